#include <halleyvs/reach.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/robot/vpRobot.h>

#include <halleyvs/exception.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/simulation.h>

namespace hvs {

namespace {

// The desired pose moved parallel to the plane of the first three points, its optical centre a `fraction` of the
// way to the line through their circumcentre along the plane's normal.
vpHomogeneousMatrix waypointOf(const Scenario &sc, double fraction, double depth)
{
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const vpRotationMatrix R = cdMo.getRotationMatrix();
  const vpTranslationVector t = cdMo.getTranslationVector();
  const vpColVector c = -1.0 * (R.t() * vpColVector(t)); // optical centre in the object frame
  vpColVector a(3), b(3), q(3);
  for (unsigned int k = 0; k < 3; ++k) {
    a[k] = sc.target_points[1][k] - sc.target_points[0][k];
    b[k] = sc.target_points[2][k] - sc.target_points[0][k];
  }
  const vpColVector n = vpColVector::crossProd(a, b);
  const double n2 = n.sumSquare();
  // Circumcentre of P0, P0 + a, P0 + b: P0 + (|a|^2 (b x n) + |b|^2 (n x a)) / (2 |n|^2).
  const vpColVector cc = (a.sumSquare() * vpColVector::crossProd(b, n) + b.sumSquare() * vpColVector::crossProd(n, a)) *
                         (1.0 / (2.0 * n2));
  for (unsigned int k = 0; k < 3; ++k)
    q[k] = sc.target_points[0][k] + cc[k];
  vpColVector d = q - c;
  d -= (vpColVector::dotProd(d, n) / n2) * n; // parallel to the plane
  vpColVector cw = c + fraction * d;
  if (depth > 0.0) { // along the normal, to `depth` from the plane, on the side of the camera
    const double h = vpColVector::dotProd(cw - q, n) / std::sqrt(n2);
    cw += ((h > 0.0 ? depth : -depth) - h) / std::sqrt(n2) * n;
  }
  const vpColVector tw = -1.0 * (vpMatrix(R) * cw);
  return vpHomogeneousMatrix(vpTranslationVector(tw[0], tw[1], tw[2]), R);
}

} // namespace

ReachController::ReachController(const Scenario &sc, const ReachParams &p, std::string name)
    : p_(p), name_(std::move(name)), cdMo_(sc.desired_pose.matrix()), v_max_(6), v_prev_(6, 0.0),
      dt_(sc.servo.sampling_time)
{
  if (sc.target != TargetKind::Points)
    throw Exception(vpException::badValue, "hvs::ReachController: needs a point target, got circle");
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(p.lambda) || !positive(p.max_speed) || !positive(p.max_rot_deg))
    throw Exception(vpException::badValue, "hvs::ReachController: lambda, max_speed and max_rot_deg must be > 0, got " +
                                               formatNumber(p.lambda) + ", " + formatNumber(p.max_speed) + ", " +
                                               formatNumber(p.max_rot_deg));
  if (!positive(p.arrive_mm))
    throw Exception(vpException::badValue,
                    "hvs::ReachController: arrive_mm must be finite and > 0, got " + formatNumber(p.arrive_mm));
  if (p.rest_frames == 0)
    throw Exception(vpException::badValue, "hvs::ReachController: rest_frames must be >= 1, got 0");
  if (!std::isfinite(p.waypoint_fraction) || !std::isfinite(p.waypoint_depth) || p.waypoint_depth < 0.0)
    throw Exception(vpException::badValue,
                    "hvs::ReachController: waypoint_fraction must be finite and waypoint_depth finite and >= 0, got " +
                        formatNumber(p.waypoint_fraction) + ", " + formatNumber(p.waypoint_depth));
  std::vector<vpPoint> target;
  for (const auto &q : sc.target_points)
    target.emplace_back(q[0], q[1], q[2]);
  PoseEstimatorParams ep; // as the loop's PoseFilterDepth, with the process noises of p
  ep.process_noise_t = p.process_noise_t;
  ep.process_noise_r = p.process_noise_r;
  ep.process_noise_rel = p.process_noise_rel;
  ep.sigma_image = std::max(sc.noise.sigma_px, 0.01) / std::sqrt(sc.camera.px * sc.camera.py);
  filter_ = std::make_unique<ThreePointPoseEstimator>(target, ep);
  const bool no_waypoint = p.waypoint_fraction == 0.0 && p.waypoint_depth == 0.0;
  cwMo_ = no_waypoint ? cdMo_ : waypointOf(sc, p.waypoint_fraction, p.waypoint_depth);
  stage_after_rest_ = no_waypoint ? 3 : 1;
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
  for (unsigned int i = 0; i < 3; ++i) {
    v_max_[i] = sc.saturation.max_translation;
    v_max_[i + 3] = vpMath::rad(sc.saturation.max_rotation_deg);
  }
  xy_.resize(target.size());
}

