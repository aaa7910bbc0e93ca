/**
 * @file information_bound.h
 * @brief The Cramer-Rao bound of the camera pose from N frames of a point target at rest: how precisely any
 *        unbiased estimator can know the pose from the images alone.
 *
 * With k image coordinates, each measured with independent Gaussian noise of std sigma (normalized units,
 * sigma_px / focal), and L the k x 6 interaction matrix at the pose, the Fisher information of the error twist
 * (point_features.h, pose_estimator.h) of N frames is N L^T L / sigma^2. Over the directions the image sees at
 * first order (the right singular vectors of L with singular value > threshold * the largest), the covariance of
 * any unbiased estimator is at least
 *
 *     C = sigma^2 / N (L^T L)^+ ,
 *
 * the pseudo-inverse leaving out the null directions (at the paper's singular goal, the one null twist of L*,
 * which the image sees at second order only). The 1-sigma bounds reported are sqrt(trace) of the translation and
 * rotation blocks of C: the RMS length of the translation error (mm) and of the rotation error vector (deg).
 */
#pragma once

#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

namespace hvs {

/// The bound of informationBound().
struct InformationBound {
  vpMatrix covariance;        ///< C (6 x 6, m^2, m rad, rad^2), error twist (v, w)
  double t_mm = 0.0;          ///< sqrt(trace C_tt) (mm): RMS translation error
  double r_deg = 0.0;         ///< sqrt(trace C_ww) (deg): RMS rotation error
  unsigned int rank = 0;      ///< directions counted (singular values of L above the threshold)
  double smallest_kept = 0.0; ///< the smallest singular value of L counted
};

/**
 * @brief C = sigma^2 / N (L^T L)^+ over the singular values of L above threshold * the largest (see the file comment).
 * Precondition: L has 6 columns; sigma > 0 and finite; frames >= 1; threshold in (0, 1).
 * Throws hvs::Exception naming the bad value otherwise.
 */
InformationBound informationBound(const vpMatrix &L, double sigma, unsigned int frames, double threshold = 1e-4);

/**
 * @brief The bound of a point target (object-frame points, in measurement order) seen at cMo by the camera `cam`: L
 *        is the stacked point interaction matrix at the exact projection and depths, sigma = sigma_px / sqrt(px py).
 * Precondition: at least one point, every point in front at cMo; sigma_px > 0; frames >= 1.
 */
InformationBound informationBound(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo,
                                  const vpCameraParameters &cam, double sigma_px, unsigned int frames,
                                  double threshold = 1e-4);

} // namespace hvs
