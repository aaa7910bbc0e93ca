// hvs::DotTracker's gray-level centroid (dot_tracker.h, step 5; issue 29): the first moment of the gray levels above
// the background instead of vpDot2's binarised centroid. Proven against the closed form of a disc's image centroid
// (circleImageCentre(), circle_image.h, itself proven against a fine integration in test_disc_centroid) on frames
// rendered by ViSP's vpImageSimulator, noise-free and under gray-level noise; against the same dot on an inverted
// frame (a dark dot on a bright plane); against the dot alone when a neighbour shares its window.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <vector>

#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/robot/vpImageSimulator.h>

#include <halleyvs/circle_image.h>
#include <halleyvs/dot_tracker.h>

#include "exception_message.h"

namespace {

const vpCameraParameters kCam(800, 800, 320, 240);
// The paper's target as the example renders it: white discs of radius 4 mm at the triangle's corners on black.
const std::vector<std::array<double, 2>> kPoints = {{0.0, 0.0}, {0.06, 0.0}, {0.0, 0.06}};
const double kRadius = 0.004;

// vpImageSimulator's frame of the target at cMo: a 10 cm square of 2001 x 2001 texels (50 um; texel c at c / 2000 of
// the side, as vpImageSimulator maps it), bilinear interpolation.
// The distance from (x, y) to the triangle of kPoints (0 inside).
double triangleDistance(double x, double y)
{
  bool inside = true;
  double d2 = 1e300;
  for (std::size_t k = 0; k < kPoints.size(); ++k) {
    const auto &p = kPoints[k], &q = kPoints[(k + 1) % kPoints.size()];
    const double ex = q[0] - p[0], ey = q[1] - p[1], px = x - p[0], py = y - p[1];
    inside = inside && ex * py - ey * px >= 0.0; // kPoints are counter-clockwise in (x, y)
    const double s = std::clamp((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    d2 = std::min(d2, (px - s * ex) * (px - s * ex) + (py - s * ey) * (py - s * ey));
  }
  return inside ? 0.0 : std::sqrt(d2);
}

class Scene
{
public:
  // card_margin > 0: the discs on a black card, the triangle of the points grown by kRadius + card_margin (m), in a
  // room of gray `room` (beyond the card, and beyond the texture's square).
  // With a picture, the room is the picture (nearest texel), stretched over the texture's square.
  explicit Scene(double card_margin = 0.0, unsigned char room = 200, const vpImage<unsigned char> *picture = nullptr)
      : room_(card_margin > 0.0 ? room : 0)
  {
    const unsigned int n = 2001;
    const double side = 0.1, origin = -0.02;
    vpImage<unsigned char> T(n, n, 0);
    for (unsigned int r = 0; r < n; ++r)
      for (unsigned int c = 0; c < n; ++c) {
        const double X = origin + side * c / (n - 1), Y = origin + side * r / (n - 1);
        for (const auto &p : kPoints)
          if (std::hypot(X - p[0], Y - p[1]) <= kRadius)
            T[r][c] = 255;
        if (card_margin > 0.0 && triangleDistance(X, Y) > kRadius + card_margin)
          T[r][c] = picture == nullptr ? room : (*picture)[r * picture->getHeight() / n][c * picture->getWidth() / n];
      }
    std::vector<vpPoint> corners = {vpPoint(origin, origin, 0), vpPoint(origin + side, origin, 0),
                                    vpPoint(origin + side, origin + side, 0), vpPoint(origin, origin + side, 0)};
    sim_.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
    sim_.init(T, corners);
  }
  // A camera's pixel integrates the light over its area: the frame rendered at kSub times the resolution (pixel (i, j)
  // of the frame is the kSub x kSub block whose centres average (kSub i + (kSub - 1) / 2, ...)), then each block's
  // mean, rounded.
  // gain(u, v): a light that scales each pixel (1: none), applied to its integrated gray level before rounding, then
  // clamped at 255 (saturation).
  vpImage<unsigned char> frame(const vpHomogeneousMatrix &cMo, double (*gain)(double u, double v) = nullptr)
  {
    const unsigned int k = kSub;
    const double half = 0.5 * (k - 1);
    const vpCameraParameters fine(k * kCam.get_px(), k * kCam.get_py(), k * kCam.get_u0() + half,
                                  k * kCam.get_v0() + half);
    vpImage<unsigned char> F(480 * k, 640 * k, room_), I(480, 640, 0);
    sim_.setCameraPosition(cMo);
    sim_.getImage(F, fine);
    for (unsigned int r = 0; r < I.getHeight(); ++r)
      for (unsigned int c = 0; c < I.getWidth(); ++c) {
        unsigned int sum = 0;
        for (unsigned int a = 0; a < k; ++a)
          for (unsigned int b = 0; b < k; ++b)
            sum += F[k * r + a][k * c + b];
        const double g = (gain != nullptr ? gain(c, r) : 1.0) * static_cast<double>(sum) / (k * k);
        I[r][c] = static_cast<unsigned char>(std::min(255L, std::lround(g)));
      }
    return I;
  }
  static constexpr unsigned int kSub = 8;

private:
  unsigned char room_;
  vpImageSimulator sim_;
};

// The centroid of each disc's image (px), by the closed form.
std::vector<vpImagePoint> truth(const vpHomogeneousMatrix &cMo)
{
  std::vector<vpImagePoint> out;
  for (const auto &p : kPoints) {
    std::array<double, 3> c{}, n{};
    for (unsigned int i = 0; i < 3; ++i) {
      c[i] = cMo[i][0] * p[0] + cMo[i][1] * p[1] + cMo[i][3];
      n[i] = cMo[i][2];
    }
    const std::array<double, 2> xy = *hvs::circleImageCentre(c, n, kRadius);
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(kCam, xy[0], xy[1], ip);
    out.push_back(ip);
  }
  return out;
}

// Seeds where the disc centres project.
std::vector<vpImagePoint> seeds(const vpHomogeneousMatrix &cMo)
{
  std::vector<vpImagePoint> out;
  for (const auto &p : kPoints) {
    vpPoint P(p[0], p[1], 0);
    P.track(cMo);
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(kCam, P.get_x(), P.get_y(), ip);
    out.push_back(ip);
  }
  return out;
}

hvs::DotTrackerParams grayLevel(bool on)
{
  hvs::DotTrackerParams p;
  p.gray_level_centroid = on;
  return p;
}

double worstError(const std::vector<vpImagePoint> &a, const std::vector<vpImagePoint> &b)
{
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, vpImagePoint::distance(a[i], b[i]));
  return worst;
}

// The poses: the paper's goal (0.5 m, the dots 12.8 px across), nearer (0.3 and 0.16 m, Reach's waypoints), and
// tilted by 20 to 35 deg.
std::vector<vpHomogeneousMatrix> poses()
{
  return {vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0),
          vpHomogeneousMatrix(0.0022, 0.001, 0.501, vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)),
          vpHomogeneousMatrix(-0.01, -0.02, 0.3, 0, 0, 0),
          vpHomogeneousMatrix(-0.02, -0.02, 0.16, vpMath::rad(3), vpMath::rad(-2), 0.1),
          vpHomogeneousMatrix(-0.02, -0.01, 0.3, 0, 0, 0) * vpHomogeneousMatrix(0, 0, 0, vpMath::rad(30), 0, 0),
          vpHomogeneousMatrix(-0.03, -0.02, 0.25, 0, 0, 0) *
              vpHomogeneousMatrix(0, 0, 0, vpMath::rad(-20), vpMath::rad(35), 0.2),
          // Tilted by 60 deg about the image's diagonal, the dots near: ellipses whose axes are diagonal.
          vpHomogeneousMatrix(-0.02, -0.02, 0.2, 0, 0, 0) *
              vpHomogeneousMatrix(0, 0, 0, vpMath::rad(60) / std::sqrt(2.0), vpMath::rad(60) / std::sqrt(2.0), 0)};
}

