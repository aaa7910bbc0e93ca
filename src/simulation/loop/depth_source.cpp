#include <halleyvs/simulation/depth_source.h>

#include <algorithm>
#include <cmath>

#include <halleyvs/pose_estimator.h>
#include <halleyvs/format_number.h>

namespace hvs {

std::optional<Stop> TrueDepth::estimate(unsigned int, const Measurement &, const vpHomogeneousMatrix &cMo_true,
                                        const vpColVector &, DepthEstimate &d)
{
  target_.depths(cMo_true, d.Z);
  d.cMo = cMo_true;
  d.at_desired = false;
  return std::nullopt;
}

DesiredDepth::DesiredDepth(const Target &target, const vpHomogeneousMatrix &cdMo)
{
  target.depths(cdMo, desired_.Z);
  desired_.cMo = cdMo;
  desired_.at_desired = true;
}

std::optional<Stop> DesiredDepth::estimate(unsigned int, const Measurement &, const vpHomogeneousMatrix &,
                                           const vpColVector &, DepthEstimate &d)
{
  d = desired_;
  return std::nullopt;
}

PoseFilterDepth::PoseFilterDepth(const Scenario &sc, const Target &target)
    : cdMo_(sc.desired_pose.matrix()), dt_(sc.servo.sampling_time)
{
  PoseEstimatorParams ep;
  // The filter needs sigma > 0: a noise-free run is given a 0.01 px measurement noise.
  ep.sigma_image = std::max(sc.noise.sigma_px, 0.01) / std::sqrt(sc.camera.px * sc.camera.py);
  filter_ = std::make_unique<ThreePointPoseEstimator>(target.imagedPoints(), ep);
}

PoseFilterDepth::~PoseFilterDepth() = default;

std::optional<Stop> PoseFilterDepth::estimate(unsigned int it, const Measurement &m, const vpHomogeneousMatrix &,
                                              const vpColVector &v_sent, DepthEstimate &d)
{
  if (it == 0 && rest_.empty())
    filter_->initialize(m.xy, cdMo_);
  else if (it == 0) {
    rest_.push_back(m.xy);
    filter_->initialize(rest_, cdMo_);
  } else if (m.visible.empty())
    filter_->update(v_sent, dt_, m.xy);
  else // a partial frame (occlusions): the visible points correct, the motion predicts the rest
    filter_->update(v_sent, dt_, m.xy, m.visible);
  d.Z = filter_->depths();
  d.cMo = filter_->cMo();
  d.at_desired = false;
  for (std::size_t i = 0; i < d.Z.size(); ++i)
    if (!std::isfinite(d.Z[i]) || d.Z[i] <= 0.0)
      return Stop{RunStatus::Diverged, "the depth estimate of point " + std::to_string(i + 1) + " is " +
                                           (std::isfinite(d.Z[i]) ? formatNumber(d.Z[i]) : std::string("not finite"))};
  return std::nullopt;
}

std::unique_ptr<DepthSource> makeDepthSource(const Scenario &sc, const Target &target)
{
  switch (sc.depth) {
  case DepthMode::True:
    return std::make_unique<TrueDepth>(target);
  case DepthMode::Desired:
    return std::make_unique<DesiredDepth>(target, sc.desired_pose.matrix());
  case DepthMode::Pose:
    break;
  }
  return std::make_unique<PoseFilterDepth>(sc, target);
}

} // namespace hvs
