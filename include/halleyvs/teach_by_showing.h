/**
 * @file teach_by_showing.h
 * @brief How precisely s* alone defines a singular goal: the pose that best fits s* taught from N noisy frames,
 *        along the null twist of L*, to leading order (docs/teach-by-showing.md).
 *
 * Near the goal, with the camera moved by the constant twist xi for unit time (cdMc = exp(xi), the convention of
 * the Hessians, point_features.h), s(xi) = s* + L* xi + 1/2 [xi^T H*_i xi]_i + O(|xi|^3). Let L* (k x 6, k >= 6)
 * have rank 5: one unit null twist n (L* n = 0), and P the projector onto the orthogonal complement of range(L*).
 * Teaching averages N frames of Gaussian noise sigma per coordinate: s*_N = s* + w, w ~ N(0, sigma^2 / N I_k).
 * Write xi = beta + alpha n with beta orthogonal to n; for w -> 0, beta = O(|w|), alpha = O(|w|^1/2), and to
 * leading order (O(|w|)) the residual is L* beta + alpha^2 / 2 h - w, h_i = n^T H*_i n. beta absorbs the part in
 * range(L*), so the cost that remains is |alpha^2 / 2 h_p - P w|^2, h_p = P h, minimal at
 *
 *     alpha^2 = max(0, 2 h_p^T w / |h_p|^2),     beta = L*^+ (w - alpha^2 / 2 h),
 *
 * with two minima alpha = +-sqrt(alpha^2). Since h_p^T w / |h_p| ~ N(0, sigma^2 / N), with z ~ N(0, 1),
 *
 *     |alpha| = c sqrt(max(0, z)),   c = sqrt(2 sigma / (|h_p| sqrt(N))):
 *
 * P(alpha = 0) = 1/2 (the teaching error makes the goal itself look best), the quantile p > 1/2 of |alpha| is
 * c sqrt(Phi^-1(p)), E|alpha| = c 2^-1/4 Gamma(3/4) / sqrt(2 pi) = 0.4111 c and RMS = c (2 pi)^-1/4 = 0.6316 c.
 * So |alpha| scales as sigma^1/2 N^-1/4, where the five other directions scale as sigma N^-1/2.
 *
 * Next order. L* has a weak direction too (sigma_5 = 9.1e-3 at the paper's goal), so beta = L*^+ w is not small next
 * to alpha, and the residual along e = h_p / |h_p| is, to the next order,
 *
 *     |h_p| alpha^2 / 2 + b alpha - (e^T w - beta^T H_e beta / 2),   H_e = sum_i e_i H*_i,  beta = L*^+ w.
 *
 * The quadratic term of beta shifts the effective teaching error: alpha_2^2 = max(0, 2 (e^T w - beta^T H_e beta / 2)
 * / |h_p|) (teachingAlphaSquaredNextOrder()); its size relative to e^T w is rho_2 = sigma / sqrt(N) |M|_F / sqrt 2,
 * M = (L*^+)^T H_e L*^+ (teachingNextOrderRatio()), ~ N^-1/2. The linear term b alpha (from alpha n^T H*_i beta and the
 * third-order term in n, beta, beta, of the same order here because beta is large along the weak direction; not in
 * closed form here) shifts the two minima by -b / |h_p| and makes them unequal; apps/studies/sstar_study measures its
 * effect.
 */
#pragma once

#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

