// The inverse of a symmetric positive-definite matrix (an innovation covariance L P L^T + R, an information matrix),
// checked before ViSP inverts it: vpMatrix::inverseByLU() goes through GSL, whose error handler aborts the process on
// a singular matrix instead of throwing (the fuzzer reached it through a huge odometry error, docs/fuzzing.md).
// Internal to halleyvs::core.
#pragma once

#include <string>

#include <visp3/core/vpMatrix.h>

namespace hvs {

/// S^-1 = S.inverseByLU() (ViSP's, so that results stay those of the unchecked call) when S is square, finite and
/// positive definite to double precision: its Cholesky factor exists (Eigen's LLT) and the ratio of its smallest to
/// largest diagonal entry, squared (a lower bound of 1 / cond(S)), is above 1e-15. Otherwise throws hvs::Exception
/// (vpException::badValue, or dimensionError when S is not square) "<who>: ... got <what>".
vpMatrix inverseSpd(const vpMatrix &S, const std::string &who);

} // namespace hvs
