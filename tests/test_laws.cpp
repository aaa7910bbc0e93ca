// The control laws against independent references: ViSP's own vpServo for D, C and M; the paper's
// formulas written out with plain loops and ViSP's vpMatrix::pseudoInverse (Lapack SVD, not the
// library's Eigen one) for G, N, K, K* and Ki; and the paper's properties at its singular configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/laws.h>
#include <halleyvs/point_features.h>

#include "../src/core/laws/linalg.h" // the internal SVD helper, tested against ViSP's

namespace {

constexpr double kThreshold = 1e-4; // the paper's condition-number threshold
constexpr double kLambda = 0.5;     // the paper's gains
constexpr double kLambda1 = 1.0;

// Tolerance of an equality between two SVD-based pseudo-inverse solves, relative to the natural scale
// lambda |e| / sigma_r (sigma_r the smallest singular value kept). A backward-stable SVD solves within
// c eps cond_r of that scale; cond_r <= 1/threshold = 1e4 here, so eps cond_r = 2.2e-12 and 1e-10
// leaves a factor 45 for c.
constexpr double kSolveTol = 1e-10;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

int propertyCount(int fallback)
{
  const char *env = std::getenv("HVS_PROPERTY_COUNT");
  return env ? std::max(1, std::atoi(env)) : fallback;
}

// ---------------------------------------------------------------------------------------------
// Scenes: the paper's triangle, seen from poses built with ViSP.

std::vector<vpPoint> triangle(unsigned int n = 3)
{
  // The paper's three points, then extra ones for other feature counts.
  const double xyz[5][3] = {{0, 0, 0}, {0.06, 0, 0}, {0, 0.06, 0}, {0.05, 0.07, 0.01}, {-0.04, 0.03, -0.02}};
  std::vector<vpPoint> pts;
  for (unsigned int i = 0; i < n; ++i)
    pts.emplace_back(xyz[i][0], xyz[i][1], xyz[i][2]);
  return pts;
}

vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg = 0, double ry_deg = 0, double rz_deg = 0)
{
  return vpHomogeneousMatrix(vpTranslationVector(tx, ty, tz),
                             vpThetaUVector(vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg)));
}

// The paper's singular desired pose: the triangle parallel to the image at 0.5 m, point 1 on the optical axis.
const vpHomogeneousMatrix kSingularDesired = pose(0, 0, 0.5);

std::vector<vpFeaturePoint> project(std::vector<vpPoint> pts, const vpHomogeneousMatrix &cMo)
{
  std::vector<vpFeaturePoint> f(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].track(cMo);
    vpFeatureBuilder::create(f[i], pts[i]); // x, y and Z = depth in the camera frame
  }
  return f;
}

hvs::ServoState stateFrom(const std::vector<vpFeaturePoint> &cur, const std::vector<vpFeaturePoint> &des)
{
  const hvs::PointFeatures c = hvs::stackPointFeatures(cur);
  const hvs::PointFeatures d = hvs::stackPointFeatures(des);
  return {c.s, d.s, c.L, d.L, c.H, d.H};
}

struct Scenario {
  std::vector<vpFeaturePoint> cur, des;
  hvs::ServoState state;
};

Scenario scenario(const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo, unsigned int n = 3)
{
  Scenario sc;
  sc.cur = project(triangle(n), cMo);
  sc.des = project(triangle(n), cdMo);
  sc.state = stateFrom(sc.cur, sc.des);
  return sc;
}

// A random desired pose: the paper's singular one half of the time, else a generic frontal one.
vpHomogeneousMatrix randomDesired(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> coin(0, 1), t(-0.05, 0.05), z(0.3, 0.8), r(-20, 20);
  if (coin(rng) < 0.5)
    return kSingularDesired;
  return pose(t(rng), t(rng), z(rng), r(rng), r(rng), r(rng));
}

// The desired pose moved by a random twist of log-uniform size in [1e-6, 0.5] (rad, and 0.2 of it in m):
// from almost at the goal (near the singularity if the goal is singular) to far from it.
vpHomogeneousMatrix randomCurrent(std::mt19937 &rng, const vpHomogeneousMatrix &cdMo)
{
  std::uniform_real_distribution<double> u(-1, 1), logScale(std::log(1e-6), std::log(0.5));
  const double scale = std::exp(logScale(rng));
  vpColVector v(6);
  for (unsigned int i = 0; i < 6; ++i)
    v[i] = scale * u(rng) * (i < 3 ? 0.2 : 1.0);
  return vpExponentialMap::direct(v, 1.0).inverse() * cdMo;
}

vpColVector error(const hvs::ServoState &st)
{
  return st.s - st.s_star;
}

// ---------------------------------------------------------------------------------------------
// Independent references.

struct Reference {
  vpColVector v;
  vpMatrix A; // the matrix that was pseudo-inverted
  unsigned int rank = 0;
  vpColVector sv;
  vpColVector e; // vpServo's own error vector
};

// v = -lambda A^+ b by ViSP's pseudo-inverse (Lapack).
Reference vispSolve(const vpMatrix &A, const vpColVector &b, double lambda = kLambda, double thr = kThreshold)
{
  Reference r;
  r.A = A;
  vpMatrix Ap;
  r.rank = A.pseudoInverse(Ap, r.sv, thr);
  r.v = -lambda * (Ap * b);
  return r;
}

