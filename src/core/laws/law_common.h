// Internal helpers shared by the laws (not installed): validation, vpMatrix <-> Eigen views, results.
#pragma once

#include <vector>

#include <Eigen/Core>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <halleyvs/control_law.h>

#include "linalg.h"

namespace hvs {
namespace detail {

/// Throws hvs::Exception, message prefixed by `who`, unless the state is consistent and finite.
void checkState(const ServoState &state, const char *who);
/// Throws hvs::Exception, message prefixed by `who`, unless the gains are valid.
void checkParams(const LawParams &params, const char *who);

using ConstMapX6 = Eigen::Map<const RowMatrixX6>;
using ConstMap6 = Eigen::Map<const Matrix6>;

/// Views of a validated state's matrices and vectors (no copies).
inline ConstMapX6 view(const vpMatrix &A)
{
  return ConstMapX6(A.data, A.getRows(), 6);
}
inline ConstMap6 view6(const vpMatrix &H)
{
  return ConstMap6(H.data);
}
inline Eigen::Map<const Eigen::VectorXd> view(const vpColVector &c)
{
  return {c.data, c.getRows()};
}

/// e = s - s*.
inline Eigen::VectorXd error(const ServoState &state)
{
  return view(state.s) - view(state.s_star);
}

/// The result of v = -lambda * x, with the control matrix A, its rank and singular values.
LawResult makeResult(const Vector6 &x, double lambda, const Eigen::Ref<const RowMatrixX6> &A, unsigned int rank,
                     const SingularValues &sv);

/// Halley's matrix of K and K*: A - (lambda1/2) [w^T H_1 ; ... ; w^T H_k], with w = A^+ e (paper eq. 10, 11).
RowMatrixX6 halleyMatrix(const Eigen::Ref<const RowMatrixX6> &A, const std::vector<vpMatrix> &H, const Vector6 &w,
                         double lambda1);

/// Halley's matrix of Ki and KiDLS, feature by feature (paper eq. 13):
/// L - (lambda1/2) [ e_1 r_1^T H_1 ; ... ; e_k r_k^T H_k ] with r_i = L_i^T / (|L_i|^2 + mu2), the inverse of the
/// 1 x 6 row L_i (mu2 = 0: its pseudo-inverse, zero for a zero row; mu2 = mu^2: its damped inverse).
RowMatrixX6 rowwiseHalleyMatrix(const Eigen::Ref<const RowMatrixX6> &L, const std::vector<vpMatrix> &H,
                                const Eigen::Ref<const Eigen::VectorXd> &e, double lambda1, double mu2);

} // namespace detail
} // namespace hvs
