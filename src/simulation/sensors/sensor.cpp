#include <halleyvs/simulation/sensor.h>

#include <halleyvs/simulation/contour_ellipse_sensor.h>
#include <halleyvs/simulation/gaussian_point_sensor.h>
#include <halleyvs/simulation/image_dot_sensor.h>

namespace hvs {

std::unique_ptr<Sensor> makeSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
{
  if (sc.target == TargetKind::Circle)
    return std::make_unique<ContourEllipseSensor>(sc, target, noise_stream);
  if (sc.measurement == MeasurementMode::Image)
    return std::make_unique<ImageDotSensor>(sc, target, noise_stream);
  return std::make_unique<GaussianPointSensor>(sc, target, noise_stream);
}

} // namespace hvs
