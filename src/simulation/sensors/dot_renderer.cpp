#include <halleyvs/simulation/dot_renderer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImageFilter.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpImageSimulator.h>

#include "../splitmix.h"
#include "../ziggurat.h"

namespace hvs {
namespace {

using detail::splitmix64;

// The noise windows reach this far beyond the disc (px): a chain of noise pixels over the threshold that touches the
// dot's edge is longer than this with a probability under 1e-5 per edge pixel at the default noise.
constexpr double kWindowMarginPx = 6.0;

const detail::Ziggurat &ziggurat()
{
  static const detail::Ziggurat z;
  return z;
}

// The disc's texture: texels x texels, the disc of radius 1/4 of the side centred, 8 x 8 coverage per texel.
vpImage<unsigned char> discTexture(unsigned int texels)
{
  vpImage<unsigned char> T(texels, texels, 0);
  for (unsigned int a = 0; a < texels; ++a)
    for (unsigned int b = 0; b < texels; ++b) {
      int inside = 0;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
          const double y = (a + (i + 0.5) / 8.0) / texels - 0.5, x = (b + (j + 0.5) / 8.0) / texels - 0.5;
          inside += x * x + y * y <= 0.0625 ? 1 : 0;
        }
      T[a][b] = static_cast<unsigned char>((255 * inside + 32) / 64);
    }
  return T;
}

// The convex hull of the points q (Andrew's monotone chain), counter-clockwise, without repeated points: 1 or 2
// points when they are one or collinear.
std::vector<std::array<double, 2>> convexHull(std::vector<std::array<double, 2>> q)
{
  std::sort(q.begin(), q.end());
  q.erase(std::unique(q.begin(), q.end()), q.end());
  if (q.size() < 3)
    return q;
  const auto cross = [](const std::array<double, 2> &o, const std::array<double, 2> &a,
                        const std::array<double, 2> &b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<std::array<double, 2>> h(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); h[k++] = q[i++])
    while (k >= 2 && cross(h[k - 2], h[k - 1], q[i]) <= 0.0)
      --k;
  for (std::size_t i = q.size() - 1, t = k + 1; i > 0; h[k++] = q[--i])
    while (k >= t && cross(h[k - 2], h[k - 1], q[i - 1]) <= 0.0)
      --k;
  h.resize(k - 1);
  return h;
}

// The distance from (a, b) to the convex polygon h (counter-clockwise; 0 inside).
double hullDistance(const std::vector<std::array<double, 2>> &h, double a, double b)
{
  bool inside = h.size() >= 3;
  double d2 = 1e300;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const std::array<double, 2> &p = h[k], &q = h[(k + 1) % h.size()];
    const double ex = q[0] - p[0], ey = q[1] - p[1], px = a - p[0], py = b - p[1];
    inside = inside && ex * py - ey * px >= 0.0;
    const double l2 = ex * ex + ey * ey;
    const double s = l2 > 0.0 ? std::clamp((px * ex + py * ey) / l2, 0.0, 1.0) : 0.0;
    d2 = std::min(d2, (px - s * ex) * (px - s * ex) + (py - s * ey) * (py - s * ey));
  }
  return inside ? 0.0 : std::sqrt(d2);
}

