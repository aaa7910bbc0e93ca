#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawGradient::LawGradient(const LawParams &params) : ParametrizedLaw(params, "hvs::LawGradient") {}

LawResult LawGradient::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawGradient");
  const auto L = detail::view(state.L);
  const detail::Vector6 g = L.transpose() * detail::error(state);
  const detail::SingularValues sv = detail::singularValues(L);
  return detail::makeResult(g, params_.lambda, L, detail::relativeRank(sv, params_.svd_threshold), sv);
}

} // namespace hvs
