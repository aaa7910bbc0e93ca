// The prediction of the error at the goal (goal_prediction.h) against independent references:
//   - equation (1)'s carrying: the Jacobian, by central differences, of the error twist at the goal with respect to
//     the error twist here, both computed from the poses by ViSP's exponential map (the true motion);
//   - equation (1)'s odometry term: the same differences with respect to the scale errors of a trip executed as
//     exp(diag(1 + eps) xi) (exact for a trip without rotation, where the model is exact);
//   - equation (2): the information form (P^-1 + frames L^T L / sigma^2)^-1 with ViSP's vpFeaturePoint::interaction(),
//     and the paper's structural fact: at a singular goal the image adds nothing along the null twist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/goal_prediction.h>

#include "exception_message.h"

namespace {

// A fixed symmetric positive definite covariance: mm and tenths of a degree, correlated.
vpMatrix someCovariance()
{
  vpMatrix A(6, 6);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      A[i][j] = (i < 3 ? 1e-3 : 2e-3) * (i == j ? 1.0 : 0.2 * std::sin(1.0 + i + 2.0 * j));
  return A * A.t();
}

std::vector<vpPoint> paperTarget()
{
  return {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
}

// The paper's singular goal: point 1 on the optical axis, 0.5 m away, the target parallel to the image.
const vpHomogeneousMatrix kGoal(0, 0, 0.5, 0, 0, 0);

// The error twist at the goal of an estimate cMo_est whose true pose is exp(e)^-1 cMo_est, after both move by the
// planned displacement M = cMo_est cdMo^-1 (pose_estimator.h's convention).
vpColVector errorAtGoal(const vpColVector &e, const vpHomogeneousMatrix &cMo_est, const vpHomogeneousMatrix &cdMo)
{
  const vpHomogeneousMatrix M = cMo_est * cdMo.inverse();
  const vpHomogeneousMatrix cMo_true = vpExponentialMap::direct(e, 1.0).inverse() * cMo_est;
  const vpHomogeneousMatrix cg_est = M.inverse() * cMo_est, cg_true = M.inverse() * cMo_true;
  return vpExponentialMap::inverse(cg_est * cg_true.inverse(), 1.0);
}

vpMatrix centralJacobian(const std::function<vpColVector(const vpColVector &)> &f, double h)
{
  vpMatrix J(6, 6);
  for (unsigned int k = 0; k < 6; ++k) {
    vpColVector d(6, 0.0);
    d[k] = h;
    const vpColVector col = (f(d) - f(-1.0 * d)) * (1.0 / (2.0 * h));
    for (unsigned int i = 0; i < 6; ++i)
      J[i][k] = col[i];
  }
  return J;
}

void expectNear(const vpMatrix &A, const vpMatrix &B, double rel)
{
  double scale = 0.0;
  for (unsigned int i = 0; i < 6; ++i)
    scale = std::max(scale, std::fabs(B[i][i]));
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_NEAR(A[i][j], B[i][j], rel * scale) << "entry (" << i << ", " << j << ")";
}

} // namespace

// Equation (1) without odometry: J P J^T, J the numerical Jacobian of the true motion of the error twist.
TEST(GoalPrediction, CarryingIsTheMotionOfTheErrorTwist)
{
  const vpHomogeneousMatrix cMo = vpHomogeneousMatrix(0.02, 0.02, -0.2, vpMath::rad(3), vpMath::rad(-2), 0.1) * kGoal;
  const vpMatrix J = centralJacobian([&](const vpColVector &e) { return errorAtGoal(e, cMo, kGoal); }, 1e-6);
  const vpMatrix P = someCovariance();
  expectNear(hvs::carryToGoal(P, cMo, kGoal, 0.0), J * P * J.t(), 1e-6);
}

// Equation (1)'s odometry term: for a trip without rotation, executed as exp(diag(1 + eps) xi), the error twist at
// the goal is exactly diag(xi) eps: the term is s^2 diag(xi^2).
TEST(GoalPrediction, OdometryTermIsTheScaleErrorOfTheTrip)
{
  const vpHomogeneousMatrix cMo = vpHomogeneousMatrix(0.02, -0.03, -0.2, 0, 0, 0) * kGoal;
  const vpHomogeneousMatrix M = cMo * kGoal.inverse();
  const vpColVector xi = vpExponentialMap::inverse(M, 1.0);
  const auto errorOfTrip = [&](const vpColVector &eps) {
    vpColVector executed = xi;
    for (unsigned int j = 0; j < 6; ++j)
      executed[j] *= 1.0 + eps[j];
    // The estimate moved as planned (to the goal); the camera moved as executed.
    const vpHomogeneousMatrix cg_true = vpExponentialMap::direct(executed, 1.0).inverse() * cMo;
    return vpExponentialMap::inverse(kGoal * cg_true.inverse(), 1.0);
  };
  const vpMatrix J = centralJacobian(errorOfTrip, 1e-6);
  const double s = 0.005;
  const vpMatrix zero(6, 6);
  expectNear(hvs::carryToGoal(zero, cMo, kGoal, s), s * s * J * J.t(), 1e-6);
}

// Equation (2) is the information form with ViSP's interaction matrices; frames = 0 leaves P; at the singular goal
// the information along the null twist n of L is unchanged (n^T P^-1 n), while the seen directions gain
// frames / sigma^2 L^T L.
TEST(GoalPrediction, TheGoalsImageAddsItsInformationButNotAlongTheNullTwist)
{
  const std::vector<vpPoint> target = paperTarget();
  const double sigma = 0.1 / 800.0;
  const unsigned int frames = 500;
  vpMatrix L(0, 6);
  for (vpPoint p : target) {
    p.track(kGoal);
    vpFeaturePoint f;
    vpFeatureBuilder::create(f, p);
    L.stack(f.interaction());
  }
  const vpMatrix P = someCovariance();
  const vpMatrix information = P.inverseByLU() + (frames / (sigma * sigma)) * L.t() * L;
  expectNear(hvs::fuseGoalImage(P, target, kGoal, sigma, frames), information.inverseByLU(), 1e-6);
  expectNear(hvs::fuseGoalImage(P, target, kGoal, sigma, 0), P, 0.0);

  vpColVector sv;
  vpMatrix V;
  vpMatrix U = L;
  U.svd(sv, V);
  unsigned int k_min = 0;
  for (unsigned int k = 1; k < 6; ++k)
    if (sv[k] < sv[k_min])
      k_min = k;
  ASSERT_LT(sv[k_min], 1e-9 * sv[0] + 1e-12); // the goal is singular
  const vpColVector n = V.getCol(k_min);
  const double before = vpColVector::dotProd(n, P.inverseByLU() * n);
  const double after = vpColVector::dotProd(n, hvs::fuseGoalImage(P, target, kGoal, sigma, frames).inverseByLU() * n);
  EXPECT_NEAR(after, before, 1e-6 * before);
}

// One sigma is sqrt(trace) of each block, in mm and degrees; a wrong size and a bad argument name themselves.
TEST(GoalPrediction, SigmaAndBadInput)
{
  vpMatrix P(6, 6);
  for (unsigned int i = 0; i < 3; ++i) {
    P[i][i] = 1e-6 * (i + 1);                        // (1 + 2 + 3) mm^2
    P[i + 3][i + 3] = std::pow(vpMath::rad(0.1), 2); // 3 x (0.1 deg)^2
  }
  const hvs::PoseSigma s = hvs::poseSigma(P);
  EXPECT_NEAR(s.t_mm, std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(s.r_deg, 0.1 * std::sqrt(3.0), 1e-12);
  EXPECT_THROW(hvs::poseSigma(vpMatrix(5, 6)), hvs::Exception);
  try {
    hvs::carryToGoal(P, kGoal, kGoal, -0.1);
    ADD_FAILURE() << "a negative odometry error was accepted";
  } catch (const hvs::Exception &e) {
    EXPECT_EQ(e.getStringMessage(), "hvs::carryToGoal: odometry_error must be finite and >= 0, got -0.1");
  }
  try {
    hvs::fuseGoalImage(P, paperTarget(), vpHomogeneousMatrix(0, 0, -0.5, 0, 0, 0), 1e-4, 10);
    ADD_FAILURE() << "a target behind the camera was accepted";
  } catch (const hvs::Exception &e) {
    EXPECT_EQ(e.getStringMessage(), "hvs::fuseGoalImage: target point 1 is behind the camera at the goal (Z = -0.5 m)");
  }
}

// An innovation covariance that cannot be inverted as one is refused with hvs::Exception naming the function, where
// ViSP's LU (GSL) may abort the process on a singular matrix (the fuzzer's finding of issue 29, a huge odometry error):
// a covariance that is not positive definite (negative variances), and one that is not finite.
TEST(GoalPrediction, AnInnovationThatCannotBeInvertedIsNamed)
{
  vpMatrix P(6, 6, 0.0);
  for (unsigned int i = 0; i < 6; ++i)
    P[i][i] = -1e-6;
  const vpMatrix L = hvs::goalInteractionMatrix(paperTarget(), kGoal);
  const std::string indefinite = hvs_test::exceptionMessage([&] { hvs::fuseGoalImage(P, L, 1e-4, 10); });
  EXPECT_EQ(indefinite.rfind("hvs::fuseGoalImage: the matrix to invert is not positive definite to double precision "
                             "(its Cholesky factorization fails), got a smallest diagonal entry of -",
                             0),
            0u)
      << indefinite;
  P[2][2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(hvs_test::exceptionMessage([&] {
              hvs::fuseGoalImage(P, L, 1e-4, 10);
            }).rfind("hvs::fuseGoalImage: the matrix to invert is not finite, got ", 0),
            0u);
}