// G(u, v) V(u, v) of the file comment at each pixel of a W x H frame.
std::vector<float> lightMap(const Scenario &sc)
{
  const ImageSpec &im = sc.image;
  const unsigned int W = sc.camera.width, H = sc.camera.height;
  const double t = im.light.direction_deg * M_PI / 180.0, ct = std::cos(t), st = std::sin(t);
  const double uc = 0.5 * (W - 1.0), vc = 0.5 * (H - 1.0),
               extent = (W - 1.0) * std::fabs(ct) + (H - 1.0) * std::fabs(st);
  double rc2 = 0.0;
  for (const double u : {0.0, W - 1.0})
    for (const double v : {0.0, H - 1.0})
      rc2 = std::max(rc2, (u - sc.camera.u0) * (u - sc.camera.u0) + (v - sc.camera.v0) * (v - sc.camera.v0));
  std::vector<float> g(static_cast<std::size_t>(W) * H);
  for (unsigned int i = 0; i < H; ++i)
    for (unsigned int j = 0; j < W; ++j) {
      const double s = extent > 0.0 ? ((j - uc) * ct + (i - vc) * st) / extent + 0.5 : 0.5;
      const double r2 = (j - sc.camera.u0) * (j - sc.camera.u0) + (i - sc.camera.v0) * (i - sc.camera.v0);
      const double G = im.light.gain_min + (im.light.gain_max - im.light.gain_min) * s;
      const double V = 1.0 - im.light.vignetting * (rc2 > 0.0 ? r2 / rc2 : 0.0);
      g[static_cast<std::size_t>(i) * W + j] = static_cast<float>(G * V);
    }
  return g;
}

} // namespace

DotRenderer::DotRenderer(const Scenario &sc, std::uint64_t stream) : sc_(sc), stream_(stream)
{
  const auto &P = sc.target_points;
  // In-plane axes of the target: e1 along p1 - p0, e2 = n x e1 with n the normal of the first three points.
  double e1[3], e2[3], n[3], u[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = P[1][k] - P[0][k];
    w[k] = P[2][k] - P[0][k];
  }
  n[0] = u[1] * w[2] - u[2] * w[1];
  n[1] = u[2] * w[0] - u[0] * w[2];
  n[2] = u[0] * w[1] - u[1] * w[0];
  const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]),
               nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3; ++k) {
    e1[k] = u[k] / nu;
    n[k] /= nn;
  }
  e2[0] = n[1] * e1[2] - n[2] * e1[1];
  e2[1] = n[2] * e1[0] - n[0] * e1[2];
  e2[2] = n[0] * e1[1] - n[1] * e1[0];
  // The card: the points' convex hull in the plane's axes (about p0), grown by card_reach_.
  if (sc.image.hasCard()) {
    card_reach_ = sc.image.dot_radius + sc.image.card_margin;
    std::vector<std::array<double, 2>> q;
    for (const auto &p : P) {
      double a = 0.0, b = 0.0;
      for (int k = 0; k < 3; ++k) {
        a += (p[k] - P[0][k]) * e1[k];
        b += (p[k] - P[0][k]) * e2[k];
      }
      q.push_back({a, b});
    }
    card_hull_ = convexHull(q);
    for (int k = 0; k < 3; ++k)
      plane_[k] = {P[0][k], e1[k], e2[k], n[k]};
    if (!sc.image.room_image.empty()) {
      picture_ = readRoomImage(sc.image.room_image);
      picture_texel_ = sc.image.room_image_width / picture_.getWidth();
      for (const auto &c : q) {
        picture_centre_[0] += c[0] / static_cast<double>(q.size());
        picture_centre_[1] += c[1] / static_cast<double>(q.size());
      }
    }
  }

  // A texel per pixel of the desired frame, at the nearest dot.
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  double z_min = 1e300;
  for (const auto &p : P)
    z_min = std::min(z_min, cdMo[2][0] * p[0] + cdMo[2][1] * p[1] + cdMo[2][2] * p[2] + cdMo[2][3]);
  const double side = 4.0 * sc.image.dot_radius;
  const double texels = std::ceil(side * std::max(sc.camera.px, sc.camera.py) / z_min);
  texture_ = discTexture(static_cast<unsigned int>(std::clamp(texels, 8.0, 512.0)));

  const double h = 0.5 * side, corner[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}}; // TL, TR, BR, BL
  for (const auto &p : P) {
    vpColVector X[4];
    std::array<std::array<double, 3>, 4> square{};
    for (int c = 0; c < 4; ++c) {
      X[c].resize(3);
      for (unsigned int k = 0; k < 3; ++k)
        square[c][k] = X[c][k] = p[k] + corner[c][0] * e1[k] + corner[c][1] * e2[k];
    }
    corners_.push_back(square);
    vpImageSimulator sim(vpImageSimulator::GRAY_SCALED);
    sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
    sim.init(texture_, X);
    discs_.push_back(sim);
  }
  if (sc.image.hasLight())
    light_ = lightMap(sc);
}

