/**
 * @file reach_task.h
 * @brief hvs::ReachTask: Reach in a user's own ViSP loop. It reaches a goal where the image cannot see one twist at
 *        first order (the paper's singular goal) by making the pose observable first; configured once, then one
 *        computeControlLaw(centroids) per frame, as vpServo.
 *
 * At such a goal (the optical centre on the danger cylinder of the first three points, e.g. one point on the optical
 * axis) the interaction matrix L* has rank 5, and the image sees its null twist only at second order: no law driven by
 * the image error can tell the goal from a pose a small tilt away along it. The task therefore servoes the estimate of
 * its own pose filter (ThreePointPoseEstimator, pose_estimator.h), fed only with the measured points and the twists it
 * commanded, and goes through a waypoint where the image sees every direction:
 *
 *   0. Rest: `rest_frames` frames at rest (v = 0); the filter starts from their mean (one frame at 0.25 px picked the
 *      wrong one of the two nearly equal P3P roots, 75 mm and 8.6 deg away, in 3 of 50 runs; docs/reach.md);
 *   1. ToWaypoint: to the waypoint, the desired pose cdMo with its optical centre moved parallel to the plane of the
 *      first three points by a fraction of the way to the axis of their danger cylinder (the line through their
 *      circumcentre along the plane's normal), then along the normal to a distance from the plane: planned to
 *      minimise the predicted time to the goal, under the image's and the workspace's constraints
 *      (`plan_waypoint`, waypoint_plan.h), or the user's `waypoint_fraction` and `waypoint_depth`;
 *   2. Dwell: there, once the estimate is within `arrive_mm` (and arrive_mm / 10 deg) of it, until the filter predicts
 *      the goal well enough: `sigmas` times the predicted sigma at the goal within `tolerance_mm` and `tolerance_deg`
 *      (goal_prediction.h: the covariance carried to the goal, the trip's odometry error `odometry_error`, and the
 *      image of `goal_frames` frames at the goal), after at least `dwell_min` frames. Every direction is observable at
 *      first order there, so the predicted variance shrinks as 1 / frames. When the tolerance cannot be confirmed
 *      (below, "A goal that cannot be confirmed"), until what the dwell can learn is;
 *   3. ToGoal: to cdMo, where the filter keeps along the null twist what it learnt at the waypoint, carried by the
 *      commanded twists, and the image corrects the other five;
 *   4. Reached: once, for `hold` frames in a row, the estimate is within a tenth of the tolerance of cdMo and
 *      `sigmas` times the filter's own sigma within the tolerance. The task keeps holding the goal. Arrived instead
 *      when the tolerance cannot be confirmed: the estimate within a tenth of the tolerance for `hold` frames.
 *
 * A goal that cannot be confirmed. `Reached` means within the tolerance at `sigmas` sigma, confirmed by the filter.
 * When what the task is told makes that impossible, it says so as soon as it knows (canConfirm() false,
 * getConfirmNote() why, getStageText()), still goes to its best estimate of the goal, and ends Arrived with the bound
 * it can promise there (getAchievedBound(), mm and deg at `sigmas` sigma). It knows at the first frame when what no
 * dwell can learn, the goal's own covariance and the focal length's stated uncertainty without the measured pose
 * (focal_sigma), alone predicts the goal beyond the tolerance; in the dwell after `dwell_min` frames when the same
 * holds of what the measured motion left of the focal scale, or when `dwell_max` frames have not predicted the goal
 * within it. The dwell then goes on until what it can learn (the filter's covariance carried to the goal) is predicted
 * within the tolerance, or until it no longer improves the whole prediction by 1 % in `dwell_min` frames, or
 * `dwell_max`. A teaching that reaches `dwell_max` ends DwellLimit at the waypoint: it has no goal to go to.
 *
 * Teaching the goal by showing (teachDesiredPose(rough), instead of setDesiredPose()): the camera stands at the goal.
 * Rest there for `teach_frames` frames (the filter starts from the first `rest_frames`, with a rough guess of the
 * goal as its prior, taught_goal.h; s*_N is the mean of all of them); to the waypoint of that first estimate; dwell
 * until the goal is predicted within `teach_margin` of the tolerance: the filter's estimate carried back by the
 * odometry commanded since the start (c0Mc cMo_est, goal_prediction.h's equation (1)) corrected by s*_N
 * (taught_goal.h); then that is the goal (getDesiredPose(), getDesiredPoseCovariance()), the camera goes back to it,
 * and the stage is Taught once the estimate has held within a tenth of the tolerance for `hold` frames. reset() then
 * starts a run to the learned goal. A goal given with its covariance (setDesiredPose(TaughtGoal)) adds it to every
 * prediction and to the final rule.
 *
 * Each stage is pose-based (the equation of the task):
 *
 *     v = lambda log(cMo_est cgMo^-1),  then  v <- v min(1, max_speed / |v_t|, max_rot / |v_w|),
 *
 * the camera twist that moves the estimated camera onto the stage's goal cgMo along the geodesic, scaled as a whole
 * within the task's own speed caps (ReachParams). The filter is predicted with that twist, saturated by
 * setVelocityLimits() when given (as vpRobot::saturateVelocities does): the twist the robot executes. A robot's own
 * limits are the user's to apply to the returned twist, as with vpServo.
 *
 * What it reads: the target model (object frame), the camera's intrinsics, the image noise, the sampling time, the
 * goal cdMo, the measured points of each frame and its own commanded twists. It never needs the true pose, nor the
 * twist the robot actually applied. With more than three points the filter uses them all; the waypoint avoids the
 * danger cylinder of the first three.
 *
 * The motion between two frames, with which the filter predicts (first that available):
 *   - measured: computeControlLaw(points, fMc), fMc the camera's pose in a fixed frame read from the robot at the
 *     frame's exposure (vpRobot::getPosition() of the end-effector times the hand-eye eMc). The filter predicts with
 *     the measured increment fMc_{n-1}^-1 fMc_n, whatever the robot's latency and lag; `odometry_error` is then the
 *     relative error of each component of the measured increments (the arm's kinematic calibration). Once a run has
 *     given fMc, every later frame must give one;
 *   - declared: ReachParams::latency_frames and time_constant (velocity_loop.h): the filter predicts with the twist
 *     the robot executes, its command delayed and lagged;
 *   - commanded: the ideal robot, each twist executed at once for one sampling period.
 *
 * What the task is told a little wrong (its calibration; docs/reach.md, "Calibration"):
 *   - the focal length (ReachParams::focal_sigma, default 1 %): a focal length f too long reads the target f farther,
 *     and a goal given in metres is reached about 5 mm per percent away, consistently with every image. With the
 *     measured pose the filter estimates the focal scale online (pose_estimator.h), from the metric motion against
 *     the image's (a trip of 0.34 m measured to encoder_error); without it the scale cannot be told from the depth,
 *     so the stated uncertainty goes into every prediction at the goal and into the final rule, and where it alone
 *     exceeds the tolerance the run ends Arrived, never Reached. A goal taught by showing is learnt in the task's own
 *     calibration and carries none of it;
 *   - the encoders' time offset (ReachParams::time_offset_sigma, default 0.04 s): with the measured pose the filter
 *     estimates how long after a frame's exposure its fMc was read, either way (a pose older than its frame: read
 *     before the exposure), the frame's camera interpolated back along the measured motion, or for an older pose
 *     extrapolated ahead and, once the offset is known, corrected a frame later inside the step then measured
 *     (pose_estimator.h); its per-frame jitter (time_jitter, 2 ms) weighs each frame by how fast the image moves;
 *   - the declared dynamics (ReachParams::dynamics_error, default 20 % of the time constant): their process noise
 *     covers a time constant that much off and a lag applied once per frame (declared_dynamics.h);
 *   - the measured motion itself (ReachParams::encoder_error, default 0.5 %): in place of odometry_error, and of the
 *     filter's per-step execution error, once the first frame gives fMc.
 * getCalibration() reports the focal scale and the time offset as estimated.
 *
 * What to state for which robot and camera. The defaults describe a lab's robot and camera that nobody has measured
 * (a user who sets nothing never gets a false Reached; where the data cannot confirm the tolerance, the run ends
 * Arrived); state better where you know better (docs/reach.md, "What to state"):
 *
 *   | your robot, camera or goal                                        | state                                    |
 *   |-------------------------------------------------------------------|------------------------------------------|
 *   | an arm with its maker's kinematics, not calibrated (default)      | encoder_error 0.005                      |
 *   | a calibrated industrial arm (links to 0.1 mm, joints to 0.01 deg) | encoder_error 0.0005                     |
 *   | ViSP's simulated arms (vpSimulatorCamera, vpSimulatorViper850:    | encoder_error 0.0005 or less (the pose   |
 *   |   getPosition() is the model's own pose)                          |   read is the model's)                   |
 *   | a robot driven by velocity, no pose read (default)                | odometry_error 0.005: 0.5 % execution    |
 *   | a camera calibrated by hand, a few checkerboard views (default)   | focal_sigma 0.01; give fMc to learn it   |
 *   | a camera calibrated carefully (many views, sub-pixel corners)     | focal_sigma 0.002                        |
 *   | a simulated camera, the images projected with the told intrinsics | focal_sigma 0                            |
 *   | the pose read when the image arrives, or published at a lower     | time_offset_sigma 0.04 (default: +-2     |
 *   |   rate (either way, up to 2 frames)                               |   frames at 2 sigma)                     |
 *   | the pose stamped with the exposure (a hardware trigger)           | time_offset_sigma 0                      |
 *   | a goal taught by showing (teachDesiredPose(), a TaughtGoal)       | nothing: it is learnt in the task's own  |
 *   |                                                                   |   calibration; focal_sigma does not count|
 *
 * The innovation monitor. When the robot does not move as the filter predicts, the image says so: the innovations
 * come out biased. Under a consistent model the normalized innovation squared (NIS, pose_estimator.h) of a frame is
 * chi-square with as many degrees of freedom as the rows it used (2N for a full frame), and its sum over the last
 * `consistency_window` frames that saw a dot with the sum of theirs. The task compares every window with the
 * chi-square quantile at `consistency_z` standard normal deviates for those degrees of freedom (Wilson-Hilferty);
 * once a window exceeds it, the motion model is inconsistent for the rest of the run (getConsistency()), and where
 * the rule of Reached (or Taught) then holds the task does not report it: stage Unconfirmed, the camera held at the
 * goal as estimated. It refuses rather than identifies the latency online: docs/reach.md gives the numbers.
 *
 * Partial frames (computeControlLaw(cogs, visible[, fMc]); DotTracker::getVisible()): a dot hidden for a moment (a
 * cable, a hand, a reflection) does not end the run.
 *   - The filter corrects with the visible dots' rows only and predicts the rest with the motion (pose_estimator.h);
 *     with no dot visible it only predicts, and its covariance grows by the motion's model and the odometry's error.
 *     A hidden dot's centroid is never read.
 *   - With no dot visible the task holds still (a zero twist; getVisibility().holding), in every stage, until one is
 *     seen again. It does not go on blind along its path: nothing then checks the motion model nor the target (the
 *     hand that hid a dot may have moved it), the estimate's error grows with the distance travelled (the odometry's
 *     relative error), and the dots come back nearer where they were lost, for the tracker. A latency or a lag the
 *     robot has still moves it after the last command; the filter predicts that with the measured pose (or the
 *     declared dynamics). With some dot visible it goes on: two dots correct four of the six directions.
 *   - At rest a frame counts only when every dot is seen (the filter starts from the mean of full frames; the
 *     teaching's s* too); a partial one waits.
 *   - The dwell counts each frame by what it informs: N dots per full frame, the dots seen in a partial one, nothing
 *     for a blind one (getDwellFrames(), dwell_min and dwell_max in full frames); the rule to leave, the predicted
 *     error at the goal, weighs a partial frame by itself (its covariance), and a blind frame decides nothing.
 *   - The final rule (Reached, Taught, Unconfirmed) holds only on frames where every dot is seen: a partial frame at
 *     the goal starts the count of `hold` frames again.
 *   - The innovation monitor skips a frame without any dot (no innovation) and counts a partial one's rows; the
 *     predicted error (getPredictedError()) is of the grown covariance over a gap.
 */
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/declared_dynamics.h>
#include <halleyvs/goal_prediction.h>
#include <halleyvs/taught_goal.h>
#include <halleyvs/velocity_loop.h>
#include <halleyvs/waypoint_plan.h>

