#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawD::LawD(const LawParams &params) : ParametrizedLaw(params, "hvs::LawD") {}

LawResult LawD::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawD");
  const auto Ls = detail::view(state.L_star);
  const detail::PinvSolve p = detail::pinvSolve(Ls, detail::error(state), params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, Ls, p.rank, p.sv);
}

} // namespace hvs
