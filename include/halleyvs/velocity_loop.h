/**
 * @file velocity_loop.h
 * @brief hvs::VelocityLoop: what a robot does with the twists it is sent, as a model. A command u_n computed at frame
 *        n (time t_n = n dt) is executed `latency_frames` periods later, through a first-order lag of time constant
 *        tau, the robot's velocity loop:
 *
 *            tau dv/dt + v = u_{n - L}   on [t_n, t_{n+1}),   L = latency_frames                              (1)
 *
 *        so that over one period, from v(t_n) = v_n under the constant input u = u_{n - L},
 *
 *            v(t_n + s) = u + (v_n - u) exp(-s / tau),   0 <= s <= dt                                          (2)
 *
 *        and the camera moves (wMc' = wMc D, camera-frame twists as vpSimulatorCamera integrates them) by
 *
 *            D = prod_{k=0}^{K-1} exp(h vbar_k),   vbar_k = u + (v_k - u) (tau / h) (1 - exp(-h / tau)),
 *            v_{k+1} = u + (v_k - u) exp(-h / tau),   h = dt / K,                                              (3)
 *
 *        vbar_k being the exact mean of (2) over substep k. (3) is exact when the executed twist keeps its
 *        direction (a translation, or a rotation about a fixed axis) and converges as K grows otherwise. tau = 0
 *        makes v = u at once and D = exp(dt u_{n-L}); with L = 0 too, D = exp(dt u_n): the ideal robot, which
 *        executes each command at once for exactly one period.
 *
 *        Per frame (LagModel::PerFrame): a robot whose controller smooths its command once per period instead, the
 *        discrete first-order lag of the same time constant, its output held over the period:
 *
 *            v_{n+1} = v_n + (1 - exp(-dt / tau)) (u - v_n),   D = exp(dt v_{n+1}),   u = u_{n - L}            (4)
 *
 *        v_{n+1} is the continuous lag's (2) at the end of the period, executed over the whole period: from rest
 *        under a constant u, with a = exp(-dt / tau), the twist after n periods is u (1 - a^n), as (2) gives it at
 *        t_n, and the distance travelled u dt (n - a (1 - a^n) / (1 - a)), ahead of the continuous lag's
 *        u (t_n - tau (1 - a^n)).
 *
 * It is the simulated robot's motion (robot.h, robot.latency_frames and robot.time_constant_s) and what
 * hvs::ReachTask predicts with when the robot's dynamics are declared (ReachParams::latency_frames, time_constant).
 */
#pragma once

#include <deque>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace hvs {

/// How the lag is applied (the file comment): continuously, equation (3), or once per period, equation (4).
enum class LagModel {
  Continuous = 0, ///< tau dv/dt + v = u within the period (3): a velocity loop faster than the frames
  PerFrame = 1    ///< v_{n+1} = v_n + (1 - exp(-dt / tau)) (u - v_n), held over the period (4)
};

/// "continuous" or "per_frame".
const char *toString(LagModel model);

/// A robot's velocity loop: latency and first-order lag (see the file comment). Starts at rest, every past command 0.
class VelocityLoop
{
public:
  /// The ideal robot (L = 0, tau = 0, dt = 0.04 s).
  VelocityLoop();
  /**
   * @param latency_frames L: periods between a command and its execution.
   * @param time_constant tau (s), finite and >= 0 (0: no lag).
   * @param dt the period (s), finite and > 0.
   * @param substeps K of equation (3), >= 1 (unused per frame).
   * @param model the lag applied continuously (3) or once per period (4).
   * Throws hvs::Exception naming the bad value.
   */
  VelocityLoop(unsigned int latency_frames, double time_constant, double dt, unsigned int substeps = 8,
               LagModel model = LagModel::Continuous);

  /**
   * @brief Sends the command u of this frame (6, camera frame, m/s and rad/s, finite) and moves one period: returns
   *        D, the camera's displacement c_n M c_{n+1} over [t_n, t_{n+1}) by equation (3), or (4) per frame.
   */
  vpHomogeneousMatrix step(const vpColVector &u);
  /**
   * @brief The camera's displacement over the first s seconds of the last period, c_n M c(t_n + s), 0 <= s <= dt
   *        (identity before the first step()): the same model as step() stopped at s, (3) over the whole substeps
   *        before s, then the exact mean of (2) over the rest (per frame: exp(s v_{n+1}); no lag: exp(s u)). At
   *        s = dt it is step()'s D. Throws hvs::Exception naming s outside [0, dt].
   */
  vpHomogeneousMatrix lastStepUntil(double s) const;
  /// The executed twist v(t_{n+1}) at the end of the last period (6; zero before the first step()).
  const vpColVector &executed() const { return v_; }
  /// Whether the loop is the ideal robot (L = 0 and tau = 0): step(u) is exp(dt u).
  bool ideal() const { return latency_ == 0 && tau_ == 0.0; }
  unsigned int latencyFrames() const { return latency_; } ///< L
  double timeConstant() const { return tau_; }            ///< tau (s)
  double period() const { return dt_; }                   ///< dt (s)
  LagModel lagModel() const { return model_; }            ///< how the lag is applied
  /// Back to rest: every past command and the executed twist 0.
  void reset();

private:
  unsigned int latency_ = 0, substeps_ = 8;
  double tau_ = 0.0, dt_ = 0.04;
  LagModel model_ = LagModel::Continuous;
  std::deque<vpColVector> queue_; // the last L commands, oldest first
  vpColVector v_;                 // the executed twist
  vpColVector u_last_, v_start_;  // the last period's input and its executed twist at the start (lastStepUntil)
};

} // namespace hvs