namespace hvs {

class ThreePointPoseEstimator;

/// An unbounded workspace (ReachParams::workspace_min, workspace_max).
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// The gains, caps and filter noises of ReachTask (and of the simulation's Reach). Defaults: docs/reach.md.
struct ReachParams {
  /// Gain of each pose-based stage (1/s), > 0. 2: the exponential tail of a trip, from the speed cap's knee
  /// (max_speed / lambda = 5 cm) down to arrive_mm, takes ln(100) / 2 = 2.3 s (waypoint_plan.h's T_trip).
  double lambda = 2.0;
  /// true: the waypoint that minimises the predicted time to the goal under the image's and the workspace's
  /// constraints (waypoint_plan.h; getWaypointPlan()); false: the user's waypoint_fraction and waypoint_depth. When
  /// no candidate is feasible, the user's waypoint is used too.
  bool plan_waypoint = true;
  double waypoint_fraction = 2.0 / 3.0; ///< 1: the optical centre over the circumcentre; 0 with depth 0: none
  double waypoint_depth = 0.3;   ///< distance of the waypoint's optical centre to the target plane (m); 0: the goal's
  double image_margin_px = 20.0; ///< planning: every dot's image this far inside the image (px), finite, >= 0
  /// Planning: the largest image of a dot across (px), finite, > 0, when the target gives its discs' radii: vpDot2
  /// tracked the 12 px dots of the paper's goal, and lost the 20 px ones of the old waypoint more often (issue 22).
  double max_dot_px = 60.0;
  /// Planning: the workspace of the waypoint's optical centre in the object frame (m), a box [min, max] on each axis
  /// (the robot's reach, expressed where the target is). Default: unbounded.
  std::array<double, 3> workspace_min{{-kUnbounded, -kUnbounded, -kUnbounded}};
  std::array<double, 3> workspace_max{{kUnbounded, kUnbounded, kUnbounded}}; ///< see workspace_min
  unsigned int rest_frames = 25;  ///< frames at rest at the start (>= 1): the filter starts from their mean
  double arrive_mm = 0.5;         ///< the waypoint is reached when the estimate is within this (mm, and deg / 10), > 0
  double tolerance_mm = 1.0;      ///< the goal's translation tolerance (mm), > 0
  double tolerance_deg = 0.1;     ///< the goal's rotation tolerance (deg), > 0
  double sigmas = 3.0;            ///< the margin: sigmas times the predicted sigma within the tolerance, > 0
  unsigned int dwell_min = 25;    ///< frames at the waypoint at least, once reached
  unsigned int dwell_max = 25000; ///< frames at the waypoint at most (1000 s at 25 Hz), >= dwell_min
  /// Frames at the goal the prediction counts on (>= 1): the final stage averages them for the five directions the
  /// goal's image sees (at 0.5 px, 50 frames would leave 0.4 mm of depth, 500 leave 0.1 mm).
  unsigned int goal_frames = 500;
  unsigned int hold = 50; ///< frames in a row the final stage's rule must hold (>= 1)
  /// The robot's odometry error the prediction assumes: 1 sigma of a constant relative error of each component
  /// of the commanded motion (0.005: 0.5 %), or of the measured increments when fMc is given (the arm's kinematic
  /// error), finite, in [0, 0.5].
  double odometry_error = 0.005;
  /// The error of the robot's measured motion (computeControlLaw(..., fMc)): 1 sigma of a constant relative error of
  /// each component of the measured increments, finite, in [0, 0.5]. Default 0.005 (0.5 %): an arm with its nominal
  /// kinematics, not calibrated (its link lengths and joint offsets as the maker gives them: 0.5-1 %). A calibrated
  /// arm's kinematic model (link lengths to a tenth of a millimetre, joint offsets to a few hundredths of a degree) is
  /// 0.0005, and ViSP's simulated arms read the model itself (the file comment's table). The prediction, the filter
  /// and the planner use it in place of odometry_error once the first frame gives fMc. Told 0.05 % on an arm of 0.5 %,
  /// the filter would learn a focal scale from the encoders' depth scale and report Reached 3 mm away (issue 43).
  double encoder_error = 0.005;
  /// What the user knows of the camera's focal length: 1 sigma of its relative error (0.01: 1 %, a lab's usual
  /// calibration), finite, in [0, 0.5]. With the measured pose the filter estimates the focal scale online from the
  /// metric motion (pose_estimator.h; getCalibration()), this its prior; without it the scale cannot be told from the
  /// depth, and this uncertainty is added to every prediction at the goal and to the final rule: a task told 1 %
  /// cannot claim 1 mm at 0.5 m, and never reports Reached (set 0 for a camera known exactly). 0: known exactly.
  double focal_sigma = 0.01;
  /// The encoders' time offset (s): 1 sigma of the delay between a frame's exposure and the measured pose given with it
  /// (finite, in [0, 1]), either way: positive when the pose was read after the exposure, negative when before (a
  /// robot state published at a lower rate, or buffered). With the measured pose the filter estimates it online
  /// (pose_estimator.h), this its prior, centred on 0; 0: the pose is stamped with the exposure exactly. Default
  /// 0.04 s (one frame at 25 Hz: +-2 frames at 2 sigma).
  double time_offset_sigma = 0.04;
  /// The jitter of the measured pose's reading against the frame's exposure (s, finite, in [0, 1]): a random delay of
  /// this std, new every frame, on top of the offset (a robot's thread that moves on between the two readings; a
  /// clock's resolution). It weighs each frame's image by how fast it moves (pose_estimator.h). Default 0.002 s.
  double time_jitter = 0.002;
  /// The robot's dynamics, declared (the file comment; velocity_loop.h): a command is executed latency_frames
  /// frames after it was computed, through a first-order lag of time_constant (s). Used when fMc is not given.
  unsigned int latency_frames = 0;
  double time_constant = 0.0; ///< the lag's time constant (s), finite and >= 0; 0 with latency 0: the ideal robot
  /// The declared dynamics' uncertainty: the time constant's relative error, in [0, 1). The filter's process noise
  /// covers the motion the robot would make with a time constant this much off either way, or smoothing its command
  /// once per frame rather than continuously (declared_dynamics.h); a latency off by a frame is refused instead.
  double dynamics_error = 0.2;
  unsigned int consistency_window = 25; ///< frames of the innovation monitor's window (>= 1)
  /// The monitor's bound in standard normal deviates (> 0): 5 is a false alarm of 2.9e-7 per window.
  double consistency_z = 5.0;
  unsigned int teach_frames = 500; ///< teaching: frames at rest at the goal for s* (>= rest_frames)
  double teach_margin = 0.5; ///< teaching: sigmas times the learned goal's sigma within this part of the tolerance
  /// true: the filter estimates the odometry's six scale errors in its state (PoseEstimatorParams::scale_prior =
  /// odometry_error). false (the default): it adds their variance per trip instead, s^2 (X'^2 - X^2). The state
  /// brought the efficiency 0.02-0.12 nearer 1 in 5 of 6 conditions, but in the sweep at 0.25 px it reported one
  /// run of 640 reached 2.7 mm from the goal (docs/reach.md), where the default ended it 0.83 mm away, unreported.
  bool estimate_scale = false;
  /// Largest translation speed commanded (m/s), > 0: 0.1 m/s, a lab arm's safe speed near a target. What limits it is
  /// the motion between two frames against the tracker's search: 4 mm per frame at 25 Hz, 27 px at 0.12 m.
  double max_speed = 0.1;
  double max_rot_deg = 10.0; ///< largest rotation speed commanded (deg/s), > 0
  // The filter's random walk per step (see pose_estimator.h). The robot does not move when it is not commanded to,
  // so these are far below the loop's PoseFilterDepth (1e-5 m, 5e-5 rad): at rest the filter keeps averaging frames
  // instead of forgetting them.
  double process_noise_t = 1e-7;   ///< translation random walk per step (m), >= 0
  double process_noise_r = 1e-7;   ///< rotation random walk per step (rad), >= 0
  double process_noise_rel = 0.01; ///< the filter's execution error per step, relative to the commanded motion, >= 0
};

/// The stage of a ReachTask (see the file comment).
enum class ReachStage {
  Rest = 0,       ///< collecting the first frames at rest
  ToWaypoint = 1, ///< on the way to the waypoint
  Dwell = 2,      ///< at the waypoint
  ToGoal = 3,     ///< on the way to the goal, and holding it until the rule of Reached holds
  Reached = 4,    ///< the goal reached by the task's rule (the file comment); it keeps holding it
  /// Teaching only (teachDesiredPose()): the dwell reached dwell_max before it predicted the goal to teach_margin of
  /// the tolerance; the camera is held at the waypoint, no goal learnt. (A run to a given goal that cannot confirm
  /// the tolerance goes on to the goal and ends Arrived.)
  DwellLimit = 5,
  Taught = 6, ///< teaching: the goal learnt and the camera back at it (teachDesiredPose())
  /// The rule of Reached, Arrived (or Taught) held, but the motion model was inconsistent with the image during the
  /// run (getConsistency()): not reported; the task keeps holding the goal as estimated
  Unconfirmed = 7,
  /// The tolerance could not be confirmed at `sigmas` sigma with what the task was told (canConfirm() false, its
  /// reason getConfirmNote()), so the task went to its best estimate of the goal and holds it there; it promises
  /// getAchievedBound(), never Reached. The rule: the estimate within a tenth of the tolerance of cdMo for `hold`
  /// full frames in a row
  Arrived = 8
};

/// What the innovation monitor saw (the file comment).
struct MotionConsistency {
  bool consistent = true; ///< false once a window's NIS exceeded its bound (for the rest of the run)
  /// The sum of the NIS over the last window of frames that saw a dot: chi-square with `dof` degrees of freedom when
  /// the model is consistent
  double window_nis = 0.0;
  double bound = 0.0;          ///< its bound: the chi-square quantile at consistency_z deviates for `dof`
  unsigned long dof = 0;       ///< the window's degrees of freedom: the rows its frames used (2N W for full frames)
  unsigned int frames = 0;     ///< frames in the window so far (at most consistency_window)
  double worst_ratio = 0.0;    ///< the largest window_nis / bound of the run
  unsigned int flagged_at = 0; ///< the frame (getFrames()) whose window first exceeded the bound; 0: none
};

/// What the task saw of the target, after the last frame (computeControlLaw(..., visible); the file comment).
struct ReachVisibility {
  unsigned int visible = 0; ///< dots measured in the last frame (N for a full frame)
  /// The last frame saw no dot: the filter only predicted, and the task held still (its twist zero) instead of going
  /// on blind along its path
  bool holding = false;
  unsigned int blind_frames = 0;   ///< frames in a row without any dot, up to the last (0 when it saw one)
  unsigned int partial_frames = 0; ///< frames of the run with at least one dot hidden (blind ones included)
  unsigned int blind_total = 0;    ///< frames of the run without any dot
};

/// What the task's filter learnt of its calibration (ReachParams::focal_sigma, time_offset_sigma; getCalibration()).
struct ReachCalibration {
  bool focal_estimated = false; ///< the focal scale is in the filter's state (the measured pose, focal_sigma > 0)
  /// The camera's focal length over the one the task was told (setCameraParameters()): 1.01 when the told one is 1 %
  /// too short. Its prior mean 1.
  double focal_scale = 1.0;
  double focal_scale_sigma = 0.0; ///< its 1 sigma: the estimate's, or focal_sigma when not estimated
  bool offset_estimated =
      false;                ///< the time offset is in the filter's state (the measured pose, time_offset_sigma > 0)
  double time_offset = 0.0; ///< how long after a frame's exposure its pose was measured (s)
  double time_offset_sigma = 0.0; ///< its 1 sigma (s): the estimate's, or 0 when not estimated
};

/// "rest", "to-waypoint", "dwell", "to-goal", "reached", "dwell-limit", "taught", "unconfirmed" or "arrived".
std::string toString(ReachStage stage);

/**
 * @brief Reach as a task in the user's own loop (see the file comment). Configure it with the setters, then call
 *        computeControlLaw() once per frame with that frame's measurement, and send the twist to the robot.
 *
 * The setters may be called in any order before the first computeControlLaw(); after it they throw (the filter is
 * under way), until reset(). Bad input throws hvs::Exception naming the value.
 */
class ReachTask
{
public:
  /// With the default ReachParams, noise 0.1 px and sampling time 0.04 s; target, camera and goal unset.
  ReachTask();
  /// With `params` (validated as setParams()).
  explicit ReachTask(const ReachParams &params);
  ~ReachTask();
  ReachTask(ReachTask &&) noexcept;            ///< moves the settings and the run (its filter)
  ReachTask &operator=(ReachTask &&) noexcept; ///< moves the settings and the run (its filter)
  ReachTask(const ReachTask &) = delete;
  ReachTask &operator=(const ReachTask &) = delete;