// vpServo with three (or n) vpFeaturePoints, eye-in-hand, pseudo-inverse.
Reference vpServoLaw(std::vector<vpFeaturePoint> cur, std::vector<vpFeaturePoint> des,
                     vpServo::vpServoIteractionMatrixType type, double lambda = kLambda)
{
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(type, vpServo::PSEUDO_INVERSE);
  task.setLambda(lambda);
  task.setPseudoInverseThreshold(kThreshold);
  for (std::size_t i = 0; i < cur.size(); ++i)
    task.addFeature(cur[i], des[i]);
  Reference r;
  r.v = task.computeControlLaw();
  r.A = task.getInteractionMatrix();
  r.rank = task.getTaskRank();
  r.sv = task.getTaskSingularValues();
  r.e = task.getError();
  task.kill();
  return r;
}

// Halley's matrix from the paper's formula, with plain loops: A - lambda1/2 [w_i^T H_i]_rows.
vpMatrix halleyRows(const vpMatrix &A, const std::vector<vpMatrix> &H, const std::vector<vpColVector> &w)
{
  vpMatrix K = A;
  for (unsigned int i = 0; i < A.getRows(); ++i)
    for (unsigned int j = 0; j < 6; ++j) {
      double acc = 0;
      for (unsigned int m = 0; m < 6; ++m)
        acc += w[i][m] * H[i][m][j];
      K[i][j] -= 0.5 * kLambda1 * acc;
    }
  return K;
}

Reference refK(const hvs::ServoState &st) // eq. 10
{
  const vpColVector e = error(st);
  const vpColVector w = st.L.pseudoInverse(kThreshold) * e;
  return vispSolve(halleyRows(st.L, st.H, std::vector<vpColVector>(e.size(), w)), e);
}

Reference refKStar(const hvs::ServoState &st) // eq. 11
{
  const vpColVector e = error(st);
  const vpColVector w = st.L_star.pseudoInverse(kThreshold) * e;
  return vispSolve(halleyRows(st.L_star, st.H_star, std::vector<vpColVector>(e.size(), w)), e);
}

Reference refKi(const hvs::ServoState &st) // eq. 13, with ViSP's pseudo-inverse of each 1 x 6 row
{
  const vpColVector e = error(st);
  std::vector<vpColVector> w;
  for (unsigned int i = 0; i < e.size(); ++i) {
    vpMatrix row(1, 6);
    for (unsigned int j = 0; j < 6; ++j)
      row[0][j] = st.L[i][j];
    vpColVector ei(1, e[i]);
    w.push_back(row.pseudoInverse(kThreshold) * ei);
  }
  return vispSolve(halleyRows(st.L, st.H, w), e);
}

Reference refN(const hvs::ServoState &st) // eq. 5
{
  const vpColVector e = error(st);
  vpMatrix K1 = st.L.t() * st.L;
  for (unsigned int i = 0; i < e.size(); ++i)
    for (unsigned int r = 0; r < 6; ++r)
      for (unsigned int c = 0; c < 6; ++c)
        K1[r][c] += st.H[i][r][c] * e[i];
  return vispSolve(K1, st.L.t() * e);
}

// Natural scale of a solve v = -lambda A^+ e: lambda |e| / (smallest kept singular value).
double solveScale(const Reference &ref, const vpColVector &b)
{
  if (ref.rank == 0)
    return 0.0;
  return kLambda * b.frobeniusNorm() / ref.sv[ref.rank - 1];
}

double diff(const vpColVector &a, const vpColVector &b)
{
  return (a - b).frobeniusNorm();
}
double diff(const vpMatrix &a, const vpMatrix &b)
{
  return (a - b).frobeniusNorm();
}

// True when the reference's singular value at the rank boundary is within `rel` of the threshold, so
// that two correct SVDs may count it differently.
bool nearThreshold(const vpColVector &sv, unsigned int rankA, unsigned int rankB, double rel = 1e-8)
{
  const unsigned int i = std::min(rankA, rankB);
  if (i >= sv.size() || sv[0] <= 0)
    return false;
  return std::fabs(sv[i] / sv[0] / kThreshold - 1.0) < rel;
}

// Compares a law's result to a reference solve; returns false (and counts) on a near-threshold rank
// disagreement, which is then not compared.
bool expectMatches(const hvs::LawResult &r, const Reference &ref, const vpColVector &b, const std::string &what,
                   int *nearThresholdCount)
{
  EXPECT_EQ(r.control_matrix.getRows(), ref.A.getRows()) << what;
  EXPECT_LE(diff(r.control_matrix, ref.A), 1e-12 * ref.A.frobeniusNorm()) << what;
  if (r.rank != ref.rank) {
    EXPECT_TRUE(nearThreshold(ref.sv, r.rank, ref.rank))
        << what << ": rank " << r.rank << " vs reference " << ref.rank << ", sv " << ref.sv.t();
    ++*nearThresholdCount;
    return false;
  }
  EXPECT_LE(diff(r.v, ref.v), kSolveTol * solveScale(ref, b) + 1e-300)
      << what << ": v = " << r.v.t() << " ref " << ref.v.t() << " rank " << r.rank;
  // Weyl: singular values move by at most the norm of the matrix difference; 1e-13 sigma_1 on top for two
  // SVDs of the same matrix (each within a few eps sigma_1).
  const double svTol = 1e-13 * ref.sv[0] + diff(r.control_matrix, ref.A);
  for (unsigned int i = 0; i < r.singular_values.size(); ++i)
    EXPECT_NEAR(r.singular_values[i], ref.sv[i], svTol) << what << " sv " << i;
  for (unsigned int i = r.singular_values.size(); i < ref.sv.size(); ++i)
    EXPECT_LE(ref.sv[i], 1e-13 * ref.sv[0]) << what << " sv " << i;
  return true;
}

