#include <halleyvs/simulation/robot.h>

#include <cmath>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/robot/vpRobot.h>

#include "../gaussian_pairs.h"

namespace hvs {

vpHomogeneousMatrix baseFrame()
{
  return vpHomogeneousMatrix(0.4, -0.1, 0.7, vpMath::rad(20), vpMath::rad(-10), vpMath::rad(35));
}

SimulatedRobot::SimulatedRobot(const Scenario &sc, std::uint64_t noise_stream)
    : v_max_(6),
      loop_(sc.robot.latency_frames, sc.robot.time_constant_s, sc.servo.sampling_time, 20, sc.robot.lag_model),
      frame_latency_(static_cast<unsigned int>(std::ceil(std::max(0.0, sc.robot.odometry.delay_frames)))),
      delay_fraction_(sc.robot.odometry.delay_frames - std::floor(sc.robot.odometry.delay_frames)),
      older_(sc.robot.odometry.delay_frames < 0.0),
      older_whole_(older_ ? static_cast<unsigned int>(std::floor(-sc.robot.odometry.delay_frames)) : 0U),
      dt_(sc.servo.sampling_time), applied_(6, 0.0)
{
  const OdometrySpec &od = sc.robot.odometry;
  perfect_ = od.scale_error == 0.0 && od.hand_eye_deg == 0.0;
  if (!perfect_) {
    detail::GaussianPairs draws(sc.noise.seed, noise_stream ^ kOdometryStream);
    for (unsigned int j = 0; j < 6; j += 2) {
      const std::array<double, 2> n = draws.next();
      scale_[j] = 1.0 + od.scale_error * n[0];
      scale_[j + 1] = 1.0 + od.scale_error * n[1];
    }
    const std::array<double, 2> m12 = draws.next(), m3 = draws.next();
    const double norm = std::sqrt(m12[0] * m12[0] + m12[1] * m12[1] + m3[0] * m3[0]);
    const double angle = vpMath::rad(od.hand_eye_deg);
    R_.buildFrom(vpThetaUVector(angle * m12[0] / norm, angle * m12[1] / norm, angle * m3[0] / norm));
  }
  robot_.setSamplingTime(sc.servo.sampling_time);
  robot_.setMaxTranslationVelocity(sc.saturation.max_translation);
  robot_.setMaxRotationVelocity(vpMath::rad(sc.saturation.max_rotation_deg));
  robot_.setPosition(sc.initial_pose.matrix().inverse()); // wMc with wMo = identity
  for (unsigned int i = 0; i < 3; ++i) {
    v_max_[i] = robot_.getMaxTranslationVelocity();
    v_max_[i + 3] = robot_.getMaxRotationVelocity();
  }
  if (od.kinematic_error > 0.0) {
    exact_encoders_ = false;
    detail::GaussianPairs draws(sc.noise.seed, noise_stream ^ kKinematicStream);
    for (unsigned int j = 0; j < 6; j += 2) {
      const std::array<double, 2> n = draws.next();
      kappa_[j] = 1.0 + od.kinematic_error * n[0];
      kappa_[j + 1] = 1.0 + od.kinematic_error * n[1];
    }
  }
  wMc_read_ = robot_.getPosition();
  fMc_ = baseFrame() * wMc_read_;
  wMc_start_ = wMc_read_;
  fMc_start_ = fMc_;
  if (older_)
    past_.push_back(fMc_); // the reading before the run: the robot at rest where it starts
}

// The encoders' reading at t + s within the period just executed from (wMc_start_, fMc_start_), its motion M(s).
vpHomogeneousMatrix SimulatedRobot::readingInto(double s) const
{
  const vpHomogeneousMatrix M = loop_.ideal() ? vpExponentialMap::direct(applied_, s) : loop_.lastStepUntil(s);
  if (exact_encoders_)
    return baseFrame() * (wMc_start_ * M);
  vpColVector xi = vpExponentialMap::inverse(M, 1.0);
  for (unsigned int j = 0; j < 6; ++j)
    xi[j] *= kappa_[j];
  return fMc_start_ * vpExponentialMap::direct(xi, 1.0);
}

void SimulatedRobot::readEncoders()
{
  const vpHomogeneousMatrix wMc = robot_.getPosition();
  if (exact_encoders_) {
    fMc_ = baseFrame() * wMc;
  } else {
    vpColVector xi = vpExponentialMap::inverse(wMc_read_.inverse() * wMc, 1.0);
    for (unsigned int j = 0; j < 6; ++j)
      xi[j] *= kappa_[j];
    fMc_ = fMc_ * vpExponentialMap::direct(xi, 1.0);
  }
  wMc_read_ = wMc;
}

vpHomogeneousMatrix SimulatedRobot::cMo() const
{
  return robot_.getPosition().inverse();
}

SaturatedTwist SimulatedRobot::saturate(const vpColVector &v) const
{
  SaturatedTwist out;
  out.v = vpRobot::saturateVelocities(v, v_max_, false);
  for (unsigned int k = 0; k < 6; ++k)
    if (std::fabs(out.v[k]) > v_max_[k])
      out.v[k] = std::copysign(v_max_[k], out.v[k]);
  for (unsigned int k = 0; k < 6; ++k)
    out.saturated = out.saturated || std::fabs(v[k]) > v_max_[k];
  return out;
}

vpColVector SimulatedRobot::distort(const vpColVector &v) const
{
  if (perfect_)
    return v;
  vpColVector t(3), w(3);
  for (unsigned int k = 0; k < 3; ++k) {
    t[k] = scale_[k] * v[k];
    w[k] = scale_[k + 3] * v[k + 3];
  }
  const vpColVector Rt = R_ * t, Rw = R_ * w;
  vpColVector out(6);
  for (unsigned int k = 0; k < 3; ++k) {
    out[k] = Rt[k];
    out[k + 3] = Rw[k];
  }
  return out;
}

void SimulatedRobot::apply(const vpColVector &v)
{
  const vpColVector applied = perfect_ ? v : saturate(distort(v)).v;
  if (frame_latency_ > 0 || older_) { // what delayedReading() interpolates from
    wMc_start_ = wMc_read_;
    fMc_start_ = fMc_;
    applied_ = applied;
  }
  if (loop_.ideal())
    robot_.setVelocity(vpRobot::CAMERA_FRAME, applied);
  else // the velocity loop's motion over the period (velocity_loop.h)
    robot_.setPosition(robot_.getPosition() * loop_.step(applied));
  readEncoders();
  if (older_) { // D = -(m + g) < 0: the reading at this period's end (g = 0), else (1 - g) dt into it; m + 1 kept
    past_.push_back(delay_fraction_ == 0.0 ? fMc_ : readingInto(delay_fraction_ * dt_));
    while (past_.size() > older_whole_ + 1)
      past_.pop_front();
  }
}

vpHomogeneousMatrix SimulatedRobot::delayedReading() const
{
  if (older_) // the reading at t_n - (m + g) dt: kept by the (n - m)-th period, or the start's before it
    return past_.size() > older_whole_ ? past_[past_.size() - 1 - older_whole_] : past_.front();
  if (delay_fraction_ == 0.0)
    return fMc_;
  return readingInto(delay_fraction_ * dt_);
}

} // namespace hvs
