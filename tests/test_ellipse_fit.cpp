// The ellipse measurement of a circle target (ellipse_fit.h): the closed-form image of a circle against ViSP's
// vpCircle projection and against the contour points themselves, the fit against the exact ellipse, the noise of the
// fitted centre against the Cramer-Rao bound of a circle fit, and every error path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/simulation/scenario.h>
#include "exception_message.h"

#include "property_count.h"

namespace {

using hvs_test::propertyCount;
using XY = std::vector<std::array<double, 2>>;

// A camera 0.3 to 1.2 m in front of the target, tilted up to 35 deg, turned anyhow about its axis.
vpHomogeneousMatrix randomPose(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> u(-1, 1);
  const vpThetaUVector tu(vpMath::rad(35) * u(rng), vpMath::rad(35) * u(rng), M_PI * u(rng));
  // The target origin at (x, y, z) in the camera frame.
  return vpHomogeneousMatrix(vpTranslationVector(0.1 * u(rng), 0.1 * u(rng), 0.75 + 0.45 * u(rng)), tu);
}

// The contour points of the circle seen from cMo, in normalized coordinates (vpPoint::track).
XY contour(const hvs::CircleSpec &c, const vpHomogeneousMatrix &cMo)
{
  XY out;
  for (const auto &p : hvs::circleContour(c)) {
    vpPoint P(p[0], p[1], p[2]);
    P.track(cMo);
    out.push_back({P.get_x(), P.get_y()});
  }
  return out;
}

vpCircle toViSP(const hvs::CircleSpec &c)
{
  vpCircle v;
  v.setWorldCoordinates(c.normal[0], c.normal[1], c.normal[2], c.center[0], c.center[1], c.center[2], c.radius);
  return v;
}

hvs::CircleSpec randomCircle(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> u(-1, 1);
  hvs::CircleSpec c;
  c.center = {0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)};
  c.normal = {0.3 * u(rng), 0.3 * u(rng), 1.0};
  c.radius = 0.03 + 0.05 * (1 + u(rng));
  c.contour_points = 24;
  return c;
}

// Scale of the features for comparisons: 1 for the centre, n20 + n02 for the moments.
double featureScale(const vpColVector &s, unsigned int i)
{
  return i < 2 ? 1.0 : std::fabs(s[2]) + std::fabs(s[4]);
}

// The fit of the exact contour points is the exact ellipse (both: the same conic, to rounding), and so is ViSP's.
TEST(EllipseFit, ExactContourGivesTheExactEllipseAndViSPs)
{
  std::mt19937 rng(5);
  double worst_fit = 0, worst_visp = 0;
  const int count = propertyCount(500);
  for (int n = 0; n < count; ++n) {
    const hvs::CircleSpec c = randomCircle(rng);
    const vpHomogeneousMatrix cMo = randomPose(rng);
    const vpColVector exact = hvs::circleFeatures(toViSP(c))(cMo);
    const vpColVector fit = hvs::fitEllipseFeatures(contour(c, cMo));
    vpCircle v = toViSP(c);
    v.track(cMo);
    vpFeatureEllipse fe;
    vpFeatureBuilder::create(fe, v);
    const vpColVector visp = fe.get_s();
    for (unsigned int i = 0; i < 5; ++i) {
      const double ref = featureScale(exact, i);
      worst_fit = std::max(worst_fit, std::fabs(fit[i] - exact[i]) / ref);
      worst_visp = std::max(worst_visp, std::fabs(visp[i] - exact[i]) / ref);
      EXPECT_LE(std::fabs(fit[i] - exact[i]), 1e-10 * ref) << "case " << n << " s[" << i << "]";
      EXPECT_LE(std::fabs(visp[i] - exact[i]), 1e-10 * ref) << "case " << n << " s[" << i << "]";
    }
  }
  std::cout << "worst relative difference to the closed form: fit of the contour " << worst_fit << ", ViSP "
            << worst_visp << std::endl;
}