// ---------------------------------------------------------------------------------------------
// The internal SVD helper against ViSP's vpMatrix::pseudoInverse (Lapack).

TEST(LinearAlgebra, PseudoInverseRankAndSingularValuesEqualViSPs)
{
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> u(-1, 1), logThr(std::log(1e-8), std::log(0.5));
  std::uniform_int_distribution<int> rows(1, 10), deficiency(0, 3);
  for (int n = 0; n < 2000; ++n) {
    const int k = rows(rng);
    // A = B C with inner dimension r <= min(k, 6): rank r, the other singular values at rounding level.
    const int r = std::max(1, std::min(k, 6) - deficiency(rng));
    vpMatrix B(k, r), C(r, 6);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < r; ++j)
        B[i][j] = u(rng);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < 6; ++j)
        C[i][j] = u(rng);
    vpMatrix A = B * C;
    const double thr = n % 2 ? kThreshold : std::exp(logThr(rng));
    vpMatrix Ap;
    vpColVector sv;
    const unsigned int rank = A.pseudoInverse(Ap, sv, thr);
    unsigned int myRank = 0;
    hvs::detail::SingularValues mySv;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> P =
        hvs::detail::pseudoInverse(Eigen::Map<const hvs::detail::RowMatrixX6>(A.data, k, 6), thr, &myRank, &mySv);
    ASSERT_EQ(mySv.size(), std::min(k, 6));
    for (Eigen::Index i = 0; i < mySv.size(); ++i)
      ASSERT_NEAR(mySv[i], sv[static_cast<unsigned int>(i)], 1e-13 * sv[0]) << n;
    if (myRank != rank) {
      ASSERT_TRUE(nearThreshold(sv, myRank, rank)) << n;
      continue;
    }
    ASSERT_EQ(hvs::detail::relativeRank(mySv, thr), myRank);
    // Both pseudo-inverses within c eps cond_r |A^+|, |A^+| = 1 / sigma_r (c <= 450 allowed).
    double d = 0;
    for (unsigned int i = 0; i < 6; ++i)
      for (int j = 0; j < k; ++j)
        d = std::max(d, std::fabs(P(i, j) - Ap[i][static_cast<unsigned int>(j)]));
    const double cond = sv[0] / sv[rank - 1];
    ASSERT_LE(d, 1e-13 * cond / sv[rank - 1]) << n << " k " << k << " rank " << rank;
    // The solve helper gives the same x = A^+ b.
    Eigen::VectorXd b(k);
    for (int j = 0; j < k; ++j)
      b[j] = u(rng);
    const hvs::detail::PinvSolve s =
        hvs::detail::pinvSolve(Eigen::Map<const hvs::detail::RowMatrixX6>(A.data, k, 6), b, thr);
    ASSERT_EQ(s.rank, myRank);
    ASSERT_LE((s.x - P * b).norm(), 1e-13 * cond / sv[rank - 1] * b.norm()) << n;
  }
}

TEST(LinearAlgebra, ZeroMatrixHasRankZero)
{
  const hvs::detail::RowMatrixX6 Z = hvs::detail::RowMatrixX6::Zero(4, 6);
  const hvs::detail::PinvSolve s = hvs::detail::pinvSolve(Z, Eigen::VectorXd::Ones(4), kThreshold);
  EXPECT_EQ(s.rank, 0u);
  EXPECT_EQ(s.x.norm(), 0.0);
  EXPECT_EQ(s.sv.size(), 4);
}

// ---------------------------------------------------------------------------------------------
// D, C and M against vpServo.

void compareWithVpServo(unsigned int nPoints, int count, unsigned int seed)
{
  std::mt19937 rng(seed);
  const std::pair<std::string, vpServo::vpServoIteractionMatrixType> laws[] = {
      {"D", vpServo::DESIRED}, {"C", vpServo::CURRENT}, {"M", vpServo::MEAN}};
  int compared = 0, near = 0, rankDrops = 0;
  for (int n = 0; n < count; ++n) {
    const vpHomogeneousMatrix cdMo = randomDesired(rng);
    const Scenario sc = scenario(n == 0 ? pose(0.0022, 0.001, 0.501, 0.8, 0.4, 0.6) : randomCurrent(rng, cdMo),
                                 n == 0 ? kSingularDesired : cdMo, nPoints);
    for (const auto &law : laws) {
      const Reference ref = vpServoLaw(sc.cur, sc.des, law.second);
      const hvs::LawResult r = hvs::makeLaw(law.first)->compute(sc.state);
      // vpServo's error is s - s* in the order of the stacked features, as the library's.
      ASSERT_LE(diff(ref.e, error(sc.state)), 1e-15 * error(sc.state).frobeniusNorm()) << n;
      compared += expectMatches(r, ref, error(sc.state), law.first + " state " + std::to_string(n), &near);
      rankDrops += r.rank < std::min(6u, 2 * nPoints);
      if (::testing::Test::HasFailure())
        return;
    }
  }
  std::cout << nPoints << " points: " << compared << " comparisons, " << rankDrops << " with a rank drop, " << near
            << " near-threshold rank disagreements" << std::endl;
  EXPECT_GT(compared, 3 * count * 99 / 100);
}

TEST(ClassicalLaws, EqualVpServoOnRandomStatesWithThreePoints)
{
  compareWithVpServo(3, 2000, 1);
}

TEST(ClassicalLaws, EqualVpServoForOtherFeatureCounts)
{
  compareWithVpServo(1, 300, 2); // k = 2
  compareWithVpServo(2, 300, 3); // k = 4
  compareWithVpServo(4, 300, 4); // k = 8
  compareWithVpServo(5, 300, 5); // k = 10
}

