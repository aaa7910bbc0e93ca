#include "spd_inverse.h"

#include <algorithm>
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
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  const Eigen::VectorXd d = llt.matrixL().toDenseMatrix().diagonal();
  const double ratio =
      llt.info() == Eigen::Success && d.maxCoeff() > 0.0 ? std::pow(d.minCoeff() / d.maxCoeff(), 2) : 0.0;
  if (!(ratio > 1e-15))
    throw Exception(vpException::badValue,
                    who +
                        ": the matrix to invert is singular to double precision (not positive definite, or its "
                        "Cholesky diagonal's squared ratio below 1e-15), got a ratio of " +
                        formatNumber(ratio));
  return S.inverseByLU();
}

} // namespace hvs
