/**
 * @file robot.h
 * @brief The robot, as one part of the loop: ViSP's vpSimulatorCamera (a free-flying camera integrating the
 *        camera-frame twist over the sampling time by the exponential map) behind its velocity saturation, with
 *        the scenario's odometry error (OdometrySpec, scenario.h): it applies
 *
 *            v_applied = blockdiag(R, R) diag(1 + eps) v_commanded,
 *            eps_j = scale_error n_j,   R = the rotation of hand_eye_deg about a,
 *
 *        with n_1..n_6 and the axis a = m / |m| (m = (m_1, m_2, m_3)) standard normals drawn once per run, in that
 *        order, from GaussianPairs(noise.seed, noise_stream ^ kOdometryStream) (src/simulation/gaussian_pairs.h):
 *        a stream of the run's seed independent of the image noise's. Perfect odometry (both 0) applies
 *        v_commanded itself. Only the robot knows v_applied: the loop gives the depth source and the controller
 *        the commanded twist.
 *
 * Its dynamics (robot.latency_frames L, robot.time_constant_s tau): v_applied goes through hvs::VelocityLoop
 * (velocity_loop.h, 20 substeps a period): it is executed L periods after it was commanded, through a first-order lag,
 * and the camera moves by the loop's displacement D (wMc <- wMc D, vpSimulatorCamera::setPosition()). With L = 0 and
 * tau = 0 the simulator integrates v_applied itself, as before (vpSimulatorCamera::setVelocity()).
 *
 * Its encoders (measuredPose()): what a real arm reports, vpRobot::getPosition() of its end-effector in its base
 * frame f times the hand-eye eMc, read at each frame's exposure (the start of a period, when the loop measures the
 * image). The base is a fixed frame apart from the world (kBaseFrame: wMo = identity is not where a robot stands).
 * The reading's error is its kinematic calibration's: each increment between two exposures, as the twist
 * xi = log(wMc_n^-1 wMc_{n+1}), is read as diag(1 + kappa) xi, kappa_j = kinematic_error m_j, m_1..m_6 standard
 * normals drawn once per run from GaussianPairs(noise.seed, noise_stream ^ kKinematicStream), then chained:
 * fMc_{n+1} = fMc_n exp(diag(1 + kappa) xi). Only with kinematic_error = 0 is the reading exact (fMw wMc).
 *
 * Its lag applied once per frame (robot.lag_model per_frame): VelocityLoop's LagModel::PerFrame, equation (4).
 *
 * Encoders read late (robot.odometry.delay_frames D > 0): a lab whose encoders are read when the frame reaches the
 * controller, not stamped with its exposure. The frame exposed at t_n reaches it ceil(D) periods later (the loop,
 * simulation.h), and the pose given with it is the reading at t_n + D dt (delayedReading()): for a whole D the
 * reading of that period's start; otherwise the reading fraction f = D - floor(D) into the last period, the true
 * pose there wMc(t_k) M(f dt), M the period's motion stopped at f dt (the ideal robot: exp(f dt v_applied), the
 * constant twist vpSimulatorCamera executed; with a latency or a lag: VelocityLoop::lastStepUntil()), read with the
 * same kinematic error as the increment from the period's start: fMc(t_k) exp(diag(1 + kappa) log M).
 *
 * A pose older than its frame (D < 0: a robot state published at a lower rate, or buffered): the frame reaches the
 * controller at once, with the reading at t_n + D dt = t_n - (m + g) dt, m = floor(-D): the reading at t_{n-m} for a
 * whole D, otherwise (1 - g) dt into the period that ends there, the same interpolation; before the run's start, the
 * start's (the robot at rest).
 */
#pragma once

#include <array>
#include <cstdint>
#include <deque>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/simulation/scenario.h>
#include <halleyvs/velocity_loop.h>

