/**
 * @file point_features.h
 * @brief Image point features s = (x, y): interaction matrices and analytic Hessians, for one point
 *        and stacked for N points.
 *
 * Conventions are ViSP's: x = X/Z, y = Y/Z are normalized coordinates of a point (X, Y, Z) given in
 * the camera frame; the camera twist is v = (vx, vy, vz, wx, wy, wz), expressed in the camera frame,
 * in m/s and rad/s. A 3-D point fixed in the scene then moves in the camera frame as
 * dP/dt = -v - w x P.
 */
#pragma once

#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/feature_stack.h>

namespace hvs {

/**
 * @brief 2 x 6 interaction matrix of an image point, rows L_x and L_y (paper eq. 15-16):
 *
 *     L_x = [ -1/Z    0   x/Z   xy      -(1+x^2)  y ]
 *     L_y = [   0   -1/Z  y/Z   1+y^2   -xy      -x ]
 *
 * Precondition: x, y finite, Z finite and > 0, and the result finite (x = 1e308 overflows 1 + x^2). Throws
 * hvs::Exception naming the bad value otherwise.
 */
vpMatrix pointInteractionMatrix(double x, double y, double Z);

/**
 * @brief 6 x 6 symmetric Hessian H_x of the image coordinate x, defined by (paper eq. 17)
 *
 *     d2x/dt2 = L_x dv/dt + v^T H_x v.
 *
 * The entries are derived from dP/dt = -v - w x P and proven against second differences of the
 * exact motion under the exponential map (tests/test_hessians.cpp). Entry (3,5) differs from the
 * paper's printed matrix: it is -(1 + 4x^2)/(2Z), as the paper's own expansion of d2x/dt2 gives.
 *
 * Precondition: x, y finite, Z finite and > 0, and the result finite (x = 1e308 overflows 1 + x^2). Throws
 * hvs::Exception naming the bad value otherwise.
 */
vpMatrix pointHessianX(double x, double y, double Z);

/**
 * @brief 6 x 6 symmetric Hessian H_y of the image coordinate y: d2y/dt2 = L_y dv/dt + v^T H_y v.
 *
 * Precondition: x, y finite, Z finite and > 0, and the result finite (x = 1e308 overflows 1 + x^2). Throws
 * hvs::Exception naming the bad value otherwise.
 */
vpMatrix pointHessianY(double x, double y, double Z);

/// One image point: normalized coordinates and the depth used for its interaction matrix.
struct ImagePoint {
  double x = 0.0; ///< normalized image coordinate X/Z (dimensionless)
  double y = 0.0; ///< normalized image coordinate Y/Z (dimensionless)
  double Z = 1.0; ///< depth of the point in the camera frame (m), > 0
};

/// Features of N points stacked as s = (x1, y1, x2, y2, ...) (2N, dimensionless), with L (rows L_x1, L_y1, ...)
/// and the Hessians (H_x1, H_y1, ...) in the same order: a FeatureStack.
using PointFeatures = FeatureStack;

/**
 * @brief Stacks the features of N points, in the order given.
 *
 * Precondition: at least one point; each point as in pointInteractionMatrix(). The message of the
 * exception names the index of the bad point.
 */
PointFeatures stackPointFeatures(const std::vector<ImagePoint> &points);

/**
 * @brief Stacks the features of N ViSP feature points, reading x, y and Z from each of them.
 *
 * Same preconditions and order as the overload above.
 */
PointFeatures stackPointFeatures(const std::vector<vpFeaturePoint> &points);

} // namespace hvs
