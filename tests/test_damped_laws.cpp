// The damped laws DLS, LM, KDLS, KiDLS against independent references: the undamped laws at mu = 0, a direct
// solve of their normal equations (Eigen's LDLT on L L^T + mu^2 I, L^T L + mu^2 I, L^T L + mu diag(L^T L),
// not the library's SVD), the bound |v| <= lambda |e| / (2 mu) on exactly singular states, and its tightness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/control_law.h>
#include <halleyvs/laws.h>
#include <halleyvs/point_features.h>

#include "property_count.h"

namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

using hvs_test::propertyCount;

Mat toEigen(const vpMatrix &A)
{
  Mat M(A.getRows(), A.getCols());
  for (unsigned int i = 0; i < A.getRows(); ++i)
    for (unsigned int j = 0; j < A.getCols(); ++j)
      M(i, j) = A[i][j];
  return M;
}
Vec toEigen(const vpColVector &c)
{
  Vec v(c.getRows());
  for (unsigned int i = 0; i < c.getRows(); ++i)
    v[i] = c[i];
  return v;
}
vpMatrix toVisp(const Mat &M)
{
  vpMatrix A(static_cast<unsigned int>(M.rows()), static_cast<unsigned int>(M.cols()));
  for (unsigned int i = 0; i < A.getRows(); ++i)
    for (unsigned int j = 0; j < A.getCols(); ++j)
      A[i][j] = M(i, j);
  return A;
}

vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg = 0, double ry_deg = 0, double rz_deg = 0)
{
  return vpHomogeneousMatrix(vpTranslationVector(tx, ty, tz),
                             vpThetaUVector(vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg)));
}

// The paper's triangle, then extra points for other feature counts; its singular goal.
std::vector<vpPoint> target(unsigned int n = 3)
{
  const double xyz[5][3] = {{0, 0, 0}, {0.06, 0, 0}, {0, 0.06, 0}, {0.05, 0.07, 0.01}, {-0.04, 0.03, -0.02}};
  std::vector<vpPoint> pts;
  for (unsigned int i = 0; i < n; ++i)
    pts.emplace_back(xyz[i][0], xyz[i][1], xyz[i][2]);
  return pts;
}
const vpHomogeneousMatrix kSingularGoal = pose(0, 0, 0.5);

hvs::PointFeatures features(const vpHomogeneousMatrix &cMo, unsigned int n)
{
  std::vector<vpFeaturePoint> f(n);
  std::vector<vpPoint> pts = target(n);
  for (unsigned int i = 0; i < n; ++i) {
    pts[i].track(cMo);
    vpFeatureBuilder::create(f[i], pts[i]);
  }
  return hvs::stackPointFeatures(f);
}

hvs::ServoState state(const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo, unsigned int n = 3)
{
  const hvs::PointFeatures c = features(cMo, n), d = features(cdMo, n);
  return {c.s, d.s, c.L, d.L, c.H, d.H};
}

// A random state near or far from a random goal (the paper's singular one half of the time).
hvs::ServoState randomState(std::mt19937 &rng, unsigned int n = 3)
{
  std::uniform_real_distribution<double> coin(0, 1), t(-0.05, 0.05), z(0.3, 0.8), r(-20, 20), u(-1, 1),
      logScale(std::log(1e-4), std::log(0.5));
  const vpHomogeneousMatrix cdMo =
      coin(rng) < 0.5 ? kSingularGoal : pose(t(rng), t(rng), z(rng), r(rng), r(rng), r(rng));
  const double scale = std::exp(logScale(rng));
  vpColVector v(6);
  for (unsigned int i = 0; i < 6; ++i)
    v[i] = scale * u(rng) * (i < 3 ? 0.2 : 1.0);
  return state(vpExponentialMap::direct(v, 1.0).inverse() * cdMo, cdMo, n);
}

hvs::LawParams params(double mu, double threshold = 1e-4)
{
  hvs::LawParams p;
  p.damping = mu;
  p.svd_threshold = threshold;
  return p;
}

double norm(const vpColVector &v)
{
  return v.frobeniusNorm();
}

