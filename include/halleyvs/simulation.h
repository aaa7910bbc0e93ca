/**
 * @file simulation.h
 * @brief One closed-loop run of a control law on the simulated eye-in-hand camera of a Scenario, its
 *        per-iteration rows, the classification of how it ended, and the files the apps write.
 *
 * The loop (runServo()) is a pipeline of parts, one file each. Before the first iteration the sensor records s*
 * (Sensor::teach()) and the target linearizes it (L*, H*). Then at iteration n = 0, 1, ...:
 *   1. pose: the true cMo = wMc^-1 of vpSimulatorCamera (SimulatedRobot, robot.h; wMo = identity, the run starts
 *      at the initial pose); only the sensor, the "true" depth source and the recorder read it;
 *   2. measure: the sensor (sensor.h) gives s and the image points: exact projection plus Gaussian noise, a
 *      circle's noisy contour and the ellipse fitted to it, or a rendered frame tracked by vpDot2;
 *   3. depths: the depth source (depth_source.h): the simulator's Z, the constant Z*, or the pose filter
 *      (ThreePointPoseEstimator, initialised at n = 0 with the desired pose as prior, then predicted with the
 *      twist sent at n - 1);
 *   4. linearize: the target (target.h) gives L and H at the measurement and those depths: analytic for points,
 *      numerical for a circle (at the depth source's pose; L*, H* with "desired"; H left zero for a controller
 *      that does not read it);
 *   5. control: v = controller.step(state) (controller.h; a law through LawController);
 *   6. record and move: the row of iteration n is delivered and classified (RunRecorder, run_recorder.h); v is
 *      saturated exactly as vpSimulatorCamera does (vpRobot::saturateVelocities, one scale for the whole twist)
 *      and applied, with the robot's odometry error (robot.odometry, robot.h); the depth source gets the
 *      commanded, saturated twist, never the applied one.
 * A part that cannot go on (a point out of the image, a lost dot, a failed fit, a non-finite depth or twist) ends
 * the run with its Stop.
 *
 * The pose errors are those of cdMc = cdMo * cMo^-1; for a circle, whose image does not change when the camera
 * turns about the circle's axis, of the closest pose modulo that rotation (poseErrors()).
 *
 * Noise stream: the generator of a run is std::mt19937_64 seeded with
 * splitmix64(splitmix64(noise.seed) ^ RunOptions::noise_stream). Each iteration draws, for each point
 * in order, two 53-bit uniforms (u1 in (0, 1], u2 in [0, 1)) and turns them by Box-Muller into
 * (n_u, n_v) = sqrt(-2 ln u1) (cos 2 pi u2, sin 2 pi u2). A circle draws a pair per contour point instead.
 * std::normal_distribution is not used: its algorithm is implementation-defined, this is not, so a seed gives the same
 * CSV with any standard library. The draws do not depend on the law, so all laws of one seed see the same noise.
 */
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include <halleyvs/control_law.h>
#include <halleyvs/controller.h>
#include <halleyvs/run_status.h>
#include <halleyvs/scenario.h>

