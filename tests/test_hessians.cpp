// The analytic Hessians H_x and H_y against second derivatives of the exact motion of a 3-D point
// under a constant camera twist (ViSP's exponential map), and the paper's claims about them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <halleyvs/point_features.h>

#include "num_diff.h"

namespace {

// Step of the numerical reference, chosen by StepIsAtTheErrorMinimum below.
constexpr double kStep = 1e-3;
// Relative tolerance of the comparison (the issue asks for ~1e-7).
constexpr double kTol = 1e-7;

int propertyCount(int fallback)
{
  const char *env = std::getenv("HVS_PROPERTY_COUNT");
  return env ? std::max(1, std::atoi(env)) : fallback;
}

vpColVector pointFromImage(double x, double y, double Z)
{
  vpColVector P(3);
  P[0] = x * Z;
  P[1] = y * Z;
  P[2] = Z;
  return P;
}

// Translations scaled by Z so that every twist component moves the image by a comparable amount.
std::array<double, 6> twistScale(double Z)
{
  return {Z, Z, Z, 1.0, 1.0, 1.0};
}

// Largest entry-wise error, each entry relative to max(|H_ij|, natural scale D_i D_j), D = (1/Z x3, 1 x3).
double relativeError(const vpMatrix &numeric, const vpMatrix &analytic, double Z)
{
  double worst = 0.0;
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j) {
      const double natural = (i < 3 ? 1.0 / Z : 1.0) * (j < 3 ? 1.0 / Z : 1.0);
      const double ref = std::max(std::fabs(analytic[i][j]), natural);
      worst = std::max(worst, std::fabs(numeric[i][j] - analytic[i][j]) / ref);
    }
  return worst;
}

double hessianError(double x, double y, double Z, int which, double h)
{
  const vpMatrix Ha = which == 0 ? hvs::pointHessianX(x, y, Z) : hvs::pointHessianY(x, y, Z);
  const vpMatrix Hn = hvs_test::numericalHessian(pointFromImage(x, y, Z), which, h, twistScale(Z));
  return relativeError(Hn, Ha, Z);
}

TEST(Hessians, AreSymmetric)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uxy(-1.5, 1.5), uZ(0.05, 10.0);
  for (int n = 0; n < 1000; ++n) {
    const double x = uxy(rng), y = uxy(rng), Z = uZ(rng);
    for (const vpMatrix &H : {hvs::pointHessianX(x, y, Z), hvs::pointHessianY(x, y, Z)})
      for (unsigned int i = 0; i < 6; ++i)
        for (unsigned int j = 0; j < 6; ++j)
          ASSERT_EQ(H[i][j], H[j][i]);
  }
}

// The step of the numerical reference is chosen, not guessed: the error falls as h^4 (truncation of
// the fourth-order stencil) until rounding, which grows as 1/h^2, takes over. kStep must sit at the
// bottom of that V, and the bottom must be far below the tolerance.
TEST(Hessians, StepIsAtTheErrorMinimum)
{
  const std::vector<double> steps = {1e-1, 5e-2, 2e-2, 1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5};
  const std::vector<std::array<double, 3>> points = {{0.3, -0.2, 0.5}, {-0.8, 0.6, 2.0}, {0.05, 0.9, 0.3}};
  std::vector<double> err(steps.size(), 0.0);
  for (size_t k = 0; k < steps.size(); ++k)
    for (const auto &p : points)
      for (int which = 0; which < 2; ++which)
        err[k] = std::max(err[k], hessianError(p[0], p[1], p[2], which, steps[k]));
  const size_t best = static_cast<size_t>(std::min_element(err.begin(), err.end()) - err.begin());
  const size_t chosen = static_cast<size_t>(std::find(steps.begin(), steps.end(), kStep) - steps.begin());
  ASSERT_LT(chosen, steps.size());
  // Truncation regime: from 1e-1 to 1e-2 the error falls by far more than the 100x of a second-order error.
  EXPECT_GT(err[0] / err[3], 1e3) << "err(1e-1) = " << err[0] << ", err(1e-2) = " << err[3];
  // Rounding regime: the smallest step is much worse than the best one.
  EXPECT_GT(err.back() / err[best], 10.0) << "err(2e-5) = " << err.back() << ", best = " << err[best];
  // The chosen step is within a factor 5 of the best one, and 10x under the tolerance.
  EXPECT_LT(err[chosen], 5.0 * err[best])
      << "err(kStep) = " << err[chosen] << ", best = " << err[best] << " at h = " << steps[best];
  EXPECT_LT(err[chosen], kTol / 10.0);
}

