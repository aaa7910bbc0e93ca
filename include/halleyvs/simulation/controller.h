/**
 * @file controller.h
 * @brief What turns one iteration's state into the twist sent to the robot, as one part of the loop. A ControlLaw
 *        (control_law.h) is immutable; a Controller may keep state from one iteration to the next (a filter, a
 *        phase, a memory of the twists it sent), and sees only what a real eye-in-hand system knows: the measured
 *        features, their L and H, s*, L*, H*. It never sees the true pose nor the twist the robot applied.
 */
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/control_law.h>
#include <halleyvs/simulation/run_status.h>

namespace hvs {

/// A controller (see the file comment).
class Controller
{
public:
  virtual ~Controller() = default;
  /// The twist of this iteration (LawResult::v, camera frame, m/s and rad/s) and its control matrix.
  virtual LawResult step(const ServoState &state) = 0;
  /// Whether step() reads the current Hessians (ServoState::H); when not, the loop may leave them at zero.
  virtual bool usesHessians() const = 0;
  /// The name the apps print ("C", "Ki", ...).
  virtual std::string name() const = 0;
  /// Whether predictedError() gives a value (the CSV's pred_t_mm and pred_r_deg columns). Default: no.
  virtual bool predicts() const { return false; }
  /// After step(): the controller's predicted 1 sigma of its error at the goal, translation (mm) and rotation (deg),
  /// NaN while it cannot tell yet; none when it does not predict (the default).
  virtual std::optional<std::array<double, 2>> predictedError() const { return std::nullopt; }
  /**
   * @brief After step(): whether the controller ends the run here. None to go on (the default). A Stop with
   *        status Converged means that the controller says the goal is reached: the loop ends the run and the truth
   *        decides (converged if the tolerances held, wrong-pose otherwise). Any other status ends the run with it.
   */
  virtual std::optional<Stop> finished() const { return std::nullopt; }
  /// Whether the controller takes partial frames (measureVisibility()): a frame where some point was not measured
  /// (scenario key occlusions). Default: no; runServo() then refuses a scenario with occlusions.
  virtual bool takesPartialFrames() const { return false; }
  /// Before step(), when the scenario has occlusions: which points this frame measured (Measurement::visible); the
  /// features of the others (ServoState::s) are not measurements. Default: ignored.
  virtual void measureVisibility(const std::vector<bool> &visible) { (void)visible; }
  /// Whether the controller reads the robot's measured pose (measurePose()). Default: no.
  virtual bool usesMeasuredPose() const { return false; }
  /// Before step(), when usesMeasuredPose(): what the robot's encoders report at this frame's exposure, fMc (the
  /// camera in the robot's base frame, robot.h). Default: ignored.
  virtual void measurePose(const vpHomogeneousMatrix &fMc) { (void)fMc; }
  /**
   * @brief After step(): when the controller is on an excursion it planned (Reach's planned waypoint, from its trip
   *        there to the goal), the largest RMS image error (px) from the goal's image that its plan goes through. The
   *        loop's blow-up rule then allows twice that (run_status.h). None (the default): the rule as for any law.
   */
  virtual std::optional<double> plannedImageError() const { return std::nullopt; }
  /// The controller's own stage, for the run's summary (RunSummary::stage): Reach's task's ("reached", "arrived",
  /// ...). Empty (the default): a law has none.
  virtual std::string endStage() const { return {}; }
};

/// A stateless law as a controller: step(state) = law.compute(state).
class LawController final : public Controller
{
public:
  /// `law` outlives the controller.
  explicit LawController(const ControlLaw &law) : law_(law) {}
  LawResult step(const ServoState &state) override { return law_.compute(state); }
  bool usesHessians() const override { return law_.usesHessians(); }
  std::string name() const override { return law_.name(); }

private:
  const ControlLaw &law_;
};

} // namespace hvs
