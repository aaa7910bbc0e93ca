#include <halleyvs/laws.h>

#include "law_common.h"

namespace hvs {

LawLM::LawLM(const LawParams &params) : ParametrizedLaw(params, "hvs::LawLM") {}

LawResult LawLM::compute(const ServoState &state) const
{
  detail::checkState(state, "hvs::LawLM");
  const auto L = detail::view(state.L);
  const Eigen::Index k = L.rows();
  const double mu = params_.damping;
  // A = L^T L + mu diag(L^T L) = S^T S with S = [L ; sqrt(mu) diag(|L_col j|)], and L^T e = S^T [e ; 0].
  const detail::Vector6 d = L.colwise().squaredNorm().transpose();
  detail::RowMatrixX6 S = detail::RowMatrixX6::Zero(k + 6, 6);
  S.topRows(k) = L;
  S.bottomRows(6).diagonal() = (mu * d).cwiseSqrt();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(k + 6);
  b.head(k) = detail::error(state);
  const detail::PinvSolve p = detail::normalPinvSolve(S, b, params_.svd_threshold);
  detail::Matrix6 A = L.transpose() * L;
  A.diagonal() += mu * d;
  return detail::makeResult(p.x, params_.lambda, A, p.rank, p.sv);
}

} // namespace hvs
