// Numerical interaction matrices and Hessians of any feature (numerical_features.h) against independent
// references: the analytic point matrices and Hessians of point_features.h, ViSP's analytic interaction
// matrices (vpFeaturePoint, vpFeatureEllipse, vpFeatureLine), a Taylor prediction of the true motion, and the
// derivative of the numerical L itself. Then the laws on ellipse features, and the centered-circle singularity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpLine.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeatureLine.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/point_features.h>

#include "property_count.h"

namespace {

using hvs_test::propertyCount;

vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg = 0, double ry_deg = 0, double rz_deg = 0)
{
  return vpHomogeneousMatrix(vpTranslationVector(tx, ty, tz),
                             vpThetaUVector(vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg)));
}

// A random pose looking at the origin of the object frame from 0.3 to 1.5 m, tilted by up to 30 deg.
vpHomogeneousMatrix randomPose(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> t(-0.1, 0.1), z(0.3, 1.5), r(-30, 30);
  return pose(t(rng), t(rng), z(rng), r(rng), r(rng), r(rng));
}

// Largest entry-wise error, each entry relative to max(|A_ij|, scale): the "natural" size of an entry.
double relErr(const vpMatrix &num, const vpMatrix &ref, double scale)
{
  double worst = 0;
  for (unsigned int i = 0; i < ref.getRows(); ++i)
    for (unsigned int j = 0; j < ref.getCols(); ++j)
      worst = std::max(worst, std::fabs(num[i][j] - ref[i][j]) / std::max(std::fabs(ref[i][j]), scale));
  return worst;
}

// Natural scale of the entries of a point's L and H, in the units of the default probing twist (1 m/s, 1 rad/s):
// translations act through 1/Z, so entries are of size (1 + 1/Z)^2 for H and 1 + 1/Z for L.
double pointScale(double Z, int order)
{
  return std::pow(1.0 + 1.0 / Z, order);
}

// One point's error of the numerical L (order 1) or of both Hessians (order 2) at step h.
double pointError(const vpPoint &P, const vpHomogeneousMatrix &cMo, double h, int order)
{
  hvs::DifferentiationOptions o;
  o.jacobian_step = o.hessian_step = h;
  const hvs::FeatureDerivatives d = hvs::differentiateFeatures(hvs::pointFeatures({P}), cMo, o);
  vpPoint Q = P;
  Q.track(cMo);
  const double x = Q.get_x(), y = Q.get_y(), Z = Q.get_Z();
  if (order == 1)
    return relErr(d.L, hvs::pointInteractionMatrix(x, y, Z), pointScale(Z, 1));
  return std::max(relErr(d.H[0], hvs::pointHessianX(x, y, Z), pointScale(Z, 2)),
                  relErr(d.H[1], hvs::pointHessianY(x, y, Z), pointScale(Z, 2)));
}

constexpr double kTolH = 1e-7; // relative tolerance on the Hessians (as test_hessians.cpp)
constexpr double kTolL = 1e-9; // and on the interaction matrices

