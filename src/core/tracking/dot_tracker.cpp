#include <halleyvs/dot_tracker.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <list>
#include <string>

#include <opencv2/imgproc.hpp>

#include <visp3/core/vpMatrix.h>
#include <visp3/vision/vpHomography.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

#include "edge_centroid.h"
#include "gray_level_centroid.h"

namespace hvs {
namespace {

// The most a rigid target's image turns (rad) and changes scale (a fraction) from one frame to the next in a
// re-detection's hypothesis that the kept dots do not confirm: a grid of dots turned or shrunk by one spacing (the
// cube's ring: 18 deg and a quarter) is not the target's motion.
constexpr double kMaxTurnStep = 0.15, kMaxScaleStep = 0.15;

double distance(const vpImagePoint &a, const vpImagePoint &b)
{
  return vpImagePoint::distance(a, b);
}

std::string dotName(std::size_t i)
{
  return "dot " + std::to_string(i + 1);
}

std::string at(const vpImagePoint &p)
{
  return "(u " + formatNumber(p.get_u()) + ", v " + formatNumber(p.get_v()) + " px)";
}

// vpDot2's gray levels for a dot whose gray level is g (vpDot2::initTracking(I, ip) and track(): the band about
// g^(1/gamma) of half width 1 - precision, gamma = 1.5).
void learnLevels(double g, double precision, unsigned int &lo, unsigned int &hi)
{
  const double gamma = 1.5, ip = std::pow(g / 255.0, 1.0 / gamma);
  lo = ip - (1.0 - precision) < 0.0
           ? 0u
           : std::min(255u, static_cast<unsigned int>(255.0 * std::pow(ip - (1.0 - precision), gamma)));
  hi = std::min(255u, static_cast<unsigned int>(255.0 * std::pow(ip + (1.0 - precision), gamma)));
}

bool meets(const vpRect &a, const vpRect &b)
{
  return a.getLeft() <= b.getRight() && b.getLeft() <= a.getRight() && a.getTop() <= b.getBottom() &&
         b.getTop() <= a.getBottom();
}

// Whether p is in the square of half side h about c.
bool inSquare(const vpImagePoint &p, const vpImagePoint &c, double h)
{
  return std::fabs(p.get_u() - c.get_u()) <= h && std::fabs(p.get_v() - c.get_v()) <= h;
}

// The index of the position nearest p.
std::size_t nearest(const std::vector<vpImagePoint> &positions, const vpImagePoint &p)
{
  std::size_t best = 0;
  for (std::size_t j = 1; j < positions.size(); ++j)
    if (distance(positions[j], p) < distance(positions[best], p))
      best = j;
  return best;
}

// A planar motion of the image, p' = M p in homogeneous pixel coordinates.
struct Motion {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  vpImagePoint apply(const vpImagePoint &p) const
  {
    const double u = p.get_u(), v = p.get_v();
    const double w = m[2][0] * u + m[2][1] * v + m[2][2];
    return vpImagePoint((m[1][0] * u + m[1][1] * v + m[1][2]) / w, (m[0][0] * u + m[0][1] * v + m[0][2]) / w);
  }
};

// The similarity (rotation, scale, translation) that takes a to a2 and b to b2; a translation if a == b.
Motion similarity(const vpImagePoint &a, const vpImagePoint &b, const vpImagePoint &a2, const vpImagePoint &b2)
{
  Motion M;
  const double du = b.get_u() - a.get_u(), dv = b.get_v() - a.get_v();
  const double du2 = b2.get_u() - a2.get_u(), dv2 = b2.get_v() - a2.get_v();
  const double d2 = du * du + dv * dv;
  double re = 1.0, im = 0.0; // (du2 + i dv2) / (du + i dv)
  if (d2 > 0.0) {
    re = (du2 * du + dv2 * dv) / d2;
    im = (dv2 * du - du2 * dv) / d2;
  }
  M.m[0][0] = re;
  M.m[0][1] = -im;
  M.m[1][0] = im;
  M.m[1][1] = re;
  M.m[0][2] = a2.get_u() - (re * a.get_u() - im * a.get_v());
  M.m[1][2] = a2.get_v() - (im * a.get_u() + re * a.get_v());
  return M;
}

// Whether M moves the two of `from` farthest apart (idx) as a rigid target can move from one frame to the next: their
// distance changed by at most max_scale (a fraction) and their direction turned by at most max_turn (rad).
bool plausibleStep(const Motion &M, const std::vector<vpImagePoint> &from, const std::vector<std::size_t> &idx,
                   double max_scale, double max_turn)
{
  std::size_t a = idx[0], b = idx[0];
  for (std::size_t p : idx)
    for (std::size_t q : idx)
      if (vpImagePoint::distance(from[p], from[q]) > vpImagePoint::distance(from[a], from[b])) {
        a = p;
        b = q;
      }
  const double d = vpImagePoint::distance(from[a], from[b]);
  if (!(d > 0.0))
    return true;
  const vpImagePoint a2 = M.apply(from[a]), b2 = M.apply(from[b]);
  const double turn =
      std::remainder(std::atan2(b2.get_v() - a2.get_v(), b2.get_u() - a2.get_u()) -
                         std::atan2(from[b].get_v() - from[a].get_v(), from[b].get_u() - from[a].get_u()),
                     2.0 * M_PI);
  return std::fabs(vpImagePoint::distance(a2, b2) / d - 1.0) <= max_scale && std::fabs(turn) <= max_turn;
}

// The motion that takes from[k] to to[k] for k in idx: a translation (1 point), a similarity (2), an affine map in
// least squares (3, or more when the homography fails), a homography by vpHomography::DLT (4 or more). Collinear
// points fall back to the similarity of the two farthest apart. The affine map's projective row is (g[0], g[1], 1)
// (0, 0: a plain affine map): a homography whose perspective part is given, here the last frame's, so that 3 points
// of a plane turning in perspective predict a fourth.
Motion fitMotion(const std::vector<vpImagePoint> &from, const std::vector<vpImagePoint> &to,
                 const std::vector<std::size_t> &idx, const std::array<double, 2> &g = {0.0, 0.0})
{
  const std::size_t k = idx.size();
  if (k == 1) {
    Motion M;
    M.m[0][2] = to[idx[0]].get_u() - from[idx[0]].get_u();
    M.m[1][2] = to[idx[0]].get_v() - from[idx[0]].get_v();
    return M;
  }
  auto farthestPair = [&]() {
    std::size_t a = idx[0], b = idx[1];
    for (std::size_t p = 0; p < k; ++p)
      for (std::size_t q = p + 1; q < k; ++q)
        if (distance(from[idx[p]], from[idx[q]]) > distance(from[a], from[b])) {
          a = idx[p];
          b = idx[q];
        }
    return similarity(from[a], from[b], to[a], to[b]);
  };
  if (k == 2)
    return farthestPair();
  if (k >= 4) {
    std::vector<double> xb, yb, xa, ya;
    for (std::size_t j : idx) {
      xb.push_back(from[j].get_u());
      yb.push_back(from[j].get_v());
      xa.push_back(to[j].get_u());
      ya.push_back(to[j].get_v());
    }
    try {
      vpHomography aHb;
      vpHomography::DLT(xb, yb, xa, ya, aHb, true);
      Motion M;
      bool ok = true;
      for (unsigned int r = 0; r < 3; ++r)
        for (unsigned int c = 0; c < 3; ++c) {
          M.m[r][c] = aHb[r][c];
          ok = ok && std::isfinite(M.m[r][c]);
        }
      // The same side of the line at infinity for every point, and the points reproduced: not degenerate.
      for (std::size_t j : idx) {
        const double w = M.m[2][0] * from[j].get_u() + M.m[2][1] * from[j].get_v() + M.m[2][2];
        ok = ok && w * (M.m[2][0] * from[idx[0]].get_u() + M.m[2][1] * from[idx[0]].get_v() + M.m[2][2]) > 0.0;
      }
      if (ok)
        return M;
    } catch (const vpException &) {
    }
  }
  // Affine in least squares, given the projective row: [u' v'] w = [u v 1] X, w = g[0] u + g[1] v + 1.
  vpMatrix A(static_cast<unsigned int>(k), 3), B(static_cast<unsigned int>(k), 2);
  for (unsigned int r = 0; r < k; ++r) {
    A[r][0] = from[idx[r]].get_u();
    A[r][1] = from[idx[r]].get_v();
    A[r][2] = 1.0;
    const double w = g[0] * A[r][0] + g[1] * A[r][1] + 1.0;
    B[r][0] = to[idx[r]].get_u() * w;
    B[r][1] = to[idx[r]].get_v() * w;
  }
  vpMatrix Ap;
  const unsigned int rank = A.pseudoInverse(Ap, 1e-9);
  if (rank < 3)
    return farthestPair();
  const vpMatrix X = Ap * B; // 3 x 2
  Motion M;
  for (unsigned int c = 0; c < 3; ++c) {
    M.m[0][c] = X[c][0];
    M.m[1][c] = X[c][1];
  }
  M.m[2][0] = g[0];
  M.m[2][1] = g[1];
  return M;
}

} // namespace

DotTracker::DotTracker(const DotTrackerParams &params)
{
  setParams(params);
}

void DotTracker::setParams(const DotTrackerParams &p)
{
  auto check = [](bool ok, const std::string &name, double value, const std::string &range) {
    if (!ok)
      throw Exception(vpException::badValue, "DotTracker: " + name + " must be " + range + ", got " +
                                                 (std::isfinite(value) ? formatNumber(value) : std::to_string(value)));
  };
  // Precondition: each field within the range of its comment.
  check(p.gray_level_max <= 255, "gray_level_max", p.gray_level_max, "at most 255");
  check(p.gray_level_min <= p.gray_level_max, "gray_level_min", p.gray_level_min,
        "at most gray_level_max (" + std::to_string(p.gray_level_max) + ")");
  check(p.gray_level_precision > 0.0 && p.gray_level_precision <= 1.0, "gray_level_precision", p.gray_level_precision,
        "in (0, 1]");
  check(p.size_precision >= 0.0 && p.size_precision <= 1.0, "size_precision", p.size_precision, "in [0, 1]");
  check(p.ellipsoid_shape_precision >= 0.0 && p.ellipsoid_shape_precision <= 1.0, "ellipsoid_shape_precision",
        p.ellipsoid_shape_precision, "in [0, 1]");
  check(p.search_grid_precision >= 0.05 && p.search_grid_precision <= 1.0, "search_grid_precision",
        p.search_grid_precision, "in [0.05, 1]");
  check(p.search_widths >= 0.0 && std::isfinite(p.search_widths), "search_widths", p.search_widths,
        "a finite number >= 0");
  check(p.gate_sigmas >= 0.0 && std::isfinite(p.gate_sigmas), "gate_sigmas", p.gate_sigmas, "a finite number >= 0");
  check(p.gate_floor_px >= 0.0 && std::isfinite(p.gate_floor_px), "gate_floor_px", p.gate_floor_px,
        "a finite number >= 0");
  check(p.sigma_start_px > 0.0 && std::isfinite(p.sigma_start_px), "sigma_start_px", p.sigma_start_px,
        "a finite number > 0");
  check(p.sigma_forget > 0.0 && p.sigma_forget <= 1.0, "sigma_forget", p.sigma_forget, "in (0, 1]");
  check(p.rigidity_motion_fraction >= 0.0 && std::isfinite(p.rigidity_motion_fraction), "rigidity_motion_fraction",
        p.rigidity_motion_fraction, "a finite number >= 0");
  check(p.rigidity_tolerance_px > 0.0 && std::isfinite(p.rigidity_tolerance_px), "rigidity_tolerance_px",
        p.rigidity_tolerance_px, "a finite number > 0");
  check(p.centroid_margin_px >= 2.0 && std::isfinite(p.centroid_margin_px), "centroid_margin_px", p.centroid_margin_px,
        "a finite number >= 2");
  check(p.lost_frames <= 100000, "lost_frames", p.lost_frames, "at most 100000");
  check(p.centroid_max_shift_px > 0.0 && std::isfinite(p.centroid_max_shift_px), "centroid_max_shift_px",
        p.centroid_max_shift_px, "a finite number > 0");
  params_ = p;
}

const vpDot2 &DotTracker::getDot(std::size_t i) const
{
  // Precondition: i < getDotCount().
  if (i >= dots_.size())
    throw Exception(vpException::dimensionError, "DotTracker::getDot: no dot " + std::to_string(i + 1) + " (" +
                                                     std::to_string(dots_.size()) + " dots)");
  return dots_[i];
}

double DotTracker::getGate(std::size_t i) const
{
  const vpDot2 &d = getDot(i);
  return 0.5 * std::max(d.getWidth(), d.getHeight()) +
         params_.gate_sigmas * std::sqrt(sigma2_[i] * (1.0 + hidden_frames_[i])) + params_.gate_floor_px;
}

void DotTracker::configure(vpDot2 &d, std::size_t i) const
{
  d.setGraphics(false);
  d.setGrayLevelMin(level_min_[i]);
  d.setGrayLevelMax(level_max_[i]);
  d.setSizePrecision(params_.size_precision);
  d.setEllipsoidShapePrecision(params_.ellipsoid_shape_precision);
}

vpDot2 DotTracker::start(const vpImage<unsigned char> &I, std::size_t i, const vpImagePoint &seed, double size) const
{
  const std::string name = dotName(i);
  if (size > 0.0) {
    // A disc of that diameter, found by searchDotsInArea() about the seed.
    const double r = 0.5 * size, half = r + params_.gate_sigmas * params_.sigma_start_px + params_.gate_floor_px;
    vpDot2 searcher;
    configure(searcher, i);
    searcher.setMaxSizeSearchDistancePrecision(params_.search_grid_precision);
    searcher.setWidth(size);
    searcher.setHeight(size);
    searcher.setArea(M_PI * r * r);
    std::list<vpDot2> candidates;
    const unsigned int side = static_cast<unsigned int>(std::ceil(2.0 * half)) + 1;
    searcher.searchDotsInArea(I, static_cast<int>(std::floor(seed.get_u() - half)),
                              static_cast<int>(std::floor(seed.get_v() - half)), side, side, candidates);
    const vpDot2 *best = nullptr;
    for (const vpDot2 &c : candidates)
      if (distance(c.getCog(), seed) <= half && (!best || distance(c.getCog(), seed) < distance(best->getCog(), seed)))
        best = &c;
    if (!best)
      throw Exception(vpException::fatalError, "DotTracker: vpDot2 could not find " + name + " within " +
                                                   formatNumber(half) + " px of its seed " + at(seed) + " (size " +
                                                   formatNumber(size) + " px)");
    return *best;
  }
  // The blob traced from most of the seed and the 2 pixels above and below it, among those that hold the seed.
  std::vector<vpDot2> blobs;
  std::vector<int> votes;
  for (int dv : {0, -1, 1, -2, 2}) {
    const double v = seed.get_v() + dv;
    if (v < 0.0 || v >= I.getHeight())
      continue;
    const unsigned char g = I[static_cast<unsigned int>(v)][static_cast<unsigned int>(seed.get_u())];
    if (g < level_min_[i] || g > level_max_[i])
      continue;
    vpDot2 d;
    configure(d, i);
    try {
      d.initTracking(I, vpImagePoint(v, seed.get_u()), level_min_[i], level_max_[i]);
    } catch (const vpException &) {
      continue;
    }
    const vpRect b = d.getBBox();
    if (seed.get_u() < b.getLeft() || seed.get_u() > b.getRight() || seed.get_v() < b.getTop() ||
        seed.get_v() > b.getBottom())
      continue;
    std::size_t k = 0;
    while (k < blobs.size() && distance(blobs[k].getCog(), d.getCog()) > 0.5)
      ++k;
    if (k == blobs.size()) {
      blobs.push_back(d);
      votes.push_back(0);
    }
    ++votes[k];
  }
  if (blobs.empty())
    throw Exception(
        vpException::fatalError,
        "DotTracker: vpDot2 found no blob holding the seed of " + name + " " + at(seed) + " (gray " +
            std::to_string(I[static_cast<unsigned int>(seed.get_v())][static_cast<unsigned int>(seed.get_u())]) +
            ", levels " + std::to_string(level_min_[i]) + ".." + std::to_string(level_max_[i]) + ")");
  std::size_t best = 0;
  for (std::size_t k = 1; k < blobs.size(); ++k)
    if (votes[k] > votes[best] || (votes[k] == votes[best] && blobs[k].getArea() > blobs[best].getArea()))
      best = k;
  return blobs[best];
}

void DotTracker::initTracking(const vpImage<unsigned char> &I, const std::vector<vpImagePoint> &seeds,
                              const std::vector<double> &sizes)
{
  // Precondition: at least one seed, each inside I; sizes empty or one finite value >= 0 per seed.
  if (seeds.empty())
    throw Exception(vpException::dimensionError, "DotTracker::initTracking: no seed (one per dot)");
  if (!sizes.empty() && sizes.size() != seeds.size())
    throw Exception(vpException::dimensionError, "DotTracker::initTracking: " + std::to_string(sizes.size()) +
                                                     " sizes for " + std::to_string(seeds.size()) + " seeds");
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const double u = seeds[i].get_u(), v = seeds[i].get_v();
    if (!(u >= 0.0 && v >= 0.0 && u < I.getWidth() && v < I.getHeight()))
      throw Exception(vpException::badValue, "DotTracker::initTracking: the seed of " + dotName(i) +
                                                 " is outside the " + std::to_string(I.getWidth()) + " x " +
                                                 std::to_string(I.getHeight()) + " image, got (u " + std::to_string(u) +
                                                 ", v " + std::to_string(v) + ")");
    if (!sizes.empty() && !(sizes[i] >= 0.0 && std::isfinite(sizes[i])))
      throw Exception(vpException::badValue, "DotTracker::initTracking: the size of " + dotName(i) +
                                                 " must be a finite number >= 0 (px), got " + std::to_string(sizes[i]));
  }
  DotTracker next(*this);
  const std::size_t n = seeds.size();
  next.dots_.assign(n, vpDot2());
  next.level_min_.assign(n, params_.gray_level_min);
  next.level_max_.assign(n, params_.gray_level_max);
  for (std::size_t i = 0; i < n; ++i) {
    if (params_.learn_gray_levels)
      learnLevels(I[static_cast<unsigned int>(seeds[i].get_v())][static_cast<unsigned int>(seeds[i].get_u())],
                  params_.gray_level_precision, next.level_min_[i], next.level_max_[i]);
    next.dots_[i] = next.start(I, i, seeds[i], sizes.empty() ? 0.0 : sizes[i]);
    if (params_.learn_gray_levels) // from the dot's own mean gray level, as vpDot2's track() then does, and held
      learnLevels(next.dots_[i].getMeanGrayLevel(), params_.gray_level_precision, next.level_min_[i],
                  next.level_max_[i]);
  }
  next.width_ = I.getWidth();
  next.height_ = I.getHeight();
  next.checkDots(next.dots_);
  next.last_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    next.last_[i] = next.dots_[i].getCog();
  next.previous_ = next.last_;
  next.hidden_frames_.assign(n, 0);
  next.anchor_ = next.last_;
  next.visible_.assign(n, true);
  next.cogs_ = next.centroids(I, next.dots_, next.visible_, next.status_);
  next.sigma2_.assign(n, params_.sigma_start_px * params_.sigma_start_px);
  next.rigid2_.assign(n, 0.0);
  next.perspective_ = {0.0, 0.0};
  next.recoveries_ = 0;
  next.fallbacks_ = 0;
  for (const DotStatus &st : next.status_)
    next.fallbacks_ += st.centroid_fallback ? 1 : 0;
  *this = next;
}

