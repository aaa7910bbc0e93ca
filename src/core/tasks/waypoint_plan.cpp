#include <halleyvs/waypoint_plan.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

#include <halleyvs/circle_image.h>
#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/goal_prediction.h>

#include "../pose/spd_inverse.h"

namespace hvs {

namespace {

[[noreturn]] void fail(const std::string &what)
{
  throw Exception(vpException::badValue, "hvs::planWaypoint: " + what);
}

vpColVector objectPoint(const vpPoint &p)
{
  return vpColVector({p.get_oX(), p.get_oY(), p.get_oZ()});
}

// The unit normal of the plane of the first three points (object frame).
vpColVector planeNormal(const std::vector<vpPoint> &target)
{
  const vpColVector p0 = objectPoint(target[0]);
  vpColVector n = vpColVector::crossProd(objectPoint(target[1]) - p0, objectPoint(target[2]) - p0);
  return n / n.frobeniusNorm();
}

vpColVector opticalCentre(const vpHomogeneousMatrix &cMo)
{
  return -1.0 * (cMo.getRotationMatrix().t() * vpColVector(cMo.getTranslationVector()));
}

vpHomogeneousMatrix withCentre(const vpHomogeneousMatrix &cMo, const vpColVector &c)
{
  const vpRotationMatrix R = cMo.getRotationMatrix();
  const vpColVector t = -1.0 * (vpMatrix(R) * c);
  return vpHomogeneousMatrix(vpTranslationVector(t[0], t[1], t[2]), R);
}

// T_trip(D, a) of the file comment for one cap c (same units as D and a).
double tripTime(double D, double a, double c, double lambda)
{
  if (!(D > a))
    return 0.0;
  const double knee = c / lambda;
  return std::max(0.0, D - knee) / c + std::log(std::min(D, knee) / a) / lambda;
}

// The larger of the translation's and the rotation's trip time from cMo to cgMo, ending within a_mm (and a_mm / 10
// deg).
double tripTime(const WaypointPlanInput &in, const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cgMo,
                double a_mm, double a_deg)
{
  const vpColVector e = vpExponentialMap::inverse(cMo * cgMo.inverse(), 1.0);
  const double t = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  const double r = std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
  return std::max(tripTime(t, 1e-3 * a_mm, in.max_speed, in.lambda),
                  tripTime(r, vpMath::rad(a_deg), vpMath::rad(in.max_rot_deg), in.lambda));
}

// What the images along the path look like: whether every dot stays inside with the margin and small enough, the
// largest RMS image error from the goal's image and the largest disc across (px).
struct PathImage {
  bool ok = true;
  double peak_error_px = 0.0;
  double largest_dot_px = 0.0;
};

PathImage checkPose(const WaypointPlanInput &in, const vpHomogeneousMatrix &cMo, const std::vector<double> &xs,
                    const vpColVector &normal)
{
  PathImage out;
  const std::size_t n = in.target.size();
  double e2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    vpPoint q = in.target[i];
    q.track(cMo);
    if (!(q.get_Z() > 0.0)) {
      out.ok = false;
      return out;
    }
    double x = q.get_x(), y = q.get_y(), half_px = 0.0;
    if (!in.radii.empty() && in.radii[i] > 0.0) {
      const CameraCircle k = circleInCamera(cMo, {in.target[i].get_oX(), in.target[i].get_oY(), in.target[i].get_oZ()},
                                            {normal[0], normal[1], normal[2]}, in.radii[i]);
      if (!(k.smallestDepth() > 0.0)) {
        out.ok = false;
        return out;
      }
      const vpColVector f = circleImageFeatures(k.centre, k.normal, in.radii[i]);
      x = f[0];
      y = f[1];
      // The semi-major axis: 2 sqrt of the largest eigenvalue of the normalized centred moments (n20, n11, n02).
      const double m = 0.5 * (f[2] + f[4]), d = std::sqrt(0.25 * (f[2] - f[4]) * (f[2] - f[4]) + f[3] * f[3]);
      half_px = 2.0 * std::sqrt(std::max(0.0, m + d)) * std::max(in.cam.get_px(), in.cam.get_py());
      out.largest_dot_px = std::max(out.largest_dot_px, 2.0 * half_px);
    }
    const double u = in.cam.get_u0() + in.cam.get_px() * x, v = in.cam.get_v0() + in.cam.get_py() * y;
    const double lo = in.margin_px + half_px;
    if (!(u >= lo && u <= in.width - 1.0 - lo && v >= lo && v <= in.height - 1.0 - lo))
      out.ok = false;
    const double ex = in.cam.get_px() * (x - xs[2 * i]), ey = in.cam.get_py() * (y - xs[2 * i + 1]);
    e2 += ex * ex + ey * ey;
  }
  if (out.largest_dot_px > in.max_dot_px)
    out.ok = false;
  out.peak_error_px = std::sqrt(e2 / static_cast<double>(2 * n));
  return out;
}

void validate(const WaypointPlanInput &in)
{
  if (in.target.size() < 3)
    fail("needs at least 3 target points, got " + std::to_string(in.target.size()));
  if (!in.radii.empty() && in.radii.size() != in.target.size())
    fail("expected " + std::to_string(in.target.size()) + " radii (one per point), got " +
         std::to_string(in.radii.size()));
  for (std::size_t i = 0; i < in.radii.size(); ++i)
    if (!std::isfinite(in.radii[i]) || in.radii[i] < 0.0)
      fail("radius " + std::to_string(i + 1) + " must be finite and >= 0, got " + formatNumber(in.radii[i]));
  const std::pair<const char *, double> positives[] = {{"sigma_px", in.sigma_px},
                                                       {"dt", in.dt},
                                                       {"lambda", in.lambda},
                                                       {"max_speed", in.max_speed},
                                                       {"max_rot_deg", in.max_rot_deg},
                                                       {"arrive_mm", in.arrive_mm},
                                                       {"tolerance_mm", in.tolerance_mm},
                                                       {"tolerance_deg", in.tolerance_deg},
                                                       {"sigmas", in.sigmas},
                                                       {"max_dot_px", in.max_dot_px},
                                                       {"depth_step", in.depth_step}};
  for (const auto &[name, value] : positives)
    if (!(std::isfinite(value) && value > 0.0))
      fail(std::string(name) + " must be finite and > 0, got " + formatNumber(value));
  if (!(std::isfinite(in.margin_px) && in.margin_px >= 0.0) ||
      !(std::isfinite(in.odometry_error) && in.odometry_error >= 0.0))
    fail("margin_px and odometry_error must be finite and >= 0, got " + formatNumber(in.margin_px) + ", " +
         formatNumber(in.odometry_error));
  if (in.width == 0 || in.height == 0 || in.goal_frames == 0 || in.path_samples == 0 || in.dwell_max < in.dwell_min)
    fail("width, height, goal_frames and path_samples must be >= 1 and dwell_max >= dwell_min, got " +
         std::to_string(in.width) + ", " + std::to_string(in.height) + ", " + std::to_string(in.goal_frames) + ", " +
         std::to_string(in.path_samples) + ", " + std::to_string(in.dwell_max) + " < " + std::to_string(in.dwell_min));
  for (unsigned int k = 0; k < 3; ++k)
    if (std::isnan(in.workspace_min[k]) || std::isnan(in.workspace_max[k]) ||
        !(in.workspace_min[k] <= in.workspace_max[k]))
      fail(std::string("the workspace's ") + "xyz"[k] + " range must be ordered, got [" +
           formatNumber(in.workspace_min[k]) + ", " + formatNumber(in.workspace_max[k]) + "]");
}

} // namespace