// ---------------------------------------------------------------------------------------------
// References by normal equations (Eigen LDLT), written from the formulas of laws.h.

// A^T (A A^T + mu^2 I)^-1 b, by LDLT of the k x k matrix.
Vec dampedRowSolve(const Mat &A, const Vec &b, double mu)
{
  const Mat M = A * A.transpose() + mu * mu * Mat::Identity(A.rows(), A.rows());
  return A.transpose() * M.ldlt().solve(b);
}
// (A^T A + mu^2 I)^-1 A^T b, by LDLT of the 6 x 6 matrix: the same vector by the push-through identity.
Vec dampedColSolve(const Mat &A, const Vec &b, double mu)
{
  const Mat M = A.transpose() * A + mu * mu * Mat::Identity(6, 6);
  return M.ldlt().solve(A.transpose() * b);
}
// Condition number of the damped normal matrix, (sigma_1^2 + mu^2) / (sigma_min^2 + mu^2) <= 1 + sigma_1^2 / mu^2.
double dampedCondition(const Mat &A, double mu)
{
  const double s1 = Eigen::JacobiSVD<Mat>(A).singularValues()[0];
  return 1.0 + s1 * s1 / (mu * mu);
}

struct Ref {
  Vec v;       // the twist
  Mat A;       // the control matrix
  double cond; // condition number of the last normal matrix solved
};

Ref refDLS(const hvs::ServoState &st, const hvs::LawParams &p)
{
  const Mat L = toEigen(st.L);
  const Vec e = toEigen(st.s) - toEigen(st.s_star);
  return {-p.lambda * dampedRowSolve(L, e, p.damping), L, dampedCondition(L, p.damping)};
}

// K_mu = L - (lambda1 / 2) [w_i^T H_i]_i, with plain loops.
Mat halley(const Mat &L, const std::vector<vpMatrix> &H, const std::vector<Vec> &w, double lambda1)
{
  Mat K = L;
  for (Eigen::Index i = 0; i < L.rows(); ++i)
    for (int j = 0; j < 6; ++j) {
      double acc = 0;
      for (int m = 0; m < 6; ++m)
        acc += w[static_cast<std::size_t>(i)][m] *
               H[static_cast<std::size_t>(i)][static_cast<unsigned int>(m)][static_cast<unsigned int>(j)];
      K(i, j) -= 0.5 * lambda1 * acc;
    }
  return K;
}

Ref refKDLS(const hvs::ServoState &st, const hvs::LawParams &p)
{
  const Mat L = toEigen(st.L);
  const Vec e = toEigen(st.s) - toEigen(st.s_star);
  const Vec w = dampedRowSolve(L, e, p.damping);
  const Mat K = halley(L, st.H, std::vector<Vec>(static_cast<std::size_t>(L.rows()), w), p.lambda1);
  return {-p.lambda * dampedColSolve(K, e, p.damping), K,
          std::max(dampedCondition(L, p.damping), dampedCondition(K, p.damping))};
}

Ref refKiDLS(const hvs::ServoState &st, const hvs::LawParams &p)
{
  const Mat L = toEigen(st.L);
  const Vec e = toEigen(st.s) - toEigen(st.s_star);
  std::vector<Vec> w;
  for (Eigen::Index i = 0; i < L.rows(); ++i)
    w.push_back(L.row(i).transpose() * (e[i] / (L.row(i).squaredNorm() + p.damping * p.damping)));
  const Mat K = halley(L, st.H, w, p.lambda1);
  return {-p.lambda * dampedRowSolve(K, e, p.damping), K, dampedCondition(K, p.damping)};
}

Ref refLM(const hvs::ServoState &st, const hvs::LawParams &p)
{
  const Mat L = toEigen(st.L);
  const Vec e = toEigen(st.s) - toEigen(st.s_star);
  Mat A = L.transpose() * L;
  A.diagonal() *= 1.0 + p.damping;
  const Eigen::JacobiSVD<Mat> svd(A);
  const double cond = svd.singularValues()[0] / svd.singularValues()[5];
  return {-p.lambda * A.ldlt().solve(L.transpose() * e), A, cond};
}

