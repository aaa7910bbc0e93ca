#include <halleyvs/gaussian_point_sensor.h>

#include "noisy_projection.h"

namespace hvs {

struct GaussianPointSensor::Noise {
  detail::GaussianPairs pairs;
};

GaussianPointSensor::GaussianPointSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : target_(target), camera_(sc.camera), sigma_px_(sc.noise.sigma_px),
      noise_(std::make_unique<Noise>(Noise{detail::GaussianPairs(sc.noise.seed, noise_stream)}))
{
}

GaussianPointSensor::~GaussianPointSensor() = default;

vpColVector GaussianPointSensor::teach(const vpHomogeneousMatrix &cdMo)
{
  return target_.features(cdMo);
}

std::optional<Stop> GaussianPointSensor::measure(const vpHomogeneousMatrix &cMo, Measurement &m)
{
  if (auto stop = detail::projectWithNoise(target_, camera_, sigma_px_, cMo, noise_->pairs, m.xy))
    return stop;
  m.s.resize(static_cast<unsigned int>(2 * m.xy.size()), false);
  for (std::size_t i = 0; i < m.xy.size(); ++i) {
    m.s[2 * static_cast<unsigned int>(i)] = m.xy[i][0];
    m.s[2 * static_cast<unsigned int>(i) + 1] = m.xy[i][1];
  }
  return std::nullopt;
}

} // namespace hvs
