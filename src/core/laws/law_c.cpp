#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawC::LawC(const LawParams &params) : ParametrizedLaw(params, "hvs::LawC") {}

LawResult LawC::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawC");
  const auto L = detail::view(state.L);
  const detail::PinvSolve p = detail::pinvSolve(L, detail::error(state), params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, L, p.rank, p.sv);
}

} // namespace hvs