  /// Precondition: lambda, max_speed, max_rot_deg, arrive_mm, tolerance_mm, tolerance_deg, sigmas, consistency_z
  /// finite and > 0; rest_frames, goal_frames, hold, consistency_window >= 1; dwell_max >= dwell_min;
  /// waypoint_fraction finite; waypoint_depth, odometry_error, time_constant and the process noises finite and >= 0;
  /// teach_frames >= rest_frames; teach_margin in (0, 1]; latency_frames <= 1000.
  void setParams(const ReachParams &params);
  const ReachParams &getParams() const { return p_; } ///< the parameters in use

  /// The target model: its points in the object frame (m), in the order of the measurements. Precondition: at
  /// least 3 finite points, no two coincident, the first three not collinear (their danger cylinder is the waypoint's
  /// reference).
  void setTarget(const std::vector<vpPoint> &points);
  /// The target as discs: each point the centre of a disc of radius radii[i] (m) in the plane of the first three
  /// points (a dot, as vpDot2 tracks it). The filter then measures the centroid of each disc's image, the centre of
  /// its ellipse (circle_image.h), not the projection of its centre; the planner bounds the dots' size. Precondition:
  /// as setTarget(points); one radius per point, finite and >= 0 (0: a point).
  void setTarget(const std::vector<vpPoint> &points, const std::vector<double> &radii);
  /// The discs' radii (m) of setTarget(points, radii); empty for a target of points.
  std::vector<double> getTargetRadii() const;
  /// The image size (px), each >= 1, for the planner's constraints. Default: 2 u0 x 2 v0 of the camera.
  void setImageSize(unsigned int width, unsigned int height);
  /// The camera's intrinsics (px, py, u0, v0; computeControlLaw(centroids) converts as vpPixelMeterConversion does).
  void setCameraParameters(const vpCameraParameters &cam);
  /// The standard deviation of a measured centroid, each coordinate (px), finite and > 0. Default 0.1 px.
  void setImageNoise(double sigma_px);
  /// The time between two calls of computeControlLaw() (s), finite and > 0. Default 0.04 s.
  void setSamplingTime(double dt);
  /// The goal cMo (cdMo), finite; every target point in front of the camera there. Known exactly: its covariance is
  /// zero.
  void setDesiredPose(const vpHomogeneousMatrix &cdMo);
  /// A goal known to its covariance (a taught one, loadTaughtGoal()): the covariance counts in the dwell's prediction
  /// and in the final rule. Precondition: as above; the covariance 6 x 6, finite, symmetric, its diagonal >= 0.
  void setDesiredPose(const TaughtGoal &goal);
  /// Teach the goal by showing (see the file comment): the camera stands at the goal now; the frames that follow
  /// learn it. `rough`: where the goal roughly is (some centimetres and degrees), the prior of the filter's first
  /// frames (it picks among the image's P3P roots, taught_goal.h). Precondition: the target and the camera are set,
  /// `rough` finite.
  /// Replaces any desired pose.
  void teachDesiredPose(const vpHomogeneousMatrix &rough);
  bool isTeaching() const { return teaching_; } ///< whether the run is a teaching (teachDesiredPose(), until reset())
  /**
   * @brief Optional: the robot's velocity limits (6, m/s and rad/s, each > 0), if it scales a faster twist down
   *        as vpRobot::saturateVelocities does; the filter then predicts with the twist the robot will execute.
   *        The returned twist is not saturated by them: that is the robot's. Default: none.
   */
  void setVelocityLimits(const vpColVector &v_max);
  /// Forgets the run (stage, frames, filter) and keeps the settings: the next computeControlLaw() starts at rest.
  void reset();