// A frame of white discs (centre (u, v), radius r, px) drawn directly in the image plane, each pixel's gray level
// 255 times the part of it the discs cover (16 x 16 samples), on black.
vpImage<unsigned char> discs(const std::vector<std::array<double, 3>> &d)
{
  vpImage<unsigned char> I(120, 160, 0);
  const int n = 16;
  for (unsigned int v = 0; v < I.getHeight(); ++v)
    for (unsigned int u = 0; u < I.getWidth(); ++u) {
      int in = 0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const double x = u - 0.5 + (b + 0.5) / n, y = v - 0.5 + (a + 0.5) / n;
          for (const auto &c : d)
            if (std::hypot(x - c[0], y - c[1]) <= c[2]) {
              ++in;
              break;
            }
        }
      I[v][u] = static_cast<unsigned char>(std::lround(255.0 * in / (n * n)));
    }
  return I;
}

} // namespace

// Noise-free frames whose pixels integrate the light: the default centroid (since issue 44 the fitted edge's centre;
// before, the first moment: 0.0034 px) is the disc's image centroid to 0.01 px at every pose (0.0028 px measured,
// printed: the residual of the 8 x 8 integration and of the texture's 50 um texels), where vpDot2's binarised
// centroid is off by more than ten times that (0.149 px measured): the bias that kept hvs-lab-simulator 0.64 mm
// from the goal. (With the window's radius half the box's larger side instead
// of the border's farthest pixel, the pose tilted about the diagonal gave 0.021 px: a check of this test.)
TEST(GrayLevelCentroid, IsTheDiscImageCentroidOnRenderedFrames)
{
  Scene scene;
  double worst_gray = 0.0, worst_binary = 0.0;
  for (const vpHomogeneousMatrix &cMo : poses()) {
    const vpImage<unsigned char> I = scene.frame(cMo);
    const std::vector<vpImagePoint> t = truth(cMo);
    double e[2];
    for (int mode = 0; mode < 2; ++mode) {
      hvs::DotTracker tracker(grayLevel(mode == 1));
      tracker.initTracking(I, seeds(cMo));
      // The frame again, tracked: the centroids of track() as of initTracking(), and getDot()'s as track()'s.
      const std::vector<vpImagePoint> c = tracker.track(I);
      e[mode] = std::max(worstError(tracker.getCogs(), t), worstError(c, t));
      for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_EQ(vpImagePoint::distance(tracker.getDot(i).getCog(), c[i]), 0.0);
    }
    std::cout << "at z " << cMo[2][3] << " m: binarised " << e[0] << " px, gray-level " << e[1] << " px\n";
    worst_binary = std::max(worst_binary, e[0]);
    worst_gray = std::max(worst_gray, e[1]);
  }
  std::cout << "worst: binarised " << worst_binary << " px, gray-level " << worst_gray << " px\n";
  EXPECT_LT(worst_gray, 0.01);
  EXPECT_GT(worst_binary, 10 * worst_gray);
}

