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
 *
 * A card (image.card_margin): the plane is black only on a card, the points' convex hull on the target plane grown by
 * dot_radius + card_margin, and the room beyond the card's edge is uniformly bright (image.room_gray), as a printed
 * card on a wall or a table. The room fills every pixel of the frame that does not see the card (also where the plane
 * is behind the camera), so every pixel the tracker may read, in the windows and in a re-detection's search area
 * beyond them, is the room or the card. A pixel within 2 px of the card's edge (at the plane's scale f / Z, the tilt
 * taken as under 60 deg) is covered by the room in the fraction of its 4 x 4 sub-pixels beyond it; the discs' squares
 * are drawn first, so a square that reaches beyond the card (card_margin < dot_radius) is covered by the room
 * there. What is modelled: a sharp-edged card, its edge anti-aliased as the discs are, the room's gray level
 * uniform (no texture, no clutter, no shading); the blur and the noise are added only in the windows about the dots,
 * as without a card (the blur from crops grown by the kernel's half width, so that each window's pixels are the blur
 * of the whole frame): beyond the windows the room and the card are noise-free. The whole frame is written at
 * every render. Without image.card_margin every frame is what it was before the key existed, byte for byte.
 *
 * An occluder (render(..., visible), scenario key occlusions): something black in front of a hidden dot, drawn over
 * the dots, the card and the room and before the blur and the noise, as the camera sees an object in front of the
 * target: a black disc (0) about the projection of the dot's centre, of radius f R (1 + |x| + |y|) / (Z - R) + 2 px
 * (every point of the disc images within f R (1 + |x| + |y|) / (Z - R) of it, and 2 px cover the anti-aliased edge),
 * inside the dot's noise window. Without `visible` nothing is drawn over the dots.
 *
 * The light (image.light, issue 44): after the occluders and before the blur and the noise, every pixel of the frame
 * is multiplied by g(u, v, k) = G(u, v) V(u, v) F(k), rounded and clamped to 0..255 (a gain that saturates), where
 *   - G(u, v) = gain_min + (gain_max - gain_min) s, s = ((u - uc) cos t + (v - vc) sin t) / E + 1/2, t =
 *     direction_deg, (uc, vc) = ((W - 1) / 2, (H - 1) / 2) the frame's centre and E = (W - 1) |cos t| + (H - 1) |sin t|
 *     its extent along t: gain_min and gain_max at the two ends of the frame along t (at the corners when t is
 *     diagonal);
 *   - V(u, v) = 1 - vignetting r^2 / r_c^2, r the distance of (u, v) from the principal point (u0, v0) and r_c that of
 *     the farthest of the frame's corner pixels;
 *   - F(k) = 1 + flicker sin(2 pi flicker_hz k T), frame k exposed at k T (T = servo.sampling_time).
 * Without image.light every frame is what it was before the keys existed, byte for byte.
 *
 * A picture beyond the card (image.room_image, with a card): the room's gray level at a pixel is the picture's,
 * interpolated bilinearly at the point of the target's plane its centre sees (the picture on the plane, texel
 * (x, y) at (a, b) = centre + texel ((x - (w - 1) / 2), (y - (h - 1) / 2)) in the plane's axes, texel =
 * room_image_width / w, centre the points' centroid); where the pixel does not see the picture (beyond it, or the
 * plane behind the camera), image.room_gray. The card's edge pixels mix it as they mix the uniform room.
 */
#pragma once

#include <array>
#include <cstdint>
#include <vector>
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
   * @param visible when given, one flag per point: a dot with false is hidden behind an occluder (the file comment)
   */
  void render(const vpHomogeneousMatrix &cMo, std::uint64_t frame, vpImage<unsigned char> &I, bool everywhere = false,
              const std::vector<bool> *visible = nullptr);

  /// The noise windows of the last render() (one per disc drawn, the whole frame with `everywhere`): every pixel the
  /// tracker reads about the dots; outside them the frame is black (without a card), or the card and the room.
  const std::vector<vpRect> &windows() const { return windows_; }

private:
  // With image.light: every pixel of I times G V F(frame) (see the file comment), rounded and clamped.
  void applyLight(std::uint64_t frame, vpImage<unsigned char> &I) const;
  // With a card: every pixel of I beyond the card's edge at cMo covered by the room (see the file comment).
  void paintRoom(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I) const;

  Scenario sc_;
  std::uint64_t stream_;
  std::vector<vpImageSimulator> discs_;
  std::vector<std::array<std::array<double, 3>, 4>> corners_; // each disc's square on the target (m)
  vpImage<unsigned char> texture_;
  std::vector<vpRect> windows_, dirty_;          // the last render's noise windows, and every pixel it wrote
  std::vector<std::array<double, 3>> occluders_; // the last render's occluders: u, v, radius (px)
  const unsigned char *last_bitmap_ = nullptr;   // the frame it wrote them in
  std::vector<std::array<double, 2>> card_hull_; // the card's hull in the plane's axes (m), empty without a card
  double card_reach_ = 0.0;                      // dot_radius + card_margin (m)
  std::array<std::array<double, 4>, 3> plane_{}; // row k: coordinate k of the plane's origin, axes e1, e2, normal
  std::vector<float> light_;                     // G V at each pixel (row-major), empty without image.light
  vpImage<unsigned char> picture_;               // image.room_image's picture, empty without it
  double picture_texel_ = 0.0;                   // its texel's side on the plane (m)
  std::array<double, 2> picture_centre_{};       // its centre in the plane's axes (m): the points' centroid
};

} // namespace hvs
