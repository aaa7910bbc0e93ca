#include <halleyvs/simulation/reach.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include <visp3/core/vpMath.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {

ReachController::ReachController(const Scenario &sc, const ReachParams &p, std::string name)
    : name_(std::move(name)), task_(toldParams(sc, p)), view_(sc),
      measured_(sc.reach.odometry == OdometrySource::Measured)
{
  if (sc.target != TargetKind::Points)
    throw Exception(vpException::badValue, "hvs::ReachController: needs a point target, got circle");
  const std::vector<vpPoint> target = targetPoints(sc);
  configureTask(task_, sc);
  if (sc.reach.goal == GoalSource::Model) {
    task_.setDesiredPose(sc.desired_pose.matrix());
  } else {
    teaching_ = teachGoal(sc, p);
    if (!teaching_->done) // the run ends at its first iteration (finished()); a goal for the constructor's checks
      task_.setDesiredPose(roughGuess(sc.desired_pose.matrix()));
    else if (sc.reach.goal == GoalSource::Image)
      task_.setDesiredPose(teaching_->goal.cdMo); // believed exact, as a classical system does
    else
      task_.setDesiredPose(teaching_->goal);
  }
  cwMo_ = task_.getWaypoint();
  if (p.plan_waypoint && (!teaching_ || teaching_->done)) {
    const WaypointPlan plan = task_.getWaypointPlan();
    if (plan.feasible)
      planned_px_ = plan.peak_image_error_px;
  }
  for (std::size_t i = 0; i < target.size(); ++i) { // a waypoint the camera can servo on
    vpPoint q = target[i];
    q.track(cwMo_);
    const double u = sc.camera.u0 + sc.camera.px * q.get_x(), v = sc.camera.v0 + sc.camera.py * q.get_y();
    if (!(q.get_Z() > 0.0) || !(u >= 0.0 && u < sc.camera.width && v >= 0.0 && v < sc.camera.height))
      throw Exception(
          vpException::badValue,
          "hvs::ReachController: waypoint_fraction " + formatNumber(p.waypoint_fraction) + ", waypoint_depth " +
              formatNumber(p.waypoint_depth) + ": target point " + std::to_string(i + 1) + " is " +
              (q.get_Z() > 0.0 ? "outside the image at (" + formatNumber(u) + ", " + formatNumber(v) + ") px"
                               : "behind the camera (Z = " + formatNumber(q.get_Z()) + " m)") +
              " at the waypoint");
  }
  points_.resize(target.size());
}

LawResult ReachController::step(const ServoState &state)
{
  if (state.s.size() != 2 * points_.size())
    throw Exception(vpException::dimensionError, "hvs::ReachController: expected " +
                                                     std::to_string(2 * points_.size()) + " features, got " +
                                                     std::to_string(state.s.size()));
  xy_.resize(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i)
    xy_[i] = {state.s[static_cast<unsigned int>(2 * i)], state.s[static_cast<unsigned int>(2 * i + 1)]};
  LawResult res;
  res.v = view_.feed(task_, xy_, measured_ ? &fMc_ : nullptr, visible_.empty() ? nullptr : &visible_);
  // The diagnostics of the loop's L at the current depths.
  res.control_matrix = state.L;
  vpMatrix U = state.L;
  vpMatrix V;
  U.svd(res.singular_values, V);
  std::sort(res.singular_values.data, res.singular_values.data + res.singular_values.size(), std::greater<double>());
  const double s_max = res.singular_values.size() ? res.singular_values[0] : 0.0;
  for (unsigned int i = 0; i < res.singular_values.size(); ++i)
    res.rank += res.singular_values[i] > 1e-4 * s_max ? 1 : 0;
  return res;
}

std::optional<std::array<double, 2>> ReachController::predictedError() const
{
  if (!task_.hasPoseEstimate())
    return std::array<double, 2>{std::nan(""), std::nan("")};
  const PoseSigma s = task_.getPredictedError();
  return std::array<double, 2>{s.t_mm, s.r_deg};
}

std::optional<double> ReachController::plannedImageError() const
{
  if (task_.getStage() == ReachStage::Rest)
    return std::nullopt;
  return planned_px_;
}

std::optional<Stop> ReachController::finished() const
{
  if (teaching_ && !teaching_->done)
    return Stop{RunStatus::DwellLimit, "the teaching learnt no goal (" + teaching_->stage + " after " +
                                           std::to_string(teaching_->iterations) + " iterations)"};
  const ReachParams &p = task_.getParams();
  const auto sigmas = [&p](const PoseSigma &s) {
    return formatNumber(p.sigmas * s.t_mm) + " mm, " + formatNumber(p.sigmas * s.r_deg) + " deg";
  };
  if (task_.getStage() == ReachStage::Reached)
    return Stop{RunStatus::Converged, "the task reported the goal reached (" + formatNumber(p.sigmas) + " sigma " +
                                          sigmas(task_.getPredictedError()) + ")"};
  if (task_.getStage() == ReachStage::Unconfirmed) {
    const MotionConsistency &c = task_.getConsistency();
    return Stop{RunStatus::Converged,
                "the task held the goal but did not report it reached: its motion model was inconsistent with the "
                "image (the NIS of the window at frame " +
                    std::to_string(c.flagged_at) + " above its bound; worst window " + formatNumber(c.worst_ratio) +
                    " times the bound)"};
  }
  if (task_.getStage() == ReachStage::Arrived) // judged by the truth, as Reached (run_recorder.h)
    return Stop{RunStatus::Converged,
                "the task arrived at its best estimate of the goal without confirming it (" + task_.getConfirmNote() +
                    "); it promises " + sigmas(task_.getPredictedError()) + " at " + formatNumber(p.sigmas) + " sigma"};
  if (task_.getStage() == ReachStage::DwellLimit) // a teaching's (not this task's: the goal is given)
    return Stop{RunStatus::DwellLimit, "the dwell reached its limit of " + std::to_string(p.dwell_max) +
                                           " frames with the goal predicted to " + formatNumber(p.sigmas) + " sigma " +
                                           sigmas(task_.getPredictedError())};
  return std::nullopt;
}

} // namespace hvs
