// Study of the image sensor (a program, not a ctest): the tracked centroid's noise against the intensity noise, and
// its perspective bias against the closed form, at the paper's desired and initial poses; with LOSS_RUNS > 0, how
// often vpDot2 loses a dot with the camera at rest at the goal and at Reach's waypoint (reach.h), LOSS_RUNS runs of
// 1500 frames each (noise seeds 100, 101, ...).
//   build/apps/studies/image_study [FRAMES [LOSS_RUNS]]        (default 1000 frames per row, 0)
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>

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
  return 0;
}