std::vector<vpImagePoint> DotTracker::centroids(const vpImage<unsigned char> &I, std::vector<vpDot2> &dots,
                                                const std::vector<bool> &visible, std::vector<DotStatus> &status) const
{
  std::vector<vpImagePoint> c(dots.size());
  status.assign(dots.size(), DotStatus());
  for (std::size_t i = 0; i < dots.size(); ++i)
    c[i] = dots[i].getCog();
  if (!params_.gray_level_centroid)
    return c;
  // The visible dots' blobs share the pixels; a hidden dot's keeps its prediction.
  std::vector<vpDot2> seen;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < dots.size(); ++i)
    if (visible[i]) {
      seen.push_back(dots[i]);
      index.push_back(i);
    }
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const std::size_t i = index[k];
    std::string edge_reason;
    if (params_.centroid_edge_fit) {
      const detail::EdgeCentroid e =
          detail::edgeCentroid(I, seen, k, params_.centroid_margin_px, params_.centroid_max_shift_px);
      if (e.ok) {
        c[i] = e.cog;
        status[i].edge_fitted = true;
        status[i].level = e.level;
        continue;
      }
      edge_reason = "the edge fit refused (" + e.reason + "), then ";
    }
    const detail::GrayLevelCentroid g =
        detail::grayLevelCentroid(I, seen, k, params_.centroid_margin_px, params_.centroid_max_shift_px);
    c[i] = g.cog;
    status[i].centroid_fallback = g.fell_back;
    if (g.fell_back)
      status[i].fallback_reason = edge_reason + g.reason;
  }
  for (std::size_t i = 0; i < dots.size(); ++i)
    dots[i].setCog(c[i]);
  return c;
}