// The steps are chosen, not guessed: the error of the Hessians falls as h^4 (truncation) until rounding, which
// grows as 1/h^2, takes over; that of L as h^4 then 1/h. kJacobianStep and kHessianStep sit at the bottoms.
TEST(NumericalFeatures, StepIsAtTheErrorMinimum)
{
  const std::vector<double> steps = {1e-1, 5e-2, 2e-2, 1e-2, 5e-3, 2e-3, 1e-3, 5e-4,
                                     2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6};
  const std::vector<std::pair<vpPoint, vpHomogeneousMatrix>> cases = {
      {vpPoint(0.05, -0.03, 0.0), pose(0.01, 0.02, 0.5, 5, -10, 20)},
      {vpPoint(-0.2, 0.1, 0.05), pose(0.0, 0.0, 0.3, -20, 15, 0)},
      {vpPoint(0.0, 0.0, 0.0), pose(0.0, 0.0, 2.0)}};
  for (int order : {1, 2}) {
    std::vector<double> err(steps.size(), 0.0);
    for (std::size_t k = 0; k < steps.size(); ++k)
      for (const auto &c : cases)
        err[k] = std::max(err[k], pointError(c.first, c.second, steps[k], order));
    const std::size_t best = static_cast<std::size_t>(std::min_element(err.begin(), err.end()) - err.begin());
    const std::size_t chosen = static_cast<std::size_t>(
        std::find(steps.begin(), steps.end(), order == 1 ? hvs::kJacobianStep : hvs::kHessianStep) - steps.begin());
    ASSERT_LT(chosen, steps.size());
    std::cout << (order == 1 ? "L" : "H") << ": error against the step:";
    for (std::size_t k = 0; k < steps.size(); ++k)
      std::cout << (k % 4 ? "" : "\n  ") << " h=" << steps[k] << ": " << err[k];
    std::cout << std::endl;
    // Truncation: from 1e-1 to 1e-2 the error falls by far more than the 100x of a second-order stencil.
    EXPECT_GT(err[0] / err[3], 1e3) << "order " << order;
    // Rounding: the smallest step is much worse than the best one.
    EXPECT_GT(err.back() / err[best], 10.0) << "order " << order;
    // The chosen step is within a factor 5 of the best one and 10x under the tolerance.
    EXPECT_LT(err[chosen], 5.0 * err[best]) << "order " << order << ", best at h = " << steps[best];
    EXPECT_LT(err[chosen], (order == 1 ? kTolL : kTolH) / 10.0) << "order " << order;
  }
}

// Points: L against point_features.h and ViSP's vpFeaturePoint::interaction(); H against the analytic Hessians.
TEST(NumericalFeatures, PointsMatchTheAnalyticMatricesAndHessians)
{
  std::mt19937 rng(81);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const int count = propertyCount(200);
  double worstL = 0, worstH = 0;
  for (int n = 0; n < count; ++n) {
    const vpHomogeneousMatrix cMo = randomPose(rng);
    const vpPoint P(u(rng), u(rng), u(rng) / 3);
    vpPoint Q = P;
    Q.track(cMo);
    if (Q.get_Z() < 0.1)
      continue;
    vpFeaturePoint fp;
    vpFeatureBuilder::create(fp, Q);
    const hvs::FeatureDerivatives d = hvs::differentiateFeatures(hvs::pointFeatures({P}), cMo);
    EXPECT_NEAR(d.s[0], fp.get_x(), 1e-15);
    EXPECT_NEAR(d.s[1], fp.get_y(), 1e-15);
    const double eL =
        std::max(relErr(d.L, fp.interaction(), pointScale(Q.get_Z(), 1)),
                 relErr(d.L, hvs::pointInteractionMatrix(Q.get_x(), Q.get_y(), Q.get_Z()), pointScale(Q.get_Z(), 1)));
    const double eH = pointError(P, cMo, hvs::kHessianStep, 2);
    EXPECT_LT(eL, kTolL) << "point " << n;
    EXPECT_LT(eH, kTolH) << "point " << n;
    worstL = std::max(worstL, eL);
    worstH = std::max(worstH, eH);
  }
  std::cout << "points: worst relative error of L " << worstL << ", of H " << worstH << std::endl;
}

// A circle of radius R in the plane Z = 0 of the object frame, centred at the origin.
vpCircle circle(double R = 0.05)
{
  vpCircle c;
  c.setWorldCoordinates(0, 0, 1, 0, 0, 0, R);
  return c;
}

// ViSP's analytic interaction matrix of the ellipse of the circle at cMo: vpFeatureBuilder sets the plane
// parameters A, B, C (1/Z = A x + B y + C) from the circle in the camera frame.
vpMatrix vispEllipseInteraction(const vpCircle &c0, const vpHomogeneousMatrix &cMo, vpColVector *s = nullptr)
{
  vpCircle c = c0;
  c.track(cMo);
  vpFeatureEllipse e;
  vpFeatureBuilder::create(e, c);
  if (s)
    *s = e.get_s();
  return e.interaction();
}

