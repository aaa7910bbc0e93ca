/**
 * @file circle_image.h
 * @brief A circle seen by the camera, in closed form: its centre, normal and radius in the camera frame, and its
 *        image, the ellipse (xc, yc, n20, n11, n02) of ViSP 3.5's vpFeatureEllipse (the feature of circleFeatures(),
 *        numerical_features.h, and of the simulation's circle target).
 */
#pragma once

#include <array>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace hvs {

/// A circle in the camera frame.
struct CameraCircle {
  std::array<double, 3> centre{}; ///< centre (m)
  std::array<double, 3> normal{}; ///< unit normal of its plane
  double radius = 0.0;            ///< radius (m)
  /// The smallest depth of its points, centre_z - radius sqrt(1 - normal_z^2): > 0 iff the whole circle is in front.
  double smallestDepth() const;
};

/// The circle of centre `centre`, normal `normal` (any non-zero length) and radius `radius`, given in the object
/// frame, seen from cMo. Precondition: a non-zero normal.
CameraCircle circleInCamera(const vpHomogeneousMatrix &cMo, const std::array<double, 3> &centre,
                            const std::array<double, 3> &normal, double radius);

/**
 * @brief (xc, yc, n20, n11, n02) of the image of a circle of centre `centre`, unit normal `normal` (both in the
 *        camera frame, m) and radius `radius`: the conic m^T Q m = 0, m = (x, y, 1), of the rays through it,
 *        Q = d^2 I - d (c n^T + n c^T) + (|c|^2 - r^2) n n^T with d = n . c, then ellipseFeaturesFromConic().
 *
 * ViSP 3.5's vpCircle::projection() returns NaN moments at some poses within 1e-5 rad of parallel (a test shows
 * them); this closed form is finite wherever the image is an ellipse. Throws hvs::Exception otherwise: the camera
 * centre in the circle's plane (the image is a segment), or the circle crossing the camera's focal plane Z = 0
 * (a hyperbola or a parabola). Q does not change with the sign of the normal nor with c -> -c, so a circle wholly
 * behind the camera gives the ellipse of its mirror image: the caller checks that the circle is in front
 * (CameraCircle::smallestDepth() > 0).
 */
vpColVector circleImageFeatures(const std::array<double, 3> &centre, const std::array<double, 3> &normal,
                                double radius);

} // namespace hvs