// Gray-level noise of std 8, rounded and clamped to 0..255 as a camera does (the black plane's noise is then not
// zero-mean about 0, which would pull a centroid that took the background for 0 to its window's centre): over 200
// frames the mean gray-level centroid of each dot is its noise-free one within 5 standard errors (its std / sqrt(200))
// on u and v. Each spread is printed beside vpDot2's. A check of this test: with the background taken as 0 it fails;
// clipping the weights at 0 pulls by some 0.002 px here, under its resolution (5 standard errors, 0.004 px), and
// passes.
TEST(GrayLevelCentroid, IsUnbiasedUnderClampedNoise)
{
  Scene scene;
  std::mt19937_64 rng(2912);
  std::normal_distribution<double> noise(0.0, 8.0);
  for (const vpHomogeneousMatrix &cMo : {poses()[1], poses()[3]}) {
    const vpImage<unsigned char> clean = scene.frame(cMo);
    for (int mode = 0; mode < 2; ++mode) {
      hvs::DotTracker tracker(grayLevel(mode == 1));
      tracker.initTracking(clean, seeds(cMo));
      const std::vector<vpImagePoint> c0 = tracker.track(clean);
      const int frames = 200;
      std::vector<std::array<double, 4>> acc(c0.size(), {0, 0, 0, 0});
      for (int f = 0; f < frames; ++f) {
        vpImage<unsigned char> I = clean;
        for (unsigned int k = 0; k < I.getSize(); ++k)
          I.bitmap[k] = static_cast<unsigned char>(std::clamp(std::round(I.bitmap[k] + noise(rng)), 0.0, 255.0));
        const std::vector<vpImagePoint> c = tracker.track(I);
        for (std::size_t i = 0; i < c.size(); ++i) {
          const double du = c[i].get_u() - c0[i].get_u(), dv = c[i].get_v() - c0[i].get_v();
          acc[i][0] += du;
          acc[i][1] += dv;
          acc[i][2] += du * du;
          acc[i][3] += dv * dv;
        }
      }
      for (std::size_t i = 0; i < c0.size(); ++i) {
        const double mu = acc[i][0] / frames, mv = acc[i][1] / frames;
        const double su = std::sqrt(acc[i][2] / frames - mu * mu), sv = std::sqrt(acc[i][3] / frames - mv * mv);
        std::cout << (mode ? "gray-level" : "binarised ") << " at z " << cMo[2][3] << " m, dot " << i + 1
                  << ": mean - noise-free (" << mu << ", " << mv << ") px, std (" << su << ", " << sv << ") px\n";
        if (mode == 1) {
          EXPECT_LE(std::fabs(mu), 5 * su / std::sqrt(frames)) << "dot " << i + 1 << " at z " << cMo[2][3];
          EXPECT_LE(std::fabs(mv), 5 * sv / std::sqrt(frames)) << "dot " << i + 1 << " at z " << cMo[2][3];
        }
      }
    }
  }
}