TEST(ClassicalLaws, DesiredMatrixAtThePapersPoseHasRankFive)
{
  const Scenario sc = scenario(pose(0.0022, 0.001, 0.501, 0.8, 0.4, 0.6), kSingularDesired);
  const hvs::LawResult d = hvs::LawD().compute(sc.state);
  EXPECT_EQ(d.rank, 5u);
  EXPECT_EQ(vispSolve(sc.state.L_star, error(sc.state)).rank, 5u);
  // At the paper's initial pose, C still has rank 6 (the paper: "rank 6 at the beginning of the servo").
  EXPECT_EQ(hvs::LawC().compute(sc.state).rank, 6u);
}

// ---------------------------------------------------------------------------------------------
// G, N, K, K*, Ki against the paper's formulas written out with ViSP's pseudo-inverse.

TEST(SecondOrderLaws, GradientIsMinusLambdaLTransposeE)
{
  std::mt19937 rng(21);
  for (int n = 0; n < 1000; ++n) {
    const vpHomogeneousMatrix cdMo = randomDesired(rng);
    const Scenario sc = scenario(randomCurrent(rng, cdMo), cdMo);
    const vpColVector e = error(sc.state);
    const vpColVector ref = -kLambda * (sc.state.L.t() * e);
    const hvs::LawResult r = hvs::LawGradient().compute(sc.state);
    // One matrix-vector product summed in another order: within k eps |L| |e|.
    ASSERT_LE(diff(r.v, ref), 6 * 2.3e-16 * kLambda * sc.state.L.frobeniusNorm() * e.frobeniusNorm()) << n;
    ASSERT_EQ(diff(r.control_matrix, sc.state.L), 0.0);
    const Reference svd = vispSolve(sc.state.L, e);
    if (r.rank != svd.rank) {
      ASSERT_TRUE(nearThreshold(svd.sv, r.rank, svd.rank));
    }
    for (unsigned int i = 0; i < 6; ++i)
      ASSERT_NEAR(r.singular_values[i], svd.sv[i], 1e-13 * svd.sv[0]);
  }
}

struct Reconstruction {
  const char *name;
  std::function<Reference(const hvs::ServoState &)> reference;
};

// The tolerance on v is kSolveTol at the scale of the outer solve. For K and K* the inner solve L^+ e
// enters K_s; its error (same bound, at the scale |e| / sigma_r(L)) perturbs K_s by lambda1/2 |H| times
// that, and the outer solve amplifies it by at most cond(K_s) <= 1e4: measured here, not assumed.
TEST(SecondOrderLaws, MatchThePapersFormulasWithViSPsPseudoInverse)
{
  const Reconstruction laws[] = {{"N", refN}, {"K", refK}, {"Ks", refKStar}, {"Ki", refKi}};
  const int count = propertyCount(2000);
  for (const Reconstruction &law : laws) {
    std::mt19937 rng(31);
    int compared = 0, near = 0, rank6 = 0;
    double worst = 0;
    const auto impl = hvs::makeLaw(law.name);
    for (int n = 0; n < count; ++n) {
      const vpHomogeneousMatrix cdMo = randomDesired(rng);
      const Scenario sc = scenario(randomCurrent(rng, cdMo), cdMo);
      const Reference ref = law.reference(sc.state);
      const hvs::LawResult r = impl->compute(sc.state);
      const vpColVector b =
          std::string(law.name) == "N" ? vpColVector(sc.state.L.t() * error(sc.state)) : error(sc.state);
      if (expectMatches(r, ref, b, std::string(law.name) + " state " + std::to_string(n), &near)) {
        ++compared;
        worst = std::max(worst, diff(r.v, ref.v) / solveScale(ref, b));
      }
      rank6 += r.rank == 6;
      if (::testing::Test::HasFailure())
        return;
    }
    std::cout << law.name << ": " << compared << " states compared, " << rank6 << " of rank 6, " << near
              << " near-threshold rank disagreements, worst |v - ref| / (lambda |b| / sigma_r) = " << worst
              << std::endl;
    EXPECT_GT(compared, count * 99 / 100);
  }
}

hvs::ServoState withZeroHessians(hvs::ServoState st)
{
  for (vpMatrix &H : st.H)
    H = 0.0;
  for (vpMatrix &H : st.H_star)
    H = 0.0;
  return st;
}

TEST(SecondOrderLaws, WithZeroHessiansReduceToGaussNewtonCAndD)
{
  std::mt19937 rng(41);
  int near = 0;
  for (int n = 0; n < 500; ++n) {
    const vpHomogeneousMatrix cdMo = randomDesired(rng);
    const Scenario sc = scenario(randomCurrent(rng, cdMo), cdMo);
    const hvs::ServoState st = withZeroHessians(sc.state);
    const vpColVector e = error(st);
    // N: the Gauss-Newton step -lambda (L^T L)^+ L^T e.
    const vpColVector g = st.L.t() * e;
    expectMatches(hvs::LawNewton().compute(st), vispSolve(st.L.t() * st.L, g), g, "N", &near);
    // K and Ki: C, that is vpServo with the current interaction matrix; K*: D, vpServo with the desired one.
    const Reference C = vpServoLaw(sc.cur, sc.des, vpServo::CURRENT), D = vpServoLaw(sc.cur, sc.des, vpServo::DESIRED);
    expectMatches(hvs::LawK().compute(st), C, e, "K", &near);
    expectMatches(hvs::LawKi().compute(st), C, e, "Ki", &near);
    expectMatches(hvs::LawKStar().compute(st), D, e, "Ks", &near);
    ASSERT_FALSE(::testing::Test::HasFailure()) << "state " << n;
  }
  EXPECT_LT(near, 5);
}

