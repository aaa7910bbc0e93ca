// reach_study: the tables of docs/reach.md. Reach (and, at the bar's condition, PBVS, C and Ki) over seeds
// FIRST..FIRST+N-1 in each condition of noise, odometry scale error, hand-eye error and measurement, from the paper's
// initial pose with pose depth and 1500 iterations (at the bar's condition also the candidates of makeCandidate()):
//   - converged count with its 95 % Wilson interval, median final errors and their efficiency (median / the
//     Cramer-Rao bound of 1500 frames at the goal, information_bound.h);
//   - the path (trajectory_metrics.h): median time to the goal, path length, largest excursion from the straight
//     path, peak image error; largest peak speeds;
//   - every run that did not converge: its status, final errors, Reach's stage and its filter's own error at the
//     start (after the frames at rest), at the end of the dwell and at the end (estimate against the true pose), to
//     tell a filter that was wrong from a controller that did not get there.
//   reach_study [SEEDS [FIRST [CONDITIONS]]]   (default 50 1 all; CONDITIONS: comma-separated names of the table)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

#include <halleyvs/simulation/controllers.h>
#include <halleyvs/information_bound.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>
#include <halleyvs/simulation/trajectory_metrics.h>

namespace {

struct Condition {
  std::string name;
  double noise_px, odometry, hand_eye_deg;
  hvs::MeasurementMode measurement;
  std::vector<std::string> controllers;
};

double median(const std::vector<double> &v)
{
  return v.empty() ? NAN : hvs::percentile(v, 0.5); // NaN: no run (a time to the goal needs a converged run)
}

// |translation| (mm) and |rotation| (deg) of est * truth^-1.
std::pair<double, double> poseError(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &truth)
{
  const vpColVector e = vpExponentialMap::inverse(est * truth.inverse(), 1.0);
  return {1e3 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]),
          vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]))};
}

// The controllers of hvs::makeController(), and the candidates the default Reach was chosen against (reach.h):
//   Reach/previous   the first Reach: over the circumcentre at the goal's depth, 0.01 m/s, 1 deg/s, gain 0.5, the
//                    loop filter's random walk (1e-5 m, 5e-5 rad), started from the first frame;
//   Reach/goal-depth the default but for the waypoint: over the circumcentre, at the goal's depth (0.5 m);
//   Reach/walk       the default but with the loop filter's random walk;
//   Reach/one-frame  the default but started from the first frame (rest_frames 1).
std::unique_ptr<hvs::Controller> makeCandidate(const std::string &name, const hvs::Scenario &sc)
{
  hvs::ReachParams p;
  if (name == "Reach/previous") {
    p.waypoint_fraction = 1.0;
    p.waypoint_depth = 0.0;
    p.max_speed = 0.01;
    p.max_rot_deg = 1.0;
    p.lambda = 0.5;
    p.process_noise_t = 1e-5;
    p.process_noise_r = 5e-5;
    p.rest_frames = 1;
  } else if (name == "Reach/goal-depth") {
    p.waypoint_fraction = 1.0;
    p.waypoint_depth = 0.0;
  } else if (name == "Reach/walk") {
    p.process_noise_t = 1e-5;
    p.process_noise_r = 5e-5;
  } else if (name == "Reach/one-frame") {
    p.rest_frames = 1;
  } else {
    return hvs::makeController(name, sc);
  }
  return std::make_unique<hvs::ReachController>(sc, p, name);
}

std::string g4(double x)
{
  if (std::isnan(x))
    return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

} // namespace

