/**
 * @file depth_source.h
 * @brief Where the depths of L and H come from, as one part of the loop (scenario key `depth`):
 *   - TrueDepth ("true"): the simulator's depths at the true pose (an oracle, for study);
 *   - DesiredDepth ("desired"): the constant depths of the desired pose;
 *   - PoseFilterDepth ("pose", the paper's choice): ThreePointPoseEstimator (pose_estimator.h), initialised at the
 *     first frame (with servo.rest_frames > 1: the mean of the frames at rest and the first frame) with the desired
 *     pose as prior, then predicted with the twist the loop sent at the previous iteration and corrected with the
 *     measured image points (with occlusions, the visible ones: Measurement::visible).
 */
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/target.h>

namespace hvs {

class ThreePointPoseEstimator;

/// A depth source (see the file comment).
class DepthSource
{
public:
  virtual ~DepthSource() = default;
  /**
   * @brief The depths of iteration `it` into `d`.
   * @param it the iteration, from 0
   * @param m this iteration's measurement
   * @param cMo_true the true pose: read by TrueDepth only
   * @param v_sent the twist sent to the robot at iteration it - 1 (zeros at it = 0), m/s and rad/s
   * @param d the depths and the pose they belong to (out)
   * @return a Stop (`diverged`) when an estimated depth is not finite or not > 0
   */
  virtual std::optional<Stop> estimate(unsigned int it, const Measurement &m, const vpHomogeneousMatrix &cMo_true,
                                       const vpColVector &v_sent, DepthEstimate &d) = 0;
  /// A frame measured at rest before iteration 0 (servo.rest_frames - 1 of them, in order); ignored by default.
  virtual void atRest(const Measurement &) {}
};

/// "true": d.Z = the target's depths at the true pose, d.cMo = the true pose.
class TrueDepth final : public DepthSource
{
public:
  /// `target` outlives the source.
  explicit TrueDepth(const Target &target) : target_(target) {}
  std::optional<Stop> estimate(unsigned int it, const Measurement &m, const vpHomogeneousMatrix &cMo_true,
                               const vpColVector &v_sent, DepthEstimate &d) override;

private:
  const Target &target_;
};

/// "desired": d.Z = the depths at cdMo, d.cMo = cdMo, d.at_desired (the same at every iteration).
class DesiredDepth final : public DepthSource
{
public:
  /// The target's depths at the desired pose cdMo, computed once.
  DesiredDepth(const Target &target, const vpHomogeneousMatrix &cdMo);
  std::optional<Stop> estimate(unsigned int it, const Measurement &m, const vpHomogeneousMatrix &cMo_true,
                               const vpColVector &v_sent, DepthEstimate &d) override;

private:
  DepthEstimate desired_;
};

/// "pose": the filter's depths and pose; never reads cMo_true. Point targets only.
class PoseFilterDepth final : public DepthSource
{
public:
  /// The filter's image noise: max(noise.sigma_px, 0.01) px (a noise-free run is given 0.01 px).
  PoseFilterDepth(const Scenario &scenario, const Target &target);
  ~PoseFilterDepth() override;
  std::optional<Stop> estimate(unsigned int it, const Measurement &m, const vpHomogeneousMatrix &cMo_true,
                               const vpColVector &v_sent, DepthEstimate &d) override;
  void atRest(const Measurement &m) override { rest_.push_back(m.xy); }

private:
  std::unique_ptr<ThreePointPoseEstimator> filter_;
  std::vector<std::vector<std::array<double, 2>>> rest_; // the frames at rest
  vpHomogeneousMatrix cdMo_;
  double dt_;
};

/// The scenario's depth source. Precondition: a valid scenario; `target` outlives it.
std::unique_ptr<DepthSource> makeDepthSource(const Scenario &scenario, const Target &target);

} // namespace hvs
