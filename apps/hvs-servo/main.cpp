// hvs-servo: one closed-loop run of one control law on a scenario; writes one CSV row per iteration.
//   hvs-servo --law Ki --depth true --output ki.csv
// Exit status: 0 done (whatever the servo's outcome, printed as "status ..."), 1 output error, 2 bad option or
// scenario value, 130 / 143 interrupted by SIGINT / SIGTERM (the output file is then left as it was).
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>

#include "../common/interrupt.h"
#include "options.h"

namespace {

// What the task is told wrong and how the robot differs (issue 36), when any is set: one line, else nothing.
std::string calibrationLine(const hvs::Scenario &sc)
{
  std::string line;
  if (const auto &c = sc.reach.camera)
    line += "the task told px " + hvs::formatNumber(c->px) + " py " + hvs::formatNumber(c->py) + " u0 " +
            hvs::formatNumber(c->u0) + " v0 " + hvs::formatNumber(c->v0) + " (focal error " +
            hvs::formatNumber(100.0 * (c->px / sc.camera.px - 1.0)) + " %, the camera's px " +
            hvs::formatNumber(sc.camera.px) + " u0 " + hvs::formatNumber(sc.camera.u0) + " v0 " +
            hvs::formatNumber(sc.camera.v0) + ")";
  if (sc.robot.odometry.delay_frames > 0.0)
    line += std::string(line.empty() ? "" : "; ") + "encoders read " +
            hvs::formatNumber(sc.robot.odometry.delay_frames) + " frames after each exposure (told 0)";
  if (sc.robot.lag_model == hvs::LagModel::PerFrame)
    line += std::string(line.empty() ? "" : "; ") + "the robot's lag applied once per frame";
  return line.empty() ? line : "calibration: " + line + "\n";
}

} // namespace