DotRenderer::~DotRenderer() = default;

void DotRenderer::applyLight(std::uint64_t frame, vpImage<unsigned char> &I) const
{
  const ImageSpec &im = sc_.image;
  const double F = 1.0 + im.light.flicker * std::sin(2.0 * M_PI * im.light.flicker_hz * static_cast<double>(frame) *
                                                     sc_.servo.sampling_time);
  const unsigned int n = I.getSize();
  for (unsigned int k = 0; k < n; ++k) {
    const double v = I.bitmap[k] * static_cast<double>(light_[k]) * F;
    I.bitmap[k] = v >= 255.0 ? 255 : static_cast<unsigned char>(std::lround(std::max(0.0, v)));
  }
}

void DotRenderer::render(const vpHomogeneousMatrix &cMo, std::uint64_t frame, vpImage<unsigned char> &I,
                         bool everywhere, const std::vector<bool> *visible)
{
  const unsigned int W = sc_.camera.width, H = sc_.camera.height;
  // Black again: the whole frame when it is not the one rendered last, else only what the last render wrote.
  if (I.getHeight() != H || I.getWidth() != W || I.bitmap != last_bitmap_ || dirty_.empty() || !card_hull_.empty()) {
    I.resize(H, W, 0);
    I = 0;
  } else
    for (const vpRect &r : dirty_)
      for (unsigned int i = static_cast<unsigned int>(r.getTop()); i <= static_cast<unsigned int>(r.getBottom()); ++i)
        std::fill(I[i] + static_cast<unsigned int>(r.getLeft()), I[i] + static_cast<unsigned int>(r.getRight()) + 1,
                  static_cast<unsigned char>(0));
  dirty_.clear();
  last_bitmap_ = I.bitmap;
  const vpCameraParameters cam(sc_.camera.px, sc_.camera.py, sc_.camera.u0, sc_.camera.v0);
  const double f = std::max(sc_.camera.px, sc_.camera.py);
  const double margin = kWindowMarginPx + 3.0 * sc_.image.blur_sigma_px, R = sc_.image.dot_radius, h = 2.0 * R;
  auto clipped = [&](double left, double top, double right, double bottom, std::vector<vpRect> &out) {
    left = std::max(0.0, std::floor(left));
    top = std::max(0.0, std::floor(top));
    right = std::min(W - 1.0, std::ceil(right));
    bottom = std::min(H - 1.0, std::ceil(bottom));
    if (left <= right && top <= bottom)
      out.emplace_back(vpImagePoint(top, left), vpImagePoint(bottom, right));
  };
  windows_.clear();
  occluders_.clear();
  bool whole_frame_dirty = everywhere;
  for (std::size_t d = 0; d < discs_.size(); ++d) {
    const auto &p = sc_.target_points[d];
    vpPoint P(p[0], p[1], p[2]);
    P.track(cMo);
    if (!(P.get_Z() > h))
      continue;
    discs_[d].setCameraPosition(cMo);
    discs_[d].getImage(I, cam);
    // What vpImageSimulator wrote: within the bounding box of the disc's square's corners (side 2 h), in front.
    double su_min = 1e300, su_max = -1e300, sv_min = 1e300, sv_max = -1e300;
    for (const auto &c : corners_[d]) {
      vpPoint C(c[0], c[1], c[2]);
      C.track(cMo);
      if (!(C.get_Z() > 0.0)) {
        whole_frame_dirty = true;
        break;
      }
      double cu = 0, cv = 0;
      vpMeterPixelConversion::convertPoint(cam, C.get_x(), C.get_y(), cu, cv);
      su_min = std::min(su_min, cu);
      su_max = std::max(su_max, cu);
      sv_min = std::min(sv_min, cv);
      sv_max = std::max(sv_max, cv);
    }
    if (!whole_frame_dirty)
      clipped(su_min - 1.0, sv_min - 1.0, su_max + 1.0, sv_max + 1.0, dirty_);
    // Window: about the projection c of the disc's centre, every point of the disc (depth >= Z - R) images within
    // f R (1 + |x_c| + |y_c|) / (Z - R) of c; grown by the margin.
    double u = 0, v = 0;
    vpMeterPixelConversion::convertPoint(cam, P.get_x(), P.get_y(), u, v);
    const double reach = f * R * (1.0 + std::fabs(P.get_x()) + std::fabs(P.get_y())) / (P.get_Z() - R);
    const double r = reach + margin;
    clipped(u - r, v - r, u + r, v + r, windows_);
    if (visible != nullptr && d < visible->size() && !(*visible)[d])
      occluders_.push_back({u, v, reach + 2.0}); // inside the window: within what dirty_ clears
  }
  if (everywhere)
    windows_.assign(1, vpRect(vpImagePoint(0, 0), vpImagePoint(H - 1.0, W - 1.0)));
  if (whole_frame_dirty)
    dirty_.assign(1, vpRect(vpImagePoint(0, 0), vpImagePoint(H - 1.0, W - 1.0)));
  else
    dirty_.insert(dirty_.end(), windows_.begin(), windows_.end());

  if (!card_hull_.empty())
    paintRoom(cMo, I);
  // The occluders, in front of everything the camera sees.
  for (const std::array<double, 3> &o : occluders_) {
    const double u = o[0], v = o[1], r = o[2];
    const int i0 = std::max(0, static_cast<int>(std::floor(v - r))),
              i1 = std::min(static_cast<int>(H) - 1, static_cast<int>(std::ceil(v + r)));
    const int j0 = std::max(0, static_cast<int>(std::floor(u - r))),
              j1 = std::min(static_cast<int>(W) - 1, static_cast<int>(std::ceil(u + r)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        if (std::hypot(j - u, i - v) <= r)
          I[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = 0;
  }

  if (!light_.empty())
    applyLight(frame, I);

  // Blur, window by window (without a card the frame is black outside the windows, so this is the blur of the whole
  // frame; with one, each window is blurred from a crop grown by the kernel's half width, so that its pixels are).
  if (sc_.image.blur_sigma_px > 0.0) {
    const unsigned int size = 2 * static_cast<unsigned int>(std::ceil(3.0 * sc_.image.blur_sigma_px)) + 1;
    const unsigned int grow = card_hull_.empty() ? 0 : size / 2;
    for (const vpRect &r : windows_) {
      const unsigned int wi0 = static_cast<unsigned int>(r.getTop()), wj0 = static_cast<unsigned int>(r.getLeft());
      const unsigned int wi1 = static_cast<unsigned int>(r.getBottom()), wj1 = static_cast<unsigned int>(r.getRight());
      const unsigned int i0 = wi0 - std::min(wi0, grow), j0 = wj0 - std::min(wj0, grow);
      const unsigned int h_w = std::min(H - 1, wi1 + grow) - i0 + 1, w_w = std::min(W - 1, wj1 + grow) - j0 + 1;
      vpImage<unsigned char> crop(h_w, w_w);
      for (unsigned int i = 0; i < h_w; ++i)
        for (unsigned int j = 0; j < w_w; ++j)
          crop[i][j] = I[i0 + i][j0 + j];
      vpImage<double> blurred;
      vpImageFilter::gaussianBlur(crop, blurred, size, sc_.image.blur_sigma_px);
      for (unsigned int i = wi0; i <= wi1; ++i)
        for (unsigned int j = wj0; j <= wj1; ++j)
          I[i][j] = static_cast<unsigned char>(std::clamp(std::lround(blurred[i - i0][j - j0]), 0L, 255L));
    }
  }

  // Noise, each pixel once (a pixel in several windows gets the noise of its first), rounded to the nearest
  // level (std::lround) and clamped to 0..255.
  const double sigma = sc_.image.intensity_sigma;
  if (!(sigma > 0.0))
    return;
  const std::uint64_t base = splitmix64(splitmix64(splitmix64(sc_.noise.seed) ^ stream_) ^ frame);
  const detail::Ziggurat &normal = ziggurat();
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    const vpRect &r = windows_[w];
    const unsigned int top = static_cast<unsigned int>(r.getTop()), bottom = static_cast<unsigned int>(r.getBottom());
    const unsigned int left = static_cast<unsigned int>(r.getLeft()), right = static_cast<unsigned int>(r.getRight());
    for (unsigned int i = top; i <= bottom; ++i) {
      unsigned char *row = I[i];
      for (unsigned int j = left; j <= right; ++j) {
        bool seen = false;
        for (std::size_t k = 0; k < w && !seen; ++k)
          seen = i >= windows_[k].getTop() && i <= windows_[k].getBottom() && j >= windows_[k].getLeft() &&
                 j <= windows_[k].getRight();
        if (seen)
          continue;
        const double g = row[j] + sigma * normal(base ^ (static_cast<std::uint64_t>(i) * W + j));
        row[j] = g <= 0.0 ? 0 : g >= 255.0 ? 255 : static_cast<unsigned char>(std::lround(g));
      }
    }
  }
}

void DotRenderer::paintRoom(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I) const
{
  const unsigned int W = I.getWidth(), H = I.getHeight();
  const double room = sc_.image.room_gray, reach = card_reach_;
  const double px = sc_.camera.px, py = sc_.camera.py, u0 = sc_.camera.u0, v0 = sc_.camera.v0;
  // The plane in the camera's frame: its origin o, axes e1, e2 and normal nc.
  double o[3], e1[3], e2[3], nc[3];
  for (int r = 0; r < 3; ++r) {
    o[r] = cMo[r][3];
    e1[r] = e2[r] = nc[r] = 0.0;
    for (int k = 0; k < 3; ++k) {
      o[r] += cMo[r][k] * plane_[k][0];
      e1[r] += cMo[r][k] * plane_[k][1];
      e2[r] += cMo[r][k] * plane_[k][2];
      nc[r] += cMo[r][k] * plane_[k][3];
    }
  }
  const double no = nc[0] * o[0] + nc[1] * o[1] + nc[2] * o[2];
  // The outer coverage of the room at the image point (x, y) (normalized), and the depth of the plane there.
  // The plane's point seen at (x, y), in its axes (a, b) about p0, and its depth (<= 0: the plane is not seen there).
  const auto onPlane = [&](double x, double y, double &depth, double &a, double &b) {
    const double nd = nc[0] * x + nc[1] * y + nc[2];
    depth = nd != 0.0 ? no / nd : -1.0; // the ray (x, y, 1) meets the plane at depth no / (n . d)
    if (!(depth > 0.0))
      return;
    const double X[3] = {depth * x - o[0], depth * y - o[1], depth - o[2]};
    a = X[0] * e1[0] + X[1] * e1[1] + X[2] * e1[2];
    b = X[0] * e2[0] + X[1] * e2[1] + X[2] * e2[2];
  };
  const auto outside = [&](double x, double y, double &depth) {
    double a = 0.0, b = 0.0;
    onPlane(x, y, depth, a, b);
    if (!(depth > 0.0))
      return std::numeric_limits<double>::infinity(); // the plane is not seen there: the room
    return hullDistance(card_hull_, a, b) - reach;    // > 0: beyond the card's edge (m)
  };
  // The room's gray level at pixel (j, i): uniform, or the picture's (bilinear) where the pixel's centre sees it.
  const auto roomAt = [&](unsigned int j, unsigned int i) {
    if (picture_.getSize() == 0)
      return room;
    double depth = 0.0, a = 0.0, b = 0.0;
    onPlane((j - u0) / px, (i - v0) / py, depth, a, b);
    if (!(depth > 0.0))
      return room;
    const double x = (a - picture_centre_[0]) / picture_texel_ + 0.5 * (picture_.getWidth() - 1.0),
                 y = (b - picture_centre_[1]) / picture_texel_ + 0.5 * (picture_.getHeight() - 1.0);
    if (!(x >= 0.0 && y >= 0.0 && x <= picture_.getWidth() - 1.0 && y <= picture_.getHeight() - 1.0))
      return room;
    const unsigned int x0 = std::min(static_cast<unsigned int>(x), picture_.getWidth() - 2),
                       y0 = std::min(static_cast<unsigned int>(y), picture_.getHeight() - 2);
    const double fx = x - x0, fy = y - y0;
    return (1 - fy) * ((1 - fx) * picture_[y0][x0] + fx * picture_[y0][x0 + 1]) +
           fy * ((1 - fx) * picture_[y0 + 1][x0] + fx * picture_[y0 + 1][x0 + 1]);
  };
  // The card's image lies within the bounding box of its outline's samples (32 per hull point on the circle of radius
  // `reach`: their chords fall short of the arcs by 0.5 % of reach), grown by 2 px; beyond it every pixel is the room.
  // With a sample behind the camera, every pixel is tested.
  double bu0 = 1e300, bu1 = -1e300, bv0 = 1e300, bv1 = -1e300;
  bool whole = false;
  for (const auto &h : card_hull_)
    for (int k = 0; k < 32 && !whole; ++k) {
      const double t = 2.0 * M_PI * k / 32.0, a = h[0] + reach * std::cos(t), b = h[1] + reach * std::sin(t);
      const double X = o[0] + a * e1[0] + b * e2[0], Y = o[1] + a * e1[1] + b * e2[1], Z = o[2] + a * e1[2] + b * e2[2];
      if (!(Z > 1e-6)) {
        whole = true;
        break;
      }
      bu0 = std::min(bu0, u0 + px * X / Z);
      bu1 = std::max(bu1, u0 + px * X / Z);
      bv0 = std::min(bv0, v0 + py * Y / Z);
      bv1 = std::max(bv1, v0 + py * Y / Z);
    }
  const double f = std::max(px, py);
  const unsigned char full = static_cast<unsigned char>(room);
  for (unsigned int i = 0; i < H; ++i) {
    unsigned char *row = I[i];
    const bool row_in = whole || (i + 2.0 >= bv0 && i - 2.0 <= bv1);
    for (unsigned int j = 0; j < W; ++j) {
      if (!row_in || !(whole || (j + 2.0 >= bu0 && j - 2.0 <= bu1))) {
        row[j] = picture_.getSize() == 0 ? full : static_cast<unsigned char>(std::lround(roomAt(j, i)));
        continue;
      }
      double depth = 0.0;
      const double d = outside((j - u0) / px, (i - v0) / py, depth);
      // Pixels more than 2 px (at f / depth px per m) from the edge are wholly on one side; the others are covered
      // by the room in the fraction of their 4 x 4 sub-pixels beyond it (the plane's tilt taken as < 60 deg).
      const double d_px = std::isinf(d) ? d : d * f / depth;
      double cover = 0.0;
      if (d_px >= 2.0)
        cover = 1.0;
      else if (d_px > -2.0) {
        int n = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            double z = 0.0;
            n += outside((j - 0.375 + 0.25 * b - u0) / px, (i - 0.375 + 0.25 * a - v0) / py, z) > 0.0 ? 1 : 0;
          }
        cover = n / 16.0;
      }
      if (cover > 0.0)
        row[j] = static_cast<unsigned char>(std::lround(cover * roomAt(j, i) + (1.0 - cover) * row[j]));
    }
  }
}

} // namespace hvs
