#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawKDLS::LawKDLS(const LawParams &params) : ParametrizedLaw(params, "hvs::LawKDLS") {}

LawResult LawKDLS::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawKDLS");
  const auto L = detail::view(state.L);
  const Eigen::VectorXd e = detail::error(state);
  const double mu = params_.damping, t = params_.svd_threshold;
  // Inner Newton step, damped: w = L^#_mu e, v1 = -lambda1 w.
  const detail::Vector6 w = detail::dampedSolve(L, e, mu, t).x;
  const detail::RowMatrixX6 K = detail::halleyMatrix(L, state.H, w, params_.lambda1);
  const detail::PinvSolve p = detail::dampedSolve(K, e, mu, t);
  return detail::makeResult(p.x, params_.lambda, K, p.rank, p.sv);
}

} // namespace hvs
