/**
 * @file gaussian_point_sensor.h
 * @brief The model sensor of the point target: each point projected exactly, plus Gaussian noise of sigma_px on
 *        u and v (scenario measurement "gaussian", the default).
 *
 * Noise stream: std::mt19937_64 seeded with splitmix64(splitmix64(noise.seed) ^ noise_stream); one Box-Muller pair
 * per point per frame, in order (simulation.h gives the scheme). s* is the exact projection at the desired pose.
 */
#pragma once

#include <memory>

#include <halleyvs/sensor.h>

namespace hvs {

/// See the file comment.
class GaussianPointSensor final : public Sensor
{
public:
  /// Precondition: a valid scenario; `target` outlives the sensor.
  GaussianPointSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream);
  ~GaussianPointSensor() override;
  /// The exact s* = target.features(cdMo).
  vpColVector teach(const vpHomogeneousMatrix &cdMo) override;
  /// m.xy: the noisy points; m.s = (x1, y1, ..., xN, yN) of them.
  std::optional<Stop> measure(const vpHomogeneousMatrix &cMo, Measurement &m) override;

private:
  struct Noise;
  const Target &target_;
  CameraSpec camera_;
  double sigma_px_;
  std::unique_ptr<Noise> noise_;
};

} // namespace hvs
