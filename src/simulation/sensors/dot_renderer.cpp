#include <halleyvs/simulation/dot_renderer.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImageFilter.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpImageSimulator.h>

#include "../gaussian_pairs.h"

namespace hvs {
namespace {

using detail::boxMuller;
using detail::splitmix64;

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

// A standard normal that depends only on the key: boxMuller() of two splitmix64 hashes.
double normalOf(std::uint64_t key)
{
  const std::uint64_t h1 = splitmix64(key), h2 = splitmix64(h1);
  return boxMuller(h1, h2)[0];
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
    for (int c = 0; c < 4; ++c) {
      X[c].resize(3);
      for (unsigned int k = 0; k < 3; ++k)
        X[c][k] = p[k] + corner[c][0] * e1[k] + corner[c][1] * e2[k];
    }
    vpImageSimulator sim(vpImageSimulator::GRAY_SCALED);
    sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
    sim.init(texture_, X);
    discs_.push_back(sim);
  }
}

DotRenderer::~DotRenderer() = default;

void DotRenderer::render(const vpHomogeneousMatrix &cMo, std::uint64_t frame, vpImage<unsigned char> &I,
                         bool everywhere)
{
  const unsigned int W = sc_.camera.width, H = sc_.camera.height;
  I.resize(H, W, 0);
  I = 0;
  const vpCameraParameters cam(sc_.camera.px, sc_.camera.py, sc_.camera.u0, sc_.camera.v0);
  const double margin = 8.0 + 3.0 * sc_.image.blur_sigma_px, h = 2.0 * sc_.image.dot_radius;
  std::vector<vpRect> windows;
  for (std::size_t d = 0; d < discs_.size(); ++d) {
    const auto &p = sc_.target_points[d];
    vpPoint P(p[0], p[1], p[2]);
    P.track(cMo);
    if (!(P.get_Z() > h))
      continue;
    discs_[d].setCameraPosition(cMo);
    discs_[d].getImage(I, cam);
    // Window: the disc's square (its bounding circle, radius h sqrt 2 at depth Z) grown by the margin.
    double u = 0, v = 0;
    vpMeterPixelConversion::convertPoint(cam, P.get_x(), P.get_y(), u, v);
    const double r = std::max(sc_.camera.px, sc_.camera.py) * h * std::sqrt(2.0) / (P.get_Z() - h) + margin;
    const double left = std::max(0.0, std::floor(u - r)), top = std::max(0.0, std::floor(v - r));
    const double right = std::min(W - 1.0, std::ceil(u + r)), bottom = std::min(H - 1.0, std::ceil(v + r));
    if (left <= right && top <= bottom)
      windows.emplace_back(vpImagePoint(top, left), vpImagePoint(bottom, right));
  }
  if (everywhere)
    windows.assign(1, vpRect(vpImagePoint(0, 0), vpImagePoint(H - 1.0, W - 1.0)));

  // Blur, window by window (the frame is black outside the windows, so this is the blur of the whole frame).
  if (sc_.image.blur_sigma_px > 0.0) {
    const unsigned int size = 2 * static_cast<unsigned int>(std::ceil(3.0 * sc_.image.blur_sigma_px)) + 1;
    for (const vpRect &r : windows) {
      const unsigned int i0 = static_cast<unsigned int>(r.getTop()), j0 = static_cast<unsigned int>(r.getLeft());
      const unsigned int h_w = static_cast<unsigned int>(r.getBottom()) - i0 + 1,
                         w_w = static_cast<unsigned int>(r.getRight()) - j0 + 1;
      vpImage<unsigned char> crop(h_w, w_w);
      for (unsigned int i = 0; i < h_w; ++i)
        for (unsigned int j = 0; j < w_w; ++j)
          crop[i][j] = I[i0 + i][j0 + j];
      vpImage<double> blurred;
      vpImageFilter::gaussianBlur(crop, blurred, size, sc_.image.blur_sigma_px);
      for (unsigned int i = 0; i < h_w; ++i)
        for (unsigned int j = 0; j < w_w; ++j)
          I[i0 + i][j0 + j] = static_cast<unsigned char>(std::clamp(std::lround(blurred[i][j]), 0L, 255L));
    }
  }

  // Noise, each pixel once (a pixel in several windows gets the noise of its first).
  const double sigma = sc_.image.intensity_sigma;
  if (!(sigma > 0.0))
    return;
  const std::uint64_t base = splitmix64(splitmix64(splitmix64(sc_.noise.seed) ^ stream_) ^ frame);
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const vpRect &r = windows[w];
    for (unsigned int i = static_cast<unsigned int>(r.getTop()); i <= static_cast<unsigned int>(r.getBottom()); ++i)
      for (unsigned int j = static_cast<unsigned int>(r.getLeft()); j <= static_cast<unsigned int>(r.getRight()); ++j) {
        bool seen = false;
        for (std::size_t k = 0; k < w && !seen; ++k)
          seen = windows[k].isInside(vpImagePoint(i, j));
        if (seen)
          continue;
        const double g = I[i][j] + sigma * normalOf(base ^ (static_cast<std::uint64_t>(i) * W + j));
        I[i][j] = static_cast<unsigned char>(std::clamp(std::lround(g), 0L, 255L));
      }
  }
}

} // namespace hvs