namespace hvs {

/// A twist after saturation.
struct SaturatedTwist {
  vpColVector v;          ///< the twist sent (6, m/s and rad/s)
  bool saturated = false; ///< whether any component of the requested twist exceeded its limit
};

/// The stream index (xored with RunOptions::noise_stream) of the odometry error's draws: "odometry" in ASCII.
constexpr std::uint64_t kOdometryStream = 0x6f646f6d65747279ull;
/// The stream index of the encoders' kinematic error's draws: "kinemati" in ASCII.
constexpr std::uint64_t kKinematicStream = 0x6b696e656d617469ull;
/// The robot's base frame f in the world (fMw): 0.4 m, -0.1 m, 0.7 m and theta-u (20, -10, 35) deg.
vpHomogeneousMatrix baseFrame();

/// vpSimulatorCamera at the scenario's sampling time, limits and initial pose (wMo = identity).
class SimulatedRobot
{
public:
  /// Precondition: a valid scenario. `noise_stream` is RunOptions::noise_stream (the odometry error's draws).
  explicit SimulatedRobot(const Scenario &scenario, std::uint64_t noise_stream = 0);
  /// The true pose cMo = wMc^-1 of the simulated camera.
  vpHomogeneousMatrix cMo() const;
  /**
   * @brief v saturated exactly as vpSimulatorCamera::setVelocity() does (vpRobot::saturateVelocities, one scale for
   *        the whole twist); a component a rounding above its limit is clamped, so that the simulator's own
   *        saturation is then the identity (and prints nothing).
   */
  SaturatedTwist saturate(const vpColVector &v) const;
  /// Applies the odometry error to v (the commanded twist, already saturated), saturates the result again and
  /// applies it for one sampling period.
  void apply(const vpColVector &v);
  /// The twist the robot applies for a commanded v (before the second saturation): v itself with perfect odometry.
  vpColVector distort(const vpColVector &v) const;
  /// What its encoders report now (the file comment): fMc, the camera in the base frame, with its kinematic error.
  const vpHomogeneousMatrix &measuredPose() const { return fMc_; }
  /// Periods between a frame's exposure and its reaching the controller: ceil(robot.odometry.delay_frames).
  unsigned int frameLatency() const { return frame_latency_; }
  /**
   * @brief What its encoders report when the frame exposed frameLatency() periods ago reaches the controller: the
   *        reading at that exposure + D periods (the file comment; D < 0: before it). measuredPose() when D is whole
   *        and >= 0.
   */
  vpHomogeneousMatrix delayedReading() const;

private:
  void readEncoders();                             // fMc_ after a motion
  vpHomogeneousMatrix readingInto(double s) const; // the reading s into the period just executed
  vpSimulatorCamera robot_;
  vpColVector v_max_;
  bool perfect_ = true;
  std::array<double, 6> scale_{1, 1, 1, 1, 1, 1}; // 1 + eps_j
  vpRotationMatrix R_;                            // the hand-eye rotation error
  VelocityLoop loop_;                             // latency and lag (ideal: none)
  std::array<double, 6> kappa_{1, 1, 1, 1, 1, 1}; // 1 + kappa_j: the encoders' kinematic error
  bool exact_encoders_ = true;
  vpHomogeneousMatrix wMc_read_, fMc_;        // the pose at the last reading, and what the encoders reported
  unsigned int frame_latency_ = 0;            // ceil(D)
  double delay_fraction_ = 0.0;               // D - floor(D)
  bool older_ = false;                        // D < 0: the pose given is older than the frame
  unsigned int older_whole_ = 0;              // floor(-D), for D < 0
  std::deque<vpHomogeneousMatrix> past_;      // D < 0: the readings delayedReading() gives, newest last
  double dt_ = 0.04;                          // the period (s)
  vpHomogeneousMatrix wMc_start_, fMc_start_; // the pose and the reading at the last period's start
  vpColVector applied_;                       // the twist applied over the last period (the ideal robot's)
};

} // namespace hvs
