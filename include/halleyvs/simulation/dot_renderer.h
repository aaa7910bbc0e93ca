/**
 * @file dot_renderer.h
 * @brief The simulated camera's 8-bit frame of the point target: a white disc (255) of radius image.dot_radius
 *        about each point on a black plane (0), projected by ViSP's vpImageSimulator with bilinear interpolation,
 *        optionally blurred (Gaussian, image.blur_sigma_px), plus Gaussian gray-level noise of image.intensity_sigma,
 *        rounded and clamped to 0..255.
 *
 * Each disc is the texture of its own small square on the target plane (side 4 radii, centred on the point),
 * sampled at a texel per pixel of the desired frame and anti-aliased (8 x 8 coverage per texel): bilinear
 * interpolation of that texture stands for the pixel's integration of light, so edge pixels take intermediate gray
 * levels, which the intensity noise moves across the tracker's threshold.
 *
 * Noise: the noise of pixel (i, j) in frame f is a fixed function of (seed, stream, f, i, j): a standard normal
 * drawn by the ziggurat method (Marsaglia & Tsang 2000) from splitmix64 hashes of the key (issue 22: it replaced
 * Box-Muller, whose log, cos and sqrt per pixel were most of a frame's cost). It is added within a window about each
 * dot (windows(): a square that holds the whole imaged disc, grown by 6 px and by 3 blur sigmas), which holds
 * every pixel of the dot and of its edge that vpDot2 reads; elsewhere the frame stays black. render(...,
 * everywhere = true) adds the same noise to every pixel: the pixels in the windows are the same byte for byte
 * (test). Only the pixels the last render wrote are cleared when the same frame is rendered into again.
 */
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRect.h>

#include <halleyvs/simulation/scenario.h>

class vpImageSimulator;

namespace hvs {

/// See the file comment.
class DotRenderer
{
public:
  /// Precondition: a valid scenario with a point target. `stream` selects the noise stream.
  DotRenderer(const Scenario &scenario, std::uint64_t stream);
  ~DotRenderer();
  DotRenderer(const DotRenderer &) = delete;
  DotRenderer &operator=(const DotRenderer &) = delete;
  /**
   * @brief Frame number `frame` at cMo into I (height x width). A disc behind the camera is not drawn.
   * @param cMo the true pose of the camera
   * @param frame the frame's number in the noise stream
   * @param I the frame (out, resized)
   * @param everywhere add the noise to every pixel instead of the windows about the dots
   */
  void render(const vpHomogeneousMatrix &cMo, std::uint64_t frame, vpImage<unsigned char> &I, bool everywhere = false);

  /// The noise windows of the last render() (one per disc drawn, the whole frame with `everywhere`): every pixel the
  /// tracker reads; outside them the frame is black.
  const std::vector<vpRect> &windows() const { return windows_; }

private:
  Scenario sc_;
  std::uint64_t stream_;
  std::vector<vpImageSimulator> discs_;
  std::vector<std::array<std::array<double, 3>, 4>> corners_; // each disc's square on the target (m)
  vpImage<unsigned char> texture_;
  std::vector<vpRect> windows_, dirty_;        // the last render's noise windows, and every pixel it wrote
  const unsigned char *last_bitmap_ = nullptr; // the frame it wrote them in
};

} // namespace hvs
