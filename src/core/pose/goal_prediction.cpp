#include <halleyvs/goal_prediction.h>

#include <cmath>
#include <string>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpVelocityTwistMatrix.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/point_features.h>

#include "spd_inverse.h"

namespace hvs {

namespace {

void requireSquare6(const vpMatrix &P, const char *who)
{
  if (P.getRows() != 6 || P.getCols() != 6)
    throw Exception(vpException::dimensionError, std::string("hvs::") + who + ": expected a 6 x 6 covariance, got " +
                                                     std::to_string(P.getRows()) + " x " + std::to_string(P.getCols()));
}

// L of the target at cdMo; `who` names the caller in the messages.
vpMatrix interactionAt(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo, const char *who)
{
  if (target.empty())
    throw Exception(vpException::dimensionError, std::string("hvs::") + who + ": no target point");
  vpMatrix L(0, 6);
  for (std::size_t i = 0; i < target.size(); ++i) {
    vpPoint q = target[i];
    q.track(cdMo);
    if (!(q.get_Z() > 0.0))
      throw Exception(vpException::badValue, std::string("hvs::") + who + ": target point " + std::to_string(i + 1) +
                                                 " is behind the camera at the goal (Z = " + formatNumber(q.get_Z()) +
                                                 " m)");
    L.stack(pointInteractionMatrix(q.get_x(), q.get_y(), q.get_Z()));
  }
  return L;
}

vpMatrix symmetric(const vpMatrix &P)
{
  return 0.5 * (P + P.t());
}

} // namespace

PoseSigma poseSigma(const vpMatrix &P)
{
  requireSquare6(P, "poseSigma");
  const double t2 = P[0][0] + P[1][1] + P[2][2], r2 = P[3][3] + P[4][4] + P[5][5];
  return {1e3 * std::sqrt(std::max(t2, 0.0)), vpMath::deg(std::sqrt(std::max(r2, 0.0)))};
}

vpMatrix carryToGoal(const vpMatrix &P, const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo,
                     double odometry_error)
{
  requireSquare6(P, "carryToGoal");
  if (!std::isfinite(odometry_error) || odometry_error < 0.0)
    throw Exception(vpException::badValue,
                    "hvs::carryToGoal: odometry_error must be finite and >= 0, got " + formatNumber(odometry_error));
  const vpHomogeneousMatrix M = cMo * cdMo.inverse(); // the camera's displacement from here to the goal
  const vpMatrix Ad(vpVelocityTwistMatrix(M.inverse()));
  vpMatrix out = Ad * P * Ad.t();
  const vpColVector xi = vpExponentialMap::inverse(M, 1.0);
  for (unsigned int j = 0; j < 6; ++j)
    out[j][j] += odometry_error * odometry_error * xi[j] * xi[j];
  return symmetric(out);
}

vpMatrix goalInteractionMatrix(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo)
{
  return interactionAt(target, cdMo, "goalInteractionMatrix");
}

vpMatrix fuseGoalImage(const vpMatrix &P, const vpMatrix &L, double sigma, unsigned int frames)
{
  requireSquare6(P, "fuseGoalImage");
  if (!(std::isfinite(sigma) && sigma > 0.0))
    throw Exception(vpException::badValue,
                    "hvs::fuseGoalImage: sigma must be finite and > 0, got " + formatNumber(sigma));
  if (L.getRows() == 0 || L.getCols() != 6)
    throw Exception(vpException::dimensionError, "hvs::fuseGoalImage: expected a k x 6 interaction matrix, got " +
                                                     std::to_string(L.getRows()) + " x " + std::to_string(L.getCols()));
  if (frames == 0)
    return P;
  vpMatrix S = L * P * L.t();
  for (unsigned int k = 0; k < S.getRows(); ++k)
    S[k][k] += sigma * sigma / frames;
  const vpMatrix K = P * L.t() * inverseSpd(S, "hvs::fuseGoalImage");
  return symmetric(P - K * L * P);
}

vpMatrix fuseGoalImage(const vpMatrix &P, const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo,
                       double sigma, unsigned int frames)
{
  requireSquare6(P, "fuseGoalImage");
  if (!(std::isfinite(sigma) && sigma > 0.0))
    throw Exception(vpException::badValue,
                    "hvs::fuseGoalImage: sigma must be finite and > 0, got " + formatNumber(sigma));
  if (target.empty())
    throw Exception(vpException::dimensionError, "hvs::fuseGoalImage: no target point");
  if (frames == 0)
    return P;
  return fuseGoalImage(P, interactionAt(target, cdMo, "fuseGoalImage"), sigma, frames);
}

} // namespace hvs
