#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawKiDLS::LawKiDLS(const LawParams &params) : ParametrizedLaw(params, "hvs::LawKiDLS") {}

LawResult LawKiDLS::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawKiDLS");
  const Eigen::VectorXd e = detail::error(state);
  // Damped inverse of each 1 x 6 row L_i: L_i^T / (|L_i|^2 + mu^2); zero for a zero row when mu = 0 (as Ki).
  const detail::RowMatrixX6 K = detail::rowwiseHalleyMatrix(detail::view(state.L), state.H, e, params_.lambda1,
                                                            params_.damping * params_.damping);
  const detail::PinvSolve p = detail::dampedSolve(K, e, params_.damping, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, K, p.rank, p.sv);
}

} // namespace hvs
