/**
 * @file pose_estimator.h
 * @brief Pose (and point depth) estimation from three image points for an eye-in-hand camera, near
 *        and at the P3P danger cylinder: an iterated error-state Kalman filter on SE(3).
 *
 * Why a filter. With three points, the pose is ill-conditioned when the optical centre is on the
 * cylinder through the points (the configuration where the 6 x 6 interaction matrix L of the three
 * points has rank 5; the paper's desired pose is on it). Along the null direction of L the image
 * does not move at first order, so a pose re-solved from each frame alone (P3P, or a Gauss-Newton
 * that restarts from the last estimate) random-walks along that direction under image noise, and the
 * depths drift with it. An eye-in-hand system knows more than one image: the rigid target, the
 * twist it applied, and its previous estimate. The filter predicts the pose with the applied twist
 * and corrects it with the image, weighting each by its uncertainty; along the unobservable direction
 * it keeps its prediction instead of following the noise.
 *
 * Conventions (ViSP's): cMo maps object-frame points to the camera frame; a twist v = (v, w) is
 * expressed in the camera frame (m/s, rad/s); the camera moved by v during dt gives
 * wMc' = wMc * exp(v dt), hence cMo' = exp(v dt)^-1 * cMo (vpExponentialMap::direct). The error
 * twist e (6-vector, m and rad) of an estimate is defined by
 *
 *     cMo_true = exp(e)^-1 * cMo_est,   i.e.  e = vpExponentialMap::inverse(cMo_est * cMo_true^-1),
 *
 * the camera displacement that brings the estimated camera onto the true one; the image then moves
 * by L e at first order, L being the stacked point interaction matrix (point_features.h) at the
 * estimate. covariance() is the covariance of e.
 *
 * The filter, per update (dt, v applied, measurement z of the N normalized points):
 *
 *     predict:  cMo- = exp(v dt)^-1 cMo,     P- = Ad P Ad^T + Q,   Ad = Ad(exp(v dt)^-1)
 *     correct (iterated, Gauss-Newton on the MAP cost |z - h(x)|^2_R + |x - x-|^2_P-):
 *               d_0 = 0;  d_{i+1} = K_i (z - h(exp(d_i)^-1 cMo-) + L_i d_i),  K_i = P- L_i^T (L_i P- L_i^T + R)^-1
 *               cMo = exp(d)^-1 cMo-,     P = (I - K L) P- (I - K L)^T + K R K^T   (Joseph form)
 *
 * with R = sigma_image^2 I and Q = diag(qt^2 I3, qr^2 I3), qt^2 = process_noise_t^2 +
 * (process_noise_rel |v_t| dt)^2 and the same for the rotation.
 *
 * With the odometry's scale errors in the state (PoseEstimatorParams::scale_prior > 0): the robot applies
 * diag(1 + eps) v, eps constant (6). The state is (cMo, eps), its error x = (e, deps), and
 *
 *     predict:  cMo- = exp(diag(1 + eps) v dt)^-1 cMo,   P- = F P F^T + diag(Q, 0),   F = [Ad  diag(v dt); 0  I]
 *     correct:  as above with H = [L 0] (the image sees the pose only), eps += the scale part of the step,
 *
 * the prior of eps being N(0, scale_prior^2 I), uncorrelated with the first pose.
 *
 * With the camera's focal scale in the state (PoseEstimatorParams::focal_prior > 0): the points are measured with
 * intrinsics whose focal lengths are 1 / c times the camera's (a calibration error common to px and py), so a frame
 * measures z = c h(x); c is constant, its prior N(1, focal_prior^2), and the first pose's error is correlated with it
 * as the image fit demands: the pose that fits the first frame moves by J dc when c moves by dc (J measured by
 * refitting the frame with c = 1 + 1e-4), so P0 = [P + J s^2 J^T, J s^2; s^2 J^T, s^2], s = focal_prior. Without a
 * metric motion c cannot be told from the depth (a target twice as far away and a focal twice as long give the same
 * image); with the robot's measured motion it can.
 *
 * With the encoders' time offset in the state (PoseEstimatorParams::time_offset_prior > 0): the pose the filter
 * carries is the camera's at the time the motion was measured, and each frame was exposed delta seconds before that.
 * The camera at the exposure is the filter's displaced back by delta along the measured motion, each step's twist
 * constant over it: within the last step cexpMo = exp(delta v_0) cMo, and further back through the steps before,
 * T = exp(r v_k) exp(dt v_{k-1}) ... exp(dt v_0), the exposure inside step k (v_0 the last step's twist), so
 *
 *     z = c h(T cMo),   H = [c L Ad(T)   0   h   -c L v_k]   (pose, scale errors, focal, offset)
 *
 * L and h at the exposure's pose; delta constant, its prior N(0, time_offset_prior^2), either way. A delta < 0 (the
 * motion read before the exposure: a robot state published at a lower rate, or buffered) puts the exposure ahead of
 * the last reading, where no step has been measured yet: the motion is extrapolated, its twist changing from step to
 * step as it did over the last one, v_{+1} = v_0 + (v_0 - v_1) over the next dt_0 and v_{+2} = v_0 + 2 (v_0 - v_1)
 * beyond, T = exp(-(a - dt_0) v_{+2}) exp(-dt_0 v_{+1}) for a = -delta > dt_0, exp(-a v_{+1}) within it, and v_k
 * above the extrapolated twist at the exposure, its error taken into R at the size of the twist's last second
 * difference, R += (c L a dd)(c L a dd)^T, dd = v_0 - 2 v_1 + v_2. No extrapolation foresees a motion's start, though:
 * so once the estimate puts the exposure ahead by more than 3 sigma (delta < -3 sigma_delta), a frame waits for the
 * next update and is corrected after its prediction, its exposure delta + dt before the new reading, inside the step
 * just measured (interpolated); that update's NIS and rows are then the waiting frame's (with its own frame's, if that
 * one is not ahead). (With the last step's twist held and no waiting, a robot starting a trip through its lag made the
 * innovations biased: a pose one frame older than its frame was refused, issue 43.) The state is held
 * as named blocks (the pose's error twist, the odometry's scale errors, the focal scale, the time offset), each with
 * its prior and its Jacobians; the correction below is written once for any of them.
 *
 * A partial frame (update(v, dt, xy, visible)): a point not seen drops its two rows from z, h, L and R, and the
 * correction runs on the rest (the NIS then has 2 x visible degrees of freedom); a frame without any point is the
 * prediction alone, P- growing by the motion's transport and Q. What a hidden point was given is never read.
 *
 * A target of dots (PoseEstimatorParams::disc_radii): h(x) of a dot is the centroid of its disc's image, the centre
 * of the ellipse of the disc (radius r, in the target's plane) seen from cMo, in closed form (circle_image.h), which
 * is what vpDot2::getCog() measures; the projection of the disc's centre differs from it by O(r^2 / Z^2), a bias that
 * the null twist carries at a singular goal. L stays the centre point's.
 *
 * Measured (apps/studies/pose_study.cpp, paper's scenario, 1000 steps of 0.04 s ending at the singular pose,
 * 20 seeds, 25 frames at rest for the initialization): depth error |Z_est - Z_true| median / p95 / max
 * 0.05 / 0.58 / 1.8 mm at 0.1 px and 0.16 / 1.4 / 5.0 mm at 0.5 px, mean NEES 5.7 and 6.6. The
 * unobservable direction is a tilt of the target about its point on the optical axis, observable at
 * second order only: a single 0.5 px frame leaves several degrees of tilt and can pick the wrong
 * branch of the near-double P3P root, hence the advice to average frames at rest before the servo.
 */
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