void DotTracker::checkDots(const std::vector<vpDot2> &dots) const
{
  for (std::size_t i = 0; i < dots.size(); ++i) {
    const vpRect b = dots[i].getBBox();
    if (b.getLeft() <= 0 || b.getTop() <= 0 || b.getRight() >= width_ - 1.0 || b.getBottom() >= height_ - 1.0)
      throw Exception(vpException::fatalError, dotName(i) + " left the image (bounding box u " +
                                                   formatNumber(b.getLeft()) + ".." + formatNumber(b.getRight()) +
                                                   ", v " + formatNumber(b.getTop()) + ".." +
                                                   formatNumber(b.getBottom()) + " px)");
    for (std::size_t j = 0; j < i; ++j)
      if (meets(b, dots[j].getBBox()))
        throw Exception(vpException::fatalError, "dots " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                                                     " merged (bounding boxes meet)");
  }
}

void DotTracker::hideUnmeasurable(const std::vector<vpDot2> &dots, std::vector<bool> &visible,
                                  std::vector<std::string> &why) const
{
  for (std::size_t i = 0; i < dots.size(); ++i) {
    if (!visible[i])
      continue;
    const vpRect b = dots[i].getBBox();
    if (b.getLeft() <= 0 || b.getTop() <= 0 || b.getRight() >= width_ - 1.0 || b.getBottom() >= height_ - 1.0) {
      visible[i] = false;
      why[i] = "at the image border (bounding box u " + formatNumber(b.getLeft()) + ".." + formatNumber(b.getRight()) +
               ", v " + formatNumber(b.getTop()) + ".." + formatNumber(b.getBottom()) + " px)";
    }
  }
  for (std::size_t i = 0; i < dots.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (visible[i] && visible[j] && meets(dots[i].getBBox(), dots[j].getBBox())) {
        visible[i] = visible[j] = false;
        why[i] = why[j] =
            "dots " + std::to_string(j + 1) + " and " + std::to_string(i + 1) + " merged (bounding boxes meet)";
      }
}

double DotTracker::tolerance(const std::vector<vpImagePoint> &now, const std::vector<std::size_t> &idx) const
{
  double moved = 0.0;
  for (std::size_t j : idx)
    moved += distance(now[j], last_[j]) / static_cast<double>(idx.size());
  return params_.rigidity_tolerance_px + params_.rigidity_motion_fraction * moved;
}

double DotTracker::slack(std::size_t i) const
{
  return params_.gate_sigmas * std::sqrt(rigid2_[i]);
}

std::vector<double> DotTracker::rigidityResiduals(const std::vector<vpImagePoint> &cogs,
                                                  const std::vector<bool> &visible) const
{
  const std::size_t n = cogs.size();
  std::vector<double> r(n, 0.0);
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < n; ++i) {
    if (!visible[i])
      continue;
    others.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && visible[j])
        others.push_back(j);
    if (params_.rigid && others.size() >= 2)
      r[i] = distance(fitMotion(last_, cogs, others, perspective_).apply(last_[i]), cogs[i]);
  }
  return r;
}

