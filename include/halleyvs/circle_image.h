/**
 * @file circle_image.h
 * @brief A circle seen by the camera, in closed form: its centre, normal and radius in the camera frame, and its
 *        image, the ellipse (xc, yc, n20, n11, n02) of ViSP 3.5's vpFeatureEllipse (the feature of circleFeatures(),
 *        numerical_features.h, and of the simulation's circle target).
 */
#pragma once

#include <array>
#include <optional>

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

/**
 * @brief The centre (xc, yc) of the image of that circle, without the rest of circleImageFeatures(): the centre of the
 *        same conic, the solution of [Q00 Q01; Q01 Q11] (xc, yc) = -(Q02, Q12). It is the centroid of the disc's
 *        image (an ellipse's centroid is its centre), not the projection of the circle's centre: the perspective moves
 *        it by O(r^2 / Z^2) towards the image's border. No allocation: the pose filter's measurement of a dot
 *        (pose_estimator.h).
 * @return none where the image is not an ellipse (Q00 Q11 - Q01^2 <= 0: the circle crossing the focal plane, or seen
 *         edge-on). As circleImageFeatures(), a circle behind the camera gives its mirror's centre.
 */
std::optional<std::array<double, 2>> circleImageCentre(const std::array<double, 3> &centre,
                                                       const std::array<double, 3> &normal, double radius);

} // namespace hvs