// |v - v_ref| <= tol: the backward error of a Cholesky-type solve is c eps cond (Higham, ch. 10); c = 100.
void expectMatches(const hvs::LawResult &r, const Ref &ref, const std::string &what)
{
  const double scale = ref.v.norm();
  const double tol = 100 * 2.2e-16 * ref.cond * scale + 1e-300;
  EXPECT_LE((toEigen(r.v) - ref.v).norm(), tol) << what << ", cond " << ref.cond;
  EXPECT_LE((toEigen(r.control_matrix) - ref.A).norm(), std::max(1e-14, 100 * 2.2e-16 * ref.cond) * ref.A.norm())
      << what;
}

// ---------------------------------------------------------------------------------------------
// mu = 0 undamps.

TEST(DampedLaws, AtMuZeroAndFullRankTheyAreTheUndampedLaws)
{
  std::mt19937 rng(71);
  const int count = propertyCount(300);
  int checked = 0;
  for (int n = 0; n < count; ++n) {
    const hvs::ServoState st = randomState(rng, n % 3 ? 3 : 4);
    const hvs::LawResult c = hvs::LawC().compute(st);
    if (c.rank < 6)
      continue; // full rank only: the paper's goal and its neighbours are rank 5 under the threshold
    ++checked;
    const hvs::LawParams p0 = params(0.0);
    const std::pair<const char *, const char *> pairs[] = {{"DLS", "C"}, {"KDLS", "K"}, {"KiDLS", "Ki"}};
    for (const auto &[damped, plain] : pairs) {
      const hvs::LawResult a = hvs::makeLaw(damped, p0)->compute(st), b = hvs::makeLaw(plain, p0)->compute(st);
      EXPECT_LE(norm(a.v - b.v), 1e-14 * norm(b.v)) << damped << " state " << n;
      EXPECT_EQ(a.rank, b.rank) << damped;
      EXPECT_LE((a.control_matrix - b.control_matrix).frobeniusNorm(), 1e-14 * b.control_matrix.frobeniusNorm())
          << damped;
    }
  }
  std::cout << checked << " of " << count << " random states have rank 6" << std::endl;
  EXPECT_GE(checked, count / 4);
}

// The damped path itself, not only its mu = 0 branch: each gain sigma / (sigma^2 + mu^2) differs from 1 / sigma
// by the factor mu^2 / (sigma^2 + mu^2), so |v_DLS - v_C| <= (mu / sigma_6)^2 |v_C| at full rank.
TEST(DampedLaws, DLSTendsToCAsMuSquared)
{
  std::mt19937 rng(72);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    const hvs::ServoState st = randomState(rng);
    const hvs::LawResult c = hvs::LawC().compute(st);
    if (c.rank < 6)
      continue;
    ++checked;
    const double s6 = c.singular_values[5];
    for (double ratio : {1e-1, 1e-2, 1e-4}) {
      const double mu = ratio * s6;
      const hvs::LawResult d = hvs::LawDLS(params(mu)).compute(st);
      const double gap = norm(d.v - c.v), bound = ratio * ratio * norm(c.v);
      EXPECT_LE(gap, bound * (1 + 1e-6) + 1e-12 * norm(c.v)) << "state " << n << " mu/sigma6 " << ratio;
      // ... and not much less: the bound is reached along the last singular vector, which e always has a part of.
      if (ratio == 1e-1) {
        EXPECT_GT(gap, 0.0);
      }
    }
  }
  EXPECT_GE(checked, 50);
}

// ---------------------------------------------------------------------------------------------
// Normal equations, an independent route (Eigen LDLT, no SVD).