TEST(Hessians, MatchSecondDerivativesOfTheTrueMotionAtRandomPoints)
{
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> uxy(-1.0, 1.0), uZ(0.1, 5.0);
  const int count = propertyCount(2000);
  double worst = 0.0;
  for (int n = 0; n < count; ++n) {
    const double x = uxy(rng), y = uxy(rng), Z = uZ(rng);
    for (int which = 0; which < 2; ++which) {
      const double e = hessianError(x, y, Z, which, kStep);
      worst = std::max(worst, e);
      ASSERT_LT(e, kTol) << (which ? "H_y" : "H_x") << " at x = " << x << ", y = " << y << ", Z = " << Z;
    }
  }
  std::ostringstream os;
  os << std::scientific << worst;
  RecordProperty("worst_relative_error", os.str());
}

// Exactly at and around the degenerate point x = y = 0 (the principal point, where the paper's
// desired configuration puts one point), where most entries vanish.
TEST(Hessians, MatchAtAndNearThePrincipalPoint)
{
  const std::vector<std::array<double, 2>> xy = {{0.0, 0.0}, {1e-9, 0.0}, {0.0, -1e-9}, {1e-6, 1e-6}, {-1e-4, 2e-4}};
  for (const auto &p : xy)
    for (double Z : {0.1, 0.5, 1.0, 3.0})
      for (int which = 0; which < 2; ++which)
        EXPECT_LT(hessianError(p[0], p[1], Z, which, kStep), kTol)
            << (which ? "H_y" : "H_x") << " at x = " << p[0] << ", y = " << p[1] << ", Z = " << Z;
}

// The definition (eq. 17) itself with v' = 0: for random points and random twists, d2s/dt2 = v^T H v.
TEST(Hessians, QuadraticFormIsTheSecondDerivativeForRandomTwists)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uxy(-1.0, 1.0), uZ(0.1, 5.0), uv(-1.0, 1.0);
  const int count = propertyCount(2000);
  for (int n = 0; n < count; ++n) {
    const double x = uxy(rng), y = uxy(rng), Z = uZ(rng);
    vpColVector v(6);
    for (unsigned int k = 0; k < 6; ++k)
      v[k] = uv(rng) * (k < 3 ? Z : 1.0);
    for (int which = 0; which < 2; ++which) {
      const vpMatrix H = which == 0 ? hvs::pointHessianX(x, y, Z) : hvs::pointHessianY(x, y, Z);
      const double analytic = vpColVector::dotProd(v, H * v);
      const double numeric = hvs_test::secondDerivative(pointFromImage(x, y, Z), v, which, kStep);
      const double scale = std::max(1.0, std::fabs(analytic)) * vpColVector::dotProd(v, v);
      ASSERT_NEAR(numeric, analytic, kTol * scale) << "x = " << x << ", y = " << y << ", Z = " << Z;
    }
  }
}

// --- The paper's printed text (Section IV) against what the tests above prove -------------------

// The paper prints H_x(3,5) = -(1 - 4x^2)/(2Z); its own expansion of d2x/dt2 has -(1 + 4x^2)/Z v_z w_y,
// i.e. H_x(3,5) = -(1 + 4x^2)/(2Z). The true motion decides: the printed entry is a typo.
TEST(PaperNotes, PrintedHx35IsATypo)
{
  const double x = 0.4, y = -0.3, Z = 0.8;
  const vpMatrix Hn = hvs_test::numericalHessian(pointFromImage(x, y, Z), 0, kStep, twistScale(Z));
  const double printed = -(1.0 - 4.0 * x * x) / (2.0 * Z);
  const double proven = -(1.0 + 4.0 * x * x) / (2.0 * Z);
  EXPECT_NEAR(Hn[2][4], proven, 1e-8);
  EXPECT_GT(std::fabs(Hn[2][4] - printed), 0.5);
  EXPECT_DOUBLE_EQ(hvs::pointHessianX(x, y, Z)[2][4], proven);
}

