#include "edge_centroid.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

#include "gray_level_centroid.h"

namespace hvs {
namespace detail {
namespace {

EdgeCentroid refuse(const vpDot2 &d, std::string reason)
{
  EdgeCentroid r;
  r.cog = d.getCog();
  r.reason = std::move(reason);
  return r;
}

// A plane a + b du + c dv fitted in least squares to (du, dv, g); the mean of g when the points do not fix a plane.
struct Plane {
  double a = 0.0, b = 0.0, c = 0.0;
  double at(double du, double dv) const { return a + b * du + c * dv; }
};

Plane fitPlane(const std::vector<std::array<double, 3>> &pts)
{
  Plane p;
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  double sum = 0.0;
  for (const auto &q : pts) {
    const Eigen::Vector3d a(1.0, q[0], q[1]);
    AtA += a * a.transpose();
    Atb += a * q[2];
    sum += q[2];
  }
  p.a = pts.empty() ? 0.0 : sum / static_cast<double>(pts.size());
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
  if (pts.size() >= 6 && ldlt.info() == Eigen::Success && ldlt.isPositive() &&
      std::fabs(AtA.determinant()) > 1e-9 * AtA.trace()) {
    const Eigen::Vector3d s = ldlt.solve(Atb);
    if (s.allFinite()) {
      p.a = s[0];
      p.b = s[1];
      p.c = s[2];
    }
  }
  return p;
}

// The distance of p from the ellipse of features f = (xc, yc, n20, n11, n02) (Q = 4 [n20 n11; n11 n02] its shape:
// (p - c)^T Q^-1 (p - c) = 1 on it), along the ray from its centre: |p - c| (1 - 1 / rho), rho the Mahalanobis radius.
double distanceToEllipse(const vpColVector &f, const std::array<double, 2> &p)
{
  const double q11 = 4.0 * f[2], q12 = 4.0 * f[3], q22 = 4.0 * f[4], det = q11 * q22 - q12 * q12;
  const double dx = p[0] - f[0], dy = p[1] - f[1];
  const double rho2 = (q22 * dx * dx - 2.0 * q12 * dx * dy + q11 * dy * dy) / det;
  if (!(rho2 > 0.0))
    return std::hypot(dx, dy);
  return std::fabs(std::hypot(dx, dy) * (1.0 - 1.0 / std::sqrt(rho2)));
}

} // namespace

EdgeCentroid edgeCentroid(const vpImage<unsigned char> &I, const std::vector<vpDot2> &dots, std::size_t i,
                          double margin_px, double max_shift_px)
{
  const vpDot2 &d = dots[i];
  const double m = margin_px;
  const DotWindow win = dotWindow(I, d, m);
  const int left = win.left, top = win.top, right = win.right, bottom = win.bottom;
  const int rows = bottom - top + 1, cols = right - left + 1;
  const double u0 = d.getCog().get_u(), v0 = d.getCog().get_v();
  // The blob (255 in `blob`), the distances outside it and inside it, and the other dots' blobs.
  cv::Mat own(rows, cols, CV_8U, cv::Scalar(255)), others(rows, cols, CV_8U, cv::Scalar(255));
  fillBlob(d, left, top, own, 0);
  cv::Mat blob = 255 - own;
  const bool any_other = fillOtherBlobs(dots, i, win, m, others);
  cv::Mat dist_out, dist_in, dist_other;
  cv::distanceTransform(own, dist_out, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(blob, dist_in, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  if (any_other)
    cv::distanceTransform(others, dist_other, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const auto ours = [&](int r, int c) {
    const float dd = dist_out.at<float>(r, c);
    return dd <= m && !(any_other && !(dist_other.at<float>(r, c) > dd));
  };
  const auto gray = [&](int r, int c) {
    return static_cast<double>(I[static_cast<unsigned int>(r + top)][static_cast<unsigned int>(c + left)]);
  };
  // The sign: a dot brighter than the median of its ring, or darker.
  std::vector<double> ring;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (ours(r, c) && dist_out.at<float>(r, c) >= m - 1.0)
        ring.push_back(gray(r, c));
  if (ring.size() < 8)
    return refuse(d, "a ring of " + std::to_string(ring.size()) + " pixels");
  const bool bright = d.getMeanGrayLevel() >= quantile(ring, 0.5);
  const auto g = [&](int r, int c) { return bright ? gray(r, c) : 255.0 - gray(r, c); };
  for (double &v : ring)
    v = bright ? v : 255.0 - v;

  // The dot's level: a plane over the blob's pixels 2 px (or 1 px) inside its border, within 4 sigma of their median.
  std::vector<std::array<double, 3>> level;
  float depth = 2.0f;
  for (; depth >= 1.0f; depth -= 1.0f) {
    level.clear();
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        if (dist_in.at<float>(r, c) >= depth)
          level.push_back({c + left - u0, r + top - v0, g(r, c)});
    if (level.size() >= 6)
      break;
  }
  depth = std::max(depth, 1.0f);
  if (level.size() < 3)
    return refuse(d, "a dot of " + std::to_string(level.size()) + " inner pixels");
  std::vector<double> lv;
  lv.reserve(level.size());
  for (const auto &q : level)
    lv.push_back(q[2]);
  const double level_median = quantile(lv, 0.5), level_sigma = robustSigma(lv);
  std::vector<std::array<double, 3>> kept;
  for (const auto &q : level)
    if (std::fabs(q[2] - level_median) <= 4.0 * level_sigma)
      kept.push_back(q);
  const Plane P = fitPlane(kept);

  // The background: the ring's pixels below the midpoint of the dot and the ring's darkest, their median.
  const double split = 0.5 * (level_median + quantile(ring, 0.05));
  std::vector<double> dark;
  for (double v : ring)
    if (v < split)
      dark.push_back(v);
  if (dark.size() < 8)
    return refuse(d, "a dark surround of " + std::to_string(dark.size()) + " ring pixels");
  // Its spread: 1.4826 median absolute deviations (at least 1), which the room's anti-aliased edge on fewer than half
  // of them does not widen.
  const double b = quantile(dark, 0.5);
  std::vector<double> deviation;
  deviation.reserve(dark.size());
  for (double v : dark)
    deviation.push_back(std::fabs(v - b));
  const double b_sigma = std::max(1.0, 1.4826 * quantile(deviation, 0.5));
  if (!(level_median - b >= 8.0 * b_sigma))
    return refuse(d, "a contrast of " + formatNumber(level_median - b) + " below 8 sigma (" + formatNumber(b_sigma) +
                         ") of the background");
  // The normalised level w = (g - b) / (P - b): 1 on the dot, 0 on its surround, the part of a pixel the dot covers
  // on its edge (whatever the blur: a step blurred by a symmetric kernel keeps its first moment).
  const auto w = [&](int r, int c) {
    const double top_level = P.at(c + left - u0, r + top - v0);
    return (g(r, c) - b) / std::max(top_level - b, 1.0);
  };
  const double w_sigma = b_sigma / std::max(level_median - b, 1.0);
  // The pixels summed past the first one below 1/2: the blur's tail (the margin is at least 2 px + 3 blur sigmas), none
  // without blur, so that a room 1 px beyond that pixel is not summed.
  const int tail = std::max(0, static_cast<int>(std::ceil(m)) - 3);
  std::vector<std::array<double, 2>> edge;
  // One scan line from its last inner pixel s (dist_in >= depth) outwards along step: the edge at s + 1/2 + the sum of
  // w beyond it, up to `tail` pixels past the first one below 1/2, stopping before the surround rises again (a room)
  // or leaves the window. Returns false when the line has no such end.
  const auto scan = [&](int r, int c, int dr, int dc, double &pos) {
    double sum = 0.0, lowest = 1e300;
    int past = -1;
    for (int k = 1;; ++k) {
      const int rr = r + k * dr, cc = c + k * dc;
      if (rr < 0 || cc < 0 || rr >= rows || cc >= cols || !ours(rr, cc))
        return false;
      const double v = w(rr, cc);
      if (past >= 0 && v > lowest + std::max(0.03, 3.0 * w_sigma))
        break; // the surround rises: what lies beyond it is not the dot's
      sum += v;
      lowest = std::min(lowest, v);
      if (past < 0 && v < 0.5)
        past = 0;
      else if (past >= 0)
        ++past;
      if (past >= tail)
        break;
    }
    pos = 0.5 + sum;
    return true;
  };
  const double slope = std::tan(50.0 * M_PI / 180.0); // a scan line keeps the edge within 50 deg of its normal
  for (int r = 0; r < rows; ++r) {
    int first = -1, last = -1;
    for (int c = 0; c < cols; ++c)
      if (dist_in.at<float>(r, c) >= depth) {
        first = first < 0 ? c : first;
        last = c;
      }
    if (first < 0)
      continue;
    double pos = 0.0;
    const double dv = r + top - v0;
    if (scan(r, last, 0, 1, pos) && std::fabs(dv) <= slope * std::fabs(last + pos + left - u0))
      edge.push_back({last + pos + left, r + top + 0.0});
    if (scan(r, first, 0, -1, pos) && std::fabs(dv) <= slope * std::fabs(first - pos + left - u0))
      edge.push_back({first - pos + left, r + top + 0.0});
  }
  for (int c = 0; c < cols; ++c) {
    int first = -1, last = -1;
    for (int r = 0; r < rows; ++r)
      if (dist_in.at<float>(r, c) >= depth) {
        first = first < 0 ? r : first;
        last = r;
      }
    if (first < 0)
      continue;
    double pos = 0.0;
    const double du = c + left - u0;
    if (scan(last, c, 1, 0, pos) && std::fabs(du) <= slope * std::fabs(last + pos + top - v0))
      edge.push_back({c + left + 0.0, last + pos + top});
    if (scan(first, c, -1, 0, pos) && std::fabs(du) <= slope * std::fabs(first - pos + top - v0))
      edge.push_back({c + left + 0.0, first - pos + top});
  }
  // The ellipse, refitted twice without the points far from it.
  const std::size_t found = edge.size();
  vpColVector f;
  for (int pass = 0; pass < 3; ++pass) {
    if (edge.size() < 12)
      return refuse(d, std::to_string(edge.size()) + " edge points");
    try {
      f = fitEllipseFeatures(edge);
    } catch (const Exception &e) {
      return refuse(d, "no ellipse fits the edge (" + e.getStringMessage() + ")");
    }
    if (pass == 2)
      break;
    std::vector<double> dist;
    dist.reserve(edge.size());
    for (const auto &p : edge)
      dist.push_back(distanceToEllipse(f, p));
    std::vector<double> sorted = dist;
    const double mad = quantile(sorted, 0.5);
    const double cut = std::max(0.3, 3.0 * 1.4826 * mad);
    std::vector<std::array<double, 2>> near;
    for (std::size_t k = 0; k < edge.size(); ++k)
      if (dist[k] <= cut)
        near.push_back(edge[k]);
    edge.swap(near);
  }
  if (edge.size() < 12)
    return refuse(d, std::to_string(edge.size()) + " edge points");
  if (10 * edge.size() < 6 * found)
    return refuse(d, std::to_string(edge.size()) + " of " + std::to_string(found) + " edge points on one ellipse");
  unsigned int octants = 0;
  for (const auto &p : edge) {
    const double a = std::atan2(p[1] - f[1], p[0] - f[0]);
    octants |= 1u << (static_cast<unsigned int>(std::floor((a + M_PI) / (M_PI / 4.0))) % 8u);
  }
  if (octants != 0xffu)
    return refuse(d, "edge points missing in an octant about the centre");
  // n = Q / 4 with det Q = (a b)^2: the mean radius sqrt(a b) = 2 det(n)^(1/4).
  const double radius = 2.0 * std::sqrt(std::sqrt(std::max(0.0, f[2] * f[4] - f[3] * f[3]))),
               blob_radius = std::sqrt(std::max(d.m00, 1.0) / M_PI);
  if (!(radius >= 0.5 * blob_radius && radius <= 2.0 * blob_radius))
    return refuse(d, "an edge of radius " + formatNumber(radius) + " px about a blob of " + formatNumber(blob_radius));
  EdgeCentroid out;
  out.level = bright ? level_median : 255.0 - level_median;
  out.cog = vpImagePoint(f[1], f[0]);
  out.points = edge.size();
  const double shift = vpImagePoint::distance(out.cog, d.getCog());
  if (!(shift <= max_shift_px))
    return refuse(d, "an edge centre " + formatNumber(shift) + " px from vpDot2's");
  out.ok = true;
  return out;
}

} // namespace detail
} // namespace hvs
