/**
 * @file numerical_features.h
 * @brief Interaction matrices and Hessians of any visual feature that can be computed from a pose, by
 *        differentiating it numerically along camera motion, so that the second-order laws of laws.h
 *        (N, K, Ks, Ki, KDLS, KiDLS) run on features other than image points: ellipses of circles, lines, ...
 *
 * The camera moves with a constant twist v = (vx, vy, vz, wx, wy, wz) (camera frame, m/s and rad/s) as the
 * simulator moves it: cMo(t) = vpExponentialMap::direct(v, t).inverse() * cMo. Then, as for the analytic point
 * Hessians of point_features.h (paper eq. 17),
 *
 *     s'(0) = L v,   s''(0) = [v^T H_1 v, ..., v^T H_k v]   (v constant).
 *
 * Column j of L is the fourth-order central first difference along e_j; H_i(j, j) the fourth-order central
 * second difference along e_j and, off the diagonal, polarization: H_i(j, l) = (q(e_j + e_l) - q(e_j - e_l)) / 4
 * with q(v) = s_i''(0) along v. 1 + 6 * 8 + 15 * 8 = 169 evaluations of the feature function per pose.
 */
#pragma once

#include <array>
#include <functional>
#include <vector>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpLine.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/control_law.h>
#include <halleyvs/feature_stack.h>

namespace hvs {

/// A visual feature as a function of the pose: cMo -> s (k values). It must be pure (same pose, same s).
using FeatureFunction = std::function<vpColVector(const vpHomogeneousMatrix &cMo)>;

/// Default time steps of the stencils, in s along a unit twist component, chosen by the test of the error
/// against the step (test_numerical_features.cpp, NumericalFeatures.StepIsAtTheErrorMinimum): each at the bottom
/// of its V between the h^4 truncation and the rounding, which grows as 1/h for L and as 1/h^2 for H.
constexpr double kJacobianStep = 2e-4; ///< for L
constexpr double kHessianStep = 5e-4;  ///< for H

/// Options of differentiateFeatures().
struct DifferentiationOptions {
  double jacobian_step = kJacobianStep; ///< time step h of the first-derivative stencil, for L (s), finite, > 0
  double hessian_step = kHessianStep;   ///< time step h of the second-derivative stencils, for H (s), finite, > 0
  std::array<double, 6> twist_scale{{1, 1, 1, 1, 1, 1}}; ///< length of probing twist j (m/s or rad/s), > 0
  std::vector<unsigned int> angles; ///< indices of s that are angles (rad): differences taken modulo 2 pi
  /// false: L only (1 + 24 evaluations), the Hessians are left zero, for laws that do not read them
  /// (ControlLaw::usesHessians()).
  bool hessians = true;
};

/// Features, interaction matrix and Hessians at one pose (s_i'' = v^T H_i v for a constant twist v): a FeatureStack.
using FeatureDerivatives = FeatureStack;

/// The pose after moving the camera for t seconds with the constant twist v (camera frame):
/// vpExponentialMap::direct(v, t).inverse() * cMo. Precondition: v has 6 rows.
vpHomogeneousMatrix moveCamera(const vpHomogeneousMatrix &cMo, const vpColVector &v, double t);

/**
 * @brief s, L and the Hessians of `f` at cMo by central differences along camera motion (see the file comment).
 *
 * Precondition: both steps and every twist_scale finite and > 0, every index of options.angles < k; f returns
 * the same number k >= 1 of finite values at every pose it is evaluated at. Throws hvs::Exception naming the
 * value otherwise.
 */
FeatureDerivatives differentiateFeatures(const FeatureFunction &f, const vpHomogeneousMatrix &cMo,
                                         const DifferentiationOptions &options = {});

/// The points' normalized coordinates s = (x1, y1, x2, y2, ...) as vpFeatureBuilder::create(vpFeaturePoint,
/// vpPoint) gives them after vpPoint::track(cMo). Throws hvs::Exception if a point is behind the camera (Z <= 0).
FeatureFunction pointFeatures(const std::vector<vpPoint> &points);

/// The ellipse of the circle, s = (xc, yc, n20, n11, n02) (ViSP 3.5's vpFeatureEllipse: centre and normalized
/// centred second-order moments): the values of vpCircle::track(cMo) and vpFeatureBuilder::create(vpFeatureEllipse,
/// vpCircle), computed in closed form by circleImageFeatures() (ellipse_fit.h), which stays finite at the poses
/// near parallel where ViSP 3.5's vpCircle::projection() returns NaN. Throws hvs::Exception if the circle has a
/// zero normal or radius, or (when called) if its image is not an ellipse.
FeatureFunction circleFeatures(const vpCircle &circle);

/// The image line of the 3-D line, s = (rho, theta) as vpFeatureBuilder::create(vpFeatureLine, vpLine) after
/// vpLine::track(cMo); theta = atan2(.) in (-pi, pi] jumps by 2 pi across pi: differentiate with
/// DifferentiationOptions::angles = {1}, which lineOptions() sets.
FeatureFunction lineFeatures(const vpLine &line);

/// Options for lineFeatures(): the default step and angles = {1} (theta).
DifferentiationOptions lineOptions();

} // namespace hvs