// A dark dot on a bright plane (the frame inverted, the gray levels learnt from the seeds) is measured as well: the
// weights are the same where the windows are (they come from vpDot2's segmentation of each frame, whose edge pixels
// differ: 5.5e-4 px apart, printed), and both are the disc's centroid to 0.01 px.
TEST(GrayLevelCentroid, ADarkDotOnABrightPlaneHasTheSameCentroid)
{
  Scene scene;
  const vpHomogeneousMatrix cMo = poses()[5];
  const vpImage<unsigned char> I = scene.frame(cMo);
  vpImage<unsigned char> J = I;
  for (unsigned int k = 0; k < J.getSize(); ++k)
    J.bitmap[k] = static_cast<unsigned char>(255 - J.bitmap[k]);
  hvs::DotTracker white, black;
  white.initTracking(I, seeds(cMo));
  black.initTracking(J, seeds(cMo));
  const std::vector<vpImagePoint> a = white.track(I), b = black.track(J);
  std::cout << "white on black and black on white: " << worstError(a, b) << " px apart\n";
  EXPECT_LT(worstError(a, truth(cMo)), 0.01);
  EXPECT_LT(worstError(b, truth(cMo)), 0.01);
}

// Two dots 2 px apart (their edges; the margin grown to 5 px, so that each window holds much of the other dot). The
// first moment (centroid_edge_fit false): each pixel counts for the dot whose disc is nearer, so each centroid is the
// one of its dot alone in the frame, and the disc's centre. The default, the fitted edge: its scan lines that meet
// the other dot's pixels are left out, so it is not the dot alone's to rounding (0.004 and 0.003 px apart, printed),
// and it is the disc's centre to 0.01 px.
TEST(GrayLevelCentroid, ANeighbourInTheWindowDoesNotPullTheCentroid)
{
  const std::array<double, 3> a{60.3, 50.6, 6.2}, b{74.2, 51.2, 5.7}; // edges at u 66.5 and 68.5
  const vpImage<unsigned char> both = discs({a, b});
  for (const bool edge : {false, true}) {
    hvs::DotTrackerParams p;
    p.centroid_margin_px = 5.0;
    p.centroid_edge_fit = edge;
    hvs::DotTracker pair(p), alone_a(p), alone_b(p);
    pair.initTracking(both, {vpImagePoint(a[1], a[0]), vpImagePoint(b[1], b[0])});
    const double gap = pair.getDot(1).getBBox().getLeft() - pair.getDot(0).getBBox().getRight();
    ASSERT_LT(gap, p.centroid_margin_px); // the windows overlap
    alone_a.initTracking(discs({a}), {vpImagePoint(a[1], a[0])});
    alone_b.initTracking(discs({b}), {vpImagePoint(b[1], b[0])});
    const std::vector<vpImagePoint> c = pair.track(both);
    const double da = vpImagePoint::distance(c[0], alone_a.getCogs()[0]),
                 db = vpImagePoint::distance(c[1], alone_b.getCogs()[0]);
    std::cout << (edge ? "edge fit" : "first moment") << ": the boxes are " << gap << " px apart; each centroid " << da
              << " and " << db << " px from its dot's alone\n";
    if (!edge) {
      EXPECT_LT(da, 1e-9);
      EXPECT_LT(db, 1e-9);
    } else {
      EXPECT_TRUE(pair.getStatus()[0].edge_fitted && pair.getStatus()[1].edge_fitted);
    }
    EXPECT_LT(vpImagePoint::distance(c[0], vpImagePoint(a[1], a[0])), 0.01);
    EXPECT_LT(vpImagePoint::distance(c[1], vpImagePoint(b[1], b[0])), 0.01);
  }
}