TEST(DampedLaws, MatchTheirNormalEquations)
{
  std::mt19937 rng(73);
  std::uniform_real_distribution<double> logMu(std::log(1e-3), std::log(1.0)), logLM(std::log(1e-3), std::log(1.0)),
      logGain(std::log(0.1), std::log(2.0));
  const int count = propertyCount(500);
  double worst = 0;
  for (int n = 0; n < count; ++n) {
    const unsigned int points = n % 4 == 0 ? 2 : (n % 4 == 1 ? 4 : 3); // k = 4 < 6, 8 > 6 and 6 rows
    const hvs::ServoState st = randomState(rng, points);
    hvs::LawParams p = params(std::exp(logMu(rng)), 1e-12); // the threshold only counts the rank here
    p.lambda = std::exp(logGain(rng));
    p.lambda1 = std::exp(logGain(rng));
    const std::string tag = "state " + std::to_string(n) + ", mu " + std::to_string(p.damping);
    const Ref dls = refDLS(st, p), kdls = refKDLS(st, p), kidls = refKiDLS(st, p);
    expectMatches(hvs::LawDLS(p).compute(st), dls, "DLS " + tag);
    expectMatches(hvs::LawKDLS(p).compute(st), kdls, "KDLS " + tag);
    expectMatches(hvs::LawKiDLS(p).compute(st), kidls, "KiDLS " + tag);
    // The push-through identity: the k x k and 6 x 6 normal equations give the same DLS step.
    const Mat L = toEigen(st.L);
    const Vec e = toEigen(st.s) - toEigen(st.s_star);
    EXPECT_LE((dampedColSolve(L, e, p.damping) - dampedRowSolve(L, e, p.damping)).norm(),
              100 * 2.2e-16 * dls.cond * dls.v.norm() / p.lambda + 1e-300);
    // LM, with its own dimensionless mu.
    hvs::LawParams q = p;
    q.damping = std::exp(logLM(rng));
    if (points >= 3) { // with 2 points L^T L has rank <= 4 and the diagonal alone regularises it
      const Ref lm = refLM(st, q);
      const hvs::LawResult r = hvs::LawLM(q).compute(st);
      expectMatches(r, lm, "LM " + tag);
      EXPECT_EQ(r.rank, 6u) << tag;
      worst = std::max(worst, (toEigen(r.v) - lm.v).norm() / lm.v.norm());
    }
  }
  std::cout << "LM: worst relative gap to the LDLT solve " << worst << std::endl;
}

// LM's diagonal scaling makes it independent of the units of the twist: scaling the columns of L by a positive
// diagonal S (e.g. translations in mm instead of m) scales v by S^-1. DLS has no such invariance.
TEST(DampedLaws, LMIsInvariantToTheUnitsOfTheTwist)
{
  std::mt19937 rng(74);
  const double scales[6] = {1e-3, 1e-3, 1e-3, 1.0, 2.0, 0.5};
  for (int n = 0; n < 100; ++n) {
    hvs::ServoState st = randomState(rng);
    const hvs::LawParams p = params(0.01, 1e-12);
    const vpColVector v = hvs::LawLM(p).compute(st).v;
    for (unsigned int i = 0; i < st.L.getRows(); ++i)
      for (unsigned int j = 0; j < 6; ++j)
        st.L[i][j] *= scales[j];
    const vpColVector w = hvs::LawLM(p).compute(st).v;
    const Ref lm = refLM(st, p);
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_NEAR(w[j] * scales[j], v[j], 100 * 2.2e-16 * lm.cond * norm(v)) << "state " << n << " axis " << j;
  }
}

// ---------------------------------------------------------------------------------------------
// Bounded where L is exactly singular.

