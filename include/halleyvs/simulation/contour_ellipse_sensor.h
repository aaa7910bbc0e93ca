/**
 * @file contour_ellipse_sensor.h
 * @brief The sensor of the circle target: its contour points (CircleTarget::imagedPoints()) projected with Gaussian
 *        noise of sigma_px on u and v (NoisyProjectionSensor), and the ellipse fitted to them (fitEllipseFeatures(),
 *        ellipse_fit.h): a coarse edge tracker such as vpMeEllipse. s* is the exact ellipse at the desired pose.
 */
#pragma once

#include <halleyvs/simulation/noisy_projection_sensor.h>

namespace hvs {

/// See the file comment.
class ContourEllipseSensor final : public NoisyProjectionSensor
{
public:
  /// Precondition: a valid scenario whose target is a circle; `target` outlives the sensor.
  ContourEllipseSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream)
      : NoisyProjectionSensor(scenario, target, noise_stream)
  {
  }

private:
  /// m.s: the ellipse fitted to the noisy contour points; a failed fit stops the run (`diverged`).
  std::optional<Stop> features(Measurement &m) const override;
};

} // namespace hvs
