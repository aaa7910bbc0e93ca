/**
 * @file laws.h
 * @brief The control laws of Marey & Chaumette, "A tentative to reach a visual singular configuration
 *        using Halley's method", one small immutable class each.
 *
 * Everywhere e = s - s*, k is the number of features, L = L_s (k x 6) and L* = L_{s*}; H_i and H*_i
 * are the 6 x 6 Hessians of feature i at s and at s*. A^+ is the Moore-Penrose pseudo-inverse in which
 * the singular values <= svd_threshold * (largest) count as zero, as in ViSP's vpMatrix::pseudoInverse().
 * Every law returns v = -lambda A^+ b for its control matrix A (LawResult::control_matrix), except the
 * gradient, which does not invert anything.
 *
 * Gains come from LawParams in the constructor, which throws hvs::Exception if lambda or lambda1 is not
 * finite and > 0 or svd_threshold is not finite and in (0, 1). compute() throws hvs::Exception on an
 * inconsistent or non-finite ServoState (see validateServoState()); a singular matrix is not an error.
 */
#pragma once

#include <string>

#include <halleyvs/control_law.h>

namespace hvs {

/// Common part of the laws: the validated gains. Not a law by itself.
class ParametrizedLaw : public ControlLaw
{
public:
  /// The gains this law was built with.
  const LawParams &params() const { return params_; }

protected:
  /// Precondition: params valid (validateLawParams()); `who` names the class in the exception message.
  ParametrizedLaw(const LawParams &params, const char *who);
  LawParams params_;
};

/**
 * @brief D: v = -lambda L*^+ e (paper eq. 1 with eq. 2). Control matrix L*.
 */
class LawD final : public ParametrizedLaw
{
public:
  explicit LawD(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "D"; }
};

/**
 * @brief C: v = -lambda L^+ e (paper eq. 1 with eq. 3). Control matrix L = L_{s(t)}.
 */
class LawC final : public ParametrizedLaw
{
public:
  explicit LawC(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "C"; }
};

/**
 * @brief M: v = -lambda ((L + L*)/2)^+ e (paper eq. 1 with eq. 4). Control matrix (L + L*)/2, as
 *        vpServo::MEAN.
 */
class LawM final : public ParametrizedLaw
{
public:
  explicit LawM(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "M"; }
};

/**
 * @brief G, steepest descent: v = -lambda L^T e (paper Section II, after eq. 5). Nothing is inverted;
 *        the control matrix reported is L, with its rank and singular values.
 */
class LawGradient final : public ParametrizedLaw
{
public:
  explicit LawGradient(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "G"; }
};

/**
 * @brief N, Newton: v = -lambda K1^+ L^T e with K1 = L^T L + sum_i H_i e_i (paper eq. 5).
 *        Control matrix K1 (6 x 6).
 */
class LawNewton final : public ParametrizedLaw
{
public:
  explicit LawNewton(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "N"; }
};

/**
 * @brief K, Halley: v = -lambda K_s^+ e (paper eq. 10) with
 *
 *     K_s = L - (lambda1/2) [ e^T L^{+T} H_1 ; ... ; e^T L^{+T} H_k ],
 *
 * row i being (L^+ e)^T H_i: the second-order term of K2 = J + 1/2 [Dp^T H_i] evaluated at the
 * Newton step Dp = v1 = -lambda1 L^+ e (eq. 8). Control matrix K_s.
 */
class LawK final : public ParametrizedLaw
{
public:
  explicit LawK(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "K"; }
};

/**
 * @brief K* ("Ks"): v = -lambda K_{s*}^+ e (paper eq. 11) with
 *
 *     K_{s*} = L* - (lambda1/2) [ e^T L*^{+T} H*_1 ; ... ; e^T L*^{+T} H*_k ].
 *
 * Control matrix K_{s*}. When e is in the null space of L*^+, K_{s*} = L* and v = 0, as for D.
 */
class LawKStar final : public ParametrizedLaw
{
public:
  explicit LawKStar(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "Ks"; }
};

/**
 * @brief Ki, Halley feature by feature: v = -lambda K_i^+ e (paper eq. 13) with
 *
 *     K_i = L - (lambda1/2) [ e_1 L_1^{+T} H_1 ; ... ; e_k L_k^{+T} H_k ],
 *
 * where L_i is row i of L and L_i^+ = L_i^T / |L_i|^2 is the pseudo-inverse of that 1 x 6 row (eq. 12),
 * zero if the row is zero. Control matrix K_i.
 */
class LawKi final : public ParametrizedLaw
{
public:
  explicit LawKi(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "Ki"; }
};

} // namespace hvs
