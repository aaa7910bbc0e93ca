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

PinvSolve dampedSolve(const Eigen::Ref<const RowMatrixX6> &A, const Eigen::Ref<const Eigen::VectorXd> &b, double mu,
                      double threshold)
{
  if (mu == 0.0)
    return pinvSolve(A, b, threshold);
  return withSvd(A, kThin, [&](const auto &svd) {
    PinvSolve out;
    out.sv = svd.singularValues();
    out.rank = relativeRank(out.sv, threshold);
    const Eigen::Index n = out.sv.size();
    // x = V diag(sigma / (sigma^2 + mu^2)) U^T b over all min(k, 6) singular values; each gain <= 1 / (2 mu).
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1> c = svd.matrixU().leftCols(n).transpose() * b;
    const double mu2 = mu * mu;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double s = out.sv[i], den = s * s + mu2;
      c[i] = den > 0.0 ? c[i] * (s / den) : 0.0;
    }
    out.x = svd.matrixV().leftCols(n) * c;
    return out;
  });
}

PinvSolve normalPinvSolve(const Eigen::Ref<const RowMatrixX6> &A, const Eigen::Ref<const Eigen::VectorXd> &b,
                          double threshold)
{
  return withSvd(A, kThin, [&](const auto &svd) {
    const SingularValues sa = svd.singularValues();
    PinvSolve out;
    out.sv = sa.array().square(); // singular values of A^T A (the first min(m, 6); the others are 0)
    if (out.sv.size() < 6) {
      const Eigen::Index m = out.sv.size();
      out.sv.conservativeResize(6);
      out.sv.tail(6 - m).setZero();
    }
    out.rank = relativeRank(out.sv, threshold);
    const Eigen::Index r = out.rank;
    // (A^T A)^+ A^T b = V_r diag(1 / sigma_r) U_r^T b.
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1> c = svd.matrixU().leftCols(r).transpose() * b;
    c.array() /= sa.head(r).array();
    out.x = svd.matrixV().leftCols(r) * c;
    return out;
  });
}

} // namespace detail
} // namespace hvs
