// Internal linear algebra of the laws (not installed): thresholded SVD, rank and pseudo-inverse of the
// k x 6 matrices of visual servoing, on Eigen, fixed-size when k = 6.
#pragma once

#include <Eigen/Core>

namespace hvs {
namespace detail {

/// A k x 6 matrix, row-major like vpMatrix, so that a vpMatrix can be mapped without a copy.
using RowMatrixX6 = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
using Matrix6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
/// At most six singular values, stored without a heap allocation.
using SingularValues = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;

/// Rank under a relative threshold, exactly as ViSP's vpMatrix::pseudoInverse(Ap, sv, svThreshold):
/// a singular value counts as non-zero when sv[i] > threshold * sv[0]. `sv` is sorted largest first.
/// A zero matrix (sv[0] = 0) has rank 0.
unsigned int relativeRank(const SingularValues &sv, double threshold);

/// Result of x = A^+ b for a k x 6 matrix A.
struct PinvSolve {
  Vector6 x;         ///< A^+ b, with the singular values <= threshold * largest taken as zero
  unsigned int rank; ///< rank of A under the threshold
  SingularValues sv; ///< the min(k, 6) singular values of A, largest first
};

/// One SVD of A (k x 6, k >= 1; fixed-size 6 x 6 when k = 6), then A^+ b. Precondition: b has k rows.
PinvSolve pinvSolve(const Eigen::Ref<const RowMatrixX6> &A, const Eigen::Ref<const Eigen::VectorXd> &b,
                    double threshold);

/// Singular values only (no singular vectors), for the laws that do not invert their matrix (G).
SingularValues singularValues(const Eigen::Ref<const RowMatrixX6> &A);

/// The full 6 x k pseudo-inverse A^+ under the relative threshold, with its rank and singular values.
Eigen::Matrix<double, 6, Eigen::Dynamic> pseudoInverse(const Eigen::Ref<const RowMatrixX6> &A, double threshold,
                                                       unsigned int *rank = nullptr, SingularValues *sv = nullptr);

/// Damped least squares for a k x 6 matrix A (Wampler; Nakamura & Hanafusa), from one SVD A = U S V^T:
///
///     x = A^T (A A^T + mu^2 I)^-1 b = (A^T A + mu^2 I)^-1 A^T b = sum_i sigma_i / (sigma_i^2 + mu^2) v_i u_i^T b,
///
/// so that |x| <= |b| / (2 mu). mu > 0 damps every singular value (the threshold is not used to solve); mu = 0
/// is exactly pinvSolve() (the thresholded pseudo-inverse, the limit of the damped inverse for sigma_i > 0).
/// rank and sv are those of A under `threshold`, as in pinvSolve(). Precondition: b has k rows, mu >= 0.
PinvSolve dampedSolve(const Eigen::Ref<const RowMatrixX6> &A, const Eigen::Ref<const Eigen::VectorXd> &b, double mu,
                      double threshold);

/// x = (A^T A)^+ A^T b for an m x 6 matrix A, the pseudo-inverse of the 6 x 6 matrix A^T A taken under the
/// relative threshold (its singular values sigma_i(A)^2 <= threshold * sigma_1(A)^2 count as zero), computed
/// from the SVD of A, not of A^T A (whose condition number is the square). rank and sv are those of A^T A.
/// Precondition: b has m rows.
PinvSolve normalPinvSolve(const Eigen::Ref<const RowMatrixX6> &A, const Eigen::Ref<const Eigen::VectorXd> &b,
                          double threshold);

} // namespace detail
} // namespace hvs
