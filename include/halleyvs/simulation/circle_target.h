/**
 * @file circle_target.h
 * @brief A circle target, seen as the ellipse s = (xc, yc, n20, n11, n02) of ViSP 3.5's vpFeatureEllipse: the home
 *        of a circle's geometry (its frame and contour in the target frame, its image in closed form, its depth,
 *        its pose errors modulo the turn about its axis) and its numerical L and H (numerical_features.h).
 */
#pragma once

#include <array>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/circle_image.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/target.h>

namespace hvs {

/**
 * @brief The circle's frame in the target frame, oMa: origin at the centre, z along the normal, x along
 *        normal x e where e is the target axis least aligned with the normal. Precondition: valid circle.
 */
vpHomogeneousMatrix circleFrame(const CircleSpec &circle);

/// The contour_points points of the circle in the target frame: oMa * (r cos a, r sin a, 0), a = 2 pi k / n.
std::vector<std::array<double, 3>> circleContour(const CircleSpec &circle);

/// A circle (see the file comment). Its image does not change when the camera turns about the circle's axis.
class CircleTarget final : public Target
{
public:
  /// Precondition: a circle as validateScenario() accepts it.
  explicit CircleTarget(const CircleSpec &circle);

  std::size_t featureCount() const override { return 5; }
  std::size_t depthCount() const override { return 1; }
  /// The contour points, circleContour().
  const std::vector<vpPoint> &imagedPoints() const override { return contour_; }
  std::string imagedPointName() const override { return "contour point "; }
  /// The whole circle in front: CameraCircle::smallestDepth() > 0.
  bool inFront(const vpHomogeneousMatrix &cMo) const override;
  /// circleImageFeatures() of circleInCamera(cMo).
  vpColVector features(const vpHomogeneousMatrix &cMo) const override;
  /// The depth of the centre.
  void depths(const vpHomogeneousMatrix &cMo, std::vector<double> &Z) const override;
  /**
   * Of the pose closest in rotation among those the image cannot tell from cMo (cMo turned about the circle's axis
   * by any phi): phi in closed form, the maximum of trace(R_d R_phi^T R^T).
   */
  void poseErrors(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                  double &r_deg) const override;
  /// (px, py, f / sqrt(n20*), f / sqrt(m*), f / sqrt(n02*)), f = sqrt(px py), m* = (n20* + n02*) / 2.
  std::vector<double> pixelScales(const CameraSpec &camera, const vpHomogeneousMatrix &cdMo) const override;
  /// L*, H* by differentiateFeatures() at cdMo (Hessians always: K* reads H*).
  void linearizeDesired(const vpColVector &s_star, const vpHomogeneousMatrix &cdMo, ServoState &state) const override;
  /// L = L*, H = H* at the desired pose (d.at_desired); otherwise differentiateFeatures() at d.cMo (H only if
  /// hessians). Stops the run when a stencil pose has no ellipse image.
  std::optional<Stop> linearize(const Measurement &m, const DepthEstimate &d, bool hessians,
                                ServoState &state) const override;
  /// The feature function cMo -> features(cMo), for differentiateFeatures().
  FeatureFunction featureFunction() const;

private:
  CircleSpec circle_;
  vpHomogeneousMatrix oMa_;
  std::vector<vpPoint> contour_;
};

} // namespace hvs
