// Study of the image sensor (a program, not a ctest): the tracked centroid's noise against the intensity noise, and
// its perspective bias against the closed form, at the paper's desired and initial poses; with LOSS_RUNS > 0, how
// often vpDot2 loses a dot with the camera at rest at the goal and at Reach's waypoint (reach.h), LOSS_RUNS runs of
// 1500 frames each (noise seeds 100, 101, ...); last, what the chain delivers against the pose filter's model (white
// noise of 0.1 px): the bias, standard deviation and frame-to-frame correlation of the centroid errors against the
// true projections, at rest and moving (FRAMES frames each).
//   build/apps/studies/image_study [FRAMES [LOSS_RUNS]]        (default 1000 frames per row, 0)
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/simulation/image_dot_sensor.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>

namespace {

// Mean and standard deviation (px) of the tracked centroids minus the projections of the dots' centres.
struct Stats {
  double bias[6] = {0}, sd = 0;
  int lost_at = -1;
  unsigned int recoveries = 0;
};

Stats measure(const hvs::Scenario &sc, const vpHomogeneousMatrix &cMo, int frames)
{
  const auto target = hvs::makeTarget(sc);
  const vpColVector s0 = target->features(cMo);
  hvs::ImageDotSensor sensor(sc, *target, 3);
  hvs::Measurement m;
  Stats st;
  double ss = 0;
  int n = 0;
  for (int f = 0; f < frames; ++f, ++n) {
    if (sensor.measure(cMo, m)) {
      st.lost_at = f;
      break;
    }
    for (unsigned int k = 0; k < 6; ++k) {
      const double d = (m.s[k] - s0[k]) * 800.0;
      st.bias[k] += d;
      ss += d * d;
    }
  }
  st.recoveries = sensor.recoveries();
  for (double &b : st.bias)
    b /= std::max(n, 1);
  double b2 = 0;
  for (double b : st.bias)
    b2 += b * b;
  st.sd = std::sqrt(std::max(0.0, ss / std::max(6 * n, 1) - b2 / 6));
  return st;
}

// Centroid errors e_k (px) against the exact projections along the poses pose(0..frames-1): the RMS over the 6
// coordinates of their means (bias), their standard deviation about the means, and the correlation of the
// fluctuations at lags 1 and 10 (pooled over the coordinates).
struct ErrorStats {
  double bias_rms = 0, sd = 0, rho1 = 0, rho10 = 0;
  bool lost = false;
};

template <class Pose> ErrorStats errorStats(const hvs::Scenario &sc, int frames, Pose pose)
{
  const auto target = hvs::makeTarget(sc);
  hvs::ImageDotSensor sensor(sc, *target, 5);
  hvs::Measurement m;
  std::vector<std::array<double, 6>> e;
  for (int f = 0; f < frames; ++f) {
    const vpHomogeneousMatrix cMo = pose(f);
    if (sensor.measure(cMo, m))
      return {0, 0, 0, 0, true};
    const vpColVector s0 = target->features(cMo);
    std::array<double, 6> d{};
    for (unsigned int k = 0; k < 6; ++k)
      d[k] = (m.s[k] - s0[k]) * 800.0;
    e.push_back(d);
  }
  ErrorStats st;
  double mean[6] = {0}, var = 0, c1 = 0, c10 = 0;
  for (const auto &d : e)
    for (int k = 0; k < 6; ++k)
      mean[k] += d[k] / frames;
  for (const double m : mean)
    st.bias_rms += m * m / 6.0;
  st.bias_rms = std::sqrt(st.bias_rms);
  for (int f = 0; f < frames; ++f)
    for (int k = 0; k < 6; ++k) {
      const double a = e[f][k] - mean[k];
      var += a * a;
      if (f >= 1)
        c1 += a * (e[f - 1][k] - mean[k]);
      if (f >= 10)
        c10 += a * (e[f - 10][k] - mean[k]);
    }
  st.sd = std::sqrt(var / (6.0 * frames));
  st.rho1 = c1 / var;
  st.rho10 = c10 / var;
  return st;
}

} // namespace

