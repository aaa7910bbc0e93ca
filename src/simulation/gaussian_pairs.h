// Internal (not installed): the project's fully specified Gaussian draws. boxMuller() turns two 64-bit words into
// two standard normals from their 53 high bits; GaussianPairs feeds it from std::mt19937_64 (the image noise of the
// model sensors, the odometry errors of the robot; the stream scheme is in simulation.h), the image sensor's
// renderer from splitmix64 hashes of (seed, frame, pixel). std::normal_distribution is not used: its algorithm is
// implementation-defined, this is not.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "splitmix.h"

namespace hvs {
namespace detail {

// (sqrt(-2 ln u1) cos 2 pi u2, sqrt(-2 ln u1) sin 2 pi u2) with u1 = (a >> 11 + 1) 2^-53 in (0, 1] and
// u2 = (b >> 11) 2^-53 in [0, 1).
inline std::array<double, 2> boxMuller(std::uint64_t a, std::uint64_t b)
{
  const double k = 1.0 / 9007199254740992.0;                  // 2^-53
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * k; // (0, 1]
  const double u2 = static_cast<double>(b >> 11) * k;         // [0, 1)
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  return {r * std::cos(angle), r * std::sin(angle)};
}

// Pairs of standard normals: boxMuller() of two successive words of mt19937_64.
class GaussianPairs
{
public:
  GaussianPairs(std::uint64_t seed, std::uint64_t stream) : rng_(splitmix64(splitmix64(seed) ^ stream)) {}
  std::array<double, 2> next()
  {
    const std::uint64_t a = rng_(); // in this order: a function's arguments have none
    const std::uint64_t b = rng_();
    return boxMuller(a, b);
  }

private:
  std::mt19937_64 rng_;
};

} // namespace detail
} // namespace hvs