vpHomogeneousMatrix waypointPose(const vpHomogeneousMatrix &cdMo, const std::vector<vpPoint> &target, double fraction,
                                 double depth)
{
  const vpColVector c = opticalCentre(cdMo);
  const vpColVector p0 = objectPoint(target[0]);
  const vpColVector a = objectPoint(target[1]) - p0, b = objectPoint(target[2]) - p0;
  const vpColVector n = vpColVector::crossProd(a, b);
  const double n2 = n.sumSquare();
  // Circumcentre of P0, P0 + a, P0 + b: P0 + (|a|^2 (b x n) + |b|^2 (n x a)) / (2 |n|^2).
  const vpColVector cc = (a.sumSquare() * vpColVector::crossProd(b, n) + b.sumSquare() * vpColVector::crossProd(n, a)) *
                         (1.0 / (2.0 * n2));
  vpColVector q(3);
  for (unsigned int k = 0; k < 3; ++k)
    q[k] = p0[k] + cc[k];
  vpColVector d = q - c;
  d -= (vpColVector::dotProd(d, n) / n2) * n; // parallel to the plane
  vpColVector cw = c + fraction * d;
  if (depth > 0.0) { // along the normal, to `depth` from the plane, on the side of the camera
    const double h = vpColVector::dotProd(cw - q, n) / std::sqrt(n2);
    cw += ((h > 0.0 ? depth : -depth) - h) / std::sqrt(n2) * n;
  }
  return withCentre(cdMo, cw);
}

