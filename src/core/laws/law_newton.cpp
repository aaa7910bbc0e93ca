#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawNewton::LawNewton(const LawParams &params) : ParametrizedLaw(params, "hvs::LawNewton") {}

LawResult LawNewton::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawNewton");
  const auto L = detail::view(state.L);
  const Eigen::VectorXd e = detail::error(state);
  // K1 = L^T L + sum_i H_i e_i (eq. 5)
  detail::Matrix6 K1 = L.transpose() * L;
  for (Eigen::Index i = 0; i < e.size(); ++i)
    K1 += e[i] * detail::view6(state.H[static_cast<std::size_t>(i)]);
  const detail::Vector6 g = L.transpose() * e;
  const detail::PinvSolve p = detail::pinvSolve(K1, g, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, K1, p.rank, p.sv);
}

} // namespace hvs