namespace hvs {

/// Parameters of ThreePointPoseEstimator. The defaults are the ones measured in apps/studies/pose_study.cpp.
struct PoseEstimatorParams {
  double sigma_image = 0.1 / 800;    ///< std of each measured normalized coordinate (dimensionless; px / focal in px)
  double process_noise_t = 1e-5;     ///< std of the translation execution error per step, each axis (m)
  double process_noise_r = 5e-5;     ///< std of the rotation execution error per step, each axis (rad)
  double process_noise_rel = 0.01;   ///< execution error proportional to the commanded displacement (fraction)
  unsigned int iterations = 1;       ///< Gauss-Newton iterations per update (1 = plain EKF), >= 1
  unsigned int init_iterations = 20; ///< Gauss-Newton iterations of the first-frame refinement, >= 1
  /// Initial covariance: number of Monte-Carlo re-solutions of the first frame under sigma_image
  /// (0: use the regularised Gauss-Newton information instead).
  unsigned int init_samples = 200;
  double prior_sigma_t = 0.005; ///< std of the prior pose given to initialize(), each axis (m); regularises P0
  double prior_sigma_r = 0.02;  ///< std of the prior pose given to initialize(), each axis (rad); regularises P0
  /// A first-frame candidate is consistent with the image when its RMS reprojection error is at most
  /// consistency_gate * sigma_image (dimensionless).
  double consistency_gate = 4.0;
  unsigned int seed = 1; ///< seed of the Monte-Carlo initial covariance (deterministic)
  /// The odometry's scale errors in the state: > 0 adds eps (6, the relative error of each twist component, the
  /// robot applying diag(1 + eps) v) to the state, prior N(0, scale_prior^2), constant; 0: not estimated.
  double scale_prior = 0.0;
  /// The camera's focal scale in the state: > 0 adds c (the camera's focal length over the one the measurements were
  /// normalized with, common to px and py) to the state, prior N(1, focal_prior^2), constant; 0: c = 1, not estimated.
  double focal_prior = 0.0;
  /// The encoders' time offset in the state (s): > 0 adds delta (how long after a frame's exposure the motion given
  /// with it was measured) to the state, prior N(0, time_offset_prior^2), constant; 0: delta = 0, not estimated.
  double time_offset_prior = 0.0;
  /// The jitter of each frame's exposure time against the motion's (s, >= 0): a random delay of this std, new every
  /// frame, which moves the image by c L v per second: R = sigma_image^2 I + time_jitter^2 (c L v)(c L v)^T. It does
  /// not accumulate as an execution error does. 0: none.
  double time_jitter = 0.0;
  /// A target of dots: the radius of each point's disc (m, finite, >= 0; 0: a point), one per target point; empty
  /// (the default): points. The measurement of a dot is then the centroid of its disc's image, the centre of the
  /// image ellipse (circleImageCentre(), circle_image.h), not the projection of its centre.
  std::vector<double> disc_radii;
  /// The normal of the discs' plane, object frame (any length, finite); zero (the default): the plane of the first
  /// three points.
  std::array<double, 3> disc_normal{};
};

/// What the last update did (an expected outcome, not an error).
struct PoseUpdateInfo {
  /// Normalized innovation squared z~^T S^-1 z~ at the prediction, over the rows used: chi-square with `rows` degrees
  /// of freedom under a consistent model (0 when no point was visible)
  double nis = 0.0;
  double residual_rms = 0.0;   ///< RMS of z - h(cMo) over the rows used, after the correction (normalized; 0: none)
  unsigned int iterations = 0; ///< Gauss-Newton iterations done (stops early when the step is below 1e-12)
  unsigned int rows = 0;       ///< measurement rows used: 2 per visible point (2N for a full frame, 0: predicted only)
};

/// How initialize() chose the first pose.
struct PoseInitInfo {
  unsigned int p3p_solutions = 0; ///< number of poses returned by cv::solveP3P (SOLVEPNP_AP3P), 0..4
  unsigned int candidates = 0;    ///< candidates refined: the P3P solutions plus the refinement of the prior
  unsigned int consistent = 0;    ///< candidates with RMS reprojection error <= consistency_gate * sigma
  bool from_prior = false;        ///< the chosen pose came from refining the prior (no P3P solution close to it)
  double residual_rms = 0.0;      ///< RMS reprojection error of the chosen pose (dimensionless)
  double prior_distance = 0.0;    ///< distance |dt| + Zmean * angle from the chosen pose to the prior (m)
};

/**
 * @brief All the poses cMo that project the first three target points onto xy exactly, by OpenCV's
 *        cv::solveP3P with SOLVEPNP_AP3P (Ke & Roumeliotis), on normalized coordinates.
 *
 * Up to four poses, sorted by OpenCV by their reprojection error. Near the danger cylinder two of
 * them nearly coincide, and image noise can make that pair complex, in which case it is missing from
 * the list. (SOLVEPNP_P3P returns no pose at all exactly on the cylinder, hence AP3P.)
 * Precondition: target.size() == xy.size() >= 3 (only the first three are used), all finite.
 */
std::vector<vpHomogeneousMatrix> p3pSolutions(const std::vector<vpPoint> &target,
                                              const std::vector<std::array<double, 2>> &xy);

/// The most target points a ThreePointPoseEstimator takes: 1000, the most a scenario may hold. Each frame stacks 2N
/// measurements, and the check that the points are not all collinear looks at their N^2 / 2 pairs.
constexpr std::size_t kMaxPoseTargetPoints = 1000;

/**
 * @brief Iterated error-state extended Kalman filter of the pose of a rigid target of N >= 3 points
 *        seen by an eye-in-hand camera; one object per servo run. See the file comment for the model.
 */
class ThreePointPoseEstimator
{
public:
  /**
   * @param target the target points, object-frame coordinates oX, oY, oZ (m), in measurement order.
   * @param p the filter's noises, iterations and initialisation.
   * Precondition: at least 3 and at most kMaxPoseTargetPoints finite points, not all collinear; parameters finite,
   * sigma_image > 0, process noises >= 0, iterations >= 1. Throws hvs::Exception naming the bad value otherwise.
   */
  ThreePointPoseEstimator(std::vector<vpPoint> target, const PoseEstimatorParams &p = {});

