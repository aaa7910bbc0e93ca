/**
 * @file run_recorder.h
 * @brief The bookkeeping part of the loop: one iteration's row (IterationRow), the run's summary (RunSummary) and
 *        its classification (StatusTracker, the blow-up bound and the early stop of RunOptions).
 */
#pragma once

#include <halleyvs/simulation/run_status.h>
#include <halleyvs/simulation/target.h>

namespace hvs {

/// See the file comment. It reads the true pose, for the errors it reports; nothing it holds goes back into the loop.
class RunRecorder
{
public:
  /// Precondition: a valid scenario; `target` outlives the recorder.
  RunRecorder(const Scenario &scenario, const Target &target, const RunOptions &options, const RowCallback &on_row);
  /**
   * @brief Records iteration `it`: the law's result, the state (s, s*), the true pose, the depths used and
   *        whether the twist was saturated. Delivers the row to the callback.
   * @return true when the run ends here: the image error blew up (`diverged`) or, with stop_early, the status is
   *         decided.
   */
  bool record(unsigned int it, const LawResult &result, const ServoState &state, const vpHomogeneousMatrix &cMo,
              const DepthEstimate &depths, bool saturated);
  /// The sensor's recoveries so far (Measurement::recoveries), for the next record() and the summary.
  void noteRecoveries(std::optional<unsigned int> recoveries);
  /// The sensor's visibility of this frame (Measurement::visible; empty without occlusions), for the next record()
  /// and the summary's counts of frames hidden.
  void noteVisibility(const std::vector<bool> &visible);
  /// The controller's prediction for the next record() (Controller::predictedError()).
  void notePrediction(std::optional<std::array<double, 2>> predicted) { row_.predicted = predicted; }
  /// The controller's planned excursion for the next record() (Controller::plannedImageError()): the blow-up bound is
  /// then at least twice it.
  void notePlannedExcursion(std::optional<double> planned_px) { planned_px_ = planned_px; }
  /**
   * @brief The controller ended the run after the row of iteration `it` (Controller::finished()). With a Stop of
   *        status Converged, the run is converged if the pose tolerances held for the last `hold` rows, else
   *        wrong-pose with the controller's reason and the true errors; any other status ends it as stop() does.
   */
  void finish(const Stop &stop, unsigned int it, const vpHomogeneousMatrix &cMo);
  /// Ends the run at iteration `it`, the camera at cMo, with `stop` (its reason gets " at iteration it"). When no
  /// row was recorded, the summary's pose errors are those of cMo (the simulator's truth), never a 0 nobody measured.
  void stop(const Stop &stop, unsigned int it, const vpHomogeneousMatrix &cMo);
  /// The summary: when no stop ended the run, its status is the classification at the last row.
  RunSummary summary() const;

private:
  const Scenario &sc_;
  const Target &target_;
  const RunOptions &options_;
  const RowCallback &on_row_;
  vpHomogeneousMatrix cdMo_;
  std::vector<double> pixel_scale_, z_true_;
  StatusTracker tracker_;
  IterationRow row_;
  RunSummary sum_;
  bool stopped_ = false;
  double e_px_initial_ = -1.0;
  std::optional<double> planned_px_;
  long long first_within_ = -1; // first row of the last stretch within the pose tolerances
};

} // namespace hvs