ReachController::~ReachController() = default;

vpHomogeneousMatrix ReachController::estimate() const
{
  return filter_->cMo();
}

LawResult ReachController::step(const ServoState &state)
{
  if (state.s.size() != 2 * xy_.size())
    throw Exception(vpException::dimensionError, "hvs::ReachController: expected " + std::to_string(2 * xy_.size()) +
                                                     " features, got " + std::to_string(state.s.size()));
  for (std::size_t i = 0; i < xy_.size(); ++i)
    xy_[i] = {state.s[static_cast<unsigned int>(2 * i)], state.s[static_cast<unsigned int>(2 * i + 1)]};
  LawResult res;
  res.v = vpColVector(6, 0.0);   // (vpColVector::resize(6, 0.0) would not nullify: its second argument is a bool)
  if (steps_ < p_.rest_frames) { // at rest: collect the first frames, start the filter from their mean
    rest_.push_back(xy_);
    if (++steps_ == p_.rest_frames) {
      filter_->initialize(rest_, cdMo_);
      rest_.clear();
      stage_ = stage_after_rest_;
    }
    v_prev_ = 0.0;
    return diagnostics(res, state);
  }
  filter_->update(v_prev_, dt_, xy_);
  ++steps_;
  const vpHomogeneousMatrix &cMo = filter_->cMo();

  // The stage's goal, and the switch from one stage to the next.
  if (stage_ == 1) {
    const vpColVector e = vpExponentialMap::inverse(cMo * cwMo_.inverse(), 1.0);
    double t2 = 0.0, r2 = 0.0;
    for (unsigned int k = 0; k < 3; ++k) {
      t2 += e[k] * e[k];
      r2 += e[k + 3] * e[k + 3];
    }
    if (1e3 * std::sqrt(t2) <= p_.arrive_mm && vpMath::deg(std::sqrt(r2)) <= p_.arrive_mm / 10.0)
      stage_ = 2;
  }
  if (stage_ == 2 && ++dwelt_ > p_.dwell)
    stage_ = 3;
  const vpHomogeneousMatrix &cgMo = stage_ == 3 ? cdMo_ : cwMo_;

  res.v = p_.lambda * vpExponentialMap::inverse(cMo * cgMo.inverse(), 1.0);
  double vn = 0.0, wn = 0.0;
  for (unsigned int k = 0; k < 3; ++k) {
    vn += res.v[k] * res.v[k];
    wn += res.v[k + 3] * res.v[k + 3];
  }
  const double scale = std::min({1.0, p_.max_speed / std::max(std::sqrt(vn), 1e-300),
                                 vpMath::rad(p_.max_rot_deg) / std::max(std::sqrt(wn), 1e-300)});
  res.v *= scale;
  // The twist the loop will send: saturated as the robot does (its limits are far above max_speed).
  v_prev_ = vpRobot::saturateVelocities(res.v, v_max_, false);
  return diagnostics(res, state);
}

LawResult &ReachController::diagnostics(LawResult &res, const ServoState &state) const
{
  // The loop's L at the current depths.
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

} // namespace hvs