// Random states whose L is singular: the paper's singular goal (rank 5), products of random k x r and r x 6
// factors (rank r < 6), duplicated rows, a zero column, points on the optical axis, and huge or tiny depths.
hvs::ServoState randomSingular(std::mt19937 &rng, int n)
{
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> logE(std::log(1e-6), std::log(10.0));
  std::uniform_int_distribution<int> rankDist(0, 5);
  hvs::ServoState st;
  const int kind = n % 5;
  if (kind == 0) {
    st = state(kSingularGoal, kSingularGoal);
  } else if (kind == 1 || kind == 2) {
    const int k = 2 * (1 + n % 4), r = std::min(rankDist(rng), k - 1);
    Mat A(k, std::max(r, 1)), B(std::max(r, 1), 6);
    for (auto *M : {&A, &B})
      for (Eigen::Index i = 0; i < M->size(); ++i)
        M->data()[i] = g(rng);
    Mat L = r == 0 ? Mat::Zero(k, 6) : Mat(A * B);
    if (kind == 2) { // exactly singular in floating point: a repeated row and a zero column
      L.row(k - 1) = L.row(0);
      L.col(n % 6).setZero();
    }
    st.L = toVisp(L);
    st.L_star = st.L;
    for (int i = 0; i < k; ++i) {
      Mat H(6, 6);
      for (Eigen::Index j = 0; j < H.size(); ++j)
        H.data()[j] = g(rng);
      st.H.push_back(toVisp(H + H.transpose()));
    }
    st.H_star = st.H;
    st.s.resize(static_cast<unsigned int>(k));
    st.s_star.resize(static_cast<unsigned int>(k));
  } else {
    // Every point on the optical axis (x = y = 0): the w_z column of L is exactly zero; Z huge or tiny.
    const double depths[] = {1e-6, 1e-3, 1.0, 1e3, 1e6};
    std::vector<hvs::ImagePoint> pts(static_cast<std::size_t>(1 + n % 3), {0.0, 0.0, depths[n % 5]});
    const hvs::PointFeatures f = hvs::stackPointFeatures(pts);
    st = {f.s, f.s, f.L, f.L, f.H, f.H};
  }
  const double size = std::exp(logE(rng));
  for (unsigned int i = 0; i < st.s.getRows(); ++i)
    st.s[i] = st.s_star[i] + size * g(rng);
  return st;
}

TEST(DampedLaws, BoundedByLambdaEOverTwoMuWhereLIsExactlySingular)
{
  std::mt19937 rng(75);
  std::uniform_real_distribution<double> logMu(std::log(1e-4), std::log(1.0));
  const int count = propertyCount(2000);
  double worstRatio = 0;
  for (int n = 0; n < count; ++n) {
    const hvs::ServoState st = randomSingular(rng, n);
    const hvs::LawParams p = params(n % 7 == 0 ? hvs::LawParams().damping : std::exp(logMu(rng)));
    const double bound = p.lambda * norm(st.s - st.s_star) / (2 * p.damping);
    for (const char *name : {"DLS", "KDLS", "KiDLS", "LM"}) {
      const hvs::LawResult r = hvs::makeLaw(name, p)->compute(st);
      for (unsigned int i = 0; i < 6; ++i)
        ASSERT_TRUE(std::isfinite(r.v[i])) << name << " state " << n;
      if (std::string(name) == "LM")
        continue; // LM damps by diag(L^T L), not by mu^2 I: no bound in lambda |e| / mu
      EXPECT_LE(norm(r.v), bound * (1 + 1e-12)) << name << " state " << n;
      worstRatio = std::max(worstRatio, norm(r.v) / bound);
    }
  }
  std::cout << "largest |v| / (lambda |e| / (2 mu)) over " << count << " singular states: " << worstRatio << std::endl;
}