  /**
   * @brief First frame. Candidates are the AP3P solutions of the first three points and the
   *        Gauss-Newton refinement of cMo_prior, each refined on all points. Rule: among the
   *        candidates consistent with the image (RMS reprojection <= consistency_gate * sigma) the one
   *        closest to cMo_prior (|dt| + Zmean * rotation angle) wins; if none is consistent, the one
   *        with the lowest reprojection error. So a failed P3P (no solution, or the near pair gone
   *        complex under noise) falls back to refining the prior; it never throws for that.
   *
   * The initial covariance is the sample covariance of the same rule re-run on init_samples
   * synthetic images (the chosen pose's projections plus noise of std sigma_image), plus the prior
   * (prior_sigma_t, prior_sigma_r) as a regulariser; or, with init_samples = 0, the Gauss-Newton
   * information L^T L / sigma^2 regularised by the same prior. Near the cylinder the information is
   * nearly singular along one direction and overstates the uncertainty there; the Monte-Carlo
   * covariance measures the actual spread.
   *
   * @param xy measured normalized points (x, y), in target order.
   * @param cMo_prior a pose the system roughly knows (e.g. the taught, desired pose).
   * Precondition: xy.size() == number of target points, finite; cMo_prior finite.
   */
  vpHomogeneousMatrix initialize(const std::vector<std::array<double, 2>> &xy, const vpHomogeneousMatrix &cMo_prior);

