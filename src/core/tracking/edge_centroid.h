/**
 * @file edge_centroid.h
 * @brief (internal) DotTracker's step 5 where the gray-level moment cannot be used (issue 44): the centre of the
 *        ellipse fitted to the dot's edge, the edge found between the dot's own gray level and its local background,
 *        as photogrammetry measures circular targets: a light that scales the frame (a gain across the image,
 *        vignetting, flicker) and a bright room or a texture beyond the dot's own dark surround do not move it.
 *
 * For dot i of dots (vpDot2's blobs of the frame I), in the values g = I for a dot brighter than its surround (the
 * blob's mean gray level at or above the median of its ring), g = 255 - I for a darker one:
 *   - the blob B (vpDot2's border filled), and its window W: the pixels within margin m of B (Euclidean distance),
 *     nearer B than any other dot's blob; the ring: the pixels of W at m - 1 or more from B;
 *   - the dot's level P(u, v): a plane fitted in least squares to B's inner pixels, 2 px or more inside its border
 *     (1 px if there are fewer than 6), those within 4 sigma of their median (sigma = IQR / 1.349, at least 1);
 *   - the background b: the median of the ring's pixels below the midpoint of the inner pixels' median and the
 *     ring's 5th percentile (the dot's own dark surround: a card, not the room or the texture beyond it, which are
 *     brighter than that midpoint), its sigma 1.4826 median absolute deviations;
 *   - the normalised level w = (g - b) / (P - b): 1 on the dot, 0 on its surround, and on the edge the part of the
 *     pixel the dot covers. A step blurred by any symmetric kernel keeps its first moment, so along a scan line from
 *     the last inner pixel s outwards the edge is at s + 1/2 + the sum of w beyond s. A scan line (each row and
 *     each column through the inner pixels, both ways) sums up to `tail` = max(0, ceil(m) - 3) pixels past its
 *     first pixel below 1/2 (the blur's tail: m is at least 2 px + 3 blur sigmas in the simulation's chain), and
 *     stops before a pixel that rises above the lowest so far by max(0.03, 3 sigma / (P - b)) (a room, a texture);
 *     it is dropped where it leaves W (another dot's pixels, the image border), and kept only where the edge
 *     point lies within 50 deg of the line's direction about vpDot2's centroid;
 *   - the ellipse: the algebraic conic of fitEllipseFeatures() (ellipse_fit.h) through the edge points, refitted
 *     twice without the points further from it than max(0.3 px, 3 robust sigmas of the distances); its centre is the
 *     centroid. The image of a disc is an ellipse whose centre is the image centroid (circle_image.h), the truth
 *     of the tests.
 * A gain that scales the dot and its surround together leaves w as it is (to first order across a pixel), and the
 * dark surround is what the sums stop on, so neither moves the centroid; a dot whose inner pixels saturate should read
 * a w above its part on the brighter side of its edge (not isolated: 0.011 px is left under a gain of 0.6 to 1.4
 * across a 640 px frame, tests/test_gray_level_centroid.cpp).
 * The centroid is refused (ok false, the reason given) when the ring has fewer than 8 pixels or the dark surround
 * fewer than 8, the contrast is below 8 sigma of the background, fewer than 12 edge points are left, fewer than
 * 60 % of them are kept, they miss one of the 8 octants about the centre, the ellipse's mean radius is not within
 * [0.5, 2] times the blob's (sqrt(area / pi)), or the centre is more than max_shift_px from vpDot2's.
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

namespace hvs {
namespace detail {

/// The fitted edge's centre of one dot (see the file comment).
struct EdgeCentroid {
  vpImagePoint cog;       ///< the centre of the fitted ellipse (px); vpDot2's when !ok
  bool ok = false;        ///< the fit passed every test
  std::string reason;     ///< why it was refused (empty when ok)
  std::size_t points = 0; ///< edge points the last fit kept
  double level = -1.0;    ///< the median gray level of the dot's inner pixels (0..255; -1 when refused early)
};

/// The edge fit of dot i of dots in I (see the file comment); margin_px >= 2, max_shift_px > 0.
EdgeCentroid edgeCentroid(const vpImage<unsigned char> &I, const std::vector<vpDot2> &dots, std::size_t i,
                          double margin_px, double max_shift_px);

} // namespace detail
} // namespace hvs