int main(int argc, char **argv)
{
  const int frames = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int loss_runs = argc > 2 ? std::atoi(argv[2]) : 0;
  hvs::Scenario sc;
  sc.measurement = hvs::MeasurementMode::Image;
  std::cout << std::setprecision(4);
  std::cout << "centroid noise at the desired pose, " << frames << " frames (dot radius " << sc.image.dot_radius
            << " m):\nintensity_sigma,centroid_sigma_px,lost_at_frame\n";
  for (double sigma : {0.0, 10.0, 20.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0}) {
    sc.image.intensity_sigma = sigma;
    const Stats st = measure(sc, sc.desired_pose.matrix(), frames);
    std::cout << sigma << "," << st.sd << "," << st.lost_at << "\n";
  }
  sc.image.intensity_sigma = hvs::ImageSpec{}.intensity_sigma;
  std::cout << "\nperspective bias (px): ellipse centre - image of the disc's centre (closed form), and the mean\n"
               "tracked centroid - image of the centre over the frames (intensity_sigma "
            << sc.image.intensity_sigma
            << ", and noise-free)\npose,dot,closed_u,closed_v,tracked_u,tracked_v,"
               "noise_free_u,noise_free_v\n";
  for (const auto &[name, pose] : {std::pair{"initial", sc.initial_pose}, std::pair{"desired", sc.desired_pose}}) {
    const vpHomogeneousMatrix cMo = pose.matrix();
    const Stats noisy = measure(sc, cMo, frames);
    hvs::Scenario clean = sc;
    clean.image.intensity_sigma = 0;
    const Stats free = measure(clean, cMo, 1);
    const vpColVector s0 = hvs::makeTarget(sc)->features(cMo);
    for (std::size_t i = 0; i < 3; ++i) {
      const hvs::CameraCircle k = hvs::circleInCamera(cMo, sc.target_points[i], {0, 0, 1}, sc.image.dot_radius);
      const vpColVector e = hvs::circleImageFeatures(k.centre, k.normal, k.radius);
      std::cout << name << "," << i + 1 << "," << (e[0] - s0[2 * i]) * 800 << "," << (e[1] - s0[2 * i + 1]) * 800 << ","
                << noisy.bias[2 * i] << "," << noisy.bias[2 * i + 1] << "," << free.bias[2 * i] << ","
                << free.bias[2 * i + 1] << "\n";
    }
  }
  if (loss_runs > 0) {
    std::cout << "\nvpDot2 losses at rest, " << loss_runs << " runs of 1500 frames (intensity_sigma "
              << sc.image.intensity_sigma << ")\npose,runs_that_lost_a_dot,runs,frames_tracked,recoveries\n";
    const hvs::ReachController reach(sc);
    for (const auto &[name, cMo] :
         {std::pair{"goal", sc.desired_pose.matrix()}, std::pair{"Reach's waypoint", reach.waypoint()}}) {
      int lost = 0;
      long tracked = 0, recoveries = 0;
      for (int r = 0; r < loss_runs; ++r) {
        hvs::Scenario s = sc;
        s.noise.seed = 100 + static_cast<unsigned int>(r);
        const Stats st = measure(s, cMo, 1500);
        lost += st.lost_at >= 0 ? 1 : 0;
        tracked += st.lost_at >= 0 ? st.lost_at : 1500;
        recoveries += st.recoveries;
      }
      std::cout << name << "," << lost << "," << loss_runs << "," << tracked << "," << recoveries << "\n";
    }
  }
  {
    std::cout << "\ncentroid errors against the exact projections, " << frames
              << " frames (the filter assumes white noise of " << sc.noise.sigma_px
              << " px)\ncondition,bias_rms_px,sd_px,rho_lag1,rho_lag10\n";
    const hvs::ReachController reach(sc);
    const vpHomogeneousMatrix goal = sc.desired_pose.matrix();
    const vpHomogeneousMatrix &waypoint = reach.waypoint();
    const vpHomogeneousMatrix initial = sc.initial_pose.matrix();
    // Moving: from the initial pose to the goal along the geodesic (vpExponentialMap of the log), in `frames` frames;
    // and sideways at 1 and 3 mm/s (0.04 s a frame: 0.064 and 0.19 px a frame; 192 px over 1000 frames at 3).
    const vpColVector v = vpExponentialMap::inverse(initial.inverse() * goal, 1.0);
    auto print = [&](const std::string &name, const ErrorStats &st) {
      std::cout << name << ",";
      if (st.lost)
        std::cout << "lost\n";
      else
        std::cout << st.bias_rms << "," << st.sd << "," << st.rho1 << "," << st.rho10 << "\n";
    };
    print("at rest at the goal", errorStats(sc, frames, [&](int) { return goal; }));
    print("at rest at Reach's waypoint", errorStats(sc, frames, [&](int) { return waypoint; }));
    print("at rest at the initial pose", errorStats(sc, frames, [&](int) { return initial; }));
    print("initial pose to the goal", errorStats(sc, frames, [&](int f) {
            return initial * vpExponentialMap::direct(v * (static_cast<double>(f) / frames), 1.0);
          }));
    for (double mm_s : {1.0, 3.0})
      print("sideways at " + std::to_string(static_cast<int>(mm_s)) + " mm/s", errorStats(sc, frames, [&](int f) {
              vpHomogeneousMatrix cMo = goal;
              cMo[0][3] -= mm_s * 1e-3 * 0.04 * f;
              return cMo;
            }));
  }
  return 0;
}