namespace {

// N(W) of the file comment, searched in [dwell_min, limit]: none when `limit` frames do not suffice. Lg: the goal's
// interaction matrix.
std::optional<unsigned int> dwellWithin(const WaypointPlanInput &in, const vpHomogeneousMatrix &cwMo,
                                        const vpHomogeneousMatrix &cdMo, const vpMatrix &Lg, unsigned int limit)
{
  const double sigma = in.sigma_px / std::sqrt(in.cam.get_px() * in.cam.get_py());
  const vpMatrix info = goalInteractionMatrix(in.target, cwMo).AtA() / (sigma * sigma);
  // The prior of the filter's first frame (pose_estimator.h: 5 mm and 0.02 rad each axis): a finite P at rank 5.
  vpMatrix prior(6, 6, 0.0);
  for (unsigned int k = 0; k < 6; ++k)
    prior[k][k] = k < 3 ? 1.0 / (0.005 * 0.005) : 1.0 / (0.02 * 0.02);
  const auto within = [&](unsigned int N) {
    const vpMatrix PN = inverseSpd(static_cast<double>(N) * info + prior, "hvs::planWaypoint");
    const PoseSigma s = poseSigma(
        fuseGoalImage(carryToGoal(PN, cwMo, cdMo, in.odometry_error), Lg, sigma, in.goal_frames) + in.goal_covariance);
    return in.sigmas * s.t_mm <= in.tolerance_mm && in.sigmas * s.r_deg <= in.tolerance_deg;
  };
  unsigned int lo = std::max(in.dwell_min, 1u), hi = limit;
  if (hi < lo || !within(hi))
    return std::nullopt;
  if (within(lo))
    return lo;
  while (hi - lo > 1) { // within(hi), !within(lo): the variance falls with N
    const unsigned int mid = lo + (hi - lo) / 2;
    (within(mid) ? hi : lo) = mid;
  }
  return hi;
}

} // namespace

std::optional<unsigned int> predictedDwell(const WaypointPlanInput &in, const vpHomogeneousMatrix &cwMo,
                                           const vpHomogeneousMatrix &cdMo)
{
  return dwellWithin(in, cwMo, cdMo, goalInteractionMatrix(in.target, cdMo), in.dwell_max);
}

WaypointPlan planWaypoint(const WaypointPlanInput &in, const vpHomogeneousMatrix &cdMo)
{
  validate(in);
  const vpColVector normal = planeNormal(in.target);
  std::vector<double> xs(2 * in.target.size());
  for (std::size_t i = 0; i < in.target.size(); ++i) {
    vpPoint q = in.target[i];
    q.track(cdMo);
    if (!(q.get_Z() > 0.0))
      fail("target point " + std::to_string(i + 1) +
           " is behind the camera at the goal (Z = " + formatNumber(q.get_Z()) + " m)");
    xs[2 * i] = q.get_x();
    xs[2 * i + 1] = q.get_y();
  }
  const vpColVector c_goal = opticalCentre(cdMo);
  const double goal_depth = std::fabs(vpColVector::dotProd(c_goal - objectPoint(in.target[0]), normal));
  const vpMatrix Lg = goalInteractionMatrix(in.target, cdMo);
  WaypointPlan best;
  best.cwMo = cdMo;
  for (int fi = 6; fi >= 0; --fi) { // over the circumcentre first: the best there prunes the others' dwell search
    const double f = fi / 6.0;
    for (double d = in.depth_step; d <= goal_depth + 1e-12; d += in.depth_step) {
      ++best.candidates;
      const vpHomogeneousMatrix W = waypointPose(cdMo, in.target, f, d);
      const vpColVector cw = opticalCentre(W);
      bool ok = true;
      for (unsigned int k = 0; k < 3 && ok; ++k)
        ok = cw[k] >= in.workspace_min[k] && cw[k] <= in.workspace_max[k];
      PathImage path;
      for (unsigned int s = 1; s <= in.path_samples && ok; ++s) {
        const double u = static_cast<double>(s) / in.path_samples;
        const PathImage here = checkPose(in, withCentre(cdMo, c_goal + u * (cw - c_goal)), xs, normal);
        ok = here.ok;
        path.peak_error_px = std::max(path.peak_error_px, here.peak_error_px);
        path.largest_dot_px = std::max(path.largest_dot_px, here.largest_dot_px);
      }
      if (!ok)
        continue;
      const double trip = tripTime(in, cdMo, W, in.arrive_mm, in.arrive_mm / 10.0) +
                          tripTime(in, W, cdMo, in.tolerance_mm / 10.0, in.tolerance_deg / 10.0) + in.dt * in.hold;
      // Only a dwell short enough to beat the best so far matters: search N up to that.
      unsigned int limit = in.dwell_max;
      if (best.feasible) {
        const double room = std::floor((best.time_s - trip) / in.dt);
        limit = room < 0.0 ? 0u : static_cast<unsigned int>(std::min(room, static_cast<double>(in.dwell_max)));
      }
      const std::optional<unsigned int> N = dwellWithin(in, W, cdMo, Lg, limit);
      if (!N)
        continue;
      ++best.feasible_count;
      const double T = trip + in.dt * *N;
      if (!best.feasible || T < best.time_s) {
        best.feasible = true;
        best.cwMo = W;
        best.fraction = f;
        best.depth = d;
        best.time_s = T;
        best.trip_s = trip;
        best.dwell_frames = *N;
        best.peak_image_error_px = path.peak_error_px;
        best.largest_dot_px = path.largest_dot_px;
      }
    }
  }
  return best;
}

} // namespace hvs