TEST(NumericalFeatures, EllipseMatchesViSPsInteractionMatrix)
{
  std::mt19937 rng(82);
  std::uniform_real_distribution<double> r(0.02, 0.1);
  const int count = propertyCount(200);
  double worst = 0, worstRow = 0, worstS = 0;
  for (int n = 0; n < count; ++n) {
    const vpCircle c = circle(r(rng));
    const vpHomogeneousMatrix cMo = randomPose(rng);
    vpColVector s;
    const vpMatrix Lv = vispEllipseInteraction(c, cMo, &s);
    const hvs::FeatureDerivatives d = hvs::differentiateFeatures(hvs::circleFeatures(c), cMo);
    ASSERT_EQ(d.s.getRows(), 5u);
    // hvs::circleFeatures() is the closed-form conic (circleImageFeatures()), ViSP's the angle-and-axes form of
    // vpCircle::projection(): the same values up to rounding, relative to the image size (xc, yc ~ 0.1, moments
    // ~ 1e-4 to 1e-3 here).
    for (unsigned int i = 0; i < 5; ++i) {
      const double ref = i < 2 ? 1.0 : std::fabs(s[2]) + std::fabs(s[4]);
      worstS = std::max(worstS, std::fabs(d.s[i] - s[i]) / ref);
      EXPECT_LE(std::fabs(d.s[i] - s[i]), 1e-11 * ref) << "state " << n << " s[" << i << "]"; // measured 7e-13
    }
    // Relative to the largest entry of L, the scale at which singular values and ranks are judged. (Relative to
    // each row's largest entry the worst error is 2e-9: the moment rows are ~1e-4 of the matrix at these sizes
    // and vpCircle::projection() rounds in absolute terms, ~1e-16 on O(1) intermediates, i.e. ~3e-13 in L.)
    const double scale = Lv.getMaxValue() > -Lv.getMinValue() ? Lv.getMaxValue() : -Lv.getMinValue();
    for (unsigned int i = 0; i < 5; ++i) {
      double rowMax = 0;
      for (unsigned int j = 0; j < 6; ++j)
        rowMax = std::max(rowMax, std::fabs(Lv[i][j]));
      for (unsigned int j = 0; j < 6; ++j) {
        const double err = std::fabs(d.L[i][j] - Lv[i][j]);
        worst = std::max(worst, err / scale);
        worstRow = std::max(worstRow, err / rowMax);
        EXPECT_LT(err / scale, kTolL) << "state " << n << " L(" << i << "," << j << "): numerical " << d.L[i][j]
                                      << ", ViSP " << Lv[i][j];
      }
    }
  }
  std::cout << "ellipse: worst error of s against ViSP's, relative " << worstS << "; of L relative to its largest "
            << "entry " << worst << ", to its row's largest entry " << worstRow << std::endl;
}

// A line: the intersection of two planes of the object frame, here the line X = a, Z = b turned about Z by phi.
vpLine line(double a, double phi)
{
  vpLine l;
  const double c = std::cos(phi), s = std::sin(phi);
  // Plane 1: c X + s Y - a = 0 (contains the line), plane 2: Z = 0.
  l.setWorldCoordinates(c, s, 0, -a, 0, 0, 1, 0);
  return l;
}

vpMatrix vispLineInteraction(const vpLine &l0, const vpHomogeneousMatrix &cMo, vpColVector *s = nullptr)
{
  vpLine l = l0;
  l.track(cMo);
  vpFeatureLine f;
  vpFeatureBuilder::create(f, l);
  if (s)
    *s = f.get_s();
  return f.interaction();
}

