#include <halleyvs/robot.h>

#include <cmath>

#include <visp3/core/vpMath.h>
#include <visp3/robot/vpRobot.h>

namespace hvs {

SimulatedRobot::SimulatedRobot(const Scenario &sc) : v_max_(6)
{
  robot_.setSamplingTime(sc.servo.sampling_time);
  robot_.setMaxTranslationVelocity(sc.saturation.max_translation);
  robot_.setMaxRotationVelocity(vpMath::rad(sc.saturation.max_rotation_deg));
  robot_.setPosition(sc.initial_pose.matrix().inverse()); // wMc with wMo = identity
  for (unsigned int i = 0; i < 3; ++i) {
    v_max_[i] = robot_.getMaxTranslationVelocity();
    v_max_[i + 3] = robot_.getMaxRotationVelocity();
  }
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

void SimulatedRobot::apply(const vpColVector &v)
{
  robot_.setVelocity(vpRobot::CAMERA_FRAME, v);
}

} // namespace hvs
