// Internal (not installed): the splitmix64 finaliser (Steele, Lea & Flood 2014), which seeds and splits
// the project's random streams (image noise in simulation.cpp, initial poses in sweep.cpp, a campaign's draws in
// campaign.cpp) so that a stream depends only on its indices, never on threads or scheduling; the splitmix64
// sequence that draws from such a stream; FNV-1a, which names a stream by a text and hashes the apps' files.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace hvs {
namespace detail {

inline std::uint64_t splitmix64(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The splitmix64 sequence: state += golden ratio, output mix of the state.
class SplitMix
{
public:
  explicit SplitMix(std::uint64_t state) : state_(state) {}
  double uniform() // [0, 1), 53 bits
  {
    const std::uint64_t x = splitmix64(state_);
    state_ += 0x9E3779B97F4A7C15ull;
    return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
  }
  std::array<double, 3> direction() // uniform on the unit sphere: z in [-1, 1), phi in [0, 2 pi)
  {
    const double z = 2.0 * uniform() - 1.0, phi = 2.0 * M_PI * uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }

private:
  std::uint64_t state_;
};

// FNV-1a, 64 bits.
inline std::uint64_t fnv1a(const std::string &text)
{
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

// 16 hexadecimal digits.
inline std::string hex64(std::uint64_t h)
{
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

} // namespace detail
} // namespace hvs
