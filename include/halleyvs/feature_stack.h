/**
 * @file feature_stack.h
 * @brief k features with their interaction matrix and Hessians, stacked in one order: what stackPointFeatures()
 *        (point_features.h, analytic) and differentiateFeatures() (numerical_features.h, numerical) both return,
 *        and the one call that turns a current and a desired stack into a ServoState.
 */
#pragma once

#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <halleyvs/control_law.h>

namespace hvs {

/// Features s, L and the Hessians, in the same order (PointFeatures and FeatureDerivatives are this type).
struct FeatureStack {
  vpColVector s;           ///< features (k)
  vpMatrix L;              ///< k x 6 interaction matrix: s' = L v
  std::vector<vpMatrix> H; ///< k Hessians (6 x 6, symmetric): s_i'' = L_i v' + v^T H_i v
};

/// The ServoState of the current and desired stacks: s, s*, L, L*, H, H*.
/// Precondition: both have the same k. Throws hvs::Exception otherwise.
ServoState servoState(const FeatureStack &current, const FeatureStack &desired);

} // namespace hvs