int main(int argc, char **argv)
{
  const unsigned int seeds = argc > 1 ? static_cast<unsigned int>(std::atoi(argv[1])) : 50;
  const unsigned int first = argc > 2 ? static_cast<unsigned int>(std::atoi(argv[2])) : 1;
  const std::string only = argc > 3 ? argv[3] : "";
  using M = hvs::MeasurementMode;
  const std::vector<Condition> conditions{
      {"bar",
       0.1,
       0.005,
       0.0,
       M::Gaussian,
       {"Reach", "PBVS", "Reach/previous", "Reach/goal-depth", "Reach/walk", "Reach/one-frame", "C", "Ki"}},
      {"noise-free", 0.0, 0.0, 0.0, M::Gaussian, {"Reach"}},
      {"noise-free-odo", 0.0, 0.005, 0.0, M::Gaussian, {"Reach"}},
      {"odo0", 0.1, 0.0, 0.0, M::Gaussian, {"Reach"}},
      {"odo2", 0.1, 0.02, 0.0, M::Gaussian, {"Reach"}},
      {"odo0-he0.5", 0.1, 0.0, 0.5, M::Gaussian, {"Reach"}},
      {"he0.5", 0.1, 0.005, 0.5, M::Gaussian, {"Reach"}},
      {"odo2-he0.5", 0.1, 0.02, 0.5, M::Gaussian, {"Reach"}},
      {"0.25px", 0.25, 0.005, 0.0, M::Gaussian, {"Reach", "Reach/one-frame"}},
      {"0.5px", 0.5, 0.005, 0.0, M::Gaussian, {"Reach", "Reach/one-frame"}},
      {"image", 0.1, 0.005, 0.0, M::Image, {"Reach", "C"}},
  };
  std::printf("seeds %u..%u; paper's initial pose, pose depth, 1500 iterations\n\n", first, first + seeds - 1);
  std::printf(
      "| condition | noise (px) | odometry | hand-eye (deg) | measurement | controller | converged [95 %% Wilson] "
      "| median t / r (mm / deg) | efficiency t / r | median time to goal (s) | median path (mm) | median "
      "excursion (mm) | median peak image error (px) | peak v (m/s), w (deg/s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::ostringstream failures;
  for (const Condition &c : conditions) {
    if (!only.empty() && ("," + only + ",").find("," + c.name + ",") == std::string::npos)
      continue;
    for (const std::string &name : c.controllers) {
      std::vector<double> t, r, ttg, path, exc, epx;
      double pv = 0.0, pw = 0.0;
      std::size_t converged = 0;
      double bound_t = NAN, bound_r = NAN;
      for (unsigned int k = first; k < first + seeds; ++k) {
        hvs::Scenario sc;
        sc.depth = hvs::DepthMode::Pose;
        sc.noise.sigma_px = c.noise_px;
        sc.noise.seed = k;
        sc.robot.odometry.scale_error = c.odometry;
        sc.robot.odometry.hand_eye_deg = c.hand_eye_deg;
        sc.measurement = c.measurement;
        if (c.noise_px > 0.0 && std::isnan(bound_t)) {
          const hvs::InformationBound b = hvs::informationBound(hvs::targetPoints(sc), sc.desired_pose.matrix(),
                                                                hvs::cameraParameters(sc), c.noise_px, 1500);
          bound_t = b.t_mm;
          bound_r = b.r_deg;
        }
        const std::unique_ptr<hvs::Controller> ctl = makeCandidate(name, sc);
        auto *reach = dynamic_cast<hvs::ReachController *>(ctl.get());
        hvs::TrajectoryMetrics metrics(sc.desired_pose.matrix(), sc.servo.sampling_time);
        vpHomogeneousMatrix last;
        std::pair<double, double> start_err{NAN, NAN}, dwell_err{NAN, NAN};
        int stage = reach ? reach->stage() : 0;
        const hvs::RunSummary s = hvs::runServo(sc, *ctl, {}, [&](const hvs::IterationRow &row) {
          metrics.push(row);
          last = row.cMo;
          if (reach) {
            if (stage == 0 && reach->stage() != 0) // the first estimate, from the frames at rest
              start_err = poseError(reach->estimate(), row.cMo);
            if (stage == 2 && reach->stage() == 3) // the estimate that carries the waypoint's knowledge back
              dwell_err = poseError(reach->estimate(), row.cMo);
            stage = reach->stage();
          }
        });
        const hvs::Trajectory tr = metrics.result();
        t.push_back(s.t_err_mm);
        r.push_back(s.r_err_deg);
        pv = std::max(pv, s.peak_v_mps);
        pw = std::max(pw, s.peak_w_dps);
        path.push_back(tr.path_mm);
        exc.push_back(tr.excursion_mm);
        epx.push_back(tr.peak_e_px);
        if (s.status == hvs::RunStatus::Converged) {
          ++converged;
          ttg.push_back(tr.time_to_goal_s);
        } else {
          failures << "| " << c.name << " | " << name << " | " << k << " | " << hvs::toString(s.status) << " | "
                   << g4(s.t_err_mm) << " / " << g4(s.r_err_deg);
          if (reach) {
            const auto end_err = reach->task().hasPoseEstimate() ? poseError(reach->estimate(), last)
                                                                 : std::pair<double, double>{NAN, NAN};
            failures << " | " << reach->stage() << " | " << g4(start_err.first) << " / " << g4(start_err.second)
                     << " | " << g4(dwell_err.first) << " / " << g4(dwell_err.second) << " | " << g4(end_err.first)
                     << " / " << g4(end_err.second);
          } else {
            failures << " | - | - | - | -";
          }
          failures << " | " << (s.reason.empty() ? "-" : s.reason) << " |\n";
        }
      }
      const hvs::Interval ci = hvs::wilsonInterval(converged, seeds);
      const double mt = median(t), mr = median(r);
      std::printf("| %s | %g | %g %% | %g | %s | %s | %zu/%u [%.2f, %.2f] | %.3g / %.3g | ", c.name.c_str(), c.noise_px,
                  100.0 * c.odometry, c.hand_eye_deg, hvs::toString(c.measurement).c_str(), name.c_str(), converged,
                  seeds, ci.lo, ci.hi, mt, mr);
      if (std::isnan(bound_t))
        std::printf("- | ");
      else
        std::printf("%.2f / %.2f | ", mt / bound_t, mr / bound_r);
      std::printf("%.3g | %.4g | %.4g | %.3g | %.3g, %.3g |\n", median(ttg), median(path), median(exc), median(epx), pv,
                  pw);
      std::fflush(stdout);
    }
  }
  std::printf("\nRuns that did not converge (Reach: its stage at the end, its filter's error t / r (mm / deg) when it "
              "started, when it left the waypoint and at the end):\n\n");
  std::printf("| condition | controller | seed | status | final t / r | stage | filter at the start | filter at the "
              "waypoint | filter at the end | reason |\n|---|---|---|---|---|---|---|---|---|---|\n%s",
              failures.str().c_str());
  return 0;
}