namespace hvs {

/// The leading-order law of the teaching error at a goal where L* has rank 5 (see the file comment).
struct TeachingAmbiguity {
  vpColVector null_twist;     ///< n (6): unit, L* n = 0, its component of largest magnitude > 0 (m, rad per unit alpha)
  vpColVector h;              ///< h (k): h_i = n^T H*_i n, the image's second-order response along n
  vpColVector h_perp;         ///< h_p (k): the part of h orthogonal to range(L*)
  vpMatrix projector;         ///< P (k x k): the projector onto the orthogonal complement of range(L*)
  vpMatrix L_pinv;            ///< L*^+ (6 x k), over the 5 singular values kept
  vpMatrix hessian_e;         ///< H_e (6 x 6) = sum_i e_i H*_i, e = h_p / |h_p|
  double smallest_kept = 0.0; ///< sigma_5 of L*
  double dropped = 0.0;       ///< sigma_6 of L* (below the threshold)
  double tilt_per_alpha = 0.0;        ///< |n_w|: rotation of the camera (rad) per unit alpha
  double translation_per_alpha = 0.0; ///< |n_v|: translation of the camera centre (m) per unit alpha
};

/**
 * @brief The ambiguity of L*, H* (the stacked features of one goal, as stackPointFeatures() returns them).
 * Precondition: L is k x 6 with k >= 6 and exactly one singular value <= threshold * the largest; H holds k
 * symmetric 6 x 6 matrices; |h_p| > 0 (else the null twist is not seen at second order either); threshold in
 * (0, 1). Throws hvs::Exception naming the bad value otherwise.
 */
TeachingAmbiguity teachingAmbiguity(const vpMatrix &L, const std::vector<vpMatrix> &H, double threshold = 1e-4);

/**
 * @brief The ambiguity of a point target (object-frame points, in measurement order) at the desired pose cdMo: L* and
 *        H* at the exact projection and depths. Precondition: every point in front at cdMo, L* of rank 5, as above.
 */
TeachingAmbiguity teachingAmbiguity(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo,
                                    double threshold = 1e-4);

/**
 * @brief alpha^2 = max(0, 2 h_p^T w / |h_p|^2): the squared distance along n of the best-fitting pose for the
 *        teaching error w = s*_N - s* (k). Precondition: w has k entries. Throws hvs::Exception otherwise.
 */
double teachingAlphaSquared(const TeachingAmbiguity &a, const vpColVector &w);

/**
 * @brief alpha_2^2 = max(0, 2 (e^T w - beta^T H_e beta / 2) / |h_p|), beta = L*^+ w: alpha^2 with the quadratic term of
 *        beta (see the file comment). Precondition: w has k entries. Throws hvs::Exception otherwise.
 */
double teachingAlphaSquaredNextOrder(const TeachingAmbiguity &a, const vpColVector &w);

/**
 * @brief The leading-order best-fitting pose xi = L*^+ (w - alpha^2 / 2 h) + branch alpha n (cdMc = exp(xi)), for
 *        branch +1 or -1 (the two minima). Precondition: w has k entries, branch is +1 or -1.
 */
vpColVector teachingPose(const TeachingAmbiguity &a, const vpColVector &w, int branch);

/**
 * @brief c = sqrt(2 sigma / (|h_p| sqrt(N))): the scale of |alpha| for noise sigma per coordinate (normalized units)
 *        and N frames. Precondition: sigma finite and > 0, frames >= 1. Throws hvs::Exception otherwise.
 */
double teachingAlphaScale(const TeachingAmbiguity &a, double sigma, unsigned int frames);

/**
 * @brief The quantile p of |alpha| / c, the law of the file comment: 0 for p <= 1/2, sqrt(Phi^-1(p)) above.
 *        Precondition: p in [0, 1). Throws hvs::Exception otherwise.
 */
double teachingAlphaQuantile(double p);

/**
 * @brief rho_2 = sigma / sqrt(N) |M|_F / sqrt 2 of the file comment: the typical size of the quadratic term of beta
 *        relative to the teaching error along e. Precondition: as teachingAlphaScale().
 */
double teachingNextOrderRatio(const TeachingAmbiguity &a, double sigma, unsigned int frames);

/// E|alpha| / c = 2^-1/4 Gamma(3/4) / sqrt(2 pi).
double teachingAlphaMean();

/// RMS(alpha) / c = (2 pi)^-1/4.
double teachingAlphaRms();

} // namespace hvs