  /**
   * @brief The twist of this frame (6, camera frame, m/s and rad/s) from the measured centroids (pixels), in the
   *        order of the target's points, as vpDot2::getCog() gives them.
   * Precondition: the target, the camera and the goal are set; one finite centroid per target point.
   */
  vpColVector computeControlLaw(const std::vector<vpImagePoint> &cogs);
  /// computeControlLaw() from the points in normalized coordinates (vpFeaturePoint::get_x(), get_y(); Z unused).
  vpColVector computeControlLaw(const std::vector<vpFeaturePoint> &points);
  /**
   * @brief computeControlLaw(cogs) with the robot's measured pose: fMc, the camera's pose in any fixed frame (the
   *        robot's base: vpRobot::getPosition() times the hand-eye eMc), read at this frame's exposure. The filter
   *        predicts with the measured increments (the file comment). Precondition: fMc a finite homogeneous matrix
   *        (its rotation orthonormal within 1e-6); once a run has given fMc, every later frame gives one.
   */
  vpColVector computeControlLaw(const std::vector<vpImagePoint> &cogs, const vpHomogeneousMatrix &fMc);
  /// computeControlLaw(points) with the robot's measured pose fMc (as above).
  vpColVector computeControlLaw(const std::vector<vpFeaturePoint> &points, const vpHomogeneousMatrix &fMc);
  /**
   * @brief computeControlLaw(cogs) from a partial frame: visible[i] says whether dot i was measured in this frame
   *        (DotTracker::getVisible()). The filter corrects with the visible dots only and predicts the rest with the
   *        motion; a hidden dot's centroid is never read (NaN, a prediction, anything). Without any dot the task
   *        holds still (twist zero; getVisibility().holding). At rest a frame counts only when every dot is seen;
   *        the dwell counts what a frame informs (the share of the dots it saw); Reached (or Taught) is reported
   *        only on a frame where every dot is seen (the file comment). All true: exactly computeControlLaw(cogs).
   * Precondition: as computeControlLaw(cogs), with one flag per target point (visible.size() == the target's
   * size), and each visible centroid finite.
   */
  vpColVector computeControlLaw(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible);
  /// computeControlLaw(cogs, visible) with the robot's measured pose fMc (as computeControlLaw(cogs, fMc)).
  vpColVector computeControlLaw(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible,
                                const vpHomogeneousMatrix &fMc);
  /// computeControlLaw(cogs, visible) from the points in normalized coordinates.
  vpColVector computeControlLaw(const std::vector<vpFeaturePoint> &points, const std::vector<bool> &visible);
  /// computeControlLaw(points, visible) with the robot's measured pose fMc.
  vpColVector computeControlLaw(const std::vector<vpFeaturePoint> &points, const std::vector<bool> &visible,
                                const vpHomogeneousMatrix &fMc);
  /// What the task saw of the target after the last frame: the dots measured, whether it held still for want of any.
  const ReachVisibility &getVisibility() const { return visibility_; }
  /// Whether this run has been given the robot's measured pose (computeControlLaw(..., fMc)).
  bool usesMeasuredPose() const { return measured_; }
  /// The camera's focal scale and the encoders' time offset as the filter knows them after the last frame (before
  /// the filter starts: their priors).
  ReachCalibration getCalibration() const;
  /// The innovation monitor after the last frame (the file comment).
  const MotionConsistency &getConsistency() const { return consistency_; }
  /// Whether the task can still confirm the tolerance at `sigmas` sigma with what it is told (the file comment, "A
  /// goal that cannot be confirmed"): true until the first frame (what no dwell can learn alone exceeds the tolerance)
  /// or the dwell (the same after dwell_min frames, or dwell_max reached) shows it cannot. From then on the run ends
  /// Arrived (or Unconfirmed), never Reached.
  bool canConfirm() const { return confirm_note_.empty(); }
  /// Why the tolerance cannot be confirmed, one line naming what was told and what it alone leaves at the goal (empty
  /// while canConfirm()).
  const std::string &getConfirmNote() const { return confirm_note_; }
  /// What the task can promise of its error at the goal: `sigmas` times the one sigma of getPredictedError() (mm and
  /// deg; at the default 3 sigma): predicted at the goal until the camera leaves for it, the filter's own from ToGoal
  /// on. In stage Arrived, the bound it reached; in Reached, within the tolerance. Throws as getPoseEstimate().
  PoseSigma getAchievedBound() const;
  /// The stage and what it means: toString(getStage()), followed, once the tolerance cannot be confirmed, by why and
  /// by getAchievedBound(), e.g. "to-goal (cannot confirm 1 mm, 0.1 deg at 3 sigma: ...; promises 4.9 mm, 0.03 deg)".
  std::string getStageText() const;

