#include <halleyvs/reach_task.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/robot/vpRobot.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/pose_estimator.h>

namespace hvs {

namespace {

[[noreturn]] void fail(const std::string &who, const std::string &what, int code = vpException::badValue)
{
  throw Exception(code, "hvs::ReachTask::" + who + ": " + what);
}

bool positive(double x)
{
  return std::isfinite(x) && x > 0.0;
}

vpColVector objectPoint(const vpPoint &p)
{
  return vpColVector({p.get_oX(), p.get_oY(), p.get_oZ()});
}

bool finitePose(const vpHomogeneousMatrix &M)
{
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      if (!std::isfinite(M[i][j]))
        return false;
  return true;
}

// The first target point behind the camera at cMo (1-based), or 0.
std::size_t firstBehind(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo, double &Z)
{
  for (std::size_t i = 0; i < target.size(); ++i) {
    vpPoint q = target[i];
    q.track(cMo);
    Z = q.get_Z();
    if (!(Z > 0.0))
      return i + 1;
  }
  return 0;
}

// Whether the estimate cMo is within t_mm and r_deg of cgMo (the twist between them).
bool withinOf(const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cgMo, double t_mm, double r_deg)
{
  const vpColVector e = vpExponentialMap::inverse(cMo * cgMo.inverse(), 1.0);
  double t2 = 0.0, r2 = 0.0;
  for (unsigned int k = 0; k < 3; ++k) {
    t2 += e[k] * e[k];
    r2 += e[k + 3] * e[k + 3];
  }
  return 1e3 * std::sqrt(t2) <= t_mm && vpMath::deg(std::sqrt(r2)) <= r_deg;
}

// Whether two matrices are equal entry by entry, exactly (ViSP's operator== allows an epsilon).
bool sameEntries(const vpArray2D<double> &a, const vpArray2D<double> &b)
{
  return a.getRows() == b.getRows() && a.getCols() == b.getCols() && std::equal(a.data, a.data + a.size(), b.data);
}

} // namespace

std::string toString(ReachStage stage)
{
  switch (stage) {
  case ReachStage::Rest:
    return "rest";
  case ReachStage::ToWaypoint:
    return "to-waypoint";
  case ReachStage::Dwell:
    return "dwell";
  case ReachStage::ToGoal:
    return "to-goal";
  case ReachStage::Reached:
    return "reached";
  case ReachStage::DwellLimit:
    return "dwell-limit";
  case ReachStage::Taught:
    return "taught";
  case ReachStage::Unconfirmed:
    return "unconfirmed";
  case ReachStage::Arrived:
    return "arrived";
  }
  return "unknown";
}

ReachTask::ReachTask() : v_prev_(6, 0.0) {}

ReachTask::ReachTask(const ReachParams &params) : ReachTask()
{
  setParams(params);
}

ReachTask::~ReachTask() = default;
ReachTask::ReachTask(ReachTask &&) noexcept = default;
ReachTask &ReachTask::operator=(ReachTask &&) noexcept = default;

void ReachTask::requireNotStarted(const char *who) const
{
  if (frames_ > 0)
    fail(who, "the task is under way (frames so far: " + std::to_string(frames_) + "); call reset() first");
}

void ReachTask::setParams(const ReachParams &p)
{
  requireNotStarted("setParams");
  if (!positive(p.lambda) || !positive(p.max_speed) || !positive(p.max_rot_deg))
    fail("setParams", "lambda, max_speed and max_rot_deg must be > 0, got " + formatNumber(p.lambda) + ", " +
                          formatNumber(p.max_speed) + ", " + formatNumber(p.max_rot_deg));
  const std::pair<const char *, double> positives[] = {{"arrive_mm", p.arrive_mm},
                                                       {"tolerance_mm", p.tolerance_mm},
                                                       {"tolerance_deg", p.tolerance_deg},
                                                       {"sigmas", p.sigmas},
                                                       {"consistency_z", p.consistency_z}};
  for (const auto &[name, value] : positives)
    if (!positive(value))
      fail("setParams", std::string(name) + " must be finite and > 0, got " + formatNumber(value));
  const std::pair<const char *, unsigned int> counts[] = {{"rest_frames", p.rest_frames},
                                                          {"goal_frames", p.goal_frames},
                                                          {"hold", p.hold},
                                                          {"consistency_window", p.consistency_window}};
  for (const auto &[name, value] : counts)
    if (value == 0)
      fail("setParams", std::string(name) + " must be >= 1, got 0");
  if (p.teach_frames < p.rest_frames)
    fail("setParams", "teach_frames must be >= rest_frames, got " + std::to_string(p.teach_frames) + " < " +
                          std::to_string(p.rest_frames));
  if (!(p.teach_margin > 0.0 && p.teach_margin <= 1.0))
    fail("setParams", "teach_margin must be in (0, 1], got " + formatNumber(p.teach_margin));
  if (p.dwell_max < p.dwell_min)
    fail("setParams",
         "dwell_max must be >= dwell_min, got " + std::to_string(p.dwell_max) + " < " + std::to_string(p.dwell_min));
  if (!std::isfinite(p.image_margin_px) || p.image_margin_px < 0.0 || !positive(p.max_dot_px))
    fail("setParams", "image_margin_px must be finite and >= 0 and max_dot_px finite and > 0, got " +
                          formatNumber(p.image_margin_px) + ", " + formatNumber(p.max_dot_px));
  for (unsigned int k = 0; k < 3; ++k)
    if (std::isnan(p.workspace_min[k]) || std::isnan(p.workspace_max[k]) || !(p.workspace_min[k] <= p.workspace_max[k]))
      fail("setParams", std::string("the workspace's ") + "xyz"[k] + " range must be ordered, got [" +
                            formatNumber(p.workspace_min[k]) + ", " + formatNumber(p.workspace_max[k]) + "]");
  if (!std::isfinite(p.waypoint_fraction) || !std::isfinite(p.waypoint_depth) || p.waypoint_depth < 0.0)
    fail("setParams", "waypoint_fraction must be finite and waypoint_depth finite and >= 0, got " +
                          formatNumber(p.waypoint_fraction) + ", " + formatNumber(p.waypoint_depth));
  const std::pair<const char *, double> noises[] = {{"process_noise_t", p.process_noise_t},
                                                    {"process_noise_r", p.process_noise_r},
                                                    {"process_noise_rel", p.process_noise_rel},
                                                    {"odometry_error", p.odometry_error},
                                                    {"time_constant", p.time_constant}};
  for (const auto &[name, value] : noises)
    if (!std::isfinite(value) || value < 0.0)
      fail("setParams", std::string(name) + " must be a finite number >= 0, got " + formatNumber(value));
  if (!std::isfinite(p.dynamics_error) || p.dynamics_error < 0.0 || p.dynamics_error >= 1.0)
    fail("setParams", "dynamics_error must be in [0, 1), got " + formatNumber(p.dynamics_error));
  const std::pair<const char *, double> fractions[] = {
      {"odometry_error", p.odometry_error}, {"encoder_error", p.encoder_error}, {"focal_sigma", p.focal_sigma}};
  for (const auto &[name, value] : fractions) // beyond 0.5, the prediction inverts a matrix below double's reach
    if (!std::isfinite(value) || value < 0.0 || value > 0.5)
      fail("setParams",
           std::string(name) + " must be in [0, 0.5] (a relative error of at most 50 %), got " + formatNumber(value));
  if (!std::isfinite(p.time_offset_sigma) || p.time_offset_sigma < 0.0 || p.time_offset_sigma > 1.0)
    fail("setParams", "time_offset_sigma must be in [0, 1] (s), got " + formatNumber(p.time_offset_sigma));
  if (!std::isfinite(p.time_jitter) || p.time_jitter < 0.0 || p.time_jitter > 1.0)
    fail("setParams", "time_jitter must be in [0, 1] (s), got " + formatNumber(p.time_jitter));
  if (p.latency_frames > 1000)
    fail("setParams", "latency_frames must be <= 1000, got " + std::to_string(p.latency_frames));
  p_ = p;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setTarget(const std::vector<vpPoint> &points)
{
  // The task runs the pose filter on its target: a target of more points than the filter takes is refused before
  // the checks' N^2 / 2 pairs (a million points took more than a minute).
  requireNotStarted("setTarget");
  radii_.clear(); // points (setTarget(points, radii) sets them after)
  if (points.size() < 3)
    fail("setTarget", "needs at least 3 points, got " + std::to_string(points.size()), vpException::dimensionError);
  if (points.size() > kMaxPoseTargetPoints)
    fail("setTarget",
         "at most " + std::to_string(kMaxPoseTargetPoints) + " points (the work of one frame), got " +
             std::to_string(points.size()),
         vpException::dimensionError);
  std::vector<vpColVector> P;
  P.reserve(points.size());
  double extent = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    P.push_back(objectPoint(points[i]));
    for (unsigned int k = 0; k < 3; ++k)
      if (!std::isfinite(P[i][k]))
        fail("setTarget", "point " + std::to_string(i + 1) + ": coordinate " + "XYZ"[k] + " is not finite, got " +
                              std::to_string(P[i][k]));
    for (std::size_t j = 0; j < i; ++j)
      extent = std::max(extent, (P[i] - P[j]).frobeniusNorm());
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (P[i] - P[j]).frobeniusNorm();
      if (!(d > 1e-9 * extent))
        fail("setTarget", "points " + std::to_string(j + 1) + " and " + std::to_string(i + 1) + " coincide (distance " +
                              formatNumber(d) + " m)");
    }
  const double area = vpColVector::crossProd(P[1] - P[0], P[2] - P[0]).frobeniusNorm();
  if (!(area > 1e-9 * extent * extent))
    fail("setTarget", "points 1, 2 and 3 are collinear (twice their triangle's area " + formatNumber(area) +
                          " m^2, extent " + formatNumber(extent) + " m): their danger cylinder is undefined");
  target_ = points;
  has_target_ = true;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setTarget(const std::vector<vpPoint> &points, const std::vector<double> &radii)
{
  requireNotStarted("setTarget");
  if (radii.size() != points.size())
    fail("setTarget",
         "expected " + std::to_string(points.size()) + " radii (one per point), got " + std::to_string(radii.size()),
         vpException::dimensionError);
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (!std::isfinite(radii[i]) || radii[i] < 0.0)
      fail("setTarget",
           "radius " + std::to_string(i + 1) + " must be a finite number >= 0 (m), got " + formatNumber(radii[i]));
  setTarget(points);
  radii_ = radii;
  ++revision_; // what the planner reads changed (plan())
}

std::vector<double> ReachTask::getTargetRadii() const
{
  return radii_;
}

void ReachTask::setImageSize(unsigned int width, unsigned int height)
{
  requireNotStarted("setImageSize");
  if (width == 0 || height == 0)
    fail("setImageSize",
         "the image size must be at least 1 x 1 px, got " + std::to_string(width) + " x " + std::to_string(height));
  width_ = width;
  height_ = height;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setCameraParameters(const vpCameraParameters &cam)
{
  requireNotStarted("setCameraParameters");
  if (!positive(cam.get_px()) || !positive(cam.get_py()) || !std::isfinite(cam.get_u0()) ||
      !std::isfinite(cam.get_v0()))
    fail("setCameraParameters", "px and py must be finite and > 0, u0 and v0 finite, got px " +
                                    formatNumber(cam.get_px()) + ", py " + formatNumber(cam.get_py()) + ", u0 " +
                                    formatNumber(cam.get_u0()) + ", v0 " + formatNumber(cam.get_v0()));
  cam_ = cam;
  has_camera_ = true;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setImageNoise(double sigma_px)
{
  requireNotStarted("setImageNoise");
  if (!positive(sigma_px))
    fail("setImageNoise", "the noise must be a finite number > 0 (px), got " + formatNumber(sigma_px));
  sigma_px_ = sigma_px;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setSamplingTime(double dt)
{
  requireNotStarted("setSamplingTime");
  if (!positive(dt))
    fail("setSamplingTime", "the sampling time must be a finite number > 0 (s), got " + formatNumber(dt));
  dt_ = dt;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setDesiredPose(const vpHomogeneousMatrix &cdMo)
{
  requireNotStarted("setDesiredPose");
  if (!finitePose(cdMo))
    fail("setDesiredPose", "the pose is not finite");
  cdMo_ = cdMo;
  goal_cov_ = vpMatrix(6, 6, 0.0);
  has_goal_ = true;
  metric_goal_ = true;
  teaching_ = false;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setDesiredPose(const TaughtGoal &goal)
{
  requireNotStarted("setDesiredPose");
  const vpMatrix &C = goal.covariance;
  if (C.getRows() != 6 || C.getCols() != 6)
    fail("setDesiredPose",
         "expected a 6 x 6 covariance, got " + std::to_string(C.getRows()) + " x " + std::to_string(C.getCols()),
         vpException::dimensionError);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      if (!std::isfinite(C[i][j]) || (i == j && C[i][i] < 0.0) ||
          std::fabs(C[i][j] - C[j][i]) > 1e-9 * (std::fabs(C[i][i]) + std::fabs(C[j][j])))
        fail("setDesiredPose", "the covariance must be finite and symmetric with a diagonal >= 0; entry (" +
                                   std::to_string(i) + ", " + std::to_string(j) + ") is " + formatNumber(C[i][j]));
  setDesiredPose(goal.cdMo);
  goal_cov_ = C;
  ++revision_;          // what the planner reads changed (plan())
  metric_goal_ = false; // learnt in the task's own calibration: a focal error moves it with the estimate
}

void ReachTask::teachDesiredPose(const vpHomogeneousMatrix &rough)
{
  requireNotStarted("teachDesiredPose");
  if (!finitePose(rough))
    fail("teachDesiredPose", "the rough guess of the goal is not finite");
  rough_ = rough;
  if (!has_target_ || !has_camera_)
    fail("teachDesiredPose",
         std::string("no ") + (has_target_ ? "camera parameters" : "target") + ": call " +
             (has_target_ ? "setCameraParameters()" : "setTarget()") + " first",
         vpException::notInitialized);
  if (!hasWaypoint())
    fail("teachDesiredPose", "the teaching needs a waypoint (plan_waypoint is false, waypoint_fraction and "
                             "waypoint_depth are 0)");
  teaching_ = true;
  metric_goal_ = false;
  has_goal_ = false;
  goal_cov_ = vpMatrix(6, 6, 0.0);
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::setVelocityLimits(const vpColVector &v_max)
{
  requireNotStarted("setVelocityLimits");
  if (v_max.size() != 6)
    fail("setVelocityLimits", "expected 6 limits, got " + std::to_string(v_max.size()), vpException::dimensionError);
  for (unsigned int k = 0; k < 6; ++k)
    if (!positive(v_max[k]))
      fail("setVelocityLimits",
           "limit " + std::to_string(k + 1) + " must be a finite number > 0, got " + formatNumber(v_max[k]));
  v_max_ = v_max;
  ++revision_; // what the planner reads changed (plan())
}

void ReachTask::reset()
{
  if (teaching_ && stage_ == ReachStage::Taught)
    teaching_ = false; // the next run goes to the learnt goal (cdMo_, goal_cov_)
  else if (teaching_)
    has_goal_ = false; // the teaching starts again
  c0Mc_.eye();
  sstar_.clear();
  taught_frames_ = 0;
  filter_.reset();
  v_prev_ = vpColVector(6, 0.0);
  frames_ = held_ = rested_ = 0;
  dwelt_dots_ = 0;
  visibility_ = {};
  nis_rows_.clear();
  predicted_ = {};
  trip_.fill(0.0);
  measured_ = false;
  if (motion_error_ >= 0.0 && motion_error_ != p_.odometry_error)
    ++revision_; // the planner's odometry error changes back (planInput())
  motion_error_ = -1.0;
  consistency_ = {};
  confirm_note_.clear();
  dwell_ref_ = {};
  dwell_check_ = 0;
  nis_.clear();
  monitored_ = 0;
  stage_ = ReachStage::Rest;
  rest_.clear();
}

const vpHomogeneousMatrix &ReachTask::getDesiredPose() const
{
  if (!has_goal_)
    fail("getDesiredPose",
         teaching_ ? "the goal is not learnt yet (stage " + toString(stage_) + ")"
                   : std::string("no desired pose: call setDesiredPose() first"),
         vpException::notInitialized);
  return cdMo_;
}

const vpMatrix &ReachTask::getDesiredPoseCovariance() const
{
  (void)getDesiredPose(); // the same precondition
  return goal_cov_;
}

TaughtGoal ReachTask::getTaughtGoal() const
{
  if (!teaching_ || stage_ != ReachStage::Taught)
    fail("getTaughtGoal",
         teaching_ ? "the teaching is not done (stage " + toString(stage_) + ")"
                   : "no teaching: call teachDesiredPose()",
         vpException::notInitialized);
  TaughtGoal g;
  g.cdMo = cdMo_;
  g.covariance = goal_cov_;
  g.frames = taught_frames_;
  return g;
}

vpHomogeneousMatrix ReachTask::getWaypoint() const
{
  if (teaching_ && hasPoseEstimate())
    return cwMo_; // from the first estimate of the goal being taught
  if (!has_target_ || !has_goal_)
    fail("getWaypoint",
         std::string("no ") + (has_target_ ? "desired pose" : "target") + ": call " +
             (has_target_ ? "setDesiredPose()" : "setTarget()") + " first",
         vpException::notInitialized);
  return waypointOfGoal();
}

bool ReachTask::hasWaypoint() const
{
  return p_.plan_waypoint || p_.waypoint_fraction != 0.0 || p_.waypoint_depth != 0.0;
}

WaypointPlanInput ReachTask::planInput() const
{
  WaypointPlanInput in;
  in.target = target_;
  in.radii = getTargetRadii();
  in.cam = cam_;
  in.width = width_ > 0 ? width_ : static_cast<unsigned int>(std::lround(std::max(1.0, 2.0 * cam_.get_u0())));
  in.height = height_ > 0 ? height_ : static_cast<unsigned int>(std::lround(std::max(1.0, 2.0 * cam_.get_v0())));
  in.sigma_px = sigma_px_;
  in.dt = dt_;
  in.lambda = p_.lambda;
  in.max_speed = p_.max_speed;
  in.max_rot_deg = p_.max_rot_deg;
  if (v_max_.size() == 6) { // the robot's limits, when slower than the task's caps
    in.max_speed = std::min({in.max_speed, v_max_[0], v_max_[1], v_max_[2]});
    in.max_rot_deg = std::min({in.max_rot_deg, vpMath::deg(v_max_[3]), vpMath::deg(v_max_[4]), vpMath::deg(v_max_[5])});
  }
  in.arrive_mm = p_.arrive_mm;
  in.tolerance_mm = p_.tolerance_mm;
  in.tolerance_deg = p_.tolerance_deg;
  in.sigmas = p_.sigmas;
  in.odometry_error = motion_error_ >= 0.0 ? motion_error_ : p_.odometry_error; // the run's, once it started
  in.goal_frames = p_.goal_frames;
  in.dwell_min = p_.dwell_min;
  in.dwell_max = p_.dwell_max;
  in.hold = p_.hold;
  in.goal_covariance = goal_cov_;
  in.margin_px = p_.image_margin_px;
  in.max_dot_px = p_.max_dot_px;
  in.workspace_min = p_.workspace_min;
  in.workspace_max = p_.workspace_max;
  return in;
}

WaypointPlan ReachTask::getWaypointPlan() const
{
  if (!has_target_ || !has_camera_ || !(has_goal_ || (teaching_ && hasPoseEstimate())))
    fail("getWaypointPlan",
         std::string("no ") +
             (!has_target_   ? "target"
              : !has_camera_ ? "camera parameters"
                             : "desired pose") +
             ": call " +
             (!has_target_   ? "setTarget()"
              : !has_camera_ ? "setCameraParameters()"
                             : "setDesiredPose()") +
             " first",
         vpException::notInitialized);
  return plan();
}

WaypointPlan ReachTask::plan() const
{
  if (!plan_cache_ || plan_cache_->revision != revision_ || !sameEntries(plan_cache_->cdMo, cdMo_))
    plan_cache_ = PlanCache{revision_, cdMo_, planWaypoint(planInput(), cdMo_)};
  return plan_cache_->plan;
}

vpHomogeneousMatrix ReachTask::waypointOfGoal() const
{
  if (!hasWaypoint())
    return cdMo_;
  if (p_.plan_waypoint && has_camera_) {
    const WaypointPlan w = plan();
    if (w.feasible)
      return w.cwMo;
  }
  return waypointPose(cdMo_, target_, p_.waypoint_fraction, p_.waypoint_depth);
}

void ReachTask::requireEstimate(const char *who) const
{
  if (!hasPoseEstimate())
    fail(who,
         "no estimate yet: the filter starts after " + std::to_string(p_.rest_frames) + " frames at rest, " +
             std::to_string(frames_) + " so far",
         vpException::notInitialized);
}

bool ReachTask::hasPoseEstimate() const
{
  return filter_ && filter_->initialized();
}

vpHomogeneousMatrix ReachTask::getPoseEstimate() const
{
  requireEstimate("getPoseEstimate");
  return filter_->cMo();
}

vpMatrix ReachTask::getPoseCovariance() const
{
  requireEstimate("getPoseCovariance");
  return filter_->covariance();
}

PoseSigma ReachTask::getPredictedError() const
{
  requireEstimate("getPredictedError");
  return predicted_;
}

std::vector<double> ReachTask::getDepths() const
{
  requireEstimate("getDepths");
  return filter_->depths();
}

std::vector<vpFeaturePoint> ReachTask::normalized(const std::vector<vpImagePoint> &cogs,
                                                  const std::vector<bool> *visible) const
{
  if (!has_camera_)
    fail("computeControlLaw", "no camera parameters: call setCameraParameters() first", vpException::notInitialized);
  std::vector<vpFeaturePoint> points(cogs.size());
  if (visible && visible->size() != cogs.size())
    return points; // run() names the sizes
  for (std::size_t i = 0; i < cogs.size(); ++i) {
    if (visible && !(*visible)[i])
      continue; // not measured: never read
    if (!std::isfinite(cogs[i].get_u()) || !std::isfinite(cogs[i].get_v()))
      fail("computeControlLaw", "centroid " + std::to_string(i + 1) + " is not finite, got (" +
                                    formatNumber(cogs[i].get_u()) + ", " + formatNumber(cogs[i].get_v()) + ") px");
    double x = 0.0, y = 0.0;
    vpPixelMeterConversion::convertPoint(cam_, cogs[i], x, y);
    points[i].set_x(x);
    points[i].set_y(y);
  }
  return points;
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpImagePoint> &cogs)
{
  return run(normalized(cogs, nullptr), nullptr, nullptr);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpImagePoint> &cogs, const vpHomogeneousMatrix &fMc)
{
  return run(normalized(cogs, nullptr), nullptr, &fMc);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpFeaturePoint> &points)
{
  return run(points, nullptr, nullptr);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpFeaturePoint> &points, const vpHomogeneousMatrix &fMc)
{
  return run(points, nullptr, &fMc);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible)
{
  return run(normalized(cogs, &visible), &visible, nullptr);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible,
                                         const vpHomogeneousMatrix &fMc)
{
  return run(normalized(cogs, &visible), &visible, &fMc);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpFeaturePoint> &points, const std::vector<bool> &visible)
{
  return run(points, &visible, nullptr);
}

vpColVector ReachTask::computeControlLaw(const std::vector<vpFeaturePoint> &points, const std::vector<bool> &visible,
                                         const vpHomogeneousMatrix &fMc)
{
  return run(points, &visible, &fMc);
}

vpColVector ReachTask::run(const std::vector<vpFeaturePoint> &points, const std::vector<bool> *visible,
                           const vpHomogeneousMatrix *fMc)
{
  const char *who = "computeControlLaw";
  if (!has_target_)
    fail(who, "no target: call setTarget() first", vpException::notInitialized);
  if (!has_camera_)
    fail(who, "no camera parameters: call setCameraParameters() first", vpException::notInitialized);
  if (!has_goal_ && !teaching_)
    fail(who, "no desired pose: call setDesiredPose() (or teachDesiredPose()) first", vpException::notInitialized);
  if (points.size() != target_.size())
    fail(who,
         "expected " + std::to_string(target_.size()) + " points (one per target point), got " +
             std::to_string(points.size()),
         vpException::dimensionError);
  if (visible && visible->size() != target_.size())
    fail(who,
         "expected " + std::to_string(target_.size()) + " visibility flags (one per target point), got " +
             std::to_string(visible->size()),
         vpException::dimensionError);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (visible && !(*visible)[i])
      continue; // not measured: never read
    const double x = points[i].get_x(), y = points[i].get_y();
    if (!std::isfinite(x) || !std::isfinite(y))
      fail(who,
           "point " + std::to_string(i + 1) + " is not finite, got (" + formatNumber(x) + ", " + formatNumber(y) + ")");
  }
  if (fMc && (!finitePose(*fMc) || !fMc->isAnHomogeneousMatrix(1e-6)))
    fail(who, "fMc is not a finite homogeneous matrix (its rotation orthonormal within 1e-6), got rows [" +
                  formatNumber((*fMc)[0][0]) + " " + formatNumber((*fMc)[0][1]) + " " + formatNumber((*fMc)[0][2]) +
                  " " + formatNumber((*fMc)[0][3]) + "] ...");
  if (!fMc && measured_)
    fail(who,
         "this run has given the robot's measured pose fMc (from frame " + std::to_string(measured_from_ + 1) +
             " on): every later frame must give it too (frame " + std::to_string(frames_ + 1) +
             " did not); call reset() to start a run without it",
         vpException::notInitialized);
  if (frames_ == 0) { // the first frame: the run's filter and waypoint from the settings
    motion_error_ = fMc ? p_.encoder_error : p_.odometry_error;
    if (motion_error_ != p_.odometry_error)
      ++revision_; // the planner's odometry error is now the run's (planInput())
    double Z = 0.0;
    if (!teaching_) { // teaching: the waypoint once the goal is first estimated (step())
      if (const std::size_t i = firstBehind(target_, cdMo_, Z))
        fail(who, "target point " + std::to_string(i) +
                      " is behind the camera at the desired pose (Z = " + formatNumber(Z) + " m)");
      setWaypoint(who);
      L_goal_ = goalInteractionMatrix(target_, cdMo_); // the goal's image, for every prediction of the run
      // The image at the goal scaled by 1 + dc is fitted by the pose moved by J dc, J = L^+ h (h the points'
      // projections there; at a singular goal the pseudo-inverse leaves the null twist out, which the scale does not
      // move at first order): focalCovariance().
      vpColVector h(2 * static_cast<unsigned int>(target_.size()));
      for (std::size_t i = 0; i < target_.size(); ++i) {
        vpPoint q = target_[i];
        q.track(cdMo_);
        h[static_cast<unsigned int>(2 * i)] = q.get_x();
        h[static_cast<unsigned int>(2 * i + 1)] = q.get_y();
      }
      J_focal_ = L_goal_.pseudoInverse(1e-4) * h;
    }
    PoseEstimatorParams ep;
    ep.process_noise_t = p_.process_noise_t;
    ep.process_noise_r = p_.process_noise_r;
    // The per-step relative error: the execution's of a commanded twist, or the encoders' of a measured increment
    // (there is no execution error in a motion that was measured).
    ep.process_noise_rel = fMc ? p_.encoder_error : p_.process_noise_rel;
    ep.sigma_image = sigma_px_ / std::sqrt(cam_.get_px() * cam_.get_py());
    ep.scale_prior = p_.estimate_scale ? motion_error_ : 0.0;
    // The calibration the metric motion reveals (pose_estimator.h): with the measured pose only.
    ep.focal_prior = fMc ? p_.focal_sigma : 0.0;
    ep.time_offset_prior = fMc ? p_.time_offset_sigma : 0.0;
    ep.time_jitter = fMc ? p_.time_jitter : 0.0;
    ep.disc_radii = getTargetRadii();
    filter_ = std::make_unique<ThreePointPoseEstimator>(target_, ep);
    stage_after_rest_ = hasWaypoint() ? ReachStage::ToWaypoint : ReachStage::ToGoal;
    // The plan shows it: what no dwell can learn alone exceeds the tolerance (the file comment). (Before the rest
    // frames the filter's focal scale, when it is in the state, has no covariance yet: it is learnt.)
    if (!teaching_ && !withinTolerance(poseSigma(unlearnableAtGoal()), 1.0))
      confirm_note_ = unlearnableNote();
    xy_.resize(target_.size());
    sstar_.assign(target_.size(), {0.0, 0.0});
    dynamics_ = DeclaredDynamics(p_.latency_frames, p_.time_constant, dt_, p_.dynamics_error);
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    xy_[i] = {points[i].get_x(), points[i].get_y()};
  seen_.assign(target_.size(), true);
  if (visible)
    seen_ = *visible;
  seen_count_ = static_cast<unsigned int>(std::count(seen_.begin(), seen_.end(), true));
  ReachVisibility &s = visibility_;
  s.visible = seen_count_;
  s.holding = seen_count_ == 0;
  s.blind_frames = seen_count_ == 0 ? s.blind_frames + 1 : 0;
  s.partial_frames += seen_count_ < target_.size() ? 1 : 0;
  s.blind_total += seen_count_ == 0 ? 1 : 0;
  vpColVector v = step(fMc);
  if (fMc) {
    if (!measured_)
      measured_from_ = frames_ - 1;
    measured_ = true;
    fMc_prev_ = *fMc;
  }
  return v;
}

vpColVector ReachTask::motion(const vpHomogeneousMatrix *fMc)
{
  if (fMc && measured_) // measured: the increment between the two exposures
    return vpExponentialMap::inverse(fMc_prev_.inverse() * *fMc, dt_);
  if (!dynamics_.ideal()) { // declared: what the robot executed of the commands, and the model's error
    const DynamicsStep d = dynamics_.step(v_prev_);
    dynamics_q_ = d.variance;
    return d.twist;
  }
  return v_prev_; // commanded: the ideal robot
}

void ReachTask::monitor(double nis, unsigned int rows)
{
  MotionConsistency &c = consistency_;
  const unsigned int w = p_.consistency_window;
  // The chi-square quantile at consistency_z deviates for k degrees of freedom (Wilson-Hilferty).
  const auto bound = [this](double k) {
    const double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + p_.consistency_z * std::sqrt(a), 3);
  };
  if (nis_.size() != w) {
    nis_.assign(w, 0.0);
    nis_rows_.assign(w, 0);
    c.dof = 2 * static_cast<unsigned long>(target_.size()) * w; // a window of full frames, until it is full
    c.bound = bound(2.0 * static_cast<double>(target_.size()) * w);
  }
  nis_[monitored_ % w] = nis; // a ring over the frames monitored (the frames that saw a dot)
  nis_rows_[monitored_ % w] = rows;
  ++monitored_;
  c.frames = static_cast<unsigned int>(std::min<unsigned long>(monitored_, w));
  if (c.frames < w)
    return;
  c.window_nis = 0.0;
  for (double x : nis_)
    c.window_nis += x;
  c.dof = 0;
  for (unsigned int r : nis_rows_)
    c.dof += r;
  c.bound = bound(static_cast<double>(c.dof)); // the window's own degrees of freedom
  c.worst_ratio = std::max(c.worst_ratio, c.window_nis / c.bound);
  if (c.consistent && c.window_nis > c.bound) {
    c.consistent = false;
    c.flagged_at = frames_;
  }
}

void ReachTask::setWaypoint(const char *who)
{
  cwMo_ = waypointOfGoal();
  double Z = 0.0;
  if (const std::size_t i = firstBehind(target_, cwMo_, Z))
    fail(who, "target point " + std::to_string(i) + " is behind the camera at the waypoint (Z = " + formatNumber(Z) +
                  " m): waypoint_fraction " + formatNumber(p_.waypoint_fraction) + ", waypoint_depth " +
                  formatNumber(p_.waypoint_depth));
}

double ReachTask::normalizedSigma() const
{
  return sigma_px_ / std::sqrt(cam_.get_px() * cam_.get_py());
}

PoseSigma ReachTask::predictAtGoal() const
{
  if (teaching_) { // the goal the teaching would learn now, carried back and corrected by s*
    const vpHomogeneousMatrix cdMo_A = c0Mc_ * filter_->cMo();
    return poseSigma(fuseGoalImage(carryToGoal(filter_->covariance(), filter_->cMo(), cdMo_A, motion_error_), target_,
                                   cdMo_A, normalizedSigma(), p_.teach_frames));
  }
  return poseSigma(learnableAtGoal() + goal_cov_ + focalCovariance());
}

vpMatrix ReachTask::learnableAtGoal() const
{
  return fuseGoalImage(carryToGoal(filter_->covariance(), filter_->cMo(), cdMo_, motion_error_), L_goal_,
                       normalizedSigma(), p_.goal_frames);
}

vpMatrix ReachTask::unlearnableAtGoal() const
{
  return goal_cov_ + focalCovariance();
}

bool ReachTask::withinTolerance(const PoseSigma &s, double margin) const
{
  return p_.sigmas * s.t_mm <= margin * p_.tolerance_mm && p_.sigmas * s.r_deg <= margin * p_.tolerance_deg;
}

namespace {

std::string sigmasText(double sigmas, const PoseSigma &s)
{
  return formatNumber(sigmas * s.t_mm) + " mm, " + formatNumber(sigmas * s.r_deg) + " deg";
}

} // namespace

std::string ReachTask::unlearnableNote() const
{
  const bool focal_estimated = filter_ && filter_->params().focal_prior > 0.0;
  const PoseSigma f = poseSigma(focalCovariance());
  std::string what;
  if (f.t_mm > 0.0 || f.r_deg > 0.0)
    what = focal_estimated ? "the focal scale learnt from the measured motion to " +
                                 formatNumber(100.0 * filter_->focalScaleSigma()) + " % (a dwell cannot learn more),"
                           : "the focal length told to " + formatNumber(100.0 * p_.focal_sigma) +
                                 " % (focal_sigma), which cannot be learnt without the measured pose,";
  if (std::any_of(goal_cov_.data, goal_cov_.data + goal_cov_.size(), [](double x) { return x != 0.0; }))
    what += std::string(what.empty() ? "" : " and ") + "the goal's own covariance,";
  return what + " alone predicts the goal to " + sigmasText(p_.sigmas, poseSigma(unlearnableAtGoal())) + " at " +
         formatNumber(p_.sigmas) + " sigma (tolerance " + formatNumber(p_.tolerance_mm) + " mm, " +
         formatNumber(p_.tolerance_deg) + " deg)";
}

PoseSigma ReachTask::getAchievedBound() const
{
  requireEstimate("getAchievedBound");
  return PoseSigma{p_.sigmas * predicted_.t_mm, p_.sigmas * predicted_.r_deg};
}

std::string ReachTask::getStageText() const
{
  std::string text = toString(stage_);
  if (canConfirm())
    return text;
  text += " (cannot confirm " + formatNumber(p_.tolerance_mm) + " mm, " + formatNumber(p_.tolerance_deg) + " deg at " +
          formatNumber(p_.sigmas) + " sigma: " + confirm_note_;
  if (hasPoseEstimate())
    text += "; " + std::string(stage_ == ReachStage::Arrived ? "promises " : "predicts ") +
            sigmasText(p_.sigmas, predicted_);
  return text + ")";
}

vpMatrix ReachTask::focalCovariance() const
{
  // The scale's sigma s adds s^2 J J^T to the error at the goal (J_focal_, the run's first frame). A goal taught by
  // showing is learnt in the task's own calibration: the same error moves the goal and the estimate.
  const double s = filter_ && filter_->params().focal_prior > 0.0 ? filter_->focalScaleSigma() : p_.focal_sigma;
  if (s == 0.0 || !metric_goal_)
    return vpMatrix(6, 6, 0.0);
  return (s * s) * (J_focal_ * J_focal_.t());
}

ReachCalibration ReachTask::getCalibration() const
{
  ReachCalibration c;
  c.focal_scale_sigma = p_.focal_sigma;
  if (!hasPoseEstimate())
    return c;
  const PoseEstimatorParams &ep = filter_->params();
  c.focal_estimated = ep.focal_prior > 0.0;
  c.offset_estimated = ep.time_offset_prior > 0.0;
  c.focal_scale = filter_->focalScale();
  if (c.focal_estimated)
    c.focal_scale_sigma = filter_->focalScaleSigma();
  c.time_offset = filter_->timeOffset();
  c.time_offset_sigma = filter_->timeOffsetSigma();
  return c;
}

TaughtGoal ReachTask::carriedGoal() const
{
  const vpHomogeneousMatrix cdMo_A = c0Mc_ * filter_->cMo();
  return fuseTaughtImage(cdMo_A, carryToGoal(filter_->covariance(), filter_->cMo(), cdMo_A, p_.odometry_error), target_,
                         sstar_, normalizedSigma(), taught_frames_);
}

vpColVector ReachTask::step(const vpHomogeneousMatrix *fMc)
{
  vpColVector v(6, 0.0); // (vpColVector::resize(6, 0.0) would not nullify: its second argument is a bool)
  const unsigned int at_rest = teaching_ ? p_.teach_frames : p_.rest_frames;
  const bool full = seen_count_ == target_.size();
  if (rested_ < at_rest) { // at rest: collect the first frames, start the filter from their mean
    if (!full) {           // a frame with a dot hidden is not counted: the mean is of full frames
      ++frames_;
      v_prev_ = 0.0;
      return v;
    }
    if (teaching_) {
      for (std::size_t i = 0; i < xy_.size(); ++i)
        for (int c = 0; c < 2; ++c)
          sstar_[i][c] += xy_[i][c];
    }
    if (rested_ < p_.rest_frames)
      rest_.push_back(xy_);
    ++frames_;
    if (++rested_ == p_.rest_frames) {
      if (teaching_) { // the prior: the rough guess (the goal is what is being learnt; taught_goal.h)
        filter_->initialize(rest_, rough_);
        cdMo_ = filter_->cMo(); // a first estimate of the goal, for the waypoint
        setWaypoint("computeControlLaw");
      } else {
        filter_->initialize(rest_, cdMo_);
      }
      rest_.clear();
      if (!teaching_)
        stage_ = stage_after_rest_;
      predicted_ = predictAtGoal();
    }
    if (teaching_ && rested_ == at_rest) {
      taught_frames_ = at_rest;
      for (auto &m : sstar_)
        for (double &c : m)
          c /= static_cast<double>(at_rest);
      stage_ = stage_after_rest_;
    }
    v_prev_ = 0.0;
    return v;
  }
  const vpColVector moved = motion(fMc); // the camera's motion since the last frame (over dt_)
  if (teaching_)
    c0Mc_ = c0Mc_ * vpExponentialMap::direct(moved, dt_); // the displacement since the start
  // The odometry error of this step: a constant relative error s of each component of the commanded motion makes
  // the error of a stage's trip s X_j on component j, X the motion commanded since the stage began; its variance
  // grows by s^2 (X_j'^2 - X_j^2) over the step (ReachParams::odometry_error; the filter's own model is white).
  // With estimate_scale the filter has the scale errors in its state instead (pose_estimator.h).
  std::array<double, 6> q = dynamics_q_; // the declared dynamics' error (declared_dynamics.h; 0 otherwise)
  dynamics_q_.fill(0.0);
  if (motion_error_ > 0.0 && !p_.estimate_scale) {
    for (unsigned int j = 0; j < 6; ++j) {
      const double x = trip_[j] + moved[j] * dt_;
      q[j] += std::max(0.0, motion_error_ * motion_error_ * (x * x - trip_[j] * trip_[j]));
      trip_[j] = x;
    }
  }
  if (std::any_of(q.begin(), q.end(), [](double x) { return x > 0.0; }))
    filter_->addProcessNoise(q);
  if (full)
    filter_->update(moved, dt_, xy_);
  else // the visible dots' rows only; none: the prediction alone
    filter_->update(moved, dt_, xy_, seen_);
  const ReachStage stage_before = stage_;
  ++frames_;
  if (seen_count_ > 0) // a frame without any dot has no innovation
    monitor(filter_->lastUpdate().nis, filter_->lastUpdate().rows);
  const vpHomogeneousMatrix &cMo = filter_->cMo();

  // The stage's goal, and the switch from one stage to the next.
  if (stage_ == ReachStage::ToWaypoint && withinOf(cMo, cwMo_, p_.arrive_mm, p_.arrive_mm / 10.0))
    stage_ = ReachStage::Dwell;
  const bool at_goal = stage_ == ReachStage::ToGoal || stage_ == ReachStage::Reached || stage_ == ReachStage::Taught ||
                       stage_ == ReachStage::Unconfirmed || stage_ == ReachStage::Arrived;
  if (at_goal) { // the filter's own covariance, here (and the goal's)
    // Without the focal scale in the state, its stated uncertainty (ReachParams::focal_sigma) comes on top.
    predicted_ = poseSigma(filter_->covariance() + goal_cov_ +
                           (filter_->params().focal_prior > 0.0 ? vpMatrix(6, 6, 0.0) : focalCovariance()));
    if (stage_ == ReachStage::ToGoal) {
      // Teaching: back at the learnt goal. Else: there, and known to be there (or, when that cannot be confirmed,
      // at the best estimate of it).
      const bool there = withinOf(cMo, cdMo_, p_.tolerance_mm / 10.0, p_.tolerance_deg / 10.0) &&
                         (teaching_ || !canConfirm() || withinTolerance(predicted_, 1.0));
      held_ = there && full ? held_ + 1 : 0; // the rule holds only on a frame where every dot is seen
      if (held_ >= p_.hold)                  // not reported where the motion model was inconsistent (the file comment)
        stage_ = !consistency_.consistent ? ReachStage::Unconfirmed
                 : teaching_              ? ReachStage::Taught
                 : canConfirm()           ? ReachStage::Reached
                                          : ReachStage::Arrived;
    }
  } else { // what the covariance predicts at the goal, from here (goal_prediction.h)
    predicted_ = predictAtGoal();
    if (stage_ == ReachStage::Dwell && seen_count_ > 0) // a frame without any dot informs nothing
      dwellStep();
  }
  if (stage_ != stage_before)
    trip_.fill(0.0); // a new trip
  const vpHomogeneousMatrix &cgMo = at_goal || stage_ == ReachStage::ToGoal ? cdMo_ : cwMo_;

  v = p_.lambda * vpExponentialMap::inverse(cMo * cgMo.inverse(), 1.0);
  double vn = 0.0, wn = 0.0;
  for (unsigned int k = 0; k < 3; ++k) {
    vn += v[k] * v[k];
    wn += v[k + 3] * v[k + 3];
  }
  const double scale = std::min({1.0, p_.max_speed / std::max(std::sqrt(vn), 1e-300),
                                 vpMath::rad(p_.max_rot_deg) / std::max(std::sqrt(wn), 1e-300)});
  v *= scale;
  if (seen_count_ == 0) // blind: hold still until a dot is seen again (the file comment)
    v = 0.0;
  // The twist the robot will execute: saturated as vpRobot does when its limits are known.
  v_prev_ = v_max_.size() == 6 ? vpRobot::saturateVelocities(v, v_max_, false) : v;
  return v;
}

} // namespace hvs

namespace hvs {

void ReachTask::dwellStep()
{
  // Each frame counts by the dots it saw: the dwell's bounds in full frames, N dots each.
  const unsigned long n = target_.size();
  dwelt_dots_ += seen_count_;
  const bool min_done = dwelt_dots_ >= n * p_.dwell_min, max_done = dwelt_dots_ >= n * p_.dwell_max;
  // The dwell's progress, once the tolerance cannot be confirmed: whether what it learns (the filter's covariance
  // carried to the goal) improved by less than 1 % (in both) over the last dwell_min frames.
  bool stalled = false;
  PoseSigma learnable;
  if (!canConfirm() || (min_done && !teaching_)) {
    learnable = poseSigma(learnableAtGoal());
    if (dwelt_dots_ >= dwell_check_) {
      stalled =
          dwell_ref_.t_mm > 0.0 && learnable.t_mm > 0.99 * dwell_ref_.t_mm && learnable.r_deg > 0.99 * dwell_ref_.r_deg;
      dwell_ref_ = learnable;
      dwell_check_ = dwelt_dots_ + n * p_.dwell_min;
    }
  }
  if (teaching_) {
    if (min_done && withinTolerance(predicted_, p_.teach_margin)) { // the goal learnt: carried back, corrected by s*
      stage_ = ReachStage::ToGoal;
      const TaughtGoal g = carriedGoal();
      cdMo_ = g.cdMo;
      goal_cov_ = g.covariance;
      ++revision_; // what the planner reads changed (plan())
      has_goal_ = true;
    } else if (max_done) {
      stage_ = ReachStage::DwellLimit; // no goal learnt: nowhere to go
    }
    return;
  }
  if (canConfirm()) {
    if (min_done && withinTolerance(predicted_, 1.0)) {
      stage_ = ReachStage::ToGoal;
      return;
    }
    // The dwell shows it: what it cannot learn alone exceeds the tolerance (the focal scale the measured motion left),
    // or its limit came first.
    if (min_done && !withinTolerance(poseSigma(unlearnableAtGoal()), 1.0))
      confirm_note_ = unlearnableNote();
    else if (max_done)
      confirm_note_ = "the dwell reached dwell_max (" + std::to_string(p_.dwell_max) +
                      " frames) with the goal predicted to " + sigmasText(p_.sigmas, predicted_) + " at " +
                      formatNumber(p_.sigmas) + " sigma (tolerance " + formatNumber(p_.tolerance_mm) + " mm, " +
                      formatNumber(p_.tolerance_deg) + " deg)";
    if (canConfirm())
      return;
  }
  // Cannot confirm: dwell while it still learns, then to the best estimate of the goal (the file comment).
  if (min_done && (max_done || stalled || withinTolerance(learnable, 1.0)))
    stage_ = ReachStage::ToGoal;
}

} // namespace hvs
