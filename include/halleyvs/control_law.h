/**
 * @file control_law.h
 * @brief The common interface of the control laws of Marey & Chaumette, "A tentative to reach a
 *        visual singular configuration using Halley's method".
 *
 * A law is a small immutable object: gains go into its constructor, compute() maps one iteration's
 * state to a camera twist and keeps nothing between iterations. Everywhere e = s - s*.
 */
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

namespace hvs {

/// One iteration's inputs, for k features.
struct ServoState {
  vpColVector s;                ///< current features (k)
  vpColVector s_star;           ///< desired features s* (k)
  vpMatrix L;                   ///< k x 6 interaction matrix at s (current depths)
  vpMatrix L_star;              ///< k x 6 interaction matrix at s* (desired depths)
  std::vector<vpMatrix> H;      ///< k Hessians (6 x 6) at s, in the order of s
  std::vector<vpMatrix> H_star; ///< k Hessians (6 x 6) at s*, in the order of s
};

/// Gains of the laws (the paper's values are the defaults).
struct LawParams {
  double lambda = 0.5;         ///< gain of every law (1/s)
  double lambda1 = 1.0;        ///< gain of the inner Newton step of K, K*, Ki (dimensionless)
  double svd_threshold = 1e-4; ///< relative: sv <= threshold * largest count as zero (as vpMatrix::pseudoInverse)
  /// Damping mu >= 0 of DLS, KDLS, KiDLS (absolute, in the units of the singular values of L, i.e. of L's
  /// entries: 1/m for the translation columns of image points, 1 for their rotation columns) and of LM
  /// (dimensionless factor of diag(L^T L)). The other laws ignore it. mu = 0 undamps: the thresholded
  /// pseudo-inverse again (DLS = C, KDLS = K, KiDLS = Ki). The default sits between sigma_6 <= 6e-4 and
  /// sigma_5 = 9e-3 of L near the paper's singular goal (test DampedLaws.DefaultDampingSits...).
  double damping = 3e-3;
};

/// One iteration's output.
struct LawResult {
  vpColVector v;               ///< camera twist (vx, vy, vz, wx, wy, wz) in the camera frame, m/s and rad/s
  vpMatrix control_matrix;     ///< the matrix that is (pseudo- or damped-) inverted (L*, L, (L+L*)/2, K1, K_s,
                               ///< K_s*, K_i; L for G; L for DLS; L^T L + mu diag(L^T L) for LM; the damped
                               ///< K_s, K_i for KDLS, KiDLS; see laws.h)
  unsigned int rank = 0;       ///< rank of control_matrix under svd_threshold
  vpColVector singular_values; ///< singular values of control_matrix, largest first
};

/// A control law: v = f(state). Implementations are immutable and thread-safe to call.
class ControlLaw
{
public:
  virtual ~ControlLaw() = default;
  /// Computes the twist for one iteration. Throws hvs::Exception on mismatched sizes or non-finite input.
  virtual LawResult compute(const ServoState &state) const = 0;
  /// The name accepted by makeLaw() ("D", "C", "M", "G", "N", "K", "Ks", "Ki", "DLS", "LM", "KDLS", "KiDLS").
  virtual std::string name() const = 0;
  /// Whether compute() reads the current Hessians H (N, K, Ki, KDLS, KiDLS; K* reads only H*, which a loop
  /// computes once at the desired pose). A law that does not still needs H sized (validateServoState()), but a
  /// caller with costly Hessians may pass zeros.
  virtual bool usesHessians() const { return true; }
};

/// Builds the law called `name` (one of lawNames()). Throws hvs::Exception listing the valid names otherwise.
std::unique_ptr<ControlLaw> makeLaw(const std::string &name, const LawParams &params = {});

/// The names makeLaw() accepts: the paper's D, C, M, G, N, K, Ks, Ki in its order, then the damped laws
/// DLS, LM, KDLS, KiDLS (the paper's future work).
std::vector<std::string> lawNames();

/**
 * @brief Checks the contract of ControlLaw::compute(): k = size of s >= 1; s* has k rows; L and L* are
 *        k x 6; H and H* hold k matrices, each 6 x 6; every entry is finite.
 *
 * Throws hvs::Exception whose message starts with `who` and names what is wrong and the value, e.g.
 * "hvs::LawK: H has 5 Hessians, expected 6 (one per feature of s)" or "hvs::LawC: L(2,3) = nan".
 */
void validateServoState(const ServoState &state, const std::string &who = "hvs::validateServoState");

/**
 * @brief Checks gains: lambda and lambda1 finite and > 0, svd_threshold finite and in (0, 1), damping finite
 *        and >= 0.
 *
 * Throws hvs::Exception whose message starts with `who` and names the field and its value.
 */
void validateLawParams(const LawParams &params, const std::string &who = "hvs::validateLawParams");

} // namespace hvs