  /**
   * @brief First frames, camera at rest: the frames are averaged (under Gaussian noise the mean
   *        image is a sufficient statistic for a fixed pose) and processed as one frame of noise
   *        sigma_image / sqrt(frames.size()).
   * Recommended: 25 frames (1 s at 25 Hz). Measured at the desired pose, 0.1 px: median tilt error of
   * the first pose 1.4 deg from one frame, 0.37 deg from 25, 0.19 deg from 100 (between N^-1/4 and N^-1/2).
   * Precondition: at least one frame, each as in initialize().
   */
  vpHomogeneousMatrix initialize(const std::vector<std::vector<std::array<double, 2>>> &frames,
                                 const vpHomogeneousMatrix &cMo_prior);

  /**
   * @brief One servo step.
   * @param v_applied the twist actually applied during dt (after any saturation), camera frame, m/s and rad/s.
   * @param dt the duration it was applied (s), > 0.
   * @param xy the new measurement, normalized (x, y), in target order.
   * Precondition: initialized; v_applied of size 6 and finite; dt finite > 0; xy as in initialize().
   */
  vpHomogeneousMatrix update(const vpColVector &v_applied, double dt, const std::vector<std::array<double, 2>> &xy);

  /**
   * @brief One servo step with a partial frame: the points with visible[i] false were not measured. The prediction is
   *        the same; the correction uses the visible points' rows only (their measurement, their rows of h and L, and
   *        of R), so the NIS is chi-square with 2 x (visible points) degrees of freedom (lastUpdate().rows). With no
   *        point visible the step only predicts: cMo- and P- (which grows by Q and the motion's transport), nis 0,
   *        rows 0. A hidden point's xy is never read (it may be NaN). All visible: exactly update(v_applied, dt, xy).
   * Precondition: as update(); visible.size() == the number of target points; each visible point's xy finite.
   */
  vpHomogeneousMatrix update(const vpColVector &v_applied, double dt, const std::vector<std::array<double, 2>> &xy,
                             const std::vector<bool> &visible);

