/**
 * @file reach.h
 * @brief The simulation's Reach and PBVS: the core's hvs::ReachTask (reach_task.h) as a Controller of the simulated
 *        loop, configured from a Scenario and fed, each iteration, with the sensor's measured points (ServoState::s).
 *
 * What the task reads from the scenario: the point target, the camera's intrinsics, the image noise (floored at
 * 0.01 px for the noise-free scenarios, since the filter needs a noise > 0), the sampling time, the desired pose,
 * the robot's saturation (so that the filter predicts with the twist the simulator executes). Never the true pose,
 * nor the applied twist, nor the odometry error drawn for the run. (makeController() sets ReachParams::odometry_error
 * to the scenario's robot.odometry.scale_error: the robot's specification, which the task's odometry model assumes.)
 *
 * The goal (scenario key reach.goal, goal_teaching.h): model, the desired pose given; image, the goal from s* alone,
 * given to the task as exact (as a classical system believes it); taught, ReachTask::teachDesiredPose() at the
 * desired pose, the learnt goal given with its covariance. The constructor does the teaching. If it did not learn a
 * goal, the run ends at its first iteration, `dwell-limit`, with the teaching's stage.
 *
 * What the filter predicts with (scenario key reach.odometry): commanded, the task's own twists; declared, the same
 * with robot.latency_frames and robot.time_constant_s declared (ReachParams::latency_frames, time_constant); measured,
 * the robot's encoders (SimulatedRobot::measuredPose(), computeControlLaw(points, fMc)), whose kinematic error
 * robot.odometry.kinematic_error is then the task's odometry_error. The measured points are given to the task in the
 * intrinsics it is told (reach.camera; the camera's own by default): a calibration error is its to bear.
 *
 * Occlusions (scenario key occlusions): the loop gives each frame's visibility (measureVisibility()), and the task
 * takes the partial frame (ReachTask::computeControlLaw(points, visible[, fMc])): it corrects with the dots measured,
 * predicts the others with the motion, holds still without any (reach_task.h). The teaching of reach.goal happens
 * before the run and sees every dot.
 *
 * The run ends when the task does: stage Reached ends it (the truth then says converged or wrong-pose), stage
 * Arrived (the tolerance could not be confirmed: the goal as estimated, ReachTask::canConfirm()) and stage Unconfirmed
 * (the goal held but the motion model inconsistent) end it with the truth's status and a reason that says the task did
 * not report it reached ("the task arrived at its best estimate of the goal without confirming it (why); it promises
 * X mm, Y deg at 3 sigma"); a teaching's DwellLimit ends it `dwell-limit`. The waypoint must be servoable: every target
 * point in front of the camera and inside the scenario's image there (the core task checks the first only; it does not
 * know the image size).
 */
#pragma once

#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/reach_task.h>
#include <halleyvs/simulation/controller.h>
#include <halleyvs/simulation/goal_teaching.h>
#include <halleyvs/simulation/task_view.h>
#include <halleyvs/simulation/scenario.h>

namespace hvs {

/// Reach (see the file comment). One object per run.
class ReachController final : public Controller
{
public:
  /// Precondition: a valid scenario with a point target. `name` is what name() returns.
  ReachController(const Scenario &scenario, const ReachParams &params = {}, std::string name = "Reach");
  LawResult step(const ServoState &state) override;
  bool usesHessians() const override { return false; }
  std::string name() const override { return name_; }
  bool predicts() const override { return true; }
  /// The task's getPredictedError() (NaN during the rest frames).
  std::optional<std::array<double, 2>> predictedError() const override;
  /// Reached, Arrived, Unconfirmed: a Stop of status Converged (the recorder then asks the truth), its reason naming
  /// the stage; DwellLimit: `dwell-limit`; none otherwise.
  std::optional<Stop> finished() const override;
  /// It takes partial frames (scenario key occlusions): measureVisibility() before step() gives the task the dots
  /// measured (ReachTask::computeControlLaw(points, visible[, fMc])).
  bool takesPartialFrames() const override { return true; }
  void measureVisibility(const std::vector<bool> &visible) override { visible_ = visible; }
  bool usesMeasuredPose() const override { return measured_; }
  void measurePose(const vpHomogeneousMatrix &fMc) override { fMc_ = fMc; }
  /// With a planned waypoint (ReachParams::plan_waypoint), from the trip to the waypoint on: the plan's largest RMS
  /// image error (WaypointPlan::peak_image_error_px). None at rest, and without a planned waypoint.
  std::optional<double> plannedImageError() const override;
  /// The task's stage (toString(ReachStage)): "arrived" when it went to its estimate of the goal unconfirmed.
  std::string endStage() const override { return toString(task_.getStage()); }
  /// The waypoint pose cMo (the desired pose when waypoint_fraction and waypoint_depth are 0: no waypoint).
  const vpHomogeneousMatrix &waypoint() const { return cwMo_; }
  /// The stage: 0 at rest, 1 to the waypoint, 2 dwelling, 3 to the goal, 4 reached, ..., 8 arrived (ReachStage).
  int stage() const { return static_cast<int>(task_.getStage()); }
  /// The filter's estimate of cMo after the last step.
  vpHomogeneousMatrix estimate() const { return task_.getPoseEstimate(); }
  /// The task itself, for its covariance and depths.
  const ReachTask &task() const { return task_; }
  /// What the teaching gave (reach.goal image or taught); none for model.
  const std::optional<GoalTeaching> &teaching() const { return teaching_; }

private:
  std::string name_;
  ReachTask task_;
  vpHomogeneousMatrix cwMo_;
  std::optional<double> planned_px_; // the plan's peak image error (a planned waypoint only)
  std::vector<vpFeaturePoint> points_;
  std::vector<std::array<double, 2>> xy_;
  std::optional<GoalTeaching> teaching_;
  TaskView view_;             // the camera as the task is told it
  bool measured_ = false;     // reach.odometry measured
  vpHomogeneousMatrix fMc_;   // the robot's measured pose of this frame
  std::vector<bool> visible_; // the dots measured in this frame (with occlusions; empty: every dot)
};

} // namespace hvs
