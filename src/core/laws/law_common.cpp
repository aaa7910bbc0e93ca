#include "law_common.h"

#include <cmath>
#include <sstream>
#include <string>

#include <halleyvs/exception.h>
#include <halleyvs/laws.h>

namespace hvs {
namespace detail {
namespace {

[[noreturn]] void fail(const char *who, int code, const std::string &what)
{
  throw Exception(code, std::string(who) + ": " + what);
}

std::string number(double value)
{
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

void checkVector(const vpColVector &c, const char *name, const char *who)
{
  for (unsigned int i = 0; i < c.getRows(); ++i)
    if (!std::isfinite(c[i]))
      fail(who, vpException::badValue, std::string(name) + "[" + std::to_string(i) + "] = " + number(c[i]));
}

// The fast path of the checks below: no message is built unless something is wrong (building the names of
// the twelve Hessians cost a quarter of law C).
bool allFinite(const vpMatrix &A)
{
  return Eigen::Map<const Eigen::ArrayXd>(A.data, A.size()).allFinite(); // vectorised
}

void checkMatrix(const vpMatrix &A, const std::string &name, const char *who)
{
  const unsigned int n = A.size();
  for (unsigned int i = 0; i < n; ++i)
    if (!std::isfinite(A.data[i]))
      fail(who, vpException::badValue,
           name + "(" + std::to_string(i / A.getCols()) + "," + std::to_string(i % A.getCols()) +
               ") = " + number(A.data[i]));
}

std::string dims(const vpMatrix &A)
{
  return std::to_string(A.getRows()) + " x " + std::to_string(A.getCols());
}

void checkInteraction(const vpMatrix &A, const char *name, unsigned int k, const char *who)
{
  if (A.getRows() != k || A.getCols() != 6)
    fail(who, vpException::dimensionError,
         std::string(name) + " is " + dims(A) + ", expected " + std::to_string(k) +
             " x 6 (k x 6, k = " + std::to_string(k) + " features in s)");
  if (!allFinite(A))
    checkMatrix(A, name, who);
}

void checkHessians(const std::vector<vpMatrix> &H, const char *name, unsigned int k, const char *who)
{
  if (H.size() != k)
    fail(who, vpException::dimensionError,
         std::string(name) + " has " + std::to_string(H.size()) + " Hessians, expected " + std::to_string(k) +
             " (one per feature of s)");
  for (unsigned int i = 0; i < k; ++i) {
    if (H[i].getRows() == 6 && H[i].getCols() == 6 && allFinite(H[i]))
      continue;
    const std::string hi = std::string(name) + "[" + std::to_string(i) + "]";
    if (H[i].getRows() != 6 || H[i].getCols() != 6)
      fail(who, vpException::dimensionError, hi + " is " + dims(H[i]) + ", expected 6 x 6");
    checkMatrix(H[i], hi, who);
  }
}

void checkGain(double value, const char *name, const char *who)
{
  if (!std::isfinite(value) || value <= 0.0)
    fail(who, vpException::badValue,
         std::string(name) + " must be finite and > 0, got " + name + " = " + number(value));
}

} // namespace

void checkState(const ServoState &state, const char *who)
{
  const unsigned int k = state.s.getRows();
  if (k == 0)
    fail(who, vpException::dimensionError, "s is empty (k = 0), at least one feature is needed");
  if (state.s_star.getRows() != k)
    fail(who, vpException::dimensionError,
         "s_star has " + std::to_string(state.s_star.getRows()) + " rows, expected " + std::to_string(k) +
             " (the size of s)");
  checkVector(state.s, "s", who);
  checkVector(state.s_star, "s_star", who);
  checkInteraction(state.L, "L", k, who);
  checkInteraction(state.L_star, "L_star", k, who);
  checkHessians(state.H, "H", k, who);
  checkHessians(state.H_star, "H_star", k, who);
}

void checkParams(const LawParams &params, const char *who)
{
  checkGain(params.lambda, "lambda", who);
  checkGain(params.lambda1, "lambda1", who);
  const double t = params.svd_threshold;
  if (!std::isfinite(t) || t <= 0.0 || t >= 1.0)
    fail(who, vpException::badValue, "svd_threshold must be finite and in (0, 1), got svd_threshold = " + number(t));
  const double mu = params.damping;
  if (!std::isfinite(mu) || mu < 0.0)
    fail(who, vpException::badValue, "damping must be finite and >= 0, got damping = " + number(mu));
}

LawResult makeResult(const Vector6 &x, double lambda, const Eigen::Ref<const RowMatrixX6> &A, unsigned int rank,
                     const SingularValues &sv)
{
  LawResult r;
  r.v.resize(6, false);
  for (unsigned int i = 0; i < 6; ++i)
    r.v[i] = -lambda * x[static_cast<Eigen::Index>(i)];
  const auto k = static_cast<unsigned int>(A.rows());
  r.control_matrix.resize(k, 6, false, false);
  Eigen::Map<RowMatrixX6>(r.control_matrix.data, k, 6) = A;
  r.rank = rank;
  r.singular_values.resize(static_cast<unsigned int>(sv.size()), false);
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    r.singular_values[static_cast<unsigned int>(i)] = sv[i];
  return r;
}

RowMatrixX6 halleyMatrix(const Eigen::Ref<const RowMatrixX6> &A, const std::vector<vpMatrix> &H, const Vector6 &w,
                         double lambda1)
{
  const Eigen::Index k = A.rows();
  RowMatrixX6 K(k, 6);
  const double half = 0.5 * lambda1;
  for (Eigen::Index i = 0; i < k; ++i)
    K.row(i) = A.row(i) - half * (w.transpose() * view6(H[static_cast<std::size_t>(i)]));
  return K;
}

RowMatrixX6 rowwiseHalleyMatrix(const Eigen::Ref<const RowMatrixX6> &L, const std::vector<vpMatrix> &H,
                                const Eigen::Ref<const Eigen::VectorXd> &e, double lambda1, double mu2)
{
  const Eigen::Index k = L.rows();
  const double half = 0.5 * lambda1;
  RowMatrixX6 K(k, 6);
  for (Eigen::Index i = 0; i < k; ++i) {
    // With mu2 = 0 the only singular value |L_i| of the row is never <= threshold * |L_i| unless it is zero,
    // so the SVD threshold changes nothing here.
    const double den = L.row(i).squaredNorm() + mu2;
    K.row(i) = L.row(i);
    if (den > 0.0) {
      const Vector6 wi = L.row(i).transpose() * (e[i] / den); // L_i^+ e_i (eq. 12 without -lambda1)
      K.row(i) -= half * (wi.transpose() * view6(H[static_cast<std::size_t>(i)]));
    }
  }
  return K;
}

} // namespace detail

ParametrizedLaw::ParametrizedLaw(const LawParams &params, const char *who) : params_(params)
{
  detail::checkParams(params, who);
}

void validateServoState(const ServoState &state, const std::string &who)
{
  detail::checkState(state, who.c_str());
}

void validateLawParams(const LawParams &params, const std::string &who)
{
  detail::checkParams(params, who.c_str());
}

} // namespace hvs
