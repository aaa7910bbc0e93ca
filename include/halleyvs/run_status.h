/**
 * @file run_status.h
 * @brief How a servo run ends: the statuses (expected outcomes, never exceptions) and the stop that a part of
 *        the loop (sensor, depth source, target, controller) reports when the run cannot go on.
 */
#pragma once

#include <string>

namespace hvs {

/// How a run ended (an expected outcome, never an exception). The rules are those of StatusCriteria (simulation.h).
enum class RunStatus {
  Converged,     ///< "converged": pose errors under the tolerances for the last hold iterations
  LocalMinimum,  ///< "local-minimum": image error above its tolerance and no longer decreasing
  WrongPose,     ///< "wrong-pose": image error at the noise level, pose error above tolerance and no longer decreasing
  Diverged,      ///< "diverged": non-finite twist, a point behind the camera / out of the image, error blow-up
  MaxIterations, ///< "max-iterations": none of the above when the iterations ran out (still moving)
  LostTracking   ///< "lost-tracking": the image sensor lost a dot (left the image, merged with another, vpDot2 threw)
};

/// "converged", "local-minimum", "wrong-pose", "diverged", "max-iterations" or "lost-tracking".
std::string toString(RunStatus status);

/// A part of the loop cannot go on: the run ends with `status`; `reason` is one line, without the iteration.
struct Stop {
  RunStatus status = RunStatus::Diverged; ///< how the run ends
  std::string reason;                     ///< what happened, with the value (e.g. "point 2 left the image (u = ...)")
};

} // namespace hvs
