/**
 * @file controller.h
 * @brief What turns one iteration's state into the twist sent to the robot, as one part of the loop. A ControlLaw
 *        (control_law.h) is immutable; a Controller may keep state from one iteration to the next (a filter, a
 *        phase, a memory of the twists it sent), and sees only what a real eye-in-hand system knows: the measured
 *        features, their L and H, s*, L*, H*. It never sees the true pose nor the twist the robot applied.
 */
#pragma once

#include <string>

#include <halleyvs/control_law.h>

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
