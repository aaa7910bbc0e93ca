/**
 * @file laws.h
 * @brief The control laws of Marey & Chaumette, "A tentative to reach a visual singular configuration
 *        using Halley's method", one small immutable class each.
 *
 * Everywhere e = s - s*, k is the number of features, L = L_s (k x 6) and L* = L_{s*}; H_i and H*_i
 * are the 6 x 6 Hessians of feature i at s and at s*. A^+ is the Moore-Penrose pseudo-inverse in which
 * the singular values <= svd_threshold * (largest) count as zero, as in ViSP's vpMatrix::pseudoInverse().
 * Every law returns v = -lambda A^+ b for its control matrix A (LawResult::control_matrix), except the
 * gradient, which does not invert anything, and the damped laws at the end (DLS, KDLS, KiDLS: damped inverse
 * `A^#_mu` in place of A^+; LM).
 *
 * Gains come from LawParams in the constructor, which throws hvs::Exception if lambda or lambda1 is not
 * finite and > 0, svd_threshold is not finite and in (0, 1), or damping is not finite and >= 0. compute() throws
 * hvs::Exception on an inconsistent or non-finite ServoState (see validateServoState()); a singular matrix is not
 * an error.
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
  LawParams params_; ///< the validated gains
};

/**
 * @brief D: v = -lambda L*^+ e (paper eq. 1 with eq. 2). Control matrix L*.
 */
class LawD final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawD(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "D"; }
  bool usesHessians() const override { return false; }
};

/**
 * @brief C: v = -lambda L^+ e (paper eq. 1 with eq. 3). Control matrix L = L_{s(t)}.
 */
class LawC final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawC(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "C"; }
  bool usesHessians() const override { return false; }
};

/**
 * @brief M: v = -lambda ((L + L*)/2)^+ e (paper eq. 1 with eq. 4). Control matrix (L + L*)/2, as
 *        vpServo::MEAN.
 */
class LawM final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawM(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "M"; }
  bool usesHessians() const override { return false; }
};

/**
 * @brief G, steepest descent: v = -lambda L^T e (paper Section II, after eq. 5). Nothing is inverted;
 *        the control matrix reported is L, with its rank and singular values.
 */
class LawGradient final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawGradient(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "G"; }
  bool usesHessians() const override { return false; }
};

/**
 * @brief N, Newton: v = -lambda K1^+ L^T e with K1 = L^T L + sum_i H_i e_i (paper eq. 5).
 *        Control matrix K1 (6 x 6).
 */
class LawNewton final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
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
  /// Throws hvs::Exception on invalid params (validateLawParams()).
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
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawKStar(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "Ks"; }
  bool usesHessians() const override { return false; } // H* only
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
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawKi(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "Ki"; }
};

// ---------------------------------------------------------------------------------------------
// Damped laws (the paper's conclusion: "combining Halley's method with the damped-least-squares method").
// A^#_mu = A^T (A A^T + mu^2 I)^-1 = (A^T A + mu^2 I)^-1 A^T = sum_i sigma_i / (sigma_i^2 + mu^2) v_i u_i^T is the
// damped inverse of A = sum_i sigma_i u_i v_i^T, computed from the SVD; |A^#_mu b| <= |b| / (2 mu) for any A,
// singular or not. mu = LawParams::damping; with mu = 0, A^#_0 is the thresholded A^+ of the laws above.
// The threshold only counts the rank reported (LawResult::rank) when mu > 0; it solves nothing.

/**
 * @brief DLS, damped least squares (Wampler 1986; Nakamura & Hanafusa 1986; paper refs. [16], [12]):
 *
 *     v = -lambda L^#_mu e = -lambda L^T (L L^T + mu^2 I)^-1 e.
 *
 * Control matrix L (its rank and singular values). |v| <= lambda |e| / (2 mu). mu = 0: C.
 */
class LawDLS final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawDLS(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "DLS"; }
  bool usesHessians() const override { return false; }
};

/**
 * @brief LM, Levenberg-Marquardt (Marquardt's scaling of the damping by the diagonal):
 *
 *     v = -lambda (L^T L + mu diag(L^T L))^+ L^T e,
 *
 * mu dimensionless. Control matrix A = L^T L + mu diag(L^T L) (6 x 6, as K1 of N), pseudo-inverted under the
 * threshold like K1, but computed from the SVD of the stacked [L ; sqrt(mu) diag(|L column j|)], whose
 * condition number is the square root of A's. A is regular for mu > 0 unless a column of L is zero.
 * mu = 0: (L^T L)^+ L^T e, i.e. C with the threshold applied to the squared singular values.
 */
class LawLM final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawLM(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "LM"; }
  bool usesHessians() const override { return false; }
};

/**
 * @brief KDLS, Halley with damped least squares: K (eq. 10) with both pseudo-inverses damped,
 *
 *     w = L^#_mu e                                     (inner Newton step, damped: v1 = -lambda1 w)
 *     K_mu = L - (lambda1/2) [ w^T H_1 ; ... ; w^T H_k ]
 *     v = -lambda K_mu^#_mu e                          (outer inverse, damped).
 *
 * Control matrix K_mu. |v| <= lambda |e| / (2 mu). mu = 0: K.
 */
class LawKDLS final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawKDLS(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "KDLS"; }
};

/**
 * @brief KiDLS, Ki (eq. 13) with both kinds of inverse damped,
 *
 *     L_i^# = L_i^T / (|L_i|^2 + mu^2)                  (damped inverse of the 1 x 6 row L_i, inner)
 *     K_i,mu = L - (lambda1/2) [ e_1 L_1^{#T} H_1 ; ... ; e_k L_k^{#T} H_k ]
 *     v = -lambda K_i,mu^#_mu e                         (outer inverse, damped).
 *
 * Control matrix K_i,mu. |v| <= lambda |e| / (2 mu). mu = 0: Ki.
 */
class LawKiDLS final : public ParametrizedLaw
{
public:
  /// Throws hvs::Exception on invalid params (validateLawParams()).
  explicit LawKiDLS(const LawParams &params = {});
  LawResult compute(const ServoState &state) const override;
  std::string name() const override { return "KiDLS"; }
};

} // namespace hvs