double DotTracker::rigidityError(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible,
                                 std::size_t &worst, double &tol) const
{
  const std::size_t n = cogs.size();
  std::vector<std::size_t> seen;
  for (std::size_t i = 0; i < n; ++i)
    if (visible[i])
      seen.push_back(i);
  tol = 0.0;
  worst = 0;
  if (seen.size() < 3)
    return 0.0;
  const double common = tolerance(cogs, seen);
  const std::vector<double> r = rigidityResiduals(cogs, visible);
  // The dot furthest beyond its own tolerance.
  worst = seen[0];
  for (std::size_t i : seen)
    if (r[i] - slack(i) > r[worst] - slack(worst))
      worst = i;
  tol = common + slack(worst);
  return r[worst];
}

std::vector<bool> DotTracker::consensus(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &kept,
                                        const std::vector<vpImagePoint> &predicted) const
{
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (kept[i])
      idx.push_back(i);
  if (idx.size() < 3)
    return kept;
  const double tol = tolerance(cogs, idx);
  auto inliersOf = [&](const Motion &M) {
    std::vector<std::size_t> in;
    for (std::size_t j : idx)
      if (distance(M.apply(last_[j]), cogs[j]) <= tol + slack(j))
        in.push_back(j);
    return in;
  };
  // The pair whose similarity explains most kept dots (ties: the least squared prediction error over them).
  std::vector<std::size_t> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < idx.size(); ++p)
    for (std::size_t q = p + 1; q < idx.size(); ++q) {
      const std::vector<std::size_t> in =
          inliersOf(similarity(last_[idx[p]], last_[idx[q]], cogs[idx[p]], cogs[idx[q]]));
      double cost = 0.0;
      for (std::size_t j : in)
        cost += std::pow(distance(cogs[j], predicted[j]), 2);
      if (in.size() > best.size() || (in.size() == best.size() && cost < best_cost)) {
        best = in;
        best_cost = cost;
      }
    }
  // The full motion of that set, which also explains what the similarity could not (the shear of a tilting plane).
  if (best.size() >= 2) {
    const std::vector<std::size_t> full = inliersOf(fitMotion(last_, cogs, best, perspective_));
    if (full.size() >= best.size())
      best = full;
  }
  std::vector<bool> out(kept.size(), false);
  for (std::size_t j : best)
    out[j] = true;
  return out;
}