  ReachStage getStage() const { return stage_; }     ///< the stage after the last frame
  unsigned int getFrames() const { return frames_; } ///< frames processed since the start (or reset())
  bool hasPoseEstimate() const;                      ///< whether the filter has started (after the rest frames)
  /// The filter's estimate of cMo after the last frame. Throws hvs::Exception before hasPoseEstimate().
  vpHomogeneousMatrix getPoseEstimate() const;
  /// The 6 x 6 covariance of the filter's error twist (m^2, m rad, rad^2; pose_estimator.h). Throws as
  /// getPoseEstimate().
  vpMatrix getPoseCovariance() const;
  /// The estimated depth Z of each target point (m). Throws as getPoseEstimate().
  std::vector<double> getDepths() const;
  /**
   * @brief The predicted one sigma of the error at the goal (goal_prediction.h), after the last frame: until the
   *        camera leaves for the goal, of the filter's covariance carried there, the trip's odometry and
   *        `goal_frames` frames at the goal (the dwell's rule); from ToGoal on, of the filter's own covariance. Throws
   * as getPoseEstimate().
   */
  PoseSigma getPredictedError() const;
  /// Frames dwelt at the waypoint so far, each counted by what it informed the filter: a full frame 1, a partial one
  /// the share of the dots it saw (2 of 3: 2/3), a frame without any dot 0; rounded down. dwell_min and dwell_max
  /// bound this count.
  unsigned int getDwellFrames() const
  {
    return target_.empty() ? 0U : static_cast<unsigned int>(dwelt_dots_ / target_.size());
  }
  /// The waypoint cMo (the goal when plan_waypoint is false and waypoint_fraction and waypoint_depth are 0).
  /// Precondition: target and goal set (and the camera, when plan_waypoint).
  vpHomogeneousMatrix getWaypoint() const;
  /// The planner's answer for the goal (waypoint_plan.h): the waypoint, its predicted dwell and time, the image
  /// constraints. Precondition: target, camera and goal set.
  WaypointPlan getWaypointPlan() const;
  /// The goal cdMo given to setDesiredPose(), or learnt by the teaching. Precondition: set, or learnt.
  const vpHomogeneousMatrix &getDesiredPose() const;
  /// The covariance of the goal's error twist (6 x 6; zero for a goal given exactly). Precondition: as
  /// getDesiredPose().
  const vpMatrix &getDesiredPoseCovariance() const;
  /// The goal learnt by the teaching (cdMo, covariance, frames), for saveTaughtGoal(). Precondition: stage Taught.
  TaughtGoal getTaughtGoal() const;

private:
  // visible: null for a full frame (the overloads without it), else one flag per target point.
  vpColVector run(const std::vector<vpFeaturePoint> &points, const std::vector<bool> *visible,
                  const vpHomogeneousMatrix *fMc);
  std::vector<vpFeaturePoint> normalized(const std::vector<vpImagePoint> &cogs, const std::vector<bool> *visible) const;
  vpColVector motion(const vpHomogeneousMatrix *fMc); // the twist of the motion since the last frame (over dt)
  void monitor(double nis, unsigned int rows);        // the innovation monitor (the file comment)
  vpColVector step(const vpHomogeneousMatrix *fMc);
  PoseSigma predictAtGoal() const;    // goal_prediction.h from the filter's estimate and covariance
  vpMatrix learnableAtGoal() const;   // its part a dwell shrinks: the filter's covariance carried there
  vpMatrix unlearnableAtGoal() const; // its part no dwell shrinks: the goal's own, the focal scale's
  bool withinTolerance(const PoseSigma &s, double margin) const; // sigmas s within margin times the tolerance
  std::string unlearnableNote() const;        // canConfirm()'s reason when unlearnableAtGoal() exceeds the tolerance
  void dwellStep();                           // the dwell's rule, once a frame that saw a dot (the file comment)
  vpMatrix focalCovariance() const;           // the focal scale's part of the error at the (metric) goal
  TaughtGoal carriedGoal() const;             // teaching: the estimate carried back to the start, corrected by s*
  vpHomogeneousMatrix waypointOfGoal() const; // the waypoint of cdMo_ (cdMo_ itself without one)
  bool hasWaypoint() const;                   // planned, or the user's fraction and depth not both 0
  WaypointPlanInput planInput() const;        // what the planner knows
  WaypointPlan plan() const;                  // planWaypoint() of planInput() and cdMo_, computed once for them
  void setWaypoint(const char *who);          // cwMo_ from cdMo_; throws (naming `who`) if a point is behind the camera
  double normalizedSigma() const;             // the image noise in normalized coordinates
  void requireNotStarted(const char *who) const;
  void requireEstimate(const char *who) const;

