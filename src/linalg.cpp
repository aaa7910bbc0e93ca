#include "linalg.h"

#include <Eigen/SVD>

namespace hvs {
namespace detail {
namespace {

// Fixed-size SVD for the 6 x 6 case (three points), dynamic thin SVD otherwise.
template <typename Fn> auto withSvd(const Eigen::Ref<const RowMatrixX6> &A, unsigned int options, Fn &&fn)
{
  if (A.rows() == 6) {
    const Eigen::Matrix<double, 6, 6> A6 = A;
    const bool full = options != 0;
    Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(
        A6, full ? static_cast<unsigned int>(Eigen::ComputeFullU | Eigen::ComputeFullV) : 0u);
    return fn(svd);
  }
  const Eigen::MatrixXd Ad = A;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ad, options);
  return fn(svd);
}

constexpr unsigned int kThin = Eigen::ComputeThinU | Eigen::ComputeThinV;

} // namespace

unsigned int relativeRank(const SingularValues &sv, double threshold)
{
  if (sv.size() == 0)
    return 0;
  const double floor = threshold * sv[0];
  unsigned int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv[i] > floor)
      ++rank;
  return rank;
}

PinvSolve pinvSolve(const Eigen::Ref<const RowMatrixX6> &A, const Eigen::Ref<const Eigen::VectorXd> &b,
                    double threshold)
{
  return withSvd(A, kThin, [&](const auto &svd) {
    PinvSolve out;
    out.sv = svd.singularValues();
    out.rank = relativeRank(out.sv, threshold);
    const Eigen::Index r = out.rank;
    // x = V_r diag(1/sv_r) U_r^T b
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1> c = svd.matrixU().leftCols(r).transpose() * b;
    c.array() /= out.sv.head(r).array();
    out.x = svd.matrixV().leftCols(r) * c;
    return out;
  });
}

SingularValues singularValues(const Eigen::Ref<const RowMatrixX6> &A)
{
  return withSvd(A, 0u, [](const auto &svd) { return SingularValues(svd.singularValues()); });
}

Eigen::Matrix<double, 6, Eigen::Dynamic> pseudoInverse(const Eigen::Ref<const RowMatrixX6> &A, double threshold,
                                                       unsigned int *rank, SingularValues *sv)
{
  return withSvd(A, kThin, [&](const auto &svd) {
    const SingularValues s = svd.singularValues();
    const unsigned int r = relativeRank(s, threshold);
    if (rank)
      *rank = r;
    if (sv)
      *sv = s;
    const Eigen::Index n = r;
    Eigen::Matrix<double, 6, Eigen::Dynamic> P =
        svd.matrixV().leftCols(n) * s.head(n).cwiseInverse().asDiagonal() * svd.matrixU().leftCols(n).transpose();
    return P;
  });
}

} // namespace detail
} // namespace hvs