unsigned int DotTracker::redetect(const vpImage<unsigned char> &I, const std::vector<vpImagePoint> &predicted,
                                  const std::vector<double> &gate, const std::vector<bool> &kept,
                                  std::vector<vpDot2> &dots, std::vector<vpImagePoint> &cogs,
                                  std::vector<bool> &redetected, std::vector<std::string> &why) const
{
  const std::size_t n = dots.size();
  std::vector<std::size_t> kept_idx;
  for (std::size_t i = 0; i < n; ++i)
    if (kept[i])
      kept_idx.push_back(i);
  if (kept_idx.size() == n)
    return 0;
  // Every dot's window: the square of half side reach[i] about its prediction; the candidates of them all, the kept
  // dots' blobs first.
  std::vector<double> reach(n);
  std::vector<vpDot2> candidates;
  candidates.reserve(kept_idx.size());
  for (std::size_t j : kept_idx)
    candidates.push_back(dots[j]);
  for (std::size_t i = 0; i < n; ++i) {
    reach[i] = std::max(gate[i], params_.search_widths * std::max(dots_[i].getWidth(), dots_[i].getHeight()));
    const int left = static_cast<int>(std::floor(predicted[i].get_u() - reach[i])),
              top = static_cast<int>(std::floor(predicted[i].get_v() - reach[i]));
    const unsigned int side = static_cast<unsigned int>(std::ceil(2.0 * reach[i])) + 1;
    // A fresh vpDot2 of the dot's size: a copy of the dot would carry its last border, which searchDotsInArea()
    // compares the germs inside a refused blob's box with, and skip a dot that has not moved.
    vpDot2 searcher;
    configure(searcher, i);
    searcher.setMaxSizeSearchDistancePrecision(params_.search_grid_precision);
    searcher.setWidth(dots_[i].getWidth());
    searcher.setHeight(dots_[i].getHeight());
    searcher.setArea(dots_[i].getArea());
    std::list<vpDot2> found;
    searcher.searchDotsInArea(I, left, top, side, side, found);
    for (const vpDot2 &c : found) {
      bool known = false; // the same blob found from another window, or a kept dot's
      for (const vpDot2 &k : candidates)
        known = known || distance(k.getCog(), c.getCog()) < 0.5;
      if (!known)
        candidates.push_back(c);
    }
  }
  const std::size_t m = candidates.size();
  std::vector<vpImagePoint> where(m);
  for (std::size_t k = 0; k < m; ++k)
    where[k] = candidates[k].getCog();
  auto lost = [&](std::size_t i, std::size_t in_window) {
    why[i] = "not found within " + formatNumber(reach[i]) + " px of its prediction (u " +
             formatNumber(predicted[i].get_u()) + ", v " + formatNumber(predicted[i].get_v()) + " px; " +
             std::to_string(in_window) + " candidates in the window, none where the motion of the other dots puts it)";
  };
  if (!params_.rigid) { // each refused dot on its own: the candidate nearest its prediction and nearer it than others'
    unsigned int recovered = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (kept[i])
        continue;
      long best = -1;
      std::size_t in_window = 0;
      for (std::size_t k = 0; k < m; ++k) {
        if (!inSquare(where[k], predicted[i], reach[i]))
          continue;
        ++in_window;
        if (nearest(predicted, where[k]) == i &&
            (best < 0 ||
             distance(where[k], predicted[i]) < distance(where[static_cast<std::size_t>(best)], predicted[i])))
          best = static_cast<long>(k);
      }
      if (best < 0) {
        lost(i, in_window);
        continue;
      }
      dots[i] = candidates[static_cast<std::size_t>(best)];
      cogs[i] = dots[i].getCog();
      redetected[i] = true;
      ++recovered;
    }
    return recovered;
  }
  // Every dot's blob under the motion M: the nearest free candidate of its window within rigidity_tolerance_px of
  // where M carries it; the cost, the squared distances of the blobs to the predictions.
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i)
    all[i] = i;
  struct Match {
    std::vector<long> blob; // per dot: the candidate, -1 none
    std::size_t count = 0;
    double cost = 0.0;
  };
  auto matchUnder = [&](const Motion &M) {
    Match r;
    r.blob.assign(n, -1);
    std::vector<bool> taken(m, false);
    std::vector<vpImagePoint> moved(n);
    for (std::size_t i = 0; i < n; ++i)
      moved[i] = M.apply(last_[i]);
    const double tol = tolerance(moved, all);
    for (std::size_t i = 0; i < n; ++i) {
      const vpImagePoint q = moved[i];
      long best = -1;
      for (std::size_t k = 0; k < m; ++k)
        if (!taken[k] && distance(where[k], q) <= tol + slack(i) && inSquare(where[k], predicted[i], reach[i]) &&
            (best < 0 || distance(where[k], q) < distance(where[static_cast<std::size_t>(best)], q)))
          best = static_cast<long>(k);
      if (best >= 0) {
        taken[static_cast<std::size_t>(best)] = true;
        r.blob[i] = best;
        ++r.count;
        r.cost += std::pow(distance(where[static_cast<std::size_t>(best)], predicted[i]), 2);
      }
    }
    return r;
  };
  // The hypotheses: the motion of the kept dots; the similarity (the translation, for one dot) that takes every pair
  // of dots to every pair of candidates of their windows; if none explains every dot, the affine map that takes every
  // triple of dots to every triple of candidates (a tilting plane shears). Each dot's candidates: the kMaxOptions
  // nearest its prediction.
  constexpr std::size_t kMaxOptions = 8;
  std::vector<std::vector<std::size_t>> options(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < m; ++k)
      if (inSquare(where[k], predicted[i], reach[i]))
        options[i].push_back(k);
    std::sort(options[i].begin(), options[i].end(), [&](std::size_t a, std::size_t b) {
      return distance(where[a], predicted[i]) < distance(where[b], predicted[i]);
    });
    if (options[i].size() > kMaxOptions)
      options[i].resize(kMaxOptions);
  }
  Match best;
  // The kept dots confirmed: all but one, or 3 or more (at least 2), each where its own motion predicts it within the
  // rigidity's tolerance.
  bool confirmed = kept_idx.size() >= std::max<std::size_t>(2, std::min<std::size_t>(n - 1, 3));
  const double tol_kept = confirmed ? tolerance(cogs, kept_idx) : 0.0;
  for (std::size_t i : kept_idx)
    confirmed = confirmed && distance(cogs[i], predicted[i]) <= tol_kept + slack(i);
  // A hypothesis that keeps every kept dot on its own blob (with 2 kept dots or more) places the others where the
  // kept ones' motion puts them. Where the kept dots are confirmed (vpDot2 found them where their own motion predicts
  // them), no other is admitted: the target shifted by one spacing to place a hidden dot on a neighbour is not the
  // target. Otherwise (vpDot2 may have landed on neighbours) any other must place at least min(n, 3) dots together, by
  // a motion a rigid target makes in a frame (plausibleStep()): two blobs a neighbour's spacing away from two dots, or
  // a grid of dots turned or shrunk by one spacing, are not the target.
  auto consider = [&](const Motion &M) {
    const Match r = matchUnder(M);
    bool keeps = kept_idx.size() >= 2;
    for (std::size_t k = 0; k < kept_idx.size() && keeps; ++k)
      keeps = r.blob[kept_idx[k]] == static_cast<long>(k);
    if (!keeps && (r.count < std::min<std::size_t>(n, 3) || !plausibleStep(M, last_, all, kMaxScaleStep, kMaxTurnStep)))
      return;
    if (!keeps && confirmed)
      return;
    if (r.count > best.count || (r.count == best.count && r.cost < best.cost))
      best = r;
  };
  if (!kept_idx.empty())
    consider(fitMotion(last_, cogs, kept_idx, perspective_));
  if (n == 1)
    for (std::size_t k : options[0])
      consider(fitMotion({last_[0]}, {where[k]}, {0}));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t ka : options[a])
        for (std::size_t kb : options[b])
          if (ka != kb)
            consider(similarity(last_[a], last_[b], where[ka], where[kb]));
  std::vector<vpImagePoint> to(n);
  for (std::size_t a = 0; a < n && best.count < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c)
        for (std::size_t ka : options[a])
          for (std::size_t kb : options[b])
            for (std::size_t kc : options[c])
              if (ka != kb && kb != kc && ka != kc) {
                to[a] = where[ka];
                to[b] = where[kb];
                to[c] = where[kc];
                consider(fitMotion(last_, to, {a, b, c}, perspective_));
              }
  // The full motion of the best match's dots, and the match again under it.
  if (best.count >= 2) {
    std::vector<std::size_t> matched;
    std::vector<vpImagePoint> now(n);
    for (std::size_t i = 0; i < n; ++i)
      if (best.blob[i] >= 0) {
        matched.push_back(i);
        now[i] = where[static_cast<std::size_t>(best.blob[i])];
      }
    const Match again = matchUnder(fitMotion(last_, now, matched, perspective_));
    if (again.count >= best.count)
      best = again;
  }
  unsigned int recovered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (best.blob.empty() || best.blob[i] < 0) {
      lost(i, options[i].size());
      continue;
    }
    const std::size_t k = static_cast<std::size_t>(best.blob[i]);
    if (kept[i] && distance(where[k], cogs[i]) < 0.5)
      continue; // vpDot2's own
    dots[i] = candidates[k];
    cogs[i] = where[k];
    redetected[i] = true;
    ++recovered;
  }
  return recovered;
}