// A dot 2.3 px from the image's border (its window clipped there, its ring only on the other sides): the disc's centre
// to 0.01 px.
TEST(GrayLevelCentroid, AWindowClippedByTheBorderKeepsTheCentroid)
{
  const std::array<double, 3> a{8.4, 60.3, 6.1}; // its left edge at u 2.3
  hvs::DotTracker t;
  t.initTracking(discs({a}), {vpImagePoint(a[1], a[0])});
  EXPECT_LT(vpImagePoint::distance(t.getCogs()[0], vpImagePoint(a[1], a[0])), 0.01);
  EXPECT_LT(vpImagePoint::distance(t.track(discs({a})).front(), vpImagePoint(a[1], a[0])), 0.01);
}

TEST(GrayLevelCentroid, ABadMarginIsNamed)
{
  hvs::DotTrackerParams p;
  p.centroid_margin_px = 1.0;
  EXPECT_MESSAGE(hvs::DotTracker{p}, "centroid_margin_px must be a finite number >= 2, got 1");
}

namespace {

// The light of issue 44: each pixel's gain from 0.6 at the image's left edge to 1.4 at its right (640 px).
double gradient(double u, double /*v*/)
{
  return 0.6 + 0.8 * u / 639.0;
}

// Lens vignetting: 30 % of the light lost at the frame's corners, as the squared distance from the principal point.
double vignetting(double u, double v)
{
  return 1.0 - 0.3 * ((u - 320.0) * (u - 320.0) + (v - 240.0) * (v - 240.0)) / (320.0 * 320.0 + 240.0 * 240.0);
}

// Both.
double gradientAndVignetting(double u, double v)
{
  return gradient(u, v) * vignetting(u, v);
}

// The worst distance (px) over poses() between each dot's centroid and the closed-form centre of its disc's image,
// for a tracker with params p, on the frames of scene under gain.
double worstOverPoses(Scene &scene, double (*gain)(double, double), const hvs::DotTrackerParams &p,
                      unsigned int *edge_fits = nullptr)
{
  double worst = 0.0;
  for (const vpHomogeneousMatrix &cMo : poses()) {
    const vpImage<unsigned char> I = scene.frame(cMo, gain);
    hvs::DotTracker tracker(p);
    tracker.initTracking(I, seeds(cMo));
    const std::vector<vpImagePoint> c = tracker.track(I), t = truth(cMo);
    worst = std::max(worst, worstError(c, t));
    if (std::getenv("HVS_DEBUG_EDGE") != nullptr)
      for (std::size_t k = 0; k < c.size(); ++k)
        std::cout << "  z " << cMo[2][3] << " dot " << k << " err " << vpImagePoint::distance(c[k], t[k]) << " edge "
                  << tracker.getStatus()[k].edge_fitted << " " << tracker.getStatus()[k].fallback_reason << "\n";
    if (edge_fits != nullptr)
      for (const hvs::DotStatus &st : tracker.getStatus())
        *edge_fits += st.edge_fitted ? 1 : 0;
  }
  return worst;
}

hvs::DotTrackerParams momentOnly()
{
  hvs::DotTrackerParams p;
  p.centroid_edge_fit = false;
  return p;
}

} // namespace

