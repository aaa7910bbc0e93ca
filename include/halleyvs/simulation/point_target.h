/**
 * @file point_target.h
 * @brief A target of N >= 3 points (the paper's three), seen as s = (x1, y1, ..., xN, yN): L and H analytic
 *        (point_features.h, paper eqs. 15, 16 and the Hessians of Section IV) at the measured x, y and the depths.
 */
#pragma once

#include <halleyvs/simulation/target.h>

namespace hvs {

/// N points in the target frame (see the file comment).
class PointTarget final : public Target
{
public:
  /// Precondition: points as validateScenario() accepts them (>= 3, finite, not collinear).
  explicit PointTarget(const std::vector<std::array<double, 3>> &points);

  std::size_t featureCount() const override { return 2 * points_.size(); }
  std::size_t depthCount() const override { return points_.size(); }
  const std::vector<vpPoint> &imagedPoints() const override { return points_; }
  std::string imagedPointName() const override { return "point "; }
  /// Every point at Z > 0.
  bool inFront(const vpHomogeneousMatrix &cMo) const override;
  /// (x_i, y_i) = (X_i / Z_i, Y_i / Z_i), as vpPoint::track(cMo).
  vpColVector features(const vpHomogeneousMatrix &cMo) const override;
  void depths(const vpHomogeneousMatrix &cMo, std::vector<double> &Z) const override;
  /// Of cdMo * cMo^-1: three points in general position fix the pose.
  void poseErrors(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                  double &r_deg) const override;
  /// (px, py, px, py, ...).
  std::vector<double> pixelScales(const CameraSpec &camera, const vpHomogeneousMatrix &cdMo) const override;
  /// L*, H* at the points of s_star with the depths of cdMo.
  void linearizeDesired(const vpColVector &s_star, const vpHomogeneousMatrix &cdMo, ServoState &state) const override;
  /// L, H at the points of m.s with the depths d.Z (never fails).
  std::optional<Stop> linearize(const Measurement &m, const DepthEstimate &d, bool hessians,
                                ServoState &state) const override;

private:
  std::vector<vpPoint> points_;
};

} // namespace hvs