  /**
   * @brief Adds the variances q (m^2, rad^2, each finite and >= 0) to the diagonal of the covariance: an execution
   *        error the caller models beyond the params' (e.g. ReachTask's constant odometry scale error). The next
   *        update() carries it with the motion.
   */
  void addProcessNoise(const std::array<double, 6> &q);
  /// The estimated scale errors eps (6; zero when PoseEstimatorParams::scale_prior is 0).
  std::array<double, 6> scaleEstimate() const { return eps_; }
  /// The estimated focal scale c (the file comment; 1 when PoseEstimatorParams::focal_prior is 0).
  double focalScale() const { return focal_; }
  /// Its standard deviation (0 when not estimated).
  double focalScaleSigma() const;
  /// The estimated time offset delta (s; the file comment; 0 when PoseEstimatorParams::time_offset_prior is 0).
  double timeOffset() const { return offset_; }
  /// Its standard deviation (s; 0 when not estimated).
  double timeOffsetSigma() const;

  const vpHomogeneousMatrix &cMo() const { return cMo_; }           ///< current estimate (object to camera)
  vpMatrix covariance() const;                                      ///< 6 x 6 covariance of the error twist (m, rad)
  std::vector<double> depths() const;                               ///< estimated Z of each target point (m)
  bool initialized() const { return initialized_; }                 ///< true once initialize() succeeded
  const PoseUpdateInfo &lastUpdate() const { return last_update_; } ///< diagnostics of the last update()
  const PoseInitInfo &initInfo() const { return init_info_; }       ///< how initialize() chose its pose
  const PoseEstimatorParams &params() const { return params_; }     ///< the parameters in use

private:
  vpHomogeneousMatrix updateMasked(const vpColVector &v_applied, double dt,
                                   const std::vector<std::array<double, 2>> &xy, const std::vector<bool> *visible);
  vpHomogeneousMatrix initializeWithSigma(const std::vector<std::array<double, 2>> &xy,
                                          const vpHomogeneousMatrix &cMo_prior, double sigma);

  std::vector<vpPoint> target_;
  PoseEstimatorParams params_;
  vpHomogeneousMatrix cMo_;
  std::array<double, 6> eps_{}; // the scale errors' estimate (scale_prior > 0)
  double focal_ = 1.0;          // the focal scale's estimate (focal_prior > 0)
  double offset_ = 0.0;         // the time offset's estimate (time_offset_prior > 0)
  std::vector<double> P_;       // row-major covariance of the error state, its blocks in the order of the file comment
  std::deque<std::pair<vpColVector, double>> history_; // the steps' twists and durations, newest first (time offset)
  struct Deferred { // a frame exposed ahead of the last reading, corrected at the next update
    std::vector<std::array<double, 2>> xy;
    std::vector<bool> visible; // empty: every point
  };
  std::optional<Deferred> deferred_;
  bool initialized_ = false;
  PoseUpdateInfo last_update_;
  PoseInitInfo init_info_;
};

} // namespace hvs
