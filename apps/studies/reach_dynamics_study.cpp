// reach_dynamics_study: Reach on a robot's dynamics (issue 28; reach_task.h, velocity_loop.h, robot.h), over seeds
// FIRST..FIRST+N-1 from the paper's initial pose to its singular goal, pose depth, 0.1 px, 0.5 % execution scale error,
// Gaussian measurement, at most ITERATIONS iterations (a run ends when the task reports reached, unconfirmed or its
// dwell limit):
//   - part 1, the dynamics: latency L frames (robot.latency_frames) and a first-order lag tau (robot.time_constant_s),
//     for the three odometries of reach.odometry: commanded (the task's twists, the dynamics undeclared), declared (the
//     robot's L and tau told to the task) and measured (the robot's encoders, 0.2 % kinematic error);
//   - part 2, the camera's calibration: the task told a focal length (px, py) 0.5 % to 2 % too long (reach.camera),
//     the robot ideal, with the goal given (reach.goal model) and taught (reach.goal taught).
// Per condition: converged (1 mm / 0.1 deg held for the last 50 iterations), reported reached while outside the
// tolerance ("false reached"), unconfirmed (the innovation monitor refused), the median final error, the task's 3 sigma
// coverage (the final true error within 3 times its predicted 1 sigma, translation and rotation both) and the median
// time until the task reported reached.
//   reach_dynamics_study [SEEDS [FIRST [ITERATIONS [PARTS]]]]   (default 20 1 40000 dynamics,calibration)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <halleyvs/simulation/controllers.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>

namespace {

struct Row {
  unsigned int runs = 0, converged = 0, false_reached = 0, unconfirmed = 0, covered = 0;
  std::vector<double> t_err, time_s;
};

Row runCondition(hvs::Scenario sc, unsigned int seeds, unsigned int first)
{
  Row row;
  for (unsigned int k = first; k < first + seeds; ++k) {
    sc.noise.seed = k;
    const std::unique_ptr<hvs::Controller> c = hvs::makeController("Reach", sc);
    const auto &reach = dynamic_cast<const hvs::ReachController &>(*c);
    const hvs::RunSummary s = hvs::runServo(sc, *c);
    const hvs::ReachStage stage = reach.task().getStage();
    const bool converged = s.status == hvs::RunStatus::Converged;
    ++row.runs;
    row.converged += converged;
    row.false_reached += stage == hvs::ReachStage::Reached && !converged;
    row.unconfirmed += stage == hvs::ReachStage::Unconfirmed;
    row.t_err.push_back(s.t_err_mm);
    if (reach.task().hasPoseEstimate()) {
      const hvs::PoseSigma p = reach.task().getPredictedError();
      row.covered += s.t_err_mm <= 3.0 * p.t_mm && s.r_err_deg <= 3.0 * p.r_deg;
    }
    if (stage == hvs::ReachStage::Reached)
      row.time_s.push_back(s.iterations * sc.servo.sampling_time);
  }
  return row;
}

void print(const std::string &label, const Row &r)
{
  const auto med = [](const std::vector<double> &v) { return v.empty() ? -1.0 : hvs::percentile(v, 0.5); };
  std::printf("| %s | %u/%u | %u | %u | %.3f | %u/%u | ", label.c_str(), r.converged, r.runs, r.false_reached,
              r.unconfirmed, med(r.t_err), r.covered, r.runs);
  if (r.time_s.empty())
    std::printf("- |\n");
  else
    std::printf("%.1f |\n", med(r.time_s));
  std::fflush(stdout);
}

void header(const char *first)
{
  std::printf("| %s | converged | false reached | unconfirmed | median t (mm) | 3 sigma covers | median time to "
              "reached (s) |\n|---|---|---|---|---|---|---|\n",
              first);
}

} // namespace

int main(int argc, char **argv)
{
  const unsigned int seeds = argc > 1 ? static_cast<unsigned int>(std::atoi(argv[1])) : 20;
  const unsigned int first = argc > 2 ? static_cast<unsigned int>(std::atoi(argv[2])) : 1;
  const unsigned int iterations = argc > 3 ? static_cast<unsigned int>(std::atoi(argv[3])) : 40000;
  const std::string parts = argc > 4 ? argv[4] : "dynamics,calibration";
  hvs::Scenario base;
  base.depth = hvs::DepthMode::Pose;
  base.noise.sigma_px = 0.1;
  base.robot.odometry.scale_error = 0.005;
  base.servo.iterations = iterations;
  std::printf("seeds %u..%u; paper's scenario, pose depth, 0.1 px, 0.5 %% execution scale error, at most %u "
              "iterations\n\n",
              first, first + seeds - 1, iterations);
  if (parts.find("dynamics") != std::string::npos) {
    header("latency (frames), lag (s), odometry");
    const std::vector<std::pair<unsigned int, double>> dynamics = {
        {0, 0.0}, {1, 0.0}, {2, 0.0}, {3, 0.0}, {4, 0.0}, {0, 0.05}, {0, 0.1}, {0, 0.2}, {2, 0.08}, {3, 0.1}, {4, 0.2}};
    for (const auto &[latency, tau] : dynamics)
      for (const hvs::OdometrySource o :
           {hvs::OdometrySource::Commanded, hvs::OdometrySource::Declared, hvs::OdometrySource::Measured}) {
        if (latency == 0 && tau == 0.0 && o == hvs::OdometrySource::Declared)
          continue; // the same as commanded
        hvs::Scenario sc = base;
        sc.robot.latency_frames = latency;
        sc.robot.time_constant_s = tau;
        sc.reach.odometry = o;
        if (o == hvs::OdometrySource::Measured)
          sc.robot.odometry.kinematic_error = 0.002;
        char label[96];
        std::snprintf(label, sizeof label, "%u, %g, %s", latency, tau, hvs::toString(o).c_str());
        print(label, runCondition(sc, seeds, first));
      }
    std::printf("\n");
  }
  if (parts.find("calibration") != std::string::npos) {
    header("focal length error the task is told, goal");
    for (const double f : {0.0, 0.005, 0.01, 0.02})
      for (const hvs::GoalSource g : {hvs::GoalSource::Model, hvs::GoalSource::Taught}) {
        hvs::Scenario sc = base;
        sc.reach.goal = g;
        if (f != 0.0)
          sc.reach.camera =
              hvs::TaskCameraSpec{(1.0 + f) * sc.camera.px, (1.0 + f) * sc.camera.py, sc.camera.u0, sc.camera.v0};
        char label[96];
        std::snprintf(label, sizeof label, "%+g %%, %s", 100.0 * f, hvs::toString(g).c_str());
        print(label, runCondition(sc, seeds, first));
      }
  }
  return 0;
}
