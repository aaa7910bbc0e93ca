#include <halleyvs/simulation/noisy_projection_sensor.h>

#include <visp3/core/vpPoint.h>

#include <halleyvs/format_number.h>

#include "../gaussian_pairs.h"

namespace hvs {
namespace {

// Each imaged point of `target` projected at cMo, (u, v) + sigma_px (n_u, n_v) with one pair drawn per point in
// order, back to normalized x, y in `xy` (resized). A point behind the camera or outside [0, width) x [0, height)
// stops (`diverged`); the draws of the points before it are made.
std::optional<Stop> projectWithNoise(const Target &target, const CameraSpec &cam, double sigma_px,
                                     const vpHomogeneousMatrix &cMo, detail::GaussianPairs &noise,
                                     std::vector<std::array<double, 2>> &xy)
{
  const std::vector<vpPoint> &points = target.imagedPoints();
  xy.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    vpPoint P = points[i];
    P.track(cMo);
    const std::array<double, 2> g = noise.next();
    auto name = [&] { return target.imagedPointName() + std::to_string(i + 1); };
    if (!(P.get_Z() > 0.0))
      return Stop{RunStatus::Diverged, name() + " is behind the camera (Z = " + formatNumber(P.get_Z()) + " m)"};
    const double u = cam.u0 + cam.px * P.get_x(), v = cam.v0 + cam.py * P.get_y();
    if (!(u >= 0.0 && u < cam.width && v >= 0.0 && v < cam.height))
      return Stop{RunStatus::Diverged,
                  name() + " left the image (u = " + formatNumber(u) + ", v = " + formatNumber(v) + " px)"};
    const double um = u + sigma_px * g[0], vm = v + sigma_px * g[1];
    xy[i] = {(um - cam.u0) / cam.px, (vm - cam.v0) / cam.py};
  }
  return std::nullopt;
}

} // namespace

struct NoisyProjectionSensor::Noise {
  detail::GaussianPairs pairs;
};

NoisyProjectionSensor::NoisyProjectionSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : target_(target), camera_(sc.camera), sigma_px_(sc.noise.sigma_px),
      noise_(std::make_unique<Noise>(Noise{detail::GaussianPairs(sc.noise.seed, noise_stream)})), occlusions_(sc)
{
}

NoisyProjectionSensor::~NoisyProjectionSensor() = default;

vpColVector NoisyProjectionSensor::teach(const vpHomogeneousMatrix &cdMo)
{
  return target_.features(cdMo);
}

std::optional<Stop> NoisyProjectionSensor::measure(const vpHomogeneousMatrix &cMo, Measurement &m)
{
  if (auto stop = projectWithNoise(target_, camera_, sigma_px_, cMo, noise_->pairs, m.xy))
    return stop;
  if (occlusions_.any()) { // a hidden point keeps its last measured xy
    occlusions_.visibleAt(frame_, m.visible);
    held_.resize(m.xy.size());
    for (std::size_t i = 0; i < m.xy.size(); ++i)
      if (m.visible[i])
        held_[i] = m.xy[i];
      else
        m.xy[i] = held_[i];
  }
  ++frame_;
  return features(m);
}

} // namespace hvs
