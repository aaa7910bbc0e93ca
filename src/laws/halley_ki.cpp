#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawKi::LawKi(const LawParams &params) : ParametrizedLaw(params, "hvs::LawKi") {}

LawResult LawKi::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawKi");
  const auto L = detail::view(state.L);
  const Eigen::VectorXd e = detail::error(state);
  const Eigen::Index k = L.rows();
  const double half = 0.5 * params_.lambda1;
  detail::RowMatrixX6 Ki(k, 6);
  for (Eigen::Index i = 0; i < k; ++i) {
    // Pseudo-inverse of the 1 x 6 row L_i: L_i^T / |L_i|^2, zero for a zero row. Its only singular
    // value |L_i| is never <= threshold * |L_i| unless it is zero, so the threshold changes nothing else.
    const double n2 = L.row(i).squaredNorm();
    Ki.row(i) = L.row(i);
    if (n2 > 0.0) {
      const detail::Vector6 wi = L.row(i).transpose() * (e[i] / n2); // L_i^+ e_i (eq. 12 without -lambda1)
      Ki.row(i) -= half * (wi.transpose() * detail::view6(state.H[static_cast<std::size_t>(i)]));
    }
  }
  const detail::PinvSolve p = detail::pinvSolve(Ki, e, params_.svd_threshold);
  return detail::makeResult(p.x, params_.lambda, Ki, p.rank, p.sv);
}

} // namespace hvs
