#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawKi::LawKi(const LawParams &params) : ParametrizedLaw(params, "hvs::LawKi") {}

LawResult LawKi::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawKi");
  const Eigen::VectorXd e = detail::error(state);
  const detail::RowMatrixX6 Ki = detail::rowwiseHalleyMatrix(detail::view(state.L), state.H, e, params_.lambda1, 0.0);
  const detail::PinvSolve p = detail::pinvSolve(Ki, e, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, Ki, p.rank, p.sv);
}

} // namespace hvs