int main(int argc, char **argv)
{
  hvs_apps::ServoRun run;
  if (const auto status = hvs_apps::parseServoArgs(argc, argv, run, std::cout, std::cerr))
    return *status;
  const hvs::Scenario &sc = run.sc;
  const std::string &law_name = run.law_name, &output = run.output;
  hvs::Controller *law = run.law.get();

  hvs_apps::installInterruptHandler("hvs-servo");
  try {
    std::unique_ptr<hvs::OutputFile> file; // a file written beside and renamed; a device or a FIFO written directly
    if (!output.empty()) {
      file = std::make_unique<hvs::OutputFile>(output);
      file->write(hvs::csvHeader(sc, law->predicts()) + '\n');
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    hvs::RunOptions opt;
    opt.stop_early = run.stop_early;
    const hvs::RunSummary m = hvs::runServo(sc, *law, opt, [&](const hvs::IterationRow &row) {
      hvs_apps::throwIfInterrupted();
      if (file)
        file->write(hvs::csvRow(row) + '\n');
      if (row.iter % 50 == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last > std::chrono::seconds(1)) {
          std::cerr << "hvs-servo: iteration " << row.iter << " / " << sc.servo.iterations << std::endl;
          last = now;
        }
      }
    });
    hvs_apps::throwIfInterrupted();
    if (file)
      file->commit();
    std::cout << "law " << law_name << ", depth " << hvs::toString(sc.depth) << ", noise " << sc.noise.sigma_px
              << " px (seed " << sc.noise.seed << "), lambda " << sc.servo.lambda << ", lambda1 " << sc.servo.lambda1
              << ", threshold " << sc.servo.svd_threshold << "\n";
    if (sc.measurement == hvs::MeasurementMode::Image)
      std::cout << "measurement image: rendered frames tracked by vpDot2, dot radius " << sc.image.dot_radius
                << " m, intensity noise " << sc.image.intensity_sigma << " gray levels, blur " << sc.image.blur_sigma_px
                << " px"
                << (sc.image.hasCard()
                        ? ", on a card " + hvs::formatNumber(sc.image.card_margin) +
                              " m beyond the dots in a room of gray " + std::to_string(sc.image.room_gray)
                        : std::string())
                << ", s* "
                << (sc.image.desired == hvs::DesiredSource::Exact
                        ? std::string("exact")
                        : "from " + std::to_string(sc.image.desired_frames) + " frames")
                << " (noise.sigma_px is the filter's and the classification's nominal sigma); dots re-detected: "
                << m.recoveries.value_or(0) << "\n";
    std::cout << "saturation (vpSimulatorCamera, whole twist scaled): " << sc.saturation.max_translation << " m/s, "
              << sc.saturation.max_rotation_deg << " deg/s per axis; saturated iterations: " << m.saturated_iterations
              << "\n"
              << (sc.robot.latency_frames == 0 && sc.robot.time_constant_s == 0.0 &&
                          sc.robot.odometry.kinematic_error == 0.0
                      ? std::string()
                      : "robot dynamics: latency " + std::to_string(sc.robot.latency_frames) + " frames, lag " +
                            hvs::formatNumber(sc.robot.time_constant_s) + " s, encoders' kinematic error " +
                            hvs::formatNumber(sc.robot.odometry.kinematic_error) + "; Reach's odometry " +
                            hvs::toString(sc.reach.odometry) + "\n")
              << calibrationLine(sc) << "status " << hvs::toString(m.status)
              << (m.reason.empty() ? "" : " (" + m.reason + ")") << " after " << m.iterations << " iterations\n";
    if (!sc.occlusions.empty()) {
      std::cout << "occlusions: frames hidden per dot (as the sensor reported them):";
      for (std::size_t i = 0; i < sc.target_points.size(); ++i)
        std::cout << " " << (i < m.hidden_frames.size() ? m.hidden_frames[i] : 0u);
      std::cout << "; frames with a dot hidden " << m.partial_frames << "\n";
    }
    if (m.iterations == 0) // nothing was measured: no errors to report (never "t_err 0 mm")
      std::cout << "final: not measured (the run stopped before its first iteration)\n";
    else
      std::cout << "final: t_err " << m.t_err_mm << " mm, r_err " << m.r_err_deg << " deg, |e| " << m.e_norm << " ("
                << m.e_px << " px RMS); rank 6 at " << m.rank6_iterations << " iterations; peak |v| " << m.peak_v_mps
                << " m/s, |w| " << m.peak_w_dps << " deg/s; max depth error " << m.max_depth_err_mm << " mm\n";
    if (const auto *reach = dynamic_cast<const hvs::ReachController *>(law)) {
      if (m.iterations > 0) {
        const hvs::ReachTask &task = reach->task();
        std::cout << "reach: stage " << task.getStageText() << ", dwelt " << task.getDwellFrames()
                  << " frames; time to goal ";
        if (m.time_to_goal_s < 0.0)
          std::cout << "- (not within the tolerances at the end)";
        else
          std::cout << m.time_to_goal_s << " s";
        if (task.hasPoseEstimate()) {
          const hvs::PoseSigma s = task.getPredictedError();
          std::cout << "; predicted 1 sigma " << s.t_mm << " mm, " << s.r_deg << " deg";
        }
        if (!sc.occlusions.empty()) {
          const hvs::ReachVisibility &vis = task.getVisibility();
          std::cout << "; partial frames " << vis.partial_frames << " (blind " << vis.blind_total << ")";
        }
        const hvs::MotionConsistency &c = task.getConsistency();
        if (!c.consistent)
          std::cout << "; motion model inconsistent with the image from frame " << c.flagged_at
                    << " (worst window's NIS " << c.worst_ratio << " times its bound)";
        std::cout << "\n";
        if (task.getParams().plan_waypoint && (!reach->teaching() || reach->teaching()->done)) {
          const hvs::WaypointPlan w = task.getWaypointPlan();
          std::cout << "waypoint: " << (w.feasible ? "planned" : "none feasible (the user's)") << ", fraction "
                    << w.fraction << ", depth " << w.depth << " m; predicted dwell " << w.dwell_frames
                    << " frames, time " << w.time_s << " s; peak image error " << w.peak_image_error_px
                    << " px; largest dot " << w.largest_dot_px << " px\n";
        }
      }
      if (const std::optional<hvs::GoalTeaching> &g = reach->teaching()) {
        std::cout << "goal " << hvs::toString(g->source) << ": " << (g->done ? "learnt" : "not learnt")
                  << " at the desired pose in " << g->iterations << " iterations (" << g->stage << ")";
        if (g->done)
          std::cout << "; the learnt goal is " << g->t_err_mm << " mm, " << g->r_err_deg
                    << " deg from the true desired pose (its own 1 sigma " << g->sigma.t_mm << " mm, " << g->sigma.r_deg
                    << " deg)";
        std::cout << "\n";
      }
    }
    if (!output.empty())
      std::cout << "wrote " << output << "\n";
  } catch (const hvs_apps::Interrupted &e) {
    std::cerr << "hvs-servo: " << e.getStringMessage() << std::endl;
    return 128 + e.signal();
  } catch (const vpException &e) {
    std::cerr << "hvs-servo: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