double leadingMinor(const vpMatrix &H, unsigned int k)
{
  if (k == 0)
    return 1.0;
  Eigen::MatrixXd sub(k, k);
  for (unsigned int i = 0; i < k; ++i)
    for (unsigned int j = 0; j < k; ++j)
      sub(i, j) = H[i][j];
  return sub.fullPivLu().determinant();
}

// The determinants of the leading principal minors, computed by LU from the proven matrices, against
// closed forms: M_x = (0, 0, 0, x^2/(4Z^6), x^3(1+x^2)/(8Z^6), 0), M_y = (0, 0, 0, 0, y^3(1+y^2)/(8Z^6), 0).
// The paper prints x^3(1+x^2)/Z^6 and y^3(1+y^2)/Z^6 for the fifth: 8 times too large.
TEST(PaperNotes, LeadingPrincipalMinors)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uxy(-1.0, 1.0), uZ(0.3, 2.0);
  for (int n = 0; n < 500; ++n) {
    const double x = uxy(rng), y = uxy(rng), Z = uZ(rng);
    const double Z6 = std::pow(Z, 6);
    const vpMatrix Hx = hvs::pointHessianX(x, y, Z), Hy = hvs::pointHessianY(x, y, Z);
    const double Mx[6] = {0, 0, 0, x * x / (4 * Z6), x * x * x * (1 + x * x) / (8 * Z6), 0};
    const double My[6] = {0, 0, 0, 0, y * y * y * (1 + y * y) / (8 * Z6), 0};
    for (unsigned int k = 1; k <= 6; ++k) {
      const double scale = 1e-10 * std::max(1.0, 1.0 / Z6);
      ASSERT_NEAR(leadingMinor(Hx, k), Mx[k - 1], scale) << "M_x[" << k << "] at x = " << x << ", Z = " << Z;
      ASSERT_NEAR(leadingMinor(Hy, k), My[k - 1], scale) << "M_y[" << k << "] at y = " << y << ", Z = " << Z;
    }
    if (std::fabs(x) > 0.1 && std::fabs(y) > 0.1) { // the printed fifth minors are 8 times the true ones
      EXPECT_NEAR(leadingMinor(Hx, 5) / (x * x * x * (1 + x * x) / Z6), 0.125, 1e-9);
      EXPECT_NEAR(leadingMinor(Hy, 5) / (y * y * y * (1 + y * y) / Z6), 0.125, 1e-9);
    }
  }
}

// The paper concludes that H_x and H_y are positive semi-definite iff x (resp. y) is positive. Leading
// minors cannot show semi-definiteness; the principal minor on (vx, vz) of H_x, det [0, -1/Z^2; -1/Z^2, 2x/Z^2]
// = -1/Z^4, and on (vy, vz) of H_y, are always negative: both Hessians are indefinite at every point.
TEST(PaperNotes, HessiansAreAlwaysIndefinite)
{
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uxy(-1.0, 1.0), uZ(0.1, 5.0);
  std::vector<std::array<double, 3>> points = {{0, 0, 0.5}, {0.5, 0.5, 1.0}, {1.0, 1.0, 0.2}};
  for (int n = 0; n < 1000; ++n)
    points.push_back({uxy(rng), uxy(rng), uZ(rng)});
  for (const auto &p : points) {
    for (int which = 0; which < 2; ++which) {
      const vpMatrix H = which == 0 ? hvs::pointHessianX(p[0], p[1], p[2]) : hvs::pointHessianY(p[0], p[1], p[2]);
      Eigen::Matrix<double, 6, 6> E;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          E(i, j) = H[i][j];
      const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(E).eigenvalues();
      ASSERT_LT(ev.minCoeff(), 0.0) << "at x = " << p[0] << ", y = " << p[1];
      ASSERT_GT(ev.maxCoeff(), 0.0) << "at x = " << p[0] << ", y = " << p[1];
    }
  }
}

} // namespace
