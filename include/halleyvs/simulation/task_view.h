/**
 * @file task_view.h
 * @brief What a ReachTask in the simulation is given each frame (reach.h, goal_teaching.h): the measured points as
 *        the task's own calibration reads them and, with reach.odometry measured, the robot's measured pose.
 *
 * The sensor gives normalized points in the camera's true intrinsics (scenario key camera). The task is told
 * reach.camera (taskCameraParameters()); it reads each pixel with those:
 *
 *     x_task = (px x + u0 - u0_task) / px_task,   y_task = (py y + v0 - v0_task) / py_task,
 *
 * the pixel (u, v) = (u0 + px x, v0 + py y) converted as vpPixelMeterConversion does with the task's intrinsics.
 * Without reach.camera the points go through unchanged.
 */
#pragma once

#include <array>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/reach_task.h>
#include <halleyvs/simulation/scenario.h>

namespace hvs {

/// See the file comment.
class TaskView
{
public:
  TaskView() = default;
  /// Precondition: a valid scenario with a point target.
  explicit TaskView(const Scenario &scenario);
  /**
   * @brief The task's twist of this frame: task.computeControlLaw() of the points `xy` (normalized, the camera's
   *        intrinsics, in target order) as the task reads them, with `fMc` when given (reach.odometry measured), and
   *        with `visible` when given (a partial frame, scenario key occlusions: ReachTask's partial-frame overloads).
   */
  vpColVector feed(ReachTask &task, const std::vector<std::array<double, 2>> &xy, const vpHomogeneousMatrix *fMc,
                   const std::vector<bool> *visible = nullptr);
  /// The points `xy` (normalized, the camera's intrinsics) as the task reads them (the file comment).
  std::vector<std::array<double, 2>> read(const std::vector<std::array<double, 2>> &xy) const;
  /// One point as the task reads it.
  std::array<double, 2> read(const std::array<double, 2> &xy) const;
  /// Whether the robot's measured pose is the task's odometry (reach.odometry measured).
  bool measured() const { return measured_; }

private:
  bool recalibrate_ = false, measured_ = false;
  std::array<double, 4> a_{1.0, 0.0, 1.0, 0.0}; // x_task = a0 x + a1, y_task = a2 y + a3
  std::vector<vpFeaturePoint> points_;
};

/// The ReachParams of the scenario's robot: odometry_error from robot.odometry (kinematic_error with reach.odometry
/// measured, scale_error otherwise), and with declared the robot's latency_frames and time_constant_s; the rest of
/// `params` kept.
ReachParams robotReachParams(const Scenario &scenario, ReachParams params);

/// What the scenario tells the task of its calibration, over `params` (hvs::ReachController applies it to any params):
/// focal_sigma and time_offset_sigma from reach.focal_sigma and reach.time_offset_sigma (0 by default: the task is
/// told the simulated camera and encoders stamped with the frame, the truth unless reach.camera or a delay say
/// otherwise), and with reach.odometry measured encoder_error = params.odometry_error (the simulation's convention:
/// odometry_error is the error of the motion the task predicts with).
ReachParams toldParams(const Scenario &scenario, ReachParams params);

} // namespace hvs
