#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawDLS::LawDLS(const LawParams &params) : ParametrizedLaw(params, "hvs::LawDLS") {}

LawResult LawDLS::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawDLS");
  const auto L = detail::view(state.L);
  const detail::PinvSolve p = detail::dampedSolve(L, detail::error(state), params_.damping, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, L, p.rank, p.sv);
}

} // namespace hvs
