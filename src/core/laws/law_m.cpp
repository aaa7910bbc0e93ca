#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawM::LawM(const LawParams &params) : ParametrizedLaw(params, "hvs::LawM") {}

LawResult LawM::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawM");
  // (L + L*)/2, as vpServo::MEAN.
  const detail::RowMatrixX6 Lm = (detail::view(state.L) + detail::view(state.L_star)) / 2.0;
  const detail::PinvSolve p = detail::pinvSolve(Lm, detail::error(state), params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, Lm, p.rank, p.sv);
}

} // namespace hvs