// The bound is sharp: L with a singular value equal to mu and e along its left singular vector gives
// |v| = lambda |e| / (2 mu) exactly; C, undamped, gives lambda |e| / mu, twice the bound.
TEST(DampedLaws, TheBoundIsReachedWhenASingularValueEqualsMu)
{
  std::mt19937 rng(76);
  std::normal_distribution<double> g;
  const double mu = 0.01;
  for (int n = 0; n < 20; ++n) {
    Mat G(6, 6);
    for (Eigen::Index i = 0; i < G.size(); ++i)
      G.data()[i] = g(rng);
    const Eigen::HouseholderQR<Mat> qrU(G);
    const Mat U = qrU.householderQ();
    for (Eigen::Index i = 0; i < G.size(); ++i)
      G.data()[i] = g(rng);
    const Eigen::HouseholderQR<Mat> qrV(G);
    const Mat V = qrV.householderQ();
    Vec sigma(6);
    sigma << 3.0, 2.0, 1.0, 0.5, 0.2, mu; // sigma_6 / sigma_1 = 3.3e-3 > threshold: rank 6, C inverts it
    hvs::ServoState st;
    st.L = toVisp(U * sigma.asDiagonal() * V.transpose());
    st.L_star = st.L;
    st.H.assign(6, vpMatrix(6, 6, 0.0));
    st.H_star = st.H;
    st.s_star = vpColVector(6, 0.0);
    st.s = vpColVector(6);
    for (unsigned int i = 0; i < 6; ++i)
      st.s[i] = 0.3 * U(i, 5);
    const hvs::LawParams p = params(mu);
    const double bound = p.lambda * 0.3 / (2 * mu);
    EXPECT_NEAR(norm(hvs::LawDLS(p).compute(st).v), bound, 1e-9 * bound);
    EXPECT_NEAR(norm(hvs::LawKDLS(p).compute(st).v), bound, 1e-9 * bound); // H = 0: K_mu = L
    EXPECT_NEAR(norm(hvs::LawC(p).compute(st).v), 2 * bound, 1e-9 * bound);
  }
}

// The adversarial corner: mu = 0 on an exactly singular L falls back on the thresholded pseudo-inverse (C, K, Ki),
// finite; and the paper's goal with the default mu gives a step bounded where C's is not.
TEST(DampedLaws, MuZeroOnASingularLIsTheThresholdedPseudoInverse)
{
  std::mt19937 rng(77);
  for (int n = 0; n < 200; ++n) {
    const hvs::ServoState st = randomSingular(rng, n);
    const hvs::LawParams p0 = params(0.0);
    const std::pair<const char *, const char *> pairs[] = {{"DLS", "C"}, {"KDLS", "K"}, {"KiDLS", "Ki"}};
    for (const auto &[damped, plain] : pairs) {
      const vpColVector a = hvs::makeLaw(damped, p0)->compute(st).v, b = hvs::makeLaw(plain, p0)->compute(st).v;
      for (unsigned int i = 0; i < 6; ++i)
        ASSERT_TRUE(std::isfinite(a[i])) << damped << " state " << n;
      EXPECT_LE(norm(a - b), 1e-14 * norm(b)) << damped << " state " << n;
    }
  }
}

// The default mu = 3e-3 (units of L: 1/m for translations, 1 for rotations), near the geometric mean of sigma_6
// and sigma_5 of L around the paper's singular goal: sigma_6 = 0 at the goal and 5.6e-4 at the initial pose
// (2 mm and 1 deg away), sigma_5 = 9.1e-3, the smallest regular one. So the singular direction is capped at
// 1 / (2 mu) = 167 instead of 1 / sigma_6, while sigma_5 keeps 90% of its undamped gain sigma^2 / (sigma^2 + mu^2).
// (mu = 1e-2 > sigma_5 would halve it; hvs-fig2 --damping compares 1e-3, 3e-3, 1e-2, 1e-1.)
TEST(DampedLaws, DefaultDampingSitsBetweenTheSingularAndTheRegularDirections)
{
  const double mu = hvs::LawParams().damping;
  EXPECT_EQ(mu, 3e-3);
  const vpHomogeneousMatrix initial = vpHomogeneousMatrix(
      vpTranslationVector(0.0022, 0.001, 0.501), vpThetaUVector(vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)));
  for (const auto &[what, cMo] : {std::pair<const char *, vpHomogeneousMatrix>{"goal", kSingularGoal},
                                  std::pair<const char *, vpHomogeneousMatrix>{"initial", initial}}) {
    const hvs::LawResult r = hvs::LawDLS().compute(state(cMo, kSingularGoal));
    const vpColVector &sv = r.singular_values;
    const double kept = sv[4] * sv[4] / (sv[4] * sv[4] + mu * mu);
    std::cout << what << ": sv(L) = " << sv.t() << "; gain kept on sigma_5: " << kept << std::endl;
    EXPECT_GT(kept, 0.85) << what;
    EXPECT_GT(sv[4], 2 * mu) << what;
    EXPECT_LT(sv[5], mu / 2) << what;
  }
}
} // namespace
