/**
 * @file gaussian_point_sensor.h
 * @brief The model sensor of the point target (scenario measurement "gaussian", the default): each point projected
 *        exactly plus Gaussian noise of sigma_px on u and v (NoisyProjectionSensor), s = (x1, y1, ..., xN, yN).
 */
#pragma once

#include <halleyvs/simulation/noisy_projection_sensor.h>

namespace hvs {

/// See the file comment.
class GaussianPointSensor final : public NoisyProjectionSensor
{
public:
  /// Precondition: a valid scenario; `target` outlives the sensor.
  GaussianPointSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream)
      : NoisyProjectionSensor(scenario, target, noise_stream)
  {
  }

private:
  /// m.s = the stacked points (stackImagePoints()); never stops.
  std::optional<Stop> features(Measurement &m) const override;
};

} // namespace hvs