// usesHessians() is what runServo() trusts to skip the numerical Hessians at the current pose: a law that says
// false gives the same twist with the current Hessians H zeroed, bit for bit; a law that says true gives a
// different one on generic states.
TEST(AllLaws, UsesHessiansSaysWhetherTheHessiansChangeTheTwist)
{
  std::mt19937 rng(43);
  for (const std::string &name : hvs::lawNames()) {
    const auto law = hvs::makeLaw(name);
    int changed = 0;
    for (int n = 0; n < 20; ++n) {
      const vpHomogeneousMatrix cdMo = randomDesired(rng);
      const hvs::ServoState st = scenario(randomCurrent(rng, cdMo), cdMo).state;
      hvs::ServoState zeroed = st;
      for (vpMatrix &H : zeroed.H)
        H = 0.0;
      const vpColVector a = law->compute(st).v, b = law->compute(zeroed).v;
      changed += (a - b).frobeniusNorm() > 1e-12 * a.frobeniusNorm();
      if (!law->usesHessians()) {
        for (unsigned int i = 0; i < 6; ++i)
          EXPECT_EQ(a[i], b[i]) << name << " state " << n;
      }
    }
    if (law->usesHessians()) {
      EXPECT_EQ(changed, 20) << name;
    }
  }
}

TEST(AllLaws, AtZeroErrorReturnZeroAndTheInteractionMatrix)
{
  for (const vpHomogeneousMatrix &cMo : {kSingularDesired, pose(0.01, -0.02, 0.6, 5, -3, 10)}) {
    const Scenario sc = scenario(cMo, cMo);
    ASSERT_EQ(error(sc.state).frobeniusNorm(), 0.0);
    for (const std::string &name : hvs::lawNames()) {
      const hvs::LawResult r = hvs::makeLaw(name)->compute(sc.state);
      ASSERT_EQ(r.v.size(), 6u);
      for (unsigned int i = 0; i < 6; ++i)
        EXPECT_EQ(r.v[i], 0.0) << name;
      if (name == "N")
        EXPECT_EQ(diff(r.control_matrix, sc.state.L.t() * sc.state.L), 0.0) << name; // K1 = L^T L
      else if (name == "LM") {
        vpMatrix A = sc.state.L.t() * sc.state.L; // L^T L + mu diag(L^T L)
        for (unsigned int j = 0; j < 6; ++j)
          A[j][j] *= 1.0 + hvs::LawParams().damping;
        EXPECT_LE(diff(r.control_matrix, A), 1e-14 * A.frobeniusNorm()) << name;
      } else if (name == "D" || name == "Ks")
        EXPECT_EQ(diff(r.control_matrix, sc.state.L_star), 0.0) << name; // K_s* = L*
      else
        EXPECT_EQ(diff(r.control_matrix, sc.state.L), 0.0) << name; // K_s = K_i = L (and L = L* here)
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The paper's properties at its singular desired pose.

// Left singular vector of the smallest singular value, from ViSP's SVD.
vpColVector leftNullVector(const vpMatrix &A, double *smallest = nullptr)
{
  vpMatrix U = A, V;
  vpColVector w;
  U.svd(w, V);
  unsigned int imin = 0;
  for (unsigned int i = 1; i < w.size(); ++i)
    if (w[i] < w[imin])
      imin = i;
  if (smallest)
    *smallest = w[imin];
  return U.getCol(imin);
}

// Features s = s* + e with the desired depths, and their L and H (a "configuration" of the paper).
hvs::ServoState offsetState(const Scenario &goal, const vpColVector &e)
{
  std::vector<hvs::ImagePoint> pts;
  for (unsigned int i = 0; i < goal.des.size(); ++i)
    pts.push_back({goal.des[i].get_x() + e[2 * i], goal.des[i].get_y() + e[2 * i + 1], goal.des[i].get_Z()});
  hvs::ServoState st = goal.state;
  const hvs::PointFeatures c = hvs::stackPointFeatures(pts);
  st.s = c.s;
  st.L = c.L;
  st.H = c.H;
  return st;
}

TEST(PapersProperties, ErrorsInTheNullSpaceOfLStarPlusAreFixedPointsOfDAndKStar)
{
  const Scenario goal = scenario(kSingularDesired, kSingularDesired);
  double smallest = 0;
  const vpColVector u = leftNullVector(goal.state.L_star, &smallest);
  vpColVector sv;
  vpMatrix Ap;
  ASSERT_EQ(goal.state.L_star.pseudoInverse(Ap, sv, kThreshold), 5u);
  ASSERT_LE(smallest, 1e-14 * sv[0]);
  ASSERT_LE((Ap * u).frobeniusNorm(), 1e-12 * Ap.frobeniusNorm()); // u is in N(L*^+)
  for (double eps : {1e-5, 1e-3, 1e-2}) {
    const hvs::ServoState st = offsetState(goal, eps * u);
    const vpColVector e = error(st);
    ASSERT_NEAR(e.frobeniusNorm(), eps, 1e-12);
    const double scale = kLambda * eps / sv[4]; // |v| of a generic error of that size
    const hvs::LawResult d = hvs::LawD().compute(st), ks = hvs::LawKStar().compute(st);
    EXPECT_LE(d.v.frobeniusNorm(), 1e-10 * scale) << eps;
    EXPECT_LE(ks.v.frobeniusNorm(), 1e-10 * scale) << eps;
    EXPECT_EQ(d.rank, 5u);
    EXPECT_EQ(ks.rank, 5u);
    EXPECT_LE(diff(ks.control_matrix, st.L_star), 1e-10 * st.L_star.frobeniusNorm()); // K_s* = L*
    // C and Ki, which use L at s, move: slowly, |v| grows as |e|^2 (L - L* is of the order of e), but 1000
    // times above the fixed-point bound even at |e| = 1e-5.
    EXPECT_GT(hvs::LawC().compute(st).v.frobeniusNorm(), 1e-7 * scale) << eps;
    EXPECT_GT(hvs::LawKi().compute(st).v.frobeniusNorm(), 1e-7 * scale) << eps;
    std::cout << "e = " << eps << " u: |v_D| = " << d.v.frobeniusNorm() << ", |v_Ks| = " << ks.v.frobeniusNorm()
              << ", |v_C| = " << hvs::LawC().compute(st).v.frobeniusNorm()
              << ", |v_Ki| = " << hvs::LawKi().compute(st).v.frobeniusNorm() << std::endl;
  }
}

// Eq. 10 implies the same for K when L_s itself is singular: e in N(L_s^+) makes L_s^+ e = 0, so
// K_s = L_s and v = 0, while Ki (per-row pseudo-inverses) still moves. A current pose on the singular
// cylinder: point 1 on the optical axis, the camera 5 cm further and turned about its axis.
TEST(PapersProperties, ErrorsInTheNullSpaceOfLPlusAreFixedPointsOfKButNotOfKi)
{
  const Scenario here = scenario(pose(0, 0, 0.55, 0, 0, 10), pose(0, 0, 0.55, 0, 0, 10));
  double smallest = 0;
  const vpColVector u = leftNullVector(here.state.L, &smallest);
  vpColVector sv;
  vpMatrix Ap;
  ASSERT_EQ(here.state.L.pseudoInverse(Ap, sv, kThreshold), 5u);
  hvs::ServoState st = here.state;
  st.s_star = st.s - 1e-3 * u; // e = 1e-3 u; s* is not used beyond e by C, K and Ki
  const double scale = kLambda * 1e-3 / sv[4];
  const hvs::LawResult k = hvs::LawK().compute(st), c = hvs::LawC().compute(st), ki = hvs::LawKi().compute(st);
  EXPECT_LE(c.v.frobeniusNorm(), 1e-10 * scale);
  EXPECT_LE(k.v.frobeniusNorm(), 1e-10 * scale);
  EXPECT_LE(diff(k.control_matrix, st.L), 1e-10 * st.L.frobeniusNorm());
  EXPECT_GT(ki.v.frobeniusNorm(), 1e-7 * scale); // 1000 times the fixed-point bound
  std::cout << "e = 1e-3 u in N(L^+): |v_C| = " << c.v.frobeniusNorm() << ", |v_K| = " << k.v.frobeniusNorm()
            << ", |v_Ki| = " << ki.v.frobeniusNorm() << " (rank " << ki.rank << ")" << std::endl;
}

// "If L_s is singular, it does not necessarily imply that K_s is singular." Ranks are counted by ViSP's
// SVD of the library's K_s, by the reference K_s and by the library.
void expectKsRankSixWhereLRankFive(const hvs::ServoState &st, const std::string &what)
{
  const vpColVector e = error(st);
  vpColVector svL, svK;
  vpMatrix Lp, Kp;
  ASSERT_EQ(st.L.pseudoInverse(Lp, svL, kThreshold), 5u) << what;
  ASSERT_GT((Lp * e).frobeniusNorm(), 0.0) << what; // e is not in N(L^+)
  const hvs::LawResult k = hvs::LawK().compute(st);
  EXPECT_EQ(k.control_matrix.pseudoInverse(Kp, svK, kThreshold), 6u) << what;
  EXPECT_EQ(refK(st).rank, 6u) << what;
  EXPECT_EQ(k.rank, 6u) << what;
  std::cout << what << ": |e| = " << e.frobeniusNorm() << "\n  sv(L)   = " << svL.t() << "\n  sv(K_s) = " << svK.t()
            << "\n  sigma6/sigma1: L " << svL[5] / svL[0] << ", K_s " << svK[5] / svK[0] << std::endl;
}

// A true pose on the singular cylinder: point 1 on the optical axis at the desired depth, the camera
// turned by 45 deg about it. Smaller turns give K_s of rank 5 under the 1e-4 threshold (sigma6/sigma1
// of K_s grows as the square of the angle: 2.9e-5 at 20 deg, 1.6e-4 at 45 deg).
TEST(PapersProperties, KsHasRankSixWhereLHasRankFiveOnTheCylinder)
{
  const Scenario sc = scenario(pose(0, 0, 0.5, 0, 0, 45), kSingularDesired);
  expectKsRankSixWhereLRankFive(sc.state, "camera turned 45 deg about point 1");
}

// Near s*: L and H taken at the singular goal (L = L*, rank 5) and s = s* + e for random directions of
// |e| = 0.01. Most give K_s of rank 6; e in N(L*^+) would not (previous tests).
TEST(PapersProperties, KsHasRankSixWhereLHasRankFiveNearTheGoal)
{
  const Scenario goal = scenario(kSingularDesired, kSingularDesired);
  std::mt19937 rng(61);
  std::normal_distribution<double> g;
  int rank6 = 0, n = 200;
  for (int i = 0; i < n; ++i) {
    vpColVector e(6);
    for (unsigned int j = 0; j < 6; ++j)
      e[j] = g(rng);
    hvs::ServoState st = goal.state;
    st.s = st.s_star + e * (0.01 / e.frobeniusNorm());
    if (i == 0)
      expectKsRankSixWhereLRankFive(st, "L = L*, |e| = 0.01, first random direction");
    rank6 += hvs::LawK().compute(st).rank == 6;
  }
  std::cout << rank6 << " of " << n << " random directions give K_s of rank 6" << std::endl;
  EXPECT_GE(rank6, n * 3 / 4);
}

// ---------------------------------------------------------------------------------------------
// Property test: any state, any law.

TEST(AllLaws, PropertyFiniteVelocityAndConsistentRank)
{
  const int count = propertyCount(3000);
  std::mt19937 rng(51);
  std::uniform_int_distribution<unsigned int> points(1, 5);
  std::uniform_real_distribution<double> logGain(std::log(1e-3), std::log(10.0)), logThr(std::log(1e-8), std::log(0.5));
  std::mt19937 rngDamping(52); // a stream of its own, so that the states of the paper's eight laws do not change
  std::uniform_real_distribution<double> logDamping(std::log(1e-6), std::log(10.0));
  for (int n = 0; n < count; ++n) {
    hvs::LawParams p;
    p.lambda = std::exp(logGain(rng));
    p.lambda1 = std::exp(logGain(rng));
    p.svd_threshold = n % 2 ? kThreshold : std::exp(logThr(rng));
    p.damping = n % 5 == 0 ? 0.0 : std::exp(logDamping(rngDamping));
    const unsigned int nPoints = n % 3 ? 3 : points(rng);
    const vpHomogeneousMatrix cdMo = randomDesired(rng);
    const Scenario sc = scenario(randomCurrent(rng, cdMo), cdMo, nPoints);
    const unsigned int k = 2 * nPoints;
    for (const std::string &name : hvs::lawNames()) {
      const auto law = hvs::makeLaw(name, p);
      ASSERT_EQ(law->name(), name);
      const hvs::LawResult r = law->compute(sc.state);
      ASSERT_EQ(r.v.size(), 6u) << name;
      for (unsigned int i = 0; i < 6; ++i)
        ASSERT_TRUE(std::isfinite(r.v[i])) << name << " state " << n;
      const unsigned int rows = name == "N" || name == "LM" ? 6 : k;
      ASSERT_EQ(r.control_matrix.getRows(), rows) << name;
      ASSERT_EQ(r.control_matrix.getCols(), 6u) << name;
      const unsigned int nsv = std::min(rows, 6u);
      ASSERT_EQ(r.singular_values.size(), nsv) << name;
      ASSERT_LE(r.rank, nsv) << name;
      unsigned int counted = 0;
      for (unsigned int i = 0; i < nsv; ++i) {
        ASSERT_TRUE(std::isfinite(r.singular_values[i])) << name;
        ASSERT_GE(r.singular_values[i], 0.0) << name;
        if (i > 0) {
          ASSERT_LE(r.singular_values[i], r.singular_values[i - 1]) << name;
        }
        counted += r.singular_values[i] > p.svd_threshold * r.singular_values[0];
      }
      ASSERT_EQ(r.rank, counted) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Error paths: every message names what is wrong and its value.

void expectThrowsWith(const std::function<void()> &f, const std::vector<std::string> &parts)
{
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << parts.front() << "'";
  } catch (const hvs::Exception &e) {
    for (const std::string &part : parts)
      EXPECT_NE(e.getStringMessage().find(part), std::string::npos)
          << "message '" << e.getStringMessage() << "' lacks '" << part << "'";
  }
}

hvs::ServoState goodState()
{
  return scenario(pose(0.0022, 0.001, 0.501, 0.8, 0.4, 0.6), kSingularDesired).state;
}

struct BadState {
  std::string what;
  std::function<void(hvs::ServoState &)> spoil;
  std::vector<std::string> message;
};

TEST(Errors, InconsistentOrNonFiniteStatesAreNamed)
{
  const std::vector<BadState> cases = {
      {"empty s", [](hvs::ServoState &s) { s.s.resize(0, false); }, {"s is empty", "k = 0"}},
      {"short s*", [](hvs::ServoState &s) { s.s_star.resize(5, false); }, {"s_star has 5 rows, expected 6"}},
      {"L rows", [](hvs::ServoState &s) { s.L.resize(5, 6, false); }, {"L is 5 x 6, expected 6 x 6"}},
      {"L cols", [](hvs::ServoState &s) { s.L.resize(6, 5, false); }, {"L is 6 x 5, expected 6 x 6"}},
      {"L* rows", [](hvs::ServoState &s) { s.L_star.resize(7, 6, false); }, {"L_star is 7 x 6, expected 6 x 6"}},
      {"H count", [](hvs::ServoState &s) { s.H.pop_back(); }, {"H has 5 Hessians, expected 6 (one per feature of s)"}},
      {"H* count",
       [](hvs::ServoState &s) { s.H_star.push_back(vpMatrix(6, 6)); },
       {"H_star has 7 Hessians, expected 6"}},
      {"H size", [](hvs::ServoState &s) { s.H[2].resize(6, 5, false); }, {"H[2] is 6 x 5, expected 6 x 6"}},
      {"H* size", [](hvs::ServoState &s) { s.H_star[4].resize(5, 6, false); }, {"H_star[4] is 5 x 6, expected 6 x 6"}},
      {"s nan", [](hvs::ServoState &s) { s.s[3] = kNaN; }, {"s[3] = nan"}},
      {"s* inf", [](hvs::ServoState &s) { s.s_star[1] = -kInf; }, {"s_star[1] = -inf"}},
      {"L nan", [](hvs::ServoState &s) { s.L[2][3] = kNaN; }, {"L(2,3) = nan"}},
      {"L* inf", [](hvs::ServoState &s) { s.L_star[5][0] = kInf; }, {"L_star(5,0) = inf"}},
      {"H nan", [](hvs::ServoState &s) { s.H[1][4][2] = kNaN; }, {"H[1](4,2) = nan"}},
      {"H* inf", [](hvs::ServoState &s) { s.H_star[5][0][5] = kInf; }, {"H_star[5](0,5) = inf"}},
  };
  const std::vector<std::pair<std::string, std::string>> classes = {
      {"D", "hvs::LawD"},      {"C", "hvs::LawC"},   {"M", "hvs::LawM"},       {"G", "hvs::LawGradient"},
      {"N", "hvs::LawNewton"}, {"K", "hvs::LawK"},   {"Ks", "hvs::LawKStar"},  {"Ki", "hvs::LawKi"},
      {"DLS", "hvs::LawDLS"},  {"LM", "hvs::LawLM"}, {"KDLS", "hvs::LawKDLS"}, {"KiDLS", "hvs::LawKiDLS"}};
  for (const BadState &c : cases) {
    hvs::ServoState st = goodState();
    c.spoil(st);
    for (const auto &law : classes) {
      std::vector<std::string> parts = c.message;
      parts.push_back(law.second + ": ");
      expectThrowsWith([&] { hvs::makeLaw(law.first)->compute(st); }, parts);
    }
    expectThrowsWith([&] { hvs::validateServoState(st, "mine"); }, {"mine: " + c.message.front()});
  }
  // The unspoiled state passes.
  EXPECT_NO_THROW(hvs::validateServoState(goodState()));
}

TEST(Errors, BadGainsAreNamed)
{
  struct BadParams {
    std::function<void(hvs::LawParams &)> spoil;
    std::string message;
  };
  const std::vector<BadParams> cases = {
      {[](hvs::LawParams &p) { p.lambda = 0; }, "lambda must be finite and > 0, got lambda = 0"},
      {[](hvs::LawParams &p) { p.lambda = -0.5; }, "lambda must be finite and > 0, got lambda = -0.5"},
      {[](hvs::LawParams &p) { p.lambda = kNaN; }, "got lambda = nan"},
      {[](hvs::LawParams &p) { p.lambda1 = kInf; }, "lambda1 must be finite and > 0, got lambda1 = inf"},
      {[](hvs::LawParams &p) { p.lambda1 = -1; }, "got lambda1 = -1"},
      {[](hvs::LawParams &p) { p.svd_threshold = 0; },
       "svd_threshold must be finite and in (0, 1), got svd_threshold = 0"},
      {[](hvs::LawParams &p) { p.svd_threshold = 1; }, "got svd_threshold = 1"},
      {[](hvs::LawParams &p) { p.svd_threshold = kNaN; }, "got svd_threshold = nan"},
      {[](hvs::LawParams &p) { p.damping = -0.01; }, "damping must be finite and >= 0, got damping = -0.01"},
      {[](hvs::LawParams &p) { p.damping = kNaN; }, "got damping = nan"},
      {[](hvs::LawParams &p) { p.damping = kInf; }, "got damping = inf"},
  };
  for (const BadParams &c : cases) {
    hvs::LawParams p;
    c.spoil(p);
    for (const std::string &name : hvs::lawNames())
      expectThrowsWith([&] { hvs::makeLaw(name, p); }, {c.message});
    expectThrowsWith([&] { hvs::LawKi law(p); }, {"hvs::LawKi: ", c.message});
    expectThrowsWith([&] { hvs::LawKStar law(p); }, {"hvs::LawKStar: ", c.message});
  }
}

TEST(Errors, UnknownNameListsTheValidOnes)
{
  for (const std::string &bad : {std::string("k"), std::string("Kstar"), std::string(""), std::string("KI ")})
    expectThrowsWith([&] { hvs::makeLaw(bad); }, {"unknown law name '" + bad + "'",
                                                  "valid names are D, C, M, G, N, K, Ks, Ki, DLS, LM, KDLS, KiDLS"});
}

TEST(MakeLaw, BuildsEveryNamedLawWithItsGains)
{
  const std::vector<std::string> expected = {"D", "C", "M", "G", "N", "K", "Ks", "Ki", "DLS", "LM", "KDLS", "KiDLS"};
  ASSERT_EQ(hvs::lawNames(), expected);
  hvs::LawParams p;
  p.lambda = 0.7;
  p.lambda1 = 2.0;
  p.svd_threshold = 1e-3;
  p.damping = 0.05;
  for (const std::string &name : expected) {
    const auto law = hvs::makeLaw(name, p);
    ASSERT_NE(law, nullptr);
    EXPECT_EQ(law->name(), name);
    const auto *pl = dynamic_cast<const hvs::ParametrizedLaw *>(law.get());
    ASSERT_NE(pl, nullptr);
    EXPECT_EQ(pl->params().lambda, 0.7);
    EXPECT_EQ(pl->params().lambda1, 2.0);
    EXPECT_EQ(pl->params().svd_threshold, 1e-3);
    EXPECT_EQ(pl->params().damping, 0.05);
  }
  // The gain scales v linearly for every law but K, K* and Ki, whose lambda1 is separate.
  const hvs::ServoState st = goodState();
  hvs::LawParams twice;
  twice.lambda = 1.0;
  for (const std::string &name : expected) {
    const vpColVector a = hvs::makeLaw(name)->compute(st).v, b = hvs::makeLaw(name, twice)->compute(st).v;
    EXPECT_LE(diff(2.0 * a, b), 1e-15 * b.frobeniusNorm()) << name;
  }
}

} // namespace
