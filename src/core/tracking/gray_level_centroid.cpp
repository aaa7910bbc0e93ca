#include "gray_level_centroid.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include <halleyvs/format_number.h>

namespace hvs {
namespace detail {

void fillBlob(const vpDot2 &d, int left, int top, cv::Mat &mask, unsigned char value)
{
  std::vector<cv::Point> contour;
  for (const vpImagePoint &e : d.getEdges())
    contour.emplace_back(static_cast<int>(std::lround(e.get_u())) - left,
                         static_cast<int>(std::lround(e.get_v())) - top);
  if (contour.empty()) { // no border: the bounding box
    const vpRect b = d.getBBox();
    cv::rectangle(mask, cv::Point(static_cast<int>(b.getLeft()) - left, static_cast<int>(b.getTop()) - top),
                  cv::Point(static_cast<int>(b.getRight()) - left, static_cast<int>(b.getBottom()) - top),
                  cv::Scalar(value), cv::FILLED);
    return;
  }
  const std::vector<std::vector<cv::Point>> polys = {contour};
  cv::fillPoly(mask, polys, cv::Scalar(value));
  cv::polylines(mask, polys, true, cv::Scalar(value)); // the border pixels themselves
}

double quantile(std::vector<double> values, double q)
{
  const std::size_t k = static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

double robustSigma(const std::vector<double> &values)
{
  return std::max(1.0, (quantile(values, 0.75) - quantile(values, 0.25)) / 1.349);
}

namespace {

GrayLevelCentroid fallBack(const vpDot2 &d, std::string reason)
{
  GrayLevelCentroid r;
  r.cog = d.getCog();
  r.fell_back = true;
  r.reason = std::move(reason);
  return r;
}

} // namespace

DotWindow dotWindow(const vpImage<unsigned char> &I, const vpDot2 &d, double margin_px)
{
  const vpRect box = d.getBBox();
  const int pad = static_cast<int>(std::ceil(margin_px)) + 1;
  DotWindow w;
  w.left = std::max(0, static_cast<int>(std::floor(box.getLeft())) - pad);
  w.top = std::max(0, static_cast<int>(std::floor(box.getTop())) - pad);
  w.right = std::min(static_cast<int>(I.getWidth()) - 1, static_cast<int>(std::ceil(box.getRight())) + pad);
  w.bottom = std::min(static_cast<int>(I.getHeight()) - 1, static_cast<int>(std::ceil(box.getBottom())) + pad);
  return w;
}

bool fillOtherBlobs(const std::vector<vpDot2> &dots, std::size_t i, const DotWindow &w, double margin_px,
                    cv::Mat &others)
{
  const double m = margin_px;
  bool any = false;
  for (std::size_t j = 0; j < dots.size(); ++j) {
    if (j == i)
      continue;
    const vpRect b = dots[j].getBBox();
    if (b.getRight() + m < w.left || b.getLeft() - m > w.right || b.getBottom() + m < w.top ||
        b.getTop() - m > w.bottom)
      continue;
    fillBlob(dots[j], w.left, w.top, others, 0);
    any = true;
  }
  return any;
}

GrayLevelCentroid grayLevelCentroid(const vpImage<unsigned char> &I, const std::vector<vpDot2> &dots, std::size_t i,
                                    double margin_px, double max_shift_px)
{
  const vpDot2 &d = dots[i];
  const double m = margin_px;
  const DotWindow win = dotWindow(I, d, m);
  const int left = win.left, top = win.top, right = win.right, bottom = win.bottom;
  const int rows = bottom - top + 1, cols = right - left + 1;
  // Not-blob masks (255) with the blobs at 0, for the distance transforms: this dot's, and the others' that reach the
  // window.
  cv::Mat own(rows, cols, CV_8U, cv::Scalar(255)), others(rows, cols, CV_8U, cv::Scalar(255));
  fillBlob(d, left, top, own, 0);
  const bool any_other = fillOtherBlobs(dots, i, win, m, others);
  cv::Mat dist_own, dist_other;
  cv::distanceTransform(own, dist_own, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  if (any_other)
    cv::distanceTransform(others, dist_other, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  // The window, the blob and the ring.
  cv::Mat_<unsigned char> zone(rows, cols, static_cast<unsigned char>(0)); // 0 out, 1 blob, 2 window, 3 ring
  std::vector<double> ring_u, ring_v, ring_g;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const float dd = dist_own.at<float>(r, c);
      if (dd > m || (any_other && !(dist_other.at<float>(r, c) > dd)))
        continue;
      if (dd == 0.0f) {
        zone(r, c) = 1;
      } else if (dd >= m - 1.0) {
        zone(r, c) = 3;
        ring_u.push_back(c + left - d.getCog().get_u());
        ring_v.push_back(r + top - d.getCog().get_v());
        ring_g.push_back(I[static_cast<unsigned int>(r + top)][static_cast<unsigned int>(c + left)]);
      } else {
        zone(r, c) = 2;
      }
    }
  // 1. A ring to estimate the background on.
  const std::size_t n_ring = ring_g.size();
  if (n_ring < 8)
    return fallBack(d, "a background ring of " + std::to_string(n_ring) + " pixels");
  // The background: a plane fitted to the ring's pixels within 4 sigma of its median.
  const double median = quantile(ring_g, 0.5), sigma0 = robustSigma(ring_g);
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n_ring; ++k)
    if (std::fabs(ring_g[k] - median) <= 4.0 * sigma0) {
      const Eigen::Vector3d a(1.0, ring_u[k], ring_v[k]);
      AtA += a * a.transpose();
      Atb += a * ring_g[k];
    }
  Eigen::Vector3d plane(median, 0.0, 0.0);
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && std::fabs(AtA.determinant()) > 1e-9 * AtA.trace()) {
    const Eigen::Vector3d p = ldlt.solve(Atb);
    if (p.allFinite())
      plane = p;
  }
  auto background = [&](double du, double dv) { return plane[0] + plane[1] * du + plane[2] * dv; };
  std::vector<double> residual(n_ring);
  for (std::size_t k = 0; k < n_ring; ++k)
    residual[k] = ring_g[k] - background(ring_u[k], ring_v[k]);
  const double sigma = robustSigma(residual);
  // 2. The ring uniform about the plane.
  std::size_t outliers = 0;
  for (double r : residual)
    outliers += std::fabs(r) > 4.0 * sigma ? 1 : 0;
  if (outliers > n_ring / 10)
    return fallBack(d, std::to_string(outliers) + " of the " + std::to_string(n_ring) +
                           " background ring's pixels beyond 4 sigma (" + formatNumber(sigma) + ") of its plane");
  // 3. The dot clear of the background's spread.
  const double b0 = background(0.0, 0.0), contrast = d.getMeanGrayLevel() - b0, s = contrast >= 0.0 ? 1.0 : -1.0;
  if (std::fabs(contrast) < 8.0 * sigma)
    return fallBack(d, "a contrast of " + formatNumber(std::fabs(contrast)) + " below 8 sigma (" + formatNumber(sigma) +
                           ") of the background");
  // The weights over the window, their fluxes and moments.
  cv::Mat_<float> weight(rows, cols, 0.0f);
  double flux_blob = 0.0, flux_window = 0.0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (zone(r, c) == 0)
        continue;
      const double w = s * (I[static_cast<unsigned int>(r + top)][static_cast<unsigned int>(c + left)] -
                            background(c + left - d.getCog().get_u(), r + top - d.getCog().get_v()));
      weight(r, c) = static_cast<float>(w);
      flux_window += w;
      if (zone(r, c) == 1)
        flux_blob += w;
    }
  // 4. The window's light the dot's.
  if (!(flux_blob > 0.0) || !(flux_window >= 0.8 * flux_blob && flux_window <= 1.6 * flux_blob))
    return fallBack(d, "a window flux " + formatNumber(flux_window) + " against the blob's " + formatNumber(flux_blob));
  const cv::Moments mo = cv::moments(weight, false);
  if (!(mo.m00 > 0.0))
    return fallBack(d, "no weight");
  GrayLevelCentroid out;
  out.cog = vpImagePoint(top + mo.m01 / mo.m00, left + mo.m10 / mo.m00);
  // 5. The centroid within the blob's reach of vpDot2's.
  const double shift = vpImagePoint::distance(out.cog, d.getCog());
  if (!(shift <= max_shift_px))
    return fallBack(d, "a centroid " + formatNumber(shift) + " px from vpDot2's");
  return out;
}

} // namespace detail
} // namespace hvs
