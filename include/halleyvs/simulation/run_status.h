/**
 * @file run_status.h
 * @brief How a servo run goes and ends: the row of one iteration, the statuses (expected outcomes, never
 *        exceptions) and the rules that classify a run (StatusCriteria, StatusTracker), the stop that a part of the
 *        loop (sensor, depth source, target, controller) reports when the run cannot go on, and the run's summary.
 *        What the parts of the loop (run_recorder.h, trajectory_metrics.h, ...) share without the loop itself.
 */
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

namespace hvs {

/// How a run ended (an expected outcome, never an exception). The rules are those of StatusCriteria.
enum class RunStatus {
  Converged,     ///< "converged": pose errors under the tolerances for the last hold iterations
  LocalMinimum,  ///< "local-minimum": image error above its tolerance and no longer decreasing
  WrongPose,     ///< "wrong-pose": image error at the noise level, pose error above tolerance and no longer decreasing
  Diverged,      ///< "diverged": non-finite twist, a point behind the camera / out of the image, error blow-up
  MaxIterations, ///< "max-iterations": none of the above when the iterations ran out (still moving)
  LostTracking,  ///< "lost-tracking": the image sensor lost a dot (left the image, merged with another, vpDot2 threw)
  DwellLimit     ///< "dwell-limit": Reach dwelt its longest at the waypoint before its filter predicted the goal
};

/// "converged", "local-minimum", "wrong-pose", "diverged", "max-iterations", "lost-tracking" or "dwell-limit".
std::string toString(RunStatus status);

/// Every status, in the order of the tables' columns.
inline constexpr std::array<RunStatus, 7> kRunStatuses = {
    RunStatus::Converged,     RunStatus::LocalMinimum, RunStatus::WrongPose, RunStatus::Diverged,
    RunStatus::MaxIterations, RunStatus::LostTracking, RunStatus::DwellLimit};

/// A part of the loop cannot go on: the run ends with `status`; `reason` is one line, without the iteration.
struct Stop {
  RunStatus status = RunStatus::Diverged; ///< how the run ends
  std::string reason;                     ///< what happened, with the value (e.g. "point 2 left the image (u = ...)")
};

/**
 * @brief Thresholds of the classification. With e_px the RMS image error in pixels (IterationRow::e_px),
 *        q = t_err/t_tol_mm + r_err/r_tol_deg, and "stagnant" meaning the mean of a series over the last
 *        window/2 iterations is >= stagnation_ratio times its mean over the window/2 before:
 *
 *   converged      t_err <= t_tol_mm and r_err <= r_tol_deg at each of the last hold iterations;
 *   wrong-pose     not converged, e_px <= image_tol at each of the last hold iterations, q stagnant;
 *   local-minimum  mean e_px over the last hold iterations > image_tol, e_px stagnant;
 *   diverged       at any iteration (the run stops there): non-finite twist or depth, a point behind the
 *                  camera or out of the image, or e_px > max(diverge_factor * e_px(0), diverge_floor_px), or,
 *                  while the controller is on an excursion it planned (Controller::plannedImageError(): Reach's
 *                  planned waypoint, classified by the task's own stages), e_px > twice the plan's peak;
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
  /// Dots the image sensor re-detected so far (Measurement::recoveries); a CSV column in image mode only
  std::optional<unsigned int> recoveries;
  /// The controller's predicted 1 sigma of its error at the goal (Controller::predictedError(), mm and deg; NaN
  /// before its filter starts): the CSV columns pred_t_mm, pred_r_deg, for the controllers that predict only
  std::optional<std::array<double, 2>> predicted;
  /// With occlusions (scenario key occlusions): whether the sensor measured each point in this frame
  /// (Measurement::visible), the CSV columns visible1..visibleN; empty otherwise
  std::vector<bool> visible;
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
  unsigned int rank6_iterations = 0;      ///< rows whose control matrix had rank 6 (never for k = 5 ellipse features)
  unsigned int saturated_iterations = 0;  ///< rows whose twist was saturated
  double peak_v_mps = 0.0;                ///< max over rows of |(vx, vy, vz)| before saturation (m/s)
  double peak_w_dps = 0.0;                ///< max over rows of |(wx, wy, wz)| before saturation (deg/s)
  double max_depth_err_mm = 0.0;          ///< max over rows and points of |Z used - Z true| (mm)
  std::optional<unsigned int> recoveries; ///< dots re-detected by the image sensor (image mode), last row
  /// Time of the first row from which the pose tolerances (StatusCriteria) held to the last row (s, from row 0);
  /// < 0 when the last row is not within them
  double time_to_goal_s = -1.0;
  /// With occlusions: the rows in which the sensor did not measure each point (IterationRow::visible); empty otherwise
  std::vector<unsigned int> hidden_frames;
  unsigned int partial_frames = 0; ///< with occlusions: the rows in which some point was not measured
  /// The controller's own stage at the end (Controller::endStage(): Reach's task's, "arrived" when it went to its
  /// estimate of the goal without confirming the tolerance); empty for a law
  std::string stage;
};

/// Options of one run that are not part of the scenario.
struct RunOptions {
  StatusCriteria criteria;        ///< thresholds of the classification
  bool stop_early = false;        ///< stop as soon as the status is decided (divergence always stops)
  std::uint64_t noise_stream = 0; ///< stream index of the noise generator (see the file comment)
};

/// Called with each row, in order; the run keeps no rows itself.
using RowCallback = std::function<void(const IterationRow &)>;

} // namespace hvs