std::vector<vpImagePoint> DotTracker::track(const vpImage<unsigned char> &I)
{
  // Precondition: initTracking() done, I of its size.
  if (dots_.empty())
    throw Exception(vpException::notInitialized, "DotTracker::track: initTracking() was not called");
  if (I.getWidth() != width_ || I.getHeight() != height_)
    throw Exception(vpException::dimensionError, "DotTracker::track: the frame is " + std::to_string(I.getWidth()) +
                                                     " x " + std::to_string(I.getHeight()) +
                                                     ", the tracker was started on " + std::to_string(width_) + " x " +
                                                     std::to_string(height_));
  const std::size_t n = dots_.size();
  std::vector<vpImagePoint> predicted(n);
  std::vector<double> gate(n);
  for (std::size_t i = 0; i < n; ++i) {
    predicted[i] = last_[i] + (last_[i] - previous_[i]);
    gate[i] = getGate(i);
  }
  // 1-2. vpDot2 from each prediction, kept within its gate and nearer its own prediction than any other's. Where it
  // fails there, or traces a blob whose area is more than a quarter off the last frame's (a part of a dot that its
  // gray levels split), vpDot2 from the last centroid too, as a plain vpDot2 starts, and the blob of the nearer area.
  std::vector<vpDot2> dots = dots_;
  std::vector<bool> kept(n, false);
  std::vector<vpImagePoint> cogs(n);
  auto traceFrom = [&](std::size_t i, const vpImagePoint &start, vpDot2 &d) {
    d = dots_[i];
    configure(d, i);
    d.setCog(start);
    try {
      d.track(I);
    } catch (const vpException &) {
      return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double area = dots_[i].getArea();
    vpDot2 d, again;
    bool found = traceFrom(i, predicted[i], d);
    if ((!found || std::fabs(d.getArea() - area) > 0.25 * area) && traceFrom(i, last_[i], again) &&
        (!found || std::fabs(again.getArea() - area) < std::fabs(d.getArea() - area))) {
      d = again;
      found = true;
    }
    if (!found)
      continue;
    const vpImagePoint c = d.getCog();
    if (distance(c, predicted[i]) <= gate[i] && nearest(predicted, c) == i) {
      dots[i] = d;
      kept[i] = true;
      cogs[i] = c;
    }
  }
  // 3. The rigidity: the kept dots that one motion explains.
  if (params_.rigid) {
    const std::vector<bool> rigid = consensus(cogs, kept, predicted);
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i] && !rigid[i]) {
        kept[i] = false;
        dots[i] = dots_[i];
      }
  }
  // Fewer than 3 kept dots cannot check one another: each must then be where its own motion predicts it, within the
  // rigidity's tolerance (not merely within its gate, which a neighbour of a grid of dots may be).
  if (params_.rigid && n >= 3) {
    std::vector<std::size_t> kept_idx;
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i])
        kept_idx.push_back(i);
    if (kept_idx.size() < 3) {
      const double tol_kept = tolerance(cogs, kept_idx);
      for (std::size_t i : kept_idx)
        if (distance(cogs[i], predicted[i]) > tol_kept + slack(i)) {
          kept[i] = false;
          dots[i] = dots_[i];
        }
    }
  }
  // 4. The refused dots, searched again where the kept ones' motion carries them; a dot placed nowhere is hidden.
  std::vector<bool> redetected(n, false);
  std::vector<std::string> why(n);
  unsigned int recovered = redetect(I, predicted, gate, kept, dots, cogs, redetected, why);
  std::vector<bool> visible(n);
  for (std::size_t i = 0; i < n; ++i)
    visible[i] = why[i].empty();
  // The loss no gate saw: a dot that the motion of all the others does not explain. Every dot is then searched
  // again (the kept ones may be the neighbours), once; a dot still unexplained is hidden, the worst first.
  std::size_t worst = 0;
  double tol = 0.0, off = rigidityError(cogs, visible, worst, tol);
  if (off > tol) {
    dots = dots_;
    cogs.assign(n, vpImagePoint());
    redetected.assign(n, false);
    why.assign(n, std::string());
    recovered = redetect(I, predicted, gate, std::vector<bool>(n, false), dots, cogs, redetected, why);
    for (std::size_t i = 0; i < n; ++i)
      visible[i] = why[i].empty();
    while ((off = rigidityError(cogs, visible, worst, tol)) > tol) {
      visible[worst] = false;
      why[worst] = formatNumber(off) + " px from where the motion of the other dots puts it (tolerance " +
                   formatNumber(tol) + " px) at " + at(cogs[worst]) + ": lost, or drifted to a neighbouring blob";
    }
  }
  // A dot whose box touches the border (leaving the image) is hidden, and so are two whose boxes meet (merged).
  hideUnmeasurable(dots, visible, why);
  // Too few to check one another (3 dots or more): one dot alone is hidden too, and two whose distance or
  // direction changed by more than a rigid target's does in a frame (kMaxScaleStep, kMaxTurnStep).
  std::vector<std::size_t> seen;
  for (std::size_t i = 0; i < n; ++i)
    if (visible[i])
      seen.push_back(i);
  if (params_.rigid && n >= 3 && (seen.size() == 1 || seen.size() == 2)) {
    bool plausible = false;
    if (seen.size() == 2) {
      const vpImagePoint a = last_[seen[0]], b = last_[seen[1]], a2 = cogs[seen[0]], b2 = cogs[seen[1]];
      const double d = distance(a, b), d2 = distance(a2, b2);
      const double turn = std::remainder(std::atan2(b2.get_v() - a2.get_v(), b2.get_u() - a2.get_u()) -
                                             std::atan2(b.get_v() - a.get_v(), b.get_u() - a.get_u()),
                                         2.0 * M_PI);
      plausible = d > 0.0 && std::fabs(d2 / d - 1.0) <= kMaxScaleStep && std::fabs(turn) <= kMaxTurnStep;
    }
    if (!plausible)
      for (std::size_t i : seen) {
        visible[i] = false;
        why[i] = seen.size() == 1 ? "the only dot found: nothing to check it against"
                                  : "one of two dots found whose distance or direction changed too much in a frame";
      }
    if (!plausible)
      seen.clear();
  }
  // The hidden dots where the visible ones' motion carries them: from the last frame where every dot was seen (no
  // drift accumulates while the others are visible), each by its own motion when none is.
  if (seen.size() < n) {
    const bool anchored = !anchor_.empty() && seen.size() >= 2;
    const Motion M = seen.empty()
                         ? Motion()
                         : (anchored ? fitMotion(anchor_, cogs, seen) : fitMotion(last_, cogs, seen, perspective_));
    for (std::size_t i = 0; i < n; ++i)
      if (!visible[i]) {
        cogs[i] = seen.empty() ? predicted[i] : M.apply(anchored ? anchor_[i] : last_[i]);
        dots[i] = dots_[i];
        dots[i].setCog(cogs[i]);
        redetected[i] = false;
      }
  }
  // A loss: a dot hidden for more than lost_frames frames in a row. The tracker stays as it was.
  std::vector<unsigned int> hidden_frames(n);
  std::string lost_dots;
  for (std::size_t i = 0; i < n; ++i) {
    hidden_frames[i] = visible[i] ? 0 : hidden_frames_[i] + 1;
    if (hidden_frames[i] > params_.lost_frames)
      lost_dots += (lost_dots.empty() ? "" : "; ") + dotName(i) + " hidden for " + std::to_string(hidden_frames[i]) +
                   " frames (" + why[i] + ")";
  }
  if (!lost_dots.empty())
    throw Exception(vpException::fatalError, "lost (more than lost_frames " + std::to_string(params_.lost_frames) +
                                                 " frames hidden in a row): " + lost_dots);
  // What the tracker learns of the target's motion, from the visible dots: each dot's rigidity residual (its running
  // mean square widens its own tolerance) and, with 4 dots or more, the perspective part of this frame's homography.
  const std::vector<double> residual = rigidityResiduals(cogs, visible);
  if (params_.rigid && seen.size() >= 4) {
    const Motion M = fitMotion(last_, cogs, seen, perspective_);
    if (std::fabs(M.m[2][2]) > 0.0 && std::isfinite(M.m[2][0] / M.m[2][2]) && std::isfinite(M.m[2][1] / M.m[2][2]))
      perspective_ = {M.m[2][0] / M.m[2][2], M.m[2][1] / M.m[2][2]};
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (visible[i]) {
      rigid2_[i] = (1.0 - params_.sigma_forget) * rigid2_[i] + params_.sigma_forget * residual[i] * residual[i];
      const double e = distance(cogs[i], predicted[i]);
      sigma2_[i] = (1.0 - params_.sigma_forget) * sigma2_[i] + params_.sigma_forget * e * e;
    }
    previous_[i] = last_[i];
    last_[i] = cogs[i];
  }
  hidden_frames_ = hidden_frames;
  visible_ = visible;
  if (seen.size() == n)
    anchor_ = cogs;
  // 5. The centroids returned.
  std::vector<DotStatus> status;
  cogs_ = centroids(I, dots, visible, status);
  for (std::size_t i = 0; i < n; ++i) {
    status[i].redetected = redetected[i];
    status[i].visible = visible[i];
    status[i].hidden_frames = hidden_frames[i];
    fallbacks_ += status[i].centroid_fallback ? 1 : 0;
  }
  status_ = status;
  dots_ = dots;
  recoveries_ += recovered;
  return cogs_;
}

} // namespace hvs
