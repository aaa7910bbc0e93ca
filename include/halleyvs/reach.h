/**
 * @file reach.h
 * @brief Reach: a controller that reaches the paper's singular goal by making the pose observable first.
 *
 * At the goal the image sees one twist only at second order (the null twist of L*), so no law driven by the image
 * error can tell the goal from a pose a small tilt away along it. Reach therefore drives the pose estimate of its own
 * pose filter (ThreePointPoseEstimator, pose_estimator.h), fed only with the measured image points (ServoState::s)
 * and the twists it commanded, and it goes through a waypoint where the image sees every direction:
 *
 *   0. at rest for `rest_frames` iterations of the servo (not the loop's servo.rest_frames, whose frames go to
 *      the loop's depth source and never to a controller): the filter starts from the mean of these frames (from a
 * single frame at 0.25 px the first pose picked the wrong one of the two nearly equal P3P roots, 75 mm and 8.6 deg
 * away, in 3 of 50 runs; docs/reach.md);
 *   1. to the waypoint: the desired pose cdMo, its optical centre moved parallel to the target plane by
 *      `waypoint_fraction` of the way to the point above the circumcentre of the first three target points (the
 *      axis of the danger cylinder), then along the plane's normal to `waypoint_depth` from the plane;
 *   2. dwell there `dwell` iterations once the estimate is within `arrive_mm` of it: the filter collects frames
 *      where every direction is observable at first order;
 *   3. to the goal cdMo, where the filter keeps along the null direction what it learnt at the waypoint, carried
 *      by the commanded twists, and the image corrects the other five.
 *
 * The default waypoint (2/3 of the way, 0.3 m from the plane: 28 mm aside and 0.2 m nearer than the goal) is the
 * pose that minimises the predicted error along the goal's null twist, sqrt(CRB at the waypoint over 500 frames,
 * transported to the goal + (0.5 % odometry error of the trip back)^2), over a grid of translations (1 cm across, 2.5
 * cm along the optical axis) whose image error stays below 45 px RMS (the loop calls a run whose image error exceeds 50
 * px and 10 times the initial one diverged): 0.034 deg, against 0.063 deg over the circumcentre at the goal's depth
 * (docs/reach.md).
 *
 * Each stage is pose-based: v = lambda log(cMo_est cgMo^-1) (the camera twist that moves the estimated camera onto
 * the goal cgMo of the stage along the geodesic), scaled as a whole so that |v| <= max_speed and |w| <= max_rot,
 * then saturated by the scenario's limits as the robot will (vpRobot::saturateVelocities). The filter is predicted
 * with that twist (the commanded one; the robot's odometry error is unknown to it). waypoint_fraction = 0 gives the
 * plain candidate "pose-based control driven by the filter" (no waypoint) when waypoint_depth is 0 too.
 *
 * What it reads: s (measured), the target model, the desired pose (as the pose that produces s*), the scenario's
 * image noise, sampling time and saturation. Never the true pose, nor the applied twist.
 */
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/controller.h>
#include <halleyvs/scenario.h>

namespace hvs {

class ThreePointPoseEstimator;

/// Parameters of ReachController.
struct ReachParams {
  double lambda = 1.0;                  ///< gain of each pose-based stage (1/s), > 0
  double waypoint_fraction = 2.0 / 3.0; ///< 1: the optical centre over the circumcentre; 0 with depth 0: none
  double waypoint_depth = 0.3;   ///< distance of the waypoint's optical centre to the target plane (m); 0: the goal's
  unsigned int rest_frames = 25; ///< iterations at rest at the start (>= 1): the filter starts from their mean
  unsigned int dwell = 500;      ///< iterations at the waypoint once reached
  double arrive_mm = 0.5;        ///< the waypoint is reached when the estimate is within this (mm, and deg / 10)
  double max_speed = 0.03;       ///< largest translation speed commanded (m/s), > 0
  double max_rot_deg = 2.0;      ///< largest rotation speed commanded (deg/s), > 0
  // The filter's random walk per step (see pose_estimator.h). The robot does not move when it is not commanded to,
  // so these are far below the loop's PoseFilterDepth (1e-5 m, 5e-5 rad): at rest the filter keeps averaging frames
  // instead of forgetting them.
  double process_noise_t = 1e-7;   ///< translation random walk per step (m)
  double process_noise_r = 1e-7;   ///< rotation random walk per step (rad)
  double process_noise_rel = 0.01; ///< the filter's execution error per step, relative to the commanded motion
};

/// The Reach controller (see the file comment). One object per run.
class ReachController final : public Controller
{
public:
  /// Precondition: a valid scenario with a point target. `name` is what name() returns.
  ReachController(const Scenario &scenario, const ReachParams &params = {}, std::string name = "Reach");
  ~ReachController() override;
  LawResult step(const ServoState &state) override;
  bool usesHessians() const override { return false; }
  std::string name() const override { return name_; }
  /// The waypoint pose cMo (the desired pose when waypoint_fraction and waypoint_depth are 0: no waypoint).
  const vpHomogeneousMatrix &waypoint() const { return cwMo_; }
  /// The stage: 0 at rest, 1 to the waypoint, 2 dwelling, 3 to the goal.
  int stage() const { return stage_; }
  /// The filter's estimate of cMo after the last step.
  vpHomogeneousMatrix estimate() const;

private:
  LawResult &diagnostics(LawResult &res, const ServoState &state) const;

  ReachParams p_;
  std::string name_;
  std::unique_ptr<ThreePointPoseEstimator> filter_;
  vpHomogeneousMatrix cdMo_, cwMo_;
  vpColVector v_max_, v_prev_;
  double dt_;
  unsigned int steps_ = 0, dwelt_ = 0;
  int stage_ = 0, stage_after_rest_ = 1;
  std::vector<std::array<double, 2>> xy_;
  std::vector<std::vector<std::array<double, 2>>> rest_;
};

} // namespace hvs
