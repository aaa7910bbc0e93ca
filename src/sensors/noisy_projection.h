// Internal (not installed): the projection of a target's imaged points with Gaussian pixel noise, shared by
// GaussianPointSensor and ContourEllipseSensor, and the fully specified Gaussian stream they draw from.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/scenario.h>
#include <halleyvs/target.h>

#include "../splitmix.h"

namespace hvs {
namespace detail {

// Pairs of standard normals by Box-Muller from the 53 high bits of mt19937_64 (fully specified, see simulation.h).
class GaussianPairs
{
public:
  GaussianPairs(std::uint64_t seed, std::uint64_t stream) : rng_(splitmix64(splitmix64(seed) ^ stream)) {}
  std::array<double, 2> next()
  {
    const double k = 1.0 / 9007199254740992.0;                       // 2^-53
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * k; // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * k;         // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    return {r * std::cos(a), r * std::sin(a)};
  }

private:
  std::mt19937_64 rng_;
};

// Each imaged point of `target` projected at cMo, (u, v) + sigma_px (n_u, n_v) with one pair drawn per point in
// order, back to normalized x, y in `xy` (resized). A point behind the camera or outside [0, width) x [0, height)
// stops (`diverged`); the draws of the points before it are made.
std::optional<Stop> projectWithNoise(const Target &target, const CameraSpec &camera, double sigma_px,
                                     const vpHomogeneousMatrix &cMo, GaussianPairs &noise,
                                     std::vector<std::array<double, 2>> &xy);

} // namespace detail
} // namespace hvs
