// Internal (not installed): the splitmix64 finaliser (Steele, Lea & Flood 2014), which seeds and splits
// the project's random streams (image noise in simulation.cpp, initial poses in sweep.cpp) so that a
// stream depends only on its indices, never on threads or scheduling.
#pragma once

#include <cstdint>

namespace hvs {
namespace detail {

inline std::uint64_t splitmix64(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

} // namespace detail
} // namespace hvs
