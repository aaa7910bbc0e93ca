#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawK::LawK(const LawParams &params) : ParametrizedLaw(params, "hvs::LawK") {}

LawResult LawK::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawK");
  const auto L = detail::view(state.L);
  const Eigen::VectorXd e = detail::error(state);
  // Inner Newton step: w = L^+ e, so that v1 = -lambda1 w (eq. 8).
  const detail::Vector6 w = detail::pinvSolve(L, e, params_.svd_threshold).x;
  const detail::RowMatrixX6 Ks = detail::halleyMatrix(L, state.H, w, params_.lambda1);
  const detail::PinvSolve p = detail::pinvSolve(Ks, e, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, Ks, p.rank, p.sv);
}

} // namespace hvs
