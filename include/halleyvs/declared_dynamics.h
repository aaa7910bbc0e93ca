/**
 * @file declared_dynamics.h
 * @brief hvs::DeclaredDynamics: a robot's declared latency and lag as a model with its uncertainty. What hvs::ReachTask
 *        predicts its motion with when the dynamics are declared (ReachParams::latency_frames, time_constant), and
 *        the process noise that covers the model's own error.
 *
 * A declared latency L and time constant tau are a model, never the robot. The motion of one period is the model's,
 * VelocityLoop's equation (3) (velocity_loop.h):
 *
 *     xi_n = log(D_n) / dt,   D_n the displacement of VelocityLoop(L, tau, dt) under the commands u_0 .. u_n      (1)
 *
 * and its error is bounded by what the robot would have done under the models the declaration cannot tell apart:
 *
 *   - the time constant off by r either way:  xi^+_n, xi^-_n of VelocityLoop(L, tau (1 + r)), VelocityLoop(L, tau (1 -
 *     r)) under the same commands;
 *   - the lag applied once per frame instead of continuously (a robot that smooths its command at each period),
 *     VelocityLoop's LagModel::PerFrame, equation (4) there:
 *
 *         w_{n+1} = w_n + a (u_{n-L} - w_n),   a = 1 - exp(-dt / tau),   held over the period: xi^f_n = w_{n+1}     (2)
 *
 * The variance of each component j of the period's displacement is the largest squared difference:
 *
 *     q_j = dt^2 max_{m in {+, -, f}} (xi^m_{n,j} - xi_{n,j})^2                                                (3)
 *
 * A latency off by a frame is not covered: its error is the size of a whole period's acceleration, which the
 * innovation monitor refuses (docs/reach.md). tau = 0 and L = 0: the ideal robot, every q_j = 0.
 */
#pragma once

#include <array>

#include <visp3/core/vpColVector.h>

#include <halleyvs/velocity_loop.h>

namespace hvs {

/// One period of the declared dynamics: its motion and the variance of its error.
struct DynamicsStep {
  vpColVector twist;                ///< xi_n of equation (1): the camera moved by exp(dt xi_n) (6, m/s and rad/s)
  std::array<double, 6> variance{}; ///< q_j of equation (3) (m^2, rad^2): the model's error over this period
};

/// The declared dynamics with their uncertainty (see the file comment). Starts at rest, every past command 0.
class DeclaredDynamics
{
public:
  /// The ideal robot (L = 0, tau = 0, dt = 0.04 s, r = 0).
  DeclaredDynamics();
  /**
   * @param latency_frames L: periods between a command and its execution.
   * @param time_constant tau (s), finite and >= 0.
   * @param dt the period (s), finite and > 0.
   * @param relative_error r: the time constant's relative uncertainty, finite, in [0, 1).
   * Throws hvs::Exception naming the bad value.
   */
  DeclaredDynamics(unsigned int latency_frames, double time_constant, double dt, double relative_error);

  /// Sends the command u of this frame (6, finite) and moves one period: equations (1) and (3).
  DynamicsStep step(const vpColVector &u);
  /// Whether the model is the ideal robot (L = 0 and tau = 0).
  bool ideal() const { return model_.ideal(); }
  double relativeError() const { return r_; } ///< r

private:
  VelocityLoop model_, slower_, faster_, per_frame_; // (1), the time constant off either way, equation (2)
  double r_ = 0.0;
};

} // namespace hvs
