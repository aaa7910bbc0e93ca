/**
 * @file contour_ellipse_sensor.h
 * @brief The sensor of the circle target: its contour points (CircleTarget::imagedPoints()) projected with
 *        Gaussian noise of sigma_px on u and v, as GaussianPointSensor projects points, and the ellipse fitted to
 *        them (fitEllipseFeatures(), ellipse_fit.h): a coarse edge tracker such as vpMeEllipse.
 *
 * One Box-Muller pair per contour point per frame, in order. s* is the exact ellipse at the desired pose.
 */
#pragma once

#include <memory>

#include <halleyvs/sensor.h>

namespace hvs {

/// See the file comment.
class ContourEllipseSensor final : public Sensor
{
public:
  /// Precondition: a valid scenario whose target is a circle; `target` outlives the sensor.
  ContourEllipseSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream);
  ~ContourEllipseSensor() override;
  /// The exact s* = target.features(cdMo).
  vpColVector teach(const vpHomogeneousMatrix &cdMo) override;
  /// m.xy: the noisy contour points; m.s: the ellipse fitted to them (a failed fit stops the run, `diverged`).
  std::optional<Stop> measure(const vpHomogeneousMatrix &cMo, Measurement &m) override;

private:
  struct Noise;
  const Target &target_;
  CameraSpec camera_;
  double sigma_px_;
  std::unique_ptr<Noise> noise_;
};

} // namespace hvs
