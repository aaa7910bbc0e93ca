#include <halleyvs/simulation/gaussian_point_sensor.h>

namespace hvs {

std::optional<Stop> GaussianPointSensor::features(Measurement &m) const
{
  stackImagePoints(m.xy, m.s);
  return std::nullopt;
}

} // namespace hvs
