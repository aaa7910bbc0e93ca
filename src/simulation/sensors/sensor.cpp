#include <halleyvs/simulation/sensor.h>

#include <limits>

#include <halleyvs/simulation/contour_ellipse_sensor.h>
#include <halleyvs/simulation/gaussian_point_sensor.h>
#include <halleyvs/simulation/image_dot_sensor.h>

namespace hvs {

FrameOcclusions::FrameOcclusions(const Scenario &sc)
    : occlusions_(sc.occlusions), points_(sc.target_points.size()), rest_frames_(sc.servo.rest_frames)
{
}

void FrameOcclusions::visibleAt(std::uint64_t frame, std::vector<bool> &visible) const
{
  visible.assign(points_, true);
  const std::uint64_t rest = rest_frames_ - 1; // frames at rest before iteration 0
  if (frame <= rest || frame - rest > std::numeric_limits<unsigned int>::max())
    return;
  const auto it = static_cast<unsigned int>(frame - rest);
  for (const Occlusion &o : occlusions_) {
    if (o.dot == 0 ? !o.hides(0, it) : (o.dot > points_ || !o.hides(o.dot - 1, it)))
      continue; // not now, or not one of these points
    if (o.dot == 0)
      visible.assign(points_, false);
    else
      visible[o.dot - 1] = false;
  }
}

std::unique_ptr<Sensor> makeSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
{
  if (sc.target == TargetKind::Circle)
    return std::make_unique<ContourEllipseSensor>(sc, target, noise_stream);
  if (sc.measurement == MeasurementMode::Image)
    return std::make_unique<ImageDotSensor>(sc, target, noise_stream);
  return std::make_unique<GaussianPointSensor>(sc, target, noise_stream);
}

} // namespace hvs
