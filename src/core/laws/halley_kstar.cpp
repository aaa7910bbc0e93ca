#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawKStar::LawKStar(const LawParams &params) : ParametrizedLaw(params, "hvs::LawKStar") {}

LawResult LawKStar::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawKStar");
  const auto Ls = detail::view(state.L_star);
  const Eigen::VectorXd e = detail::error(state);
  // Inner step at the desired configuration: w = L*^+ e.
  const detail::Vector6 w = detail::pinvSolve(Ls, e, params_.svd_threshold).x;
  const detail::RowMatrixX6 Kss = detail::halleyMatrix(Ls, state.H_star, w, params_.lambda1);
  const detail::PinvSolve p = detail::pinvSolve(Kss, e, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, Kss, p.rank, p.sv);
}

} // namespace hvs
