/**
 * @file waypoint_plan.h
 * @brief Where hvs::ReachTask dwells: the waypoint that minimises the predicted time to the goal, under the image's
 *        and the workspace's constraints.
 *
 * A candidate waypoint W(f, d) is the goal cdMo with its optical centre moved parallel to the plane of the first
 * three target points by a fraction f of the way to the axis of their danger cylinder (the line through their
 * circumcentre along the plane's normal), then along the normal to the distance d from the plane; its rotation is the
 * goal's (waypointPose()). Its predicted time to the goal is
 *
 *     T(W) = T_trip(|cdMo -> W|, arrive) + dt N(W) + T_trip(|W -> cdMo|, tolerance / 10) + dt hold        (1)
 *
 * with T_trip the time of the pose-based stage v = lambda e, its translation capped at max_speed and its rotation at
 * max_rot: a distance D at the cap down to c / lambda, then an exponential tail down to a,
 *
 *     T_trip(D, a) = max(0, D - c / lambda) / c + ln(min(D, c / lambda) / a) / lambda        (for D > a; else 0),
 *
 * the larger of the translation's and the rotation's. N(W) is the dwell the carried covariance needs: the fewest
 * frames, from dwell_min to dwell_max, for which
 *
 *     P_N    = (N L_W^T L_W / sigma^2)^-1                                    (the Fisher information of N frames at W)
 *     P_goal = fuseGoalImage(carryToGoal(P_N, W, cdMo, odometry_error), L*, sigma, goal_frames)  (goal_prediction.h)
 *
 * has sigmas * poseSigma(P_goal + goal covariance) within the tolerance. L_W and L* are the stacked point interaction
 * matrices at W and at the goal, sigma the image noise in normalized coordinates. The frames of the way are not
 * counted, nor the rest's, so N overstates the dwell a little (the task's own rule ends it, reach_task.h).
 *
 * A candidate is feasible when, at `path_samples` poses along the straight path of the optical centre from the goal
 * to W (the rotation being the goal's along it),
 *   - every target point is in front of the camera, and its image (the disc's ellipse when the target gives radii:
 *     its centre plus or minus its semi-major axis) at least `margin_px` inside the image;
 *   - each disc's image at most `max_dot_px` across (the size vpDot2 tracks);
 * and W's optical centre is inside the workspace box (object frame), and N(W) <= dwell_max. The initial pose is not
 * known when the task plans (getWaypoint() answers before the first frame), so the path is planned from the goal;
 * a start near the goal (the paper's is 8 mm away) makes it the path the camera takes.
 *
 * The grid: f in {0, 1/6, ..., 1} and d from `depth_step` to the goal's own distance to the plane, by `depth_step`.
 * The plan is the feasible candidate of least T (the first found among equals, f from 1 down, d from near to far);
 * none feasible is an expected outcome (WaypointPlan::feasible). feasible_count counts the candidates that met the
 * constraints and could beat the best found before them.
 */
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

namespace hvs {

/**
 * @brief The candidate waypoint W(f, d) of the file comment: cdMo with its optical centre moved by `fraction` of the
 *        way to the danger cylinder's axis parallel to the plane of the first three points, then along its normal to
 *        `depth` from it (depth 0: the goal's own distance).
 * Precondition: at least 3 target points, the first three not collinear.
 */
vpHomogeneousMatrix waypointPose(const vpHomogeneousMatrix &cdMo, const std::vector<vpPoint> &target, double fraction,
                                 double depth);

/// What the planner knows: the task's target, camera, noise, caps and tolerances (reach_task.h's ReachParams).
struct WaypointPlanInput {
  std::vector<vpPoint> target;         ///< the target points (object frame, m), >= 3
  std::vector<double> radii;           ///< the radius of each point's disc (m); empty: points
  vpCameraParameters cam;              ///< the camera's intrinsics
  unsigned int width = 640;            ///< image width (px), >= 1
  unsigned int height = 480;           ///< image height (px), >= 1
  double sigma_px = 0.1;               ///< image noise of each coordinate (px), > 0
  double dt = 0.04;                    ///< sampling time (s), > 0
  double lambda = 2.0;                 ///< gain of the pose-based stages (1/s), > 0
  double max_speed = 0.1;              ///< translation cap (m/s), > 0
  double max_rot_deg = 10.0;           ///< rotation cap (deg/s), > 0
  double arrive_mm = 0.5;              ///< the waypoint is reached within this (mm), > 0
  double tolerance_mm = 1.0;           ///< goal tolerance (mm), > 0
  double tolerance_deg = 0.1;          ///< goal tolerance (deg), > 0
  double sigmas = 3.0;                 ///< sigmas times the predicted sigma within the tolerance, > 0
  double odometry_error = 0.005;       ///< relative odometry error of each twist component (1 sigma), >= 0
  unsigned int goal_frames = 500;      ///< frames at the goal the prediction counts on, >= 1
  unsigned int dwell_min = 25;         ///< least dwell (frames)
  unsigned int dwell_max = 25000;      ///< largest dwell (frames), >= dwell_min
  unsigned int hold = 50;              ///< frames the final rule holds (frames)
  vpMatrix goal_covariance{6, 6, 0.0}; ///< the goal's own covariance (6 x 6; zero: known exactly)
  double margin_px = 20.0;             ///< every dot's image this far inside the image (px), >= 0
  double max_dot_px = 60.0;            ///< largest image of a disc across (px), > 0
  /// The workspace of the waypoint's optical centre, object frame (m): the lower corner of a box.
  std::array<double, 3> workspace_min{{-std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity()}};
  /// The upper corner of that box (m).
  std::array<double, 3> workspace_max{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::infinity()}};
  double depth_step = 0.005;      ///< the grid's step of d (m), > 0
  unsigned int path_samples = 20; ///< poses checked along the path, >= 1
};

/// The plan (see the file comment).
struct WaypointPlan {
  bool feasible = false;           ///< whether a candidate met every constraint (else the rest is the goal's)
  vpHomogeneousMatrix cwMo;        ///< the waypoint cMo
  double fraction = 0.0;           ///< its f
  double depth = 0.0;              ///< its d (m)
  double time_s = 0.0;             ///< its predicted time to the goal T (s), equation (1)
  double trip_s = 0.0;             ///< of which the two trips and the hold (s)
  unsigned int dwell_frames = 0;   ///< of which the dwell N (frames)
  double peak_image_error_px = 0;  ///< the largest RMS image error from the goal's image along the path (px)
  double largest_dot_px = 0;       ///< the largest disc's image across along the path (px; 0 for points)
  unsigned int candidates = 0;     ///< candidates tried
  unsigned int feasible_count = 0; ///< candidates feasible that could beat the best found before them
};

/**
 * @brief The feasible candidate of least predicted time (the file comment), from the goal cdMo.
 * Precondition: in's fields as documented (>= 3 target points, radii empty or one per point, finite and >= 0);
 * every target point in front of the camera at cdMo. Throws hvs::Exception naming the bad value otherwise.
 */
WaypointPlan planWaypoint(const WaypointPlanInput &in, const vpHomogeneousMatrix &cdMo);

/// The predicted dwell N(W) of equation (1) at the waypoint cwMo; none when even dwell_max frames do not bring the
/// goal within the tolerance. Precondition: as planWaypoint(), every point in front at cwMo.
std::optional<unsigned int> predictedDwell(const WaypointPlanInput &in, const vpHomogeneousMatrix &cwMo,
                                           const vpHomogeneousMatrix &cdMo);

} // namespace hvs
