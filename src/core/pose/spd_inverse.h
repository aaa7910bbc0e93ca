// The inverse of a symmetric positive-definite matrix (an innovation covariance L P L^T + R, an information matrix),
// checked before ViSP inverts it: vpMatrix::inverseByLU() goes through GSL, whose error handler aborts the process on
// a singular matrix instead of throwing (the fuzzer reached it through a huge odometry error, docs/fuzzing.md).
// Internal to halleyvs::core.
#pragma once

#include <string>

#include <visp3/core/vpMatrix.h>

namespace hvs {

/// S^-1 = S.inverseByLU() (ViSP's, so that results stay those of the unchecked call) when S is square, finite and
/// positive definite to double precision (Eigen's LLT factorizes it). Otherwise throws hvs::Exception
/// (vpException::badValue, or dimensionError when S is not square) "<who>: ... got <what>". A finite matrix whose
/// factorization succeeds may still be ill-conditioned: the check refuses what cannot be a covariance, not what is
/// merely imprecise (so that no valid input that ran before is refused).
vpMatrix inverseSpd(const vpMatrix &S, const std::string &who);

} // namespace hvs