// Issue 44: a light falling off across the image (each pixel x0.6 at the left to x1.4 at the right, saturating at
// 255), 30 % vignetting, a bright room (gray 200) or a painting (ViSP's Klimt.pgm) 1 mm beyond the dots' edges, on
// noise-free frames at every pose of poses(): the default centroid (the fitted edge's centre) is the disc's image
// centre within 0.05 px under each and together, where the first moment and vpDot2's binarised centroid are pulled
// (each printed).
TEST(EdgeCentroid, TheLightAndARoomNearTheDotDoNotMoveTheCentroid)
{
  const std::string file = HVS_VISP_IMAGES_DIR "/Klimt/Klimt.pgm";
  if (!std::ifstream(file).good())
    GTEST_SKIP() << "no " << file << " (visp-images-data)";
  vpImage<unsigned char> klimt;
  vpImageIo::read(klimt, file);
  Scene plane, card(0.001), painted(0.001, 200, &klimt);
  struct Case {
    const char *what;
    Scene *scene;
    double (*gain)(double, double);
  };
  for (const Case &c :
       {Case{"uniform light, black plane", &plane, nullptr}, Case{"gain 0.6 to 1.4, black plane", &plane, gradient},
        Case{"uniform light, room 1 mm beyond", &card, nullptr},
        Case{"gain 0.6 to 1.4, room 1 mm beyond", &card, gradient},
        Case{"30 % vignetting, room 1 mm beyond", &card, vignetting},
        Case{"uniform light, Klimt.pgm 1 mm beyond", &painted, nullptr},
        Case{"gain, vignetting and Klimt.pgm 1 mm beyond", &painted, gradientAndVignetting}}) {
    unsigned int fits = 0;
    const double edge = worstOverPoses(*c.scene, c.gain, hvs::DotTrackerParams(), &fits);
    const double moment = worstOverPoses(*c.scene, c.gain, momentOnly());
    const double binarised = worstOverPoses(*c.scene, c.gain, grayLevel(false));
    std::cout << c.what << ": worst edge fit " << edge << " px (" << fits << " of " << 3 * poses().size()
              << " centroids fitted), first moment " << moment << " px, binarised " << binarised << " px\n";
    EXPECT_LT(edge, 0.05) << c.what;
  }
}

// The same light and room under camera noise of 4 gray levels (rounded, clamped), near the goal (poses()[1]): over
// 100 frames each dot's mean centroid is within 0.05 px of its disc's image centre (the bias: printed with each
// centroid's, and the standard error of the mean). Frames are the noise-free frame plus the noise, as
// IsUnbiasedUnderClampedNoise draws them.
TEST(EdgeCentroid, IsUnbiasedUnderTheLightAndARoomWithCameraNoise)
{
  Scene card(0.001);
  const vpHomogeneousMatrix cMo = poses()[1];
  const vpImage<unsigned char> clean = card.frame(cMo, gradient);
  const std::vector<vpImagePoint> t = truth(cMo);
  for (int mode = 0; mode < 3; ++mode) {
    const hvs::DotTrackerParams p = mode == 0 ? hvs::DotTrackerParams() : mode == 1 ? momentOnly() : grayLevel(false);
    hvs::DotTracker tracker(p);
    tracker.initTracking(clean, seeds(cMo));
    std::mt19937_64 rng(44);
    std::normal_distribution<double> noise(0.0, 4.0);
    const int frames = 100;
    std::vector<std::array<double, 4>> acc(t.size(), {0, 0, 0, 0});
    for (int f = 0; f < frames; ++f) {
      vpImage<unsigned char> I = clean;
      for (unsigned int k = 0; k < I.getSize(); ++k)
        I.bitmap[k] = static_cast<unsigned char>(std::clamp(std::round(I.bitmap[k] + noise(rng)), 0.0, 255.0));
      const std::vector<vpImagePoint> c = tracker.track(I);
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double du = c[i].get_u() - t[i].get_u(), dv = c[i].get_v() - t[i].get_v();
        acc[i][0] += du;
        acc[i][1] += dv;
        acc[i][2] += du * du;
        acc[i][3] += dv * dv;
      }
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double mu = acc[i][0] / frames, mv = acc[i][1] / frames;
      const double su = std::sqrt(std::max(0.0, acc[i][2] / frames - mu * mu)),
                   sv = std::sqrt(std::max(0.0, acc[i][3] / frames - mv * mv));
      const double bias = std::hypot(mu, mv), se = std::hypot(su, sv) / std::sqrt(frames);
      std::cout << (mode == 0   ? "edge fit    "
                    : mode == 1 ? "first moment"
                                : "binarised   ")
                << " dot " << i + 1 << ": bias " << bias << " px (standard error " << se << " px), std (" << su << ", "
                << sv << ") px\n";
      if (mode == 0) {
        EXPECT_LT(bias, 0.05) << "dot " << i + 1;
      }
    }
  }
}
