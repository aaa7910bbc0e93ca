#include "noisy_projection.h"

#include <visp3/core/vpPoint.h>

#include <halleyvs/simulation.h>

namespace hvs {
namespace detail {

std::optional<Stop> projectWithNoise(const Target &target, const CameraSpec &cam, double sigma_px,
                                     const vpHomogeneousMatrix &cMo, GaussianPairs &noise,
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

} // namespace detail
} // namespace hvs
