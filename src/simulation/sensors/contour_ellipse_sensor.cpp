#include <halleyvs/simulation/contour_ellipse_sensor.h>

#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>

namespace hvs {

std::optional<Stop> ContourEllipseSensor::features(Measurement &m) const
{
  try {
    m.s = fitEllipseFeatures(m.xy);
  } catch (const Exception &e) {
    return Stop{RunStatus::Diverged, "the ellipse fit failed (" + e.getStringMessage() + ")"};
  }
  return std::nullopt;
}

} // namespace hvs
