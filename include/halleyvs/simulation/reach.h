/**
 * @file reach.h
 * @brief The simulation's Reach and PBVS: the core's hvs::ReachTask (reach_task.h) as a Controller of the simulated
 *        loop, configured from a Scenario and fed, each iteration, with the sensor's measured points (ServoState::s).
 *
 * What the task reads from the scenario: the point target, the camera's intrinsics, the image noise (floored at
 * 0.01 px for the noise-free scenarios, since the filter needs a noise > 0), the sampling time, the desired pose and
 * the robot's saturation (so that the filter predicts with the twist the simulator executes). Never the true pose,
 * nor the applied twist. The waypoint must be servoable: every target point in front of the camera and inside the
 * scenario's image there (the core task checks the first only; it does not know the image size).
 */
#pragma once

#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/reach_task.h>
#include <halleyvs/simulation/controller.h>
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
  /// The waypoint pose cMo (the desired pose when waypoint_fraction and waypoint_depth are 0: no waypoint).
  const vpHomogeneousMatrix &waypoint() const { return cwMo_; }
  /// The stage: 0 at rest, 1 to the waypoint, 2 dwelling, 3 to the goal (ReachStage).
  int stage() const { return static_cast<int>(task_.getStage()); }
  /// The filter's estimate of cMo after the last step.
  vpHomogeneousMatrix estimate() const { return task_.getPoseEstimate(); }
  /// The task itself, for its covariance and depths.
  const ReachTask &task() const { return task_; }

private:
  std::string name_;
  ReachTask task_;
  vpHomogeneousMatrix cwMo_;
  std::vector<vpFeaturePoint> points_;
};

} // namespace hvs
