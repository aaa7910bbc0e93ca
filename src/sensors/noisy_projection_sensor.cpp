#include <halleyvs/noisy_projection_sensor.h>

#include "noisy_projection.h"

namespace hvs {

struct NoisyProjectionSensor::Noise {
  detail::GaussianPairs pairs;
};

NoisyProjectionSensor::NoisyProjectionSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : target_(target), camera_(sc.camera), sigma_px_(sc.noise.sigma_px),
      noise_(std::make_unique<Noise>(Noise{detail::GaussianPairs(sc.noise.seed, noise_stream)}))
{
}

NoisyProjectionSensor::~NoisyProjectionSensor() = default;

vpColVector NoisyProjectionSensor::teach(const vpHomogeneousMatrix &cdMo)
{
  return target_.features(cdMo);
}

std::optional<Stop> NoisyProjectionSensor::measure(const vpHomogeneousMatrix &cMo, Measurement &m)
{
  if (auto stop = detail::projectWithNoise(target_, camera_, sigma_px_, cMo, noise_->pairs, m.xy))
    return stop;
  return features(m);
}

} // namespace hvs
