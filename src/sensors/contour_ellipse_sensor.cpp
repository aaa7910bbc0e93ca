#include <halleyvs/contour_ellipse_sensor.h>

#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>

#include "noisy_projection.h"

namespace hvs {

struct ContourEllipseSensor::Noise {
  detail::GaussianPairs pairs;
};

ContourEllipseSensor::ContourEllipseSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : target_(target), camera_(sc.camera), sigma_px_(sc.noise.sigma_px),
      noise_(std::make_unique<Noise>(Noise{detail::GaussianPairs(sc.noise.seed, noise_stream)}))
{
}

ContourEllipseSensor::~ContourEllipseSensor() = default;

vpColVector ContourEllipseSensor::teach(const vpHomogeneousMatrix &cdMo)
{
  return target_.features(cdMo);
}

std::optional<Stop> ContourEllipseSensor::measure(const vpHomogeneousMatrix &cMo, Measurement &m)
{
  if (auto stop = detail::projectWithNoise(target_, camera_, sigma_px_, cMo, noise_->pairs, m.xy))
    return stop;
  try {
    m.s = fitEllipseFeatures(m.xy);
  } catch (const Exception &e) {
    return Stop{RunStatus::Diverged, "the ellipse fit failed (" + e.getStringMessage() + ")"};
  }
  return std::nullopt;
}

} // namespace hvs