// The moments are those of the uniform ellipse: for an ellipse of semi-axes a, b turned by phi, sampled directly,
// [n20 n11; n11 n02] = R diag(a^2, b^2) R^T / 4 (the covariance of the uniform distribution on it).
TEST(EllipseFit, MomentsAreTheUniformEllipsesCovariance)
{
  const double a = 0.12, b = 0.05, phi = 0.4, xc = -0.03, yc = 0.07;
  XY pts;
  for (int k = 0; k < 40; ++k) {
    const double t = 2 * M_PI * k / 40, u = a * std::cos(t), v = b * std::sin(t);
    pts.push_back({xc + std::cos(phi) * u - std::sin(phi) * v, yc + std::sin(phi) * u + std::cos(phi) * v});
  }
  const vpColVector s = hvs::fitEllipseFeatures(pts);
  const double c = std::cos(phi), sn = std::sin(phi);
  EXPECT_NEAR(s[0], xc, 1e-14);
  EXPECT_NEAR(s[1], yc, 1e-14);
  EXPECT_NEAR(s[2], (a * a * c * c + b * b * sn * sn) / 4, 1e-15);
  EXPECT_NEAR(s[3], (a * a - b * b) * c * sn / 4, 1e-15);
  EXPECT_NEAR(s[4], (a * a * sn * sn + b * b * c * c) / 4, 1e-15);
}

// ViSP 3.5's vpCircle::projection() returns NaN moments at some poses a hair from parallel; the closed form stays
// finite there and equals the fit of the exact contour points (which do not go through vpCircle at all).
TEST(EllipseFit, ClosedFormIsFiniteWhereViSPsProjectionIsNot)
{
  hvs::CircleSpec c; // radius 0.05 at the origin, normal z
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  int visp_nan = 0;
  const int count = propertyCount(20000);
  for (int n = 0; n < count; ++n) {
    // Parallel, centred, then a translation of 1e-9 m and the rotation that keeps the circle centred, and a
    // millimetre step along one axis: the near-parallel poses the servo's numerical stencils probe at its goal.
    const double x = 1e-9 * g(rng), y = 1e-9 * g(rng);
    vpHomogeneousMatrix cMo(x, y, 0.5, -y / 0.5, x / 0.5, 0);
    vpColVector step(6, 0.0);
    step[static_cast<unsigned int>(n % 6)] = 1e-3 * (1 + n % 4);
    cMo = hvs::moveCamera(cMo, step, 0.5);
    vpCircle v = toViSP(c);
    v.track(cMo);
    bool finite = true;
    for (unsigned int i = 0; i < 5; ++i)
      finite = finite && std::isfinite(v.p[i]);
    visp_nan += !finite;
    const vpColVector exact = hvs::circleFeatures(toViSP(c))(cMo);
    const vpColVector fit = hvs::fitEllipseFeatures(contour(c, cMo));
    for (unsigned int i = 0; i < 5; ++i) {
      ASSERT_TRUE(std::isfinite(exact[i])) << "case " << n;
      ASSERT_LE(std::fabs(fit[i] - exact[i]), 1e-10 * featureScale(exact, i)) << "case " << n << " s[" << i << "]";
    }
  }
  std::cout << "ViSP's vpCircle::projection() returned NaN at " << visp_nan << " of " << count
            << " near-parallel poses; the closed form at none" << std::endl;
  // The README's note on ViSP rests on this: with the full count ViSP 3.5 gives NaN at some of these poses (14 of
  // 20000 measured). Should a ViSP release fix its projection, this fails: drop the note, keep the closed form.
  if (count >= 20000) {
    EXPECT_GT(visp_nan, 0);
  }
}