TEST(NumericalFeatures, LineMatchesViSPsInteractionMatrixAcrossTheAngleWrap)
{
  std::mt19937 rng(83);
  std::uniform_real_distribution<double> a(-0.1, 0.1), phi(-M_PI, M_PI);
  const int count = propertyCount(200);
  double worst = 0;
  int nearWrap = 0;
  for (int n = 0; n < count; ++n) {
    // Every fourth line has theta within 1e-4 rad of pi, where atan2 jumps to -pi inside the stencil.
    const vpHomogeneousMatrix cMo = n % 4 ? randomPose(rng) : pose(0, 0, 0.6);
    const vpLine l = n % 4 ? line(a(rng), phi(rng)) : line(0.05, M_PI - 1e-4 * (n % 8 ? 1 : -1));
    vpColVector s;
    const vpMatrix Lv = vispLineInteraction(l, cMo, &s);
    const hvs::FeatureDerivatives d = hvs::differentiateFeatures(hvs::lineFeatures(l), cMo, hvs::lineOptions());
    nearWrap += std::fabs(std::fabs(s[1]) - M_PI) < 1e-3;
    const double e = relErr(d.L, Lv, 1.0);
    worst = std::max(worst, e);
    EXPECT_LT(e, kTolL) << "line " << n << " theta " << s[1] << "\nnumerical\n" << d.L << "\nViSP\n" << Lv;
  }
  EXPECT_GE(nearWrap, count / 4);
  std::cout << "line: worst relative error of L " << worst << " (" << nearWrap << " lines at theta ~ pi)" << std::endl;
  // Without the angle declared, the 2 pi jump inside the stencil ruins the theta row: the option matters.
  const vpLine l = line(0.05, M_PI - 1e-4);
  const hvs::FeatureDerivatives bad = hvs::differentiateFeatures(hvs::lineFeatures(l), pose(0, 0, 0.6));
  EXPECT_GT(relErr(bad.L, vispLineInteraction(l, pose(0, 0, 0.6)), 1.0), 1.0);
}

// The ellipse Hessians have no analytic reference; two independent checks. (1) The second-order Taylor
// expansion of the true motion, s(t) = s + t L v + t^2/2 v^T H v + O(t^3): the remainder divided by t^3 stays
// bounded as t falls (it would grow as 1/t with a wrong H). (2) The Hessian is the derivative of L along the
// motion: (L(t) v - L(-t) v) / 2t -> [v^T H_i v]_i, from numerical L at the moved poses (no polarization).
TEST(NumericalFeatures, EllipseHessiansPredictTheTrueMotionAndDifferentiateL)
{
  std::mt19937 rng(84);
  std::normal_distribution<double> g;
  const vpCircle c = circle(0.05);
  const int count = propertyCount(30);
  for (int n = 0; n < count; ++n) {
    const vpHomogeneousMatrix cMo = randomPose(rng);
    vpColVector v(6);
    for (unsigned int j = 0; j < 6; ++j)
      v[j] = g(rng) * (j < 3 ? 0.1 : 0.3);
    const hvs::FeatureFunction f = hvs::circleFeatures(c);
    const hvs::FeatureDerivatives d = hvs::differentiateFeatures(f, cMo);
    // (1) Taylor remainder over t^3 at t and t/4.
    auto remainder = [&](double t) {
      const vpColVector st = f(hvs::moveCamera(cMo, v, t));
      vpColVector r = st - d.s - t * (d.L * v);
      for (unsigned int i = 0; i < 5; ++i)
        r[i] -= 0.5 * t * t * (v.t() * d.H[i] * v);
      return r.frobeniusNorm();
    };
    const double r1 = remainder(0.02) / std::pow(0.02, 3), r2 = remainder(0.005) / std::pow(0.005, 3);
    EXPECT_LT(r2, 2.0 * r1 + 1e-6) << "pose " << n << ": remainder/t^3 " << r1 << " at 0.02, " << r2 << " at 0.005";
    // Without the second-order term the remainder is O(t^2): over t^3 it grows 4x from 0.02 to 0.005.
    // (2) Derivative of L along v.
    const double tau = 1e-3;
    const vpMatrix Lp = hvs::differentiateFeatures(f, hvs::moveCamera(cMo, v, tau)).L,
                   Lm = hvs::differentiateFeatures(f, hvs::moveCamera(cMo, v, -tau)).L;
    const vpColVector dLv = (Lp * v - Lm * v) / (2 * tau);
    double scale = 0;
    for (unsigned int i = 0; i < 5; ++i)
      scale = std::max(scale, std::fabs(v.t() * d.H[i] * v));
    for (unsigned int i = 0; i < 5; ++i)
      EXPECT_NEAR(dLv[i], v.t() * d.H[i] * v, 1e-5 * scale) << "pose " << n << " feature " << i;
  }
}

