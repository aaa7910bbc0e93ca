// Internal (not installed): a standard normal that is a fixed function of a 64-bit key, drawn by the ziggurat
// method of Marsaglia & Tsang (2000, "The Ziggurat Method for Generating Random Variables", J. Stat. Softw. 5(8)),
// 128 layers, from the words splitmix64(key), splitmix64 of that, ... Exact in distribution (up to the 32-bit
// resolution of the layers): 98.8 % of the draws take one word, a multiplication and a comparison; the others
// (the wedges and the tail) use exp and log. It replaces boxMuller() for the renderer's per-pixel noise, where a
// log, a cos and a sqrt per pixel were most of a frame's cost (docs/image-measurement.md).
#pragma once

#include <cmath>
#include <cstdint>

#include "splitmix.h"

namespace hvs {
namespace detail {

class Ziggurat
{
public:
  /// The tables, from the paper's recurrence (r = 3.442619855899, v = 9.91256303526217e-3).
  Ziggurat()
  {
    const double m1 = 2147483648.0, vn = 9.91256303526217e-3;
    double dn = kR, tn = dn;
    const double q = vn / std::exp(-0.5 * dn * dn);
    k_[0] = static_cast<std::uint64_t>((dn / q) * m1);
    k_[1] = 0;
    w_[0] = q / m1;
    w_[127] = dn / m1;
    f_[0] = 1.0;
    f_[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
      k_[i + 1] = static_cast<std::uint64_t>((dn / tn) * m1);
      tn = dn;
      f_[i] = std::exp(-0.5 * dn * dn);
      w_[i] = dn / m1;
    }
  }

  /// The standard normal of `key`.
  double operator()(std::uint64_t key) const
  {
    std::uint64_t word = splitmix64(key);
    for (;;) {
      // The sign and magnitude from the low 32 bits, the layer from 7 others (not the same bits, unlike the paper).
      const std::int64_t hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(word));
      const unsigned int iz = static_cast<unsigned int>(word >> 32) & 127u;
      const double x = static_cast<double>(hz) * w_[iz];
      if (static_cast<std::uint64_t>(hz < 0 ? -hz : hz) < k_[iz])
        return x;    // inside the layer's rectangle
      if (iz == 0) { // the tail beyond r, by Marsaglia's exponential rejection
        double t = 0.0, y = 0.0;
        do {
          word = splitmix64(word);
          t = -std::log(uniform(word)) / kR;
          word = splitmix64(word);
          y = -std::log(uniform(word));
        } while (y + y < t * t);
        return hz > 0 ? kR + t : -kR - t;
      }
      word = splitmix64(word);
      if (f_[iz] + uniform(word) * (f_[iz - 1] - f_[iz]) < std::exp(-0.5 * x * x))
        return x; // in the wedge, under the density
      word = splitmix64(word);
    }
  }

private:
  static constexpr double kR = 3.442619855899; // the start of the tail
  // A uniform in (0, 1) from the 53 high bits of a word.
  static double uniform(std::uint64_t word)
  {
    return (static_cast<double>(word >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  std::uint64_t k_[128];
  double w_[128], f_[128];
};

/// The renderer's normal of a key (one table for the process, built on first use).
inline double pixelNormal(std::uint64_t key)
{
  static const Ziggurat z;
  return z(key);
}

} // namespace detail
} // namespace hvs