  ReachParams p_;
  std::vector<vpPoint> target_;
  std::vector<double> radii_; // the discs' radii (setTarget(points, radii)); empty: points
  // The plan is a function of planInput() and cdMo_: cached with the revision of the settings it was planned from
  // (every change of what planInput() reads, a setter, the run's first frame, reset(), a goal learnt, bumps it; a new
  // field of WaypointPlanInput needs no change here).
  struct PlanCache {
    unsigned long revision = 0;
    vpHomogeneousMatrix cdMo;
    WaypointPlan plan;
  };
  mutable std::optional<PlanCache> plan_cache_; // the last plan, with what it was planned from
  unsigned long revision_ = 0;                  // the settings' revision (PlanCache)
  unsigned int width_ = 0, height_ = 0;         // 0: 2 u0 x 2 v0
  vpCameraParameters cam_;
  double sigma_px_ = 0.1, dt_ = 0.04;
  vpHomogeneousMatrix cdMo_;
  vpMatrix goal_cov_{6, 6, 0.0}; // the goal's covariance (zero: given exactly)
  vpMatrix L_goal_;              // the interaction matrix at the goal (the run's first frame; not while teaching)
  vpColVector J_focal_;          // the pose's change at the goal per unit of focal scale, L_goal_^+ h (with L_goal_)
  vpColVector v_max_;            // empty: no limits
  bool has_target_ = false, has_camera_ = false, has_goal_ = false;
  bool metric_goal_ = false; // the goal a pose given in metres (setDesiredPose(cdMo)), not learnt in the calibration

