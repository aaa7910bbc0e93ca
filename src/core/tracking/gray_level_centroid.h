/**
 * @file gray_level_centroid.h
 * @brief (internal) DotTracker's step 5: the first moment of one dot's gray levels above its local background, over
 *        the dot's own blob grown by a margin, with the guard that falls back to vpDot2's binarised centroid where
 *        the window is not one dot on a locally uniform background.
 *
 * For dot i of dots (vpDot2's blobs of the frame I):
 *   - the blob B: the pixels within vpDot2's border (its Freeman chain, getEdges());
 *   - the window W: the pixels within margin m of B (Euclidean distance transform), clipped to the image, and nearer
 *     B than any other dot's blob (a pixel nearer another dot's is that dot's);
 *   - the ring R: the pixels of W at m - 1 or more from B;
 *   - the background b(u, v): a plane fitted in least squares to the ring's pixels within 4 sigma of its median,
 *     sigma = IQR / 1.349 of the ring (at least 1 gray level; robust to a bright region covering up to a quarter of
 *     the ring, and to camera noise clamped at 0);
 *   - the weights s (I - b) over W, s = +1 for a dot brighter than b at its centroid, -1 for a darker one, not
 *     clipped (the background's noise is zero-mean about b); the centroid their first moment (cv::moments).
 * The guard: the centroid returned is vpDot2's (fell_back, with the reason) when
 *   1. the ring is empty or has fewer than 8 pixels (the dot at the image border);
 *   2. more than 10 % of the ring is more than 4 sigma from the plane (a bright edge, a neighbouring blob, clutter);
 *   3. the dot's contrast |mean gray level of B - b| is below 8 sigma (a textured or low-contrast surround);
 *   4. the flux of W is not within [0.8, 1.6] times the flux of B (light that is not the dot's, or a dot whose
 *      partial edge pixels are not where they should be);
 *   5. the centroid is more than max_shift_px from vpDot2's (it left the blob).
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include <opencv2/core.hpp>

namespace hvs {
namespace detail {

/// The centroid of one dot (see the file comment).
struct GrayLevelCentroid {
  vpImagePoint cog;       ///< the centroid returned (px): the gray-level one, or vpDot2's when fell_back
  bool fell_back = false; ///< the guard returned vpDot2's centroid
  std::string reason;     ///< why it fell back (empty otherwise)
};

/// The pixels within vpDot2's border of d, set to value in mask (whose pixel (0, 0) is image pixel (left, top)); the
/// bounding box when d has no border.
void fillBlob(const vpDot2 &d, int left, int top, cv::Mat &mask, unsigned char value);
/// A dot's window in image pixels, [left, right] x [top, bottom]: d's bounding box grown by ceil(margin_px) + 1 px,
/// clipped to the image I.
struct DotWindow {
  int left = 0, top = 0, right = 0, bottom = 0; ///< px, inclusive
};
DotWindow dotWindow(const vpImage<unsigned char> &I, const vpDot2 &d, double margin_px);
/// Sets to 0 in `others` (pixel (0, 0) is image pixel (w.left, w.top)) the blob of every dot but dots[i] whose bounding
/// box comes within margin_px of the window w; true if there was one.
bool fillOtherBlobs(const std::vector<vpDot2> &dots, std::size_t i, const DotWindow &w, double margin_px,
                    cv::Mat &others);
/// The q-quantile of values (0 <= q <= 1, values not empty), by nth_element on a copy.
double quantile(std::vector<double> values, double q);
/// sigma = IQR / 1.349 of values, at least 1 gray level.
double robustSigma(const std::vector<double> &values);

/// Step 5 on dot i of dots in I (see the file comment); margin_px >= 2, max_shift_px > 0.
GrayLevelCentroid grayLevelCentroid(const vpImage<unsigned char> &I, const std::vector<vpDot2> &dots, std::size_t i,
                                    double margin_px, double max_shift_px);

} // namespace detail
} // namespace hvs
