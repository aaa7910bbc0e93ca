/**
 * @file robot.h
 * @brief The robot, as one part of the loop: ViSP's vpSimulatorCamera (a free-flying camera integrating the
 *        camera-frame twist over the sampling time by the exponential map) behind its velocity saturation.
 */
#pragma once

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/scenario.h>

namespace hvs {

/// A twist after saturation.
struct SaturatedTwist {
  vpColVector v;          ///< the twist sent (6, m/s and rad/s)
  bool saturated = false; ///< whether any component of the requested twist exceeded its limit
};

/// vpSimulatorCamera at the scenario's sampling time, limits and initial pose (wMo = identity).
class SimulatedRobot
{
public:
  /// Precondition: a valid scenario.
  explicit SimulatedRobot(const Scenario &scenario);
  /// The true pose cMo = wMc^-1 of the simulated camera.
  vpHomogeneousMatrix cMo() const;
  /**
   * @brief v saturated exactly as vpSimulatorCamera::setVelocity() does (vpRobot::saturateVelocities, one scale for
   *        the whole twist); a component a rounding above its limit is clamped, so that the simulator's own
   *        saturation is then the identity (and prints nothing).
   */
  SaturatedTwist saturate(const vpColVector &v) const;
  /// Applies v (already saturated) for one sampling period.
  void apply(const vpColVector &v);

private:
  vpSimulatorCamera robot_;
  vpColVector v_max_;
};

} // namespace hvs
