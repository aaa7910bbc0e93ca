#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawKiDLS::LawKiDLS(const LawParams &params) : ParametrizedLaw(params, "hvs::LawKiDLS") {}

LawResult LawKiDLS::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawKiDLS");
  const auto L = detail::view(state.L);
  const Eigen::VectorXd e = detail::error(state);
  const Eigen::Index k = L.rows();
  const double half = 0.5 * params_.lambda1, mu2 = params_.damping * params_.damping;
  detail::RowMatrixX6 K(k, 6);
  for (Eigen::Index i = 0; i < k; ++i) {
    // Damped inverse of the 1 x 6 row L_i: L_i^T / (|L_i|^2 + mu^2); zero for a zero row when mu = 0 (as Ki).
    const double den = L.row(i).squaredNorm() + mu2;
    K.row(i) = L.row(i);
    if (den > 0.0) {
      const detail::Vector6 wi = L.row(i).transpose() * (e[i] / den);
      K.row(i) -= half * (wi.transpose() * detail::view6(state.H[static_cast<std::size_t>(i)]));
    }
  }
  const detail::PinvSolve p = detail::dampedSolve(K, e, params_.damping, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, K, p.rank, p.sv);
}

} // namespace hvs