// The laws take such features unchanged: ellipse features (k = 5) at a current and a desired pose.
TEST(NumericalFeatures, EveryLawRunsOnEllipseFeatures)
{
  const vpCircle c = circle(0.05);
  const hvs::FeatureFunction f = hvs::circleFeatures(c);
  const hvs::ServoState st = hvs::servoState(hvs::differentiateFeatures(f, pose(0.02, -0.01, 0.55, 5, -3, 10)),
                                             hvs::differentiateFeatures(f, pose(0.01, 0.01, 0.5, 2, 2, 0)));
  for (const std::string &name : hvs::lawNames()) {
    const hvs::LawResult r = hvs::makeLaw(name)->compute(st);
    ASSERT_EQ(r.v.size(), 6u) << name;
    for (unsigned int i = 0; i < 6; ++i)
      EXPECT_TRUE(std::isfinite(r.v[i])) << name;
    // 5 features: rank <= 5, except for the 6 x 6 matrices of N (L^T L + sum H_i e_i) and LM (L^T L + mu diag).
    EXPECT_LE(r.rank, name == "N" || name == "LM" ? 6u : 5u) << name;
    std::cout << name << ": rank " << r.rank << ", |v| = " << r.v.frobeniusNorm() << std::endl;
  }
}

// On image points the numerical route and the analytic one give the same twist for every law: the paper's
// triangle near its singular goal, L and H numerical versus point_features.h.
TEST(NumericalFeatures, EveryLawGivesTheSameTwistOnNumericalAndAnalyticPointFeatures)
{
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  const vpHomogeneousMatrix cMo = pose(0.0022, 0.001, 0.501, 0.8, 0.4, 0.6), cdMo = pose(0, 0, 0.5);
  const hvs::FeatureFunction f = hvs::pointFeatures(pts);
  const hvs::ServoState num = hvs::servoState(hvs::differentiateFeatures(f, cMo), hvs::differentiateFeatures(f, cdMo));
  auto analytic = [&](const vpHomogeneousMatrix &M) {
    std::vector<vpFeaturePoint> fp(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      vpPoint P = pts[i];
      P.track(M);
      vpFeatureBuilder::create(fp[i], P);
    }
    return hvs::stackPointFeatures(fp);
  };
  // One stack type for both routes: servoState() takes the analytic stacks as it takes the numerical ones.
  const hvs::ServoState ana = hvs::servoState(analytic(cMo), analytic(cdMo));
  for (const std::string &name : hvs::lawNames()) {
    const hvs::LawResult a = hvs::makeLaw(name)->compute(ana), n = hvs::makeLaw(name)->compute(num);
    EXPECT_EQ(a.rank, n.rank) << name;
    // |L_num - L| ~ 1e-11 relative; through (pseudo-)inverses of condition <= 1e4 (threshold) that is <= 1e-7.
    EXPECT_LE((a.v - n.v).frobeniusNorm(), 1e-6 * a.v.frobeniusNorm()) << name;
  }
}

// ---------------------------------------------------------------------------------------------
// The centered-circle singularity (the paper's conclusion): a circle seen parallel and centred gives an
// interaction matrix of rank 3 (ViSP's analytic one and the numerical one agree); off-centre or tilted, rank 5.

vpColVector singularValues(vpMatrix A)
{
  vpColVector w;
  vpMatrix V;
  A.svd(w, V);
  std::sort(w.data, w.data + w.size(), [](double a, double b) { return a > b; });
  return w;
}

unsigned int rankOf(const vpColVector &sv, double threshold)
{
  unsigned int r = 0;
  for (unsigned int i = 0; i < sv.size(); ++i)
    r += sv[i] > threshold * sv[0];
  return r;
}