namespace hvs {

/**
 * @brief Thresholds of the classification. With e_px the RMS image error in pixels (IterationRow::e_px),
 *        q = t_err/t_tol_mm + r_err/r_tol_deg, and "stagnant" meaning the mean of a series over the last
 *        window/2 iterations is >= stagnation_ratio times its mean over the window/2 before:
 *
 *   converged      t_err <= t_tol_mm and r_err <= r_tol_deg at each of the last hold iterations;
 *   wrong-pose     not converged, e_px <= image_tol at each of the last hold iterations, q stagnant;
 *   local-minimum  mean e_px over the last hold iterations > image_tol, e_px stagnant;
 *   diverged       at any iteration (the run stops there): non-finite twist or depth, a point behind the
 *                  camera or out of the image, or e_px > max(diverge_factor * e_px(0), diverge_floor_px);
 *   max-iterations otherwise at the last iteration;
 *
 * where image_tol = image_tol_sigmas * sigma_px + image_tol_floor_px. The first three need at least
 * `window` iterations (converged only `hold`).
 */
struct StatusCriteria {
  double t_tol_mm = 1.0;           ///< translation tolerance (mm): 1/8 of the paper's initial 8.1 mm
  double r_tol_deg = 0.1;          ///< rotation tolerance (deg): 1/11 of the paper's initial 1.08 deg
  unsigned int hold = 50;          ///< iterations the tolerances must hold (2 s at 0.04 s)
  unsigned int window = 250;       ///< stagnation window (10 s at 0.04 s, 5 time constants at lambda = 0.5)
  double stagnation_ratio = 0.95;  ///< "no longer decreasing": less than 5 % decrease over window/2
  double image_tol_sigmas = 3.0;   ///< image tolerance, in noise standard deviations
  double image_tol_floor_px = 0.1; ///< image tolerance floor (px), for noise-free runs
  double diverge_factor = 10.0;    ///< blow-up: image error this many times the initial one...
  double diverge_floor_px = 50.0;  ///< ...and above this (px)
};

/**
 * @brief Incremental classifier: push one iteration's errors, ask whether the status is decided.
 *        Keeps only the last max(hold, window) samples.
 */
class StatusTracker
{
public:
  /// Classifies with `criteria` for an image noise of sigma_px (px) per coordinate.
  StatusTracker(const StatusCriteria &criteria, double sigma_px);
  /// One iteration's errors: translation (mm), rotation (deg), RMS image error (px).
  void push(double t_err_mm, double r_err_deg, double e_px);
  /// Converged, LocalMinimum or WrongPose once decided by the rules above; MaxIterations while undecided.
  RunStatus decided() const;
  /// The status when the iterations ran out: decided(), which is MaxIterations if undecided.
  RunStatus final() const { return decided(); }
  double imageTolerancePx() const { return image_tol_px_; } ///< image_tol of the rules (px)

private:
  double meanOf(const std::vector<double> &ring, unsigned int from_back, unsigned int count) const;
  StatusCriteria c_;
  double image_tol_px_;
  unsigned int cap_;
  unsigned long long n_ = 0;
  std::vector<double> t_, r_, e_, q_; // rings of size cap_, sample k at index k % cap_
};

/// Options of one run that are not part of the scenario.
struct RunOptions {
  StatusCriteria criteria;        ///< thresholds of the classification
  bool stop_early = false;        ///< stop as soon as the status is decided (divergence always stops)
  std::uint64_t noise_stream = 0; ///< stream index of the noise generator (see the file comment)
};

/// One iteration, as the CSV row of hvs-servo.
struct IterationRow {
  unsigned int iter = 0;      ///< iteration index, from 0 (time = iter * sampling_time)
  std::array<double, 6> v{};  ///< twist computed by the law, before saturation (m/s, rad/s)
  std::vector<double> e;      ///< e = s - s*, k features (measured s, exact s*): 2N normalized
                              ///< coordinates of N points, or the 5 ellipse features of a circle
  unsigned int rank = 0;      ///< rank of the law's control matrix
  std::array<double, 6> sv{}; ///< its singular values, largest first (0 where fewer)
  double t_err_mm = 0.0;      ///< |translation of cdMc| (mm), cdMc = cdMo * cMo^-1
  double r_err_deg = 0.0;     ///< |theta-u of cdMc| (deg)
  std::vector<double> Z;      ///< depth used for each point (m); circle: of its centre
  std::vector<double> Z_err;  ///< depth used minus true depth, each point (m); circle: of its centre
  bool saturated = false;     ///< the simulator scaled this twist down
  double e_norm = 0.0;        ///< |e| (normalized units)
  /// RMS over the k features of e_i times featurePixelScales()[i]: in pixels, the image displacement each
  /// error stands for (points: x * px, y * py; ellipse: centre likewise, moments as contour displacement)
  double e_px = 0.0;
  vpHomogeneousMatrix cMo; ///< the true pose at this iteration (for the path metrics; not a CSV column)
};

/// How a run went.
struct RunSummary {
  RunStatus status = RunStatus::MaxIterations; ///< see StatusCriteria
  std::string reason;                          ///< one line: why diverged / stopped (empty if max-iterations)
  unsigned int iterations = 0;                 ///< rows delivered
  double t_err_mm = 0.0;                       ///< final translation error (mm), last row
  double r_err_deg = 0.0;                      ///< final rotation error (deg), last row
  double e_norm = 0.0;                         ///< final |e| (normalized units), last row
  double e_px = 0.0;                           ///< final RMS image error (px), last row
  unsigned int rank6_iterations = 0;     ///< rows whose control matrix had rank 6 (never for k = 5 ellipse features)
  unsigned int saturated_iterations = 0; ///< rows whose twist was saturated
  double peak_v_mps = 0.0;               ///< max over rows of |(vx, vy, vz)| before saturation (m/s)
  double peak_w_dps = 0.0;               ///< max over rows of |(wx, wy, wz)| before saturation (deg/s)
  double max_depth_err_mm = 0.0;         ///< max over rows and points of |Z used - Z true| (mm)
};

/// Called with each row, in order; the run keeps no rows itself.
using RowCallback = std::function<void(const IterationRow &)>;

/**
 * @brief Runs `controller` on `scenario` (see the file comment): the loop of the parts sensor.h, depth_source.h,
 *        target.h, controller.h, robot.h and run_recorder.h.
 *
 * Precondition: scenario valid (validateScenario() is called and throws hvs::Exception otherwise).
 */
RunSummary runServo(const Scenario &scenario, Controller &controller, const RunOptions &options = {},
                    const RowCallback &on_row = {});

/// runServo() of the stateless `law` (LawController). Its gains are its own (build it with lawParams()).
RunSummary runServo(const Scenario &scenario, const ControlLaw &law, const RunOptions &options = {},
                    const RowCallback &on_row = {});

/// The scenario's gains as LawParams (lambda, lambda1, svd_threshold, damping).
LawParams lawParams(const Scenario &scenario);

/// Number k of features of the scenario's target: 2N for N points, 5 for a circle.
std::size_t featureCount(const Scenario &scenario);
/// Number of depths of a row (IterationRow::Z): N for N points, 1 for a circle (its centre).
std::size_t depthCount(const Scenario &scenario);

/// The exact features s of the target seen from cMo, no noise: (x1, y1, ..., xN, yN) as vpFeaturePoint, or
/// (xc, yc, n20, n11, n02) as vpFeatureEllipse. Precondition: every (contour) point in front of the camera.
vpColVector targetFeatures(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

/**
 * @brief The pixel scale of each feature, for IterationRow::e_px, from the desired features s*.
 *
 * Points: (px, py, px, py, ...). Ellipse: (px, py, f / sqrt(n20*), f / sqrt(m*), f / sqrt(n02*)) with
 * f = sqrt(px py) and m* = (n20* + n02*) / 2: a circle of image radius r has n20 = r^2 / 4, so a change dn20 moves
 * its contour by dr = dn20 / sqrt(n20) (likewise a shear dn11 stretches its diagonals by dn11 / sqrt(m)).
 */
std::vector<double> featurePixelScales(const Scenario &scenario);

/// Whether every target point is in front of the camera at cMo (Z > 0); for a circle, every point of the
/// circle (CameraCircle::smallestDepth() > 0), as validateScenario() checks it.
bool targetInFront(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

/**
 * @brief Translation (mm) and rotation (deg) of cdMc = cdMo * cMo^-1. For a circle target, of the pose closest
 *        in rotation among those the image cannot tell from cMo (cMo turned about the circle's axis by any phi):
 *        phi in closed form, the maximum of trace(R_d R_phi^T R^T).
 */
void poseErrors(const Scenario &scenario, const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo,
                double &t_err_mm, double &r_err_deg);

/**
 * @brief The camera image of the target seen from cMo: black background, each point a white disc of
 *        radius dot_radius_m (metres, on the target), anti-aliased by 4 x 4 supersampling; a circle target is
 *        drawn as its white filled ellipse.
 */
vpImage<unsigned char> renderDots(const Scenario &scenario, const vpHomogeneousMatrix &cMo,
                                  double dot_radius_m = 0.004);

// ---- Writing results (locale-independent, byte-identical for identical values) ----

/// A double as text: 10 significant digits, shortest form, "0" for -0. Never called with non-finite values.
std::string formatNumber(double value);

/// Header of the per-iteration CSV: iter,vx..wz,e1..ek,rank,t_err_mm,r_err_deg,sv1..sv6,Z1..Zn,
/// Zerr1..Zerrn (m),saturated,e_norm,e_px, for k = featureCount() and n = depthCount().
std::string csvHeader(const Scenario &scenario);
/// One row of that CSV (no trailing newline).
std::string csvRow(const IterationRow &row);

/// Columns of a summary: status,iterations,t_err_mm,r_err_deg,e_norm,e_px,rank6_iterations,
/// saturated_iterations,peak_v_mps,peak_w_dps,max_depth_err_mm.
std::string summaryCsvHeader();
/// A summary's values in the order of summaryCsvHeader().
std::string summaryCsvFields(const RunSummary &summary);

/**
 * @brief A file written under a temporary name in the same folder and renamed onto `path` by commit():
 *        the final name never holds a partial file, and an earlier file stays untouched until commit().
 *        Destroyed without commit(), the temporary file is removed.
 */
class AtomicFile
{
public:
  /// Creates the temporary file "<dir>/.<name>.tmp-XXXXXX<ext>". Throws hvs::Exception (ioError) if it cannot.
  explicit AtomicFile(const std::string &path);
  ~AtomicFile();
  AtomicFile(const AtomicFile &) = delete;
  AtomicFile &operator=(const AtomicFile &) = delete;
  const std::string &tempPath() const { return temp_; } ///< where to write (it keeps the extension of path)
  /// Renames the temporary file onto path. Throws hvs::Exception (ioError) if it cannot.
  void commit();

private:
  std::string path_, temp_;
  bool done_ = false;
};

/// Writes `text` to `path` through an AtomicFile. Throws hvs::Exception (ioError) on failure.
void writeFileAtomically(const std::string &path, const std::string &text);

} // namespace hvs