// With noise sigma on each of M contour points of a circle, the fitted centre has, per axis, the standard deviation
// sigma sqrt(2 / M) of the least-squares circle fit (its Cramer-Rao bound): the gradient of the conic is the same
// all along a circle, so the algebraic fit is the geometric one to first order.
TEST(EllipseFit, CentreNoiseIsTheCramerRaoBoundOfACircleFit)
{
  const double r = 0.1, sigma = 1e-4; // 80 px radius, 0.08 px noise at f = 800
  const int M = 36, trials = propertyCount(4000);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, sigma);
  double sx = 0, sy = 0, sr = 0;
  for (int t = 0; t < trials; ++t) {
    XY pts;
    for (int k = 0; k < M; ++k)
      pts.push_back({0.02 + r * std::cos(2 * M_PI * k / M) + g(rng), -0.01 + r * std::sin(2 * M_PI * k / M) + g(rng)});
    const vpColVector s = hvs::fitEllipseFeatures(pts);
    sx += (s[0] - 0.02) * (s[0] - 0.02);
    sy += (s[1] + 0.01) * (s[1] + 0.01);
    sr += (s[2] - r * r / 4) * (s[2] - r * r / 4);
  }
  const double bound = sigma * std::sqrt(2.0 / M), stdx = std::sqrt(sx / trials), stdy = std::sqrt(sy / trials);
  std::cout << "centre std (x, y) = " << stdx << ", " << stdy << "; bound sigma sqrt(2/M) = " << bound
            << "; n20 std = " << std::sqrt(sr / trials) << std::endl;
  if (trials >= 1000) { // the standard error of a standard deviation from N samples is 1 / sqrt(2 N): 1.1 % here
    EXPECT_NEAR(stdx / bound, 1.0, 0.06);
    EXPECT_NEAR(stdy / bound, 1.0, 0.06);
  }
}

// The closed-form smallest depth of a circle against the depths of 3600 points of it (vpPoint::track).
TEST(EllipseFit, SmallestDepthIsThatOfTheCirclesPoints)
{
  std::mt19937 rng(9);
  for (int n = 0; n < 100; ++n) {
    hvs::CircleSpec c = randomCircle(rng);
    c.contour_points = 3600;
    const vpHomogeneousMatrix cMo = randomPose(rng);
    double z_min = 1e9;
    for (const auto &p : hvs::circleContour(c)) {
      vpPoint P(p[0], p[1], p[2]);
      P.track(cMo);
      z_min = std::min(z_min, P.get_Z());
    }
    const double closed = hvs::circleInCamera(cMo, c.center, c.normal, c.radius).smallestDepth();
    EXPECT_LE(closed, z_min + 1e-12) << "case " << n;
    EXPECT_GE(closed, z_min - c.radius * 1e-6) << "case " << n; // the samples miss the minimum by 1 - cos(0.05 deg)
  }
}

TEST(EllipseFit, BadInputIsNamed)
{
  EXPECT_EQ(hvs_test::exceptionMessage([] {
              hvs::fitEllipseFeatures({{0, 0}, {1, 0}, {0, 1}, {1, 1}});
            }),
            "hvs::fitEllipseFeatures: needs at least 5 contour points, got 4");
  EXPECT_EQ(hvs_test::exceptionMessage([] {
              hvs::fitEllipseFeatures({{0, 0}, {1, 0}, {0, 1}, {1, 1}, {NAN, 0.5}});
            }),
            "hvs::fitEllipseFeatures: point 4 = (nan, 0.5) is not finite");
  const std::string same = hvs_test::exceptionMessage([] { hvs::fitEllipseFeatures(XY(6, {0.1, 0.2})); });
  EXPECT_EQ(same.rfind("hvs::fitEllipseFeatures: the 6 contour points coincide (RMS radius ", 0), 0u) << same;
  // Points on a hyperbola x y = 1: the best conic is that hyperbola.
  XY hyp;
  for (double x : {0.5, 1.0, 2.0, -0.5, -1.0, -2.0})
    hyp.push_back({x, 1.0 / x});
  const std::string h = hvs_test::exceptionMessage([&] { hvs::fitEllipseFeatures(hyp); });
  EXPECT_EQ(h.rfind("hvs::fitEllipseFeatures: the conic is not an ellipse (b^2 - 4ac = ", 0), 0u) << h;
  EXPECT_NE(h.find("(fitted to 6 contour points)"), std::string::npos) << h;
  // Collinear points: a line pair is not an ellipse either.
  const std::string l = hvs_test::exceptionMessage([] {
    hvs::fitEllipseFeatures({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}});
  });
  EXPECT_EQ(l.rfind("hvs::fitEllipseFeatures: the conic is ", 0), 0u) << l;
  // The camera in the circle's plane: its image is a segment, not an ellipse.
  const std::string p = hvs_test::exceptionMessage([] {
    hvs::circleImageFeatures({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 0.05);
  });
  EXPECT_EQ(p.rfind("hvs::circleImageFeatures: the conic is", 0), 0u) << p;
}

} // namespace