TEST(CenteredCircle, InteractionMatrixHasRankThreeOnlyWhenParallelAndCentred)
{
  const vpCircle c = circle(0.05);
  struct Case {
    std::string what;
    vpHomogeneousMatrix cMo;
    unsigned int rank;
  };
  const std::vector<Case> cases = {
      {"parallel, centred, 0.5 m", pose(0, 0, 0.5), 3},
      {"parallel, centred, 0.8 m, turned 30 deg about the axis", pose(0, 0, 0.8, 0, 0, 30), 3},
      {"parallel, 2 cm off centre", pose(0.02, 0, 0.5), 5},
      {"centred, tilted 10 deg", pose(0, 0, 0.5, 10, 0, 0), 5},
      {"5 mm off centre", pose(0.005, 0, 0.5), 5}};
  for (const Case &k : cases) {
    const vpMatrix Lv = vispEllipseInteraction(c, k.cMo);
    const vpMatrix Ln = hvs::differentiateFeatures(hvs::circleFeatures(c), k.cMo).L;
    const vpColVector sv = singularValues(Lv), svn = singularValues(Ln);
    std::cout << k.what << ":\n  sv(ViSP)      = " << sv.t() << "\n  sv(numerical) = " << svn.t() << std::endl;
    // Rank under a threshold far above the numerical errors (1e-9 relative) and far below the smallest
    // structural singular value (sigma5/sigma1 = 1e-5 at 5 mm off centre, growing linearly with the offset).
    EXPECT_EQ(rankOf(sv, 1e-6), k.rank) << k.what;
    EXPECT_EQ(rankOf(svn, 1e-6), k.rank) << k.what;
    for (unsigned int i = 0; i < 5; ++i)
      EXPECT_NEAR(svn[i], sv[i], 1e-8 * sv[0]) << k.what << " sigma " << i + 1;
    if (k.rank == 3) {
      EXPECT_LE(sv[3], 1e-12 * sv[0]) << k.what; // exactly singular in ViSP's analytic matrix
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Error paths.

TEST(NumericalFeatures, BadInputIsNamed)
{
  const hvs::FeatureFunction f = hvs::circleFeatures(circle());
  auto expectThrow = [](const std::function<void()> &fn, const std::string &part) {
    try {
      fn();
      ADD_FAILURE() << "no exception; expected '" << part << "'";
    } catch (const hvs::Exception &e) {
      EXPECT_NE(e.getStringMessage().find(part), std::string::npos) << e.getStringMessage();
    }
  };
  hvs::DifferentiationOptions o;
  o.hessian_step = 0;
  expectThrow([&] { hvs::differentiateFeatures(f, pose(0, 0, 0.5), o); },
              "hessian_step must be finite and > 0, got hessian_step = 0");
  o = {};
  o.jacobian_step = -1;
  expectThrow([&] { hvs::differentiateFeatures(f, pose(0, 0, 0.5), o); }, "got jacobian_step = -1");
  o = {};
  o.twist_scale[4] = -1;
  expectThrow([&] { hvs::differentiateFeatures(f, pose(0, 0, 0.5), o); }, "twist_scale[4] must be finite and > 0");
  o = {};
  o.angles = {5};
  expectThrow([&] { hvs::differentiateFeatures(f, pose(0, 0, 0.5), o); }, "angle index 5 is out of range (k = 5)");
  expectThrow([&] { hvs::differentiateFeatures(hvs::FeatureFunction(), pose(0, 0, 0.5)); }, "empty");
  expectThrow(
      [&] { hvs::differentiateFeatures([](const vpHomogeneousMatrix &) { return vpColVector(); }, pose(0, 0, 0.5)); },
      "k = 0");
  expectThrow([&] { hvs::differentiateFeatures(hvs::pointFeatures({vpPoint(0, 0, 0)}), pose(0, 0, -0.5)); },
              "point 0 has Z = -0.5 <= 0");
  expectThrow([&] { hvs::moveCamera(pose(0, 0, 1), vpColVector(5), 1.0); }, "the twist has 5 rows, expected 6");
  int calls = 0;
  expectThrow(
      [&] {
        hvs::differentiateFeatures([&](const vpHomogeneousMatrix &) { return vpColVector(++calls > 1 ? 3 : 2); },
                                   pose(0, 0, 0.5));
      },
      "returned 3 values after a motion, 2 at cMo");
}

} // namespace
