#include "spd_inverse.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {

vpMatrix inverseSpd(const vpMatrix &S, const std::string &who)
{
  const unsigned int n = S.getRows();
  if (n == 0 || S.getCols() != n)
    throw Exception(vpException::dimensionError, who + ": expected a square matrix to invert, got " +
                                                     std::to_string(S.getRows()) + " x " + std::to_string(S.getCols()));
  Eigen::MatrixXd A(n, n);
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < n; ++j) {
      if (!std::isfinite(S[i][j]))
        throw Exception(vpException::badValue, who + ": the matrix to invert is not finite, got " +
                                                   std::to_string(S[i][j]) + " at (" + std::to_string(i) + ", " +
                                                   std::to_string(j) + ")");
      A(i, j) = S[i][j];
    }
  if (Eigen::LLT<Eigen::MatrixXd>(A).info() != Eigen::Success)
    throw Exception(vpException::badValue,
                    who +
                        ": the matrix to invert is not positive definite to double precision (its Cholesky "
                        "factorization fails), got a smallest diagonal entry of " +
                        formatNumber(A.diagonal().minCoeff()));
  return S.inverseByLU();
}

} // namespace hvs
