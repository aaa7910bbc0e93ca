/**
 * @file target.h
 * @brief What the camera looks at, as one part of the loop: a target holds its own geometry (its features at a
 *        pose, the 3-D points the camera images, their depths, the pose errors modulo its symmetry) and turns one
 *        iteration's measurement and depths into the interaction matrix and the Hessians the laws read.
 *
 * Two targets: PointTarget (point_target.h: N points, analytic L and H of point_features.h) and CircleTarget
 * (circle_target.h: the ellipse of a circle, numerical L and H of numerical_features.h). Each sensor reads the
 * target from here; nothing else in the loop knows which target it runs.
 */
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/control_law.h>
#include <halleyvs/simulation/run_status.h>
#include <halleyvs/simulation/scenario.h>

namespace hvs {

/// One iteration's measurement, as a sensor delivers it.
struct Measurement {
  vpColVector s;                         ///< measured features (k, normalized units)
  std::vector<std::array<double, 2>> xy; ///< the measured image points (normalized x, y): the target points,
                                         ///< the circle's contour points, or the tracked dots' centroids
  /// Dots re-detected so far in the run by a sensor that tracks them (ImageDotSensor::recoveries()); absent for
  /// a sensor that tracks nothing.
  std::optional<unsigned int> recoveries;
  /// With occlusions (scenario key occlusions): whether each point was measured in this frame; a hidden point's xy
  /// is what a tracker reports for it (the image sensor's prediction, the point sensors' last measured point), never
  /// a measurement. Empty without occlusions: every point measured.
  std::vector<bool> visible;
};

/// s = (x1, y1, ..., xN, yN) of the image points xy (resized in place: no allocation at a constant N).
void stackImagePoints(const std::vector<std::array<double, 2>> &xy, vpColVector &s);

/// The depths the loop uses in L and H at one iteration, and the pose they come from.
struct DepthEstimate {
  std::vector<double> Z;   ///< depth of each of Target::depthCount() entries (m)
  vpHomogeneousMatrix cMo; ///< the pose they belong to: the true pose, the desired pose or the filter's estimate
  bool at_desired = false; ///< the desired pose's ("desired" depth): a target may then take L = L*, H = H*
};

/// A target (see the file comment). Implementations are immutable.
class Target
{
public:
  virtual ~Target() = default;
  /// Number k of features: 2N for N points, 5 for a circle's ellipse.
  virtual std::size_t featureCount() const = 0;
  /// Number of depths (IterationRow::Z): N for N points, 1 for a circle (its centre).
  virtual std::size_t depthCount() const = 0;
  /// The 3-D points the camera images, in the target frame: the points, or the circle's contour points.
  virtual const std::vector<vpPoint> &imagedPoints() const = 0;
  /// "point " or "contour point ": how messages name one of imagedPoints().
  virtual std::string imagedPointName() const = 0;
  /// Whether the whole target is in front of the camera at cMo.
  virtual bool inFront(const vpHomogeneousMatrix &cMo) const = 0;
  /// The exact features at cMo, without noise. Throws hvs::Exception if !inFront(cMo).
  virtual vpColVector features(const vpHomogeneousMatrix &cMo) const = 0;
  /// The true depths at cMo (depthCount() values, m) into `Z` (resized).
  virtual void depths(const vpHomogeneousMatrix &cMo, std::vector<double> &Z) const = 0;
  /// Translation (mm) and rotation (deg) of cdMo * cMo^-1, modulo the motions the target's image cannot show.
  virtual void poseErrors(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                          double &r_deg) const = 0;
  /// The pixel scale of each feature (see featurePixelScales() in simulation.h), from s* at cdMo.
  virtual std::vector<double> pixelScales(const CameraSpec &camera, const vpHomogeneousMatrix &cdMo) const = 0;
  /// state.s_star = s_star; L*, H* at the desired pose cdMo (with the desired depths and s_star).
  virtual void linearizeDesired(const vpColVector &s_star, const vpHomogeneousMatrix &cdMo,
                                ServoState &state) const = 0;
  /**
   * @brief state.L and state.H at the current iteration, from the measurement and the depths; state.s must hold
   *        m.s. With hessians false, a target whose Hessians are costly may leave H at zero.
   * @return a Stop when the derivatives cannot be computed there (the run ends `diverged`).
   */
  virtual std::optional<Stop> linearize(const Measurement &m, const DepthEstimate &d, bool hessians,
                                        ServoState &state) const = 0;
};

/// The scenario's target: a PointTarget or a CircleTarget. Precondition: a valid scenario.
std::unique_ptr<Target> makeTarget(const Scenario &scenario);

/// Translation (mm) and rotation (deg) of the transformation cdMc.
void transformErrors(const vpHomogeneousMatrix &cdMc, double &t_mm, double &r_deg);

} // namespace hvs