  // The run.
  std::unique_ptr<ThreePointPoseEstimator> filter_;
  vpHomogeneousMatrix cwMo_;
  vpColVector v_prev_;
  unsigned int frames_ = 0, held_ = 0;
  unsigned int rested_ = 0;      // frames at rest counted (every dot seen)
  unsigned long dwelt_dots_ = 0; // the dots seen over the frames dwelt (N per full frame)
  std::vector<bool> seen_;       // the dots measured in this frame
  unsigned int seen_count_ = 0;  // how many
  ReachVisibility visibility_;
  PoseSigma predicted_;
  std::array<double, 6> trip_{};       // the motion predicted since the stage began (m, rad), each component
  DeclaredDynamics dynamics_;          // the declared dynamics (ideal: the commanded twists)
  std::array<double, 6> dynamics_q_{}; // the declared dynamics' error over the last step (declared_dynamics.h)
  bool measured_ = false;              // the run gives fMc
  double motion_error_ = -1.0;         // the run's odometry error: encoder_error when its first frame gave fMc
  unsigned int measured_from_ = 0;     // the frame (from 0) that first gave it
  vpHomogeneousMatrix fMc_prev_;       // the last fMc given
  MotionConsistency consistency_;
  std::string confirm_note_;           // why the tolerance cannot be confirmed; empty: it can (canConfirm())
  PoseSigma dwell_ref_;                // the prediction at the last check of the dwell's progress
  unsigned long dwell_check_ = 0;      // the dots dwelt at which the next check falls
  std::vector<double> nis_;            // the monitor's window (a ring of consistency_window NIS)
  std::vector<unsigned int> nis_rows_; // the rows (degrees of freedom) of each NIS of the ring
  unsigned long monitored_ = 0;        // frames monitored in the run
  // The teaching.
  bool teaching_ = false;
  vpHomogeneousMatrix c0Mc_;                 // the camera's commanded displacement since the start
  vpHomogeneousMatrix rough_;                // the teaching's rough guess of the goal
  std::vector<std::array<double, 2>> sstar_; // sum, then mean, of the teach frames
  unsigned int taught_frames_ = 0;
  ReachStage stage_ = ReachStage::Rest, stage_after_rest_ = ReachStage::ToWaypoint;
  std::vector<std::array<double, 2>> xy_;
  std::vector<std::vector<std::array<double, 2>>> rest_;
};

} // namespace hvs
