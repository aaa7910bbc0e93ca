#include <halleyvs/simulation.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/robot/vpRobot.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>

#include "splitmix.h"

namespace hvs {
namespace {

using detail::splitmix64;

// Pairs of standard normals by Box-Muller from the 53 high bits of mt19937_64 (fully specified).
class GaussianPairs
{
public:
  GaussianPairs(std::uint64_t seed, std::uint64_t stream) : rng_(splitmix64(splitmix64(seed) ^ stream)) {}
  std::array<double, 2> next()
  {
    const double k = 1.0 / 9007199254740992.0;                       // 2^-53
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * k; // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * k;         // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    return {r * std::cos(a), r * std::sin(a)};
  }

private:
  std::mt19937_64 rng_;
};

void cdMcErrors(const vpHomogeneousMatrix &cdMc, double &t_mm, double &r_deg)
{
  const vpTranslationVector t = cdMc.getTranslationVector();
  const vpThetaUVector tu = cdMc.getThetaUVector();
  t_mm = 1000.0 * std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  r_deg = vpMath::deg(std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]));
}

vpCircle circleObject(const CircleSpec &c)
{
  vpCircle circle;
  circle.setWorldCoordinates(c.normal[0], c.normal[1], c.normal[2], c.center[0], c.center[1], c.center[2], c.radius);
  return circle;
}

// The target's image points in the target frame: the points, or the circle's contour points.
std::vector<vpPoint> imagePoints(const Scenario &sc)
{
  std::vector<vpPoint> out;
  for (const auto &p : sc.target == TargetKind::Circle ? circleContour(sc.circle) : sc.target_points)
    out.emplace_back(p[0], p[1], p[2]);
  return out;
}

// Depth of the circle's centre at cMo.
double centreDepth(const CircleSpec &c, const vpHomogeneousMatrix &cMo)
{
  return cMo[2][0] * c.center[0] + cMo[2][1] * c.center[1] + cMo[2][2] * c.center[2] + cMo[2][3];
}

std::string fmtReason(const std::string &what, unsigned int iter)
{
  return what + " at iteration " + std::to_string(iter);
}

} // namespace

std::string toString(RunStatus status)
{
  switch (status) {
  case RunStatus::Converged:
    return "converged";
  case RunStatus::LocalMinimum:
    return "local-minimum";
  case RunStatus::WrongPose:
    return "wrong-pose";
  case RunStatus::Diverged:
    return "diverged";
  case RunStatus::MaxIterations:
    return "max-iterations";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------------
StatusTracker::StatusTracker(const StatusCriteria &criteria, double sigma_px)
    : c_(criteria), image_tol_px_(criteria.image_tol_sigmas * sigma_px + criteria.image_tol_floor_px),
      cap_(std::max(std::max(criteria.hold, criteria.window), 2u))
{
  // Precondition: hold >= 1, window >= 2, positive tolerances.
  if (c_.hold < 1 || c_.window < 2 || !(c_.t_tol_mm > 0.0) || !(c_.r_tol_deg > 0.0))
    throw Exception(vpException::badValue, "hvs::StatusTracker: hold must be >= 1, window >= 2 and the tolerances > 0, "
                                           "got hold " +
                                               std::to_string(c_.hold) + ", window " + std::to_string(c_.window) +
                                               ", t_tol_mm " + formatNumber(c_.t_tol_mm) + ", r_tol_deg " +
                                               formatNumber(c_.r_tol_deg));
  t_.assign(cap_, 0.0);
  r_.assign(cap_, 0.0);
  e_.assign(cap_, 0.0);
  q_.assign(cap_, 0.0);
}

void StatusTracker::push(double t_err_mm, double r_err_deg, double e_px)
{
  const unsigned int i = static_cast<unsigned int>(n_ % cap_);
  t_[i] = t_err_mm;
  r_[i] = r_err_deg;
  e_[i] = e_px;
  q_[i] = t_err_mm / c_.t_tol_mm + r_err_deg / c_.r_tol_deg;
  ++n_;
}

// Mean of `count` samples ending `from_back` samples before the newest (from_back = 0: ends at the newest).
double StatusTracker::meanOf(const std::vector<double> &ring, unsigned int from_back, unsigned int count) const
{
  double sum = 0.0;
  for (unsigned int k = 0; k < count; ++k)
    sum += ring[static_cast<std::size_t>((n_ - 1 - from_back - k) % cap_)];
  return sum / count;
}

RunStatus StatusTracker::decided() const
{
  if (n_ < c_.hold)
    return RunStatus::MaxIterations;
  bool pose_ok = true, image_ok = true;
  for (unsigned int k = 0; k < c_.hold; ++k) {
    const std::size_t i = static_cast<std::size_t>((n_ - 1 - k) % cap_);
    pose_ok = pose_ok && t_[i] <= c_.t_tol_mm && r_[i] <= c_.r_tol_deg;
    image_ok = image_ok && e_[i] <= image_tol_px_;
  }
  if (pose_ok)
    return RunStatus::Converged;
  if (n_ < c_.window)
    return RunStatus::MaxIterations;
  const unsigned int half = c_.window / 2;
  auto stagnant = [&](const std::vector<double> &ring) {
    return meanOf(ring, 0, half) >= c_.stagnation_ratio * meanOf(ring, half, half);
  };
  if (image_ok && stagnant(q_))
    return RunStatus::WrongPose;
  if (meanOf(e_, 0, c_.hold) > image_tol_px_ && stagnant(e_))
    return RunStatus::LocalMinimum;
  return RunStatus::MaxIterations;
}

// ---------------------------------------------------------------------------------------------------
LawParams lawParams(const Scenario &sc)
{
  LawParams p;
  p.lambda = sc.servo.lambda;
  p.lambda1 = sc.servo.lambda1;
  p.svd_threshold = sc.servo.svd_threshold;
  p.damping = sc.servo.damping;
  return p;
}

std::size_t featureCount(const Scenario &sc)
{
  return sc.target == TargetKind::Circle ? 5 : 2 * sc.target_points.size();
}

std::size_t depthCount(const Scenario &sc)
{
  return sc.target == TargetKind::Circle ? 1 : sc.target_points.size();
}

vpColVector targetFeatures(const Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  if (!targetInFront(sc, cMo))
    throw Exception(vpException::badValue, "hvs::targetFeatures: a " +
                                               std::string(sc.target == TargetKind::Circle ? "contour " : "") +
                                               "point of the target is behind the camera at this pose");
  if (sc.target == TargetKind::Circle)
    return circleFeatures(circleObject(sc.circle))(cMo);
  return pointFeatures(imagePoints(sc))(cMo);
}

std::vector<double> featurePixelScales(const Scenario &sc)
{
  const double sx = sc.camera.px, sy = sc.camera.py;
  if (sc.target != TargetKind::Circle) {
    std::vector<double> scales(featureCount(sc));
    for (std::size_t k = 0; k < scales.size(); ++k)
      scales[k] = k % 2 == 0 ? sx : sy;
    return scales;
  }
  const vpColVector sd = targetFeatures(sc, sc.desired_pose.matrix());
  const double f = std::sqrt(sx * sy), m = 0.5 * (sd[2] + sd[4]);
  return {sx, sy, f / std::sqrt(sd[2]), f / std::sqrt(m), f / std::sqrt(sd[4])};
}

bool targetInFront(const Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  if (sc.target == TargetKind::Circle) // the whole circle, as validateScenario() checks it
    return circleInCamera(cMo, sc.circle.center, sc.circle.normal, sc.circle.radius).smallestDepth() > 0.0;
  for (const auto &p : sc.target_points)
    if (!(cMo[2][0] * p[0] + cMo[2][1] * p[1] + cMo[2][2] * p[2] + cMo[2][3] > 0.0))
      return false;
  return true;
}

void poseErrors(const Scenario &sc, const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                double &r_deg)
{
  if (sc.target != TargetKind::Circle) {
    cdMcErrors(cdMo * cMo.inverse(), t_mm, r_deg);
    return;
  }
  // The image of the circle is that of cMo * oMa * Rz(phi) * aMo for every phi. With N = R_a^T R^T R_d R_a, the
  // rotation error of cdMo (cMo oMa Rz(phi) aMo)^-1 is smallest where trace(N Rz(-phi)) is largest:
  // -phi = atan2(N01 - N10, N00 + N11).
  const vpHomogeneousMatrix oMa = circleFrame(sc.circle);
  const vpRotationMatrix N =
      oMa.getRotationMatrix().t() * cMo.getRotationMatrix().t() * cdMo.getRotationMatrix() * oMa.getRotationMatrix();
  const double psi = std::atan2(N[0][1] - N[1][0], N[0][0] + N[1][1]);
  const vpHomogeneousMatrix turn(vpTranslationVector(0, 0, 0), vpThetaUVector(0, 0, -psi)); // Rz(phi)
  const vpHomogeneousMatrix cMo_closest = cMo * oMa * turn * oMa.inverse();
  cdMcErrors(cdMo * cMo_closest.inverse(), t_mm, r_deg);
}

vpImage<unsigned char> renderDots(const Scenario &sc, const vpHomogeneousMatrix &cMo, double dot_radius_m)
{
  vpImage<unsigned char> I(sc.camera.height, sc.camera.width, 0);
  if (sc.target == TargetKind::Circle) {
    if (!targetInFront(sc, cMo))
      return I;
    // Inside the ellipse: (p - c)^T Q^-1 (p - c) <= 1 with Q = 4 [n20 n11; n11 n02], in pixels.
    const vpColVector s = targetFeatures(sc, cMo);
    const double uc = sc.camera.u0 + sc.camera.px * s[0], vc = sc.camera.v0 + sc.camera.py * s[1];
    const double qa = 4 * s[2] * sc.camera.px * sc.camera.px, qb = 4 * s[3] * sc.camera.px * sc.camera.py,
                 qc = 4 * s[4] * sc.camera.py * sc.camera.py, det = qa * qc - qb * qb;
    // Only the ellipse's bounding box, |du| <= sqrt(qa), |dv| <= sqrt(qc) (every other pixel stays 0): the cost is
    // the target's area, not the image's.
    const double hu = std::sqrt(std::max(0.0, qa)) + 1.0, hv = std::sqrt(std::max(0.0, qc)) + 1.0;
    const auto lo = [](double x) { return !(x > 0.0) ? 0u : static_cast<unsigned int>(std::min(x, 4.0e9)); };
    const unsigned int i0 = lo(vc - hv), i1 = std::min(sc.camera.height, lo(vc + hv + 1.0));
    const unsigned int j0 = lo(uc - hu), j1 = std::min(sc.camera.width, lo(uc + hu + 1.0));
    for (unsigned int i = i0; i < i1; ++i)
      for (unsigned int j = j0; j < j1; ++j) {
        int inside = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            const double du = j - 0.375 + 0.25 * b - uc, dv = i - 0.375 + 0.25 * a - vc;
            inside += (qc * du * du - 2 * qb * du * dv + qa * dv * dv) <= det;
          }
        I[i][j] = static_cast<unsigned char>((255 * inside + 8) / 16);
      }
    return I;
  }
  for (const auto &p : sc.target_points) {
    vpPoint P(p[0], p[1], p[2]);
    P.track(cMo);
    if (!(P.get_Z() > 0.0))
      continue;
    const double u = sc.camera.u0 + sc.camera.px * P.get_x(), v = sc.camera.v0 + sc.camera.py * P.get_y();
    const double ru = sc.camera.px * dot_radius_m / P.get_Z(), rv = sc.camera.py * dot_radius_m / P.get_Z();
    const int i0 = std::max(0, static_cast<int>(std::floor(v - rv - 1))),
              i1 = std::min(static_cast<int>(sc.camera.height) - 1, static_cast<int>(std::ceil(v + rv + 1)));
    const int j0 = std::max(0, static_cast<int>(std::floor(u - ru - 1))),
              j1 = std::min(static_cast<int>(sc.camera.width) - 1, static_cast<int>(std::ceil(u + ru + 1)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        int inside = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            // Pixel (i, j) covers [j - 0.5, j + 0.5] x [i - 0.5, i + 0.5] (pixel centres at integers, as ViSP).
            const double du = (j - 0.375 + 0.25 * b - u) / ru, dv = (i - 0.375 + 0.25 * a - v) / rv;
            inside += du * du + dv * dv <= 1.0;
          }
        const int value = std::min(255, I[i][j] + (255 * inside + 8) / 16);
        I[i][j] = static_cast<unsigned char>(value);
      }
  }
  return I;
}

// ---------------------------------------------------------------------------------------------------
RunSummary runServo(const Scenario &sc, const ControlLaw &law, const RunOptions &options, const RowCallback &on_row)
{
  validateScenario(sc);
  const bool circle = sc.target == TargetKind::Circle;
  const std::size_t k = featureCount(sc), nz = depthCount(sc);
  const double dt = sc.servo.sampling_time;
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();

  // What the camera measures: the target points, or the contour points of the circle.
  const std::vector<vpPoint> target = imagePoints(sc);
  const std::size_t n = target.size();
  const char *what = circle ? "contour point " : "point ";

  // Desired features, exact.
  std::vector<ImagePoint> desired(circle ? 0 : n);
  FeatureFunction ellipse;
  DifferentiationOptions diff;
  diff.hessians = law.usesHessians();
  ServoState state; // the law's input; its desired part is the same at every iteration
  double z_star_centre = 0.0;
  if (circle) {
    ellipse = circleFeatures(circleObject(sc.circle));
    const FeatureDerivatives fd = differentiateFeatures(ellipse, cdMo);
    state.s_star = fd.s;
    state.L_star = fd.L;
    state.H_star = fd.H;
    z_star_centre = centreDepth(sc.circle, cdMo);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      vpPoint P = target[i];
      P.track(cdMo);
      desired[i] = {P.get_x(), P.get_y(), P.get_Z()};
    }
    const PointFeatures fd = stackPointFeatures(desired);
    state.s_star = fd.s;
    state.L_star = fd.L;
    state.H_star = fd.H;
  }
  const std::vector<double> pixel_scale = featurePixelScales(sc);

  vpSimulatorCamera robot;
  robot.setSamplingTime(dt);
  robot.setMaxTranslationVelocity(sc.saturation.max_translation);
  robot.setMaxRotationVelocity(vpMath::rad(sc.saturation.max_rotation_deg));
  robot.setPosition(sc.initial_pose.matrix().inverse()); // wMc with wMo = identity
  vpColVector v_max(6);
  for (unsigned int i = 0; i < 3; ++i) {
    v_max[i] = robot.getMaxTranslationVelocity();
    v_max[i + 3] = robot.getMaxRotationVelocity();
  }

  std::unique_ptr<ThreePointPoseEstimator> estimator;
  if (sc.depth == DepthMode::Pose) { // points only (validateScenario())
    PoseEstimatorParams ep;
    // The filter needs sigma > 0: a noise-free run is given a 0.01 px measurement noise.
    ep.sigma_image = std::max(sc.noise.sigma_px, 0.01) / std::sqrt(sc.camera.px * sc.camera.py);
    estimator = std::make_unique<ThreePointPoseEstimator>(target, ep);
  }

  GaussianPairs noise(sc.noise.seed, options.noise_stream);
  StatusTracker tracker(options.criteria, sc.noise.sigma_px);
  const double sx = sc.camera.px, sy = sc.camera.py;

  RunSummary sum;
  IterationRow row;
  row.e.resize(k);
  row.Z.resize(nz);
  row.Z_err.resize(nz);
  std::vector<ImagePoint> current(circle ? 0 : n);
  std::vector<std::array<double, 2>> xy(n);
  std::vector<double> z_true(nz), z(nz);
  // Depth "desired": the depths, and for a circle L and H, are the desired ones at every iteration: set once.
  if (sc.depth == DepthMode::Desired) {
    if (circle) {
      state.L = state.L_star;
      state.H = state.H_star;
      z[0] = z_star_centre;
    } else {
      for (std::size_t i = 0; i < n; ++i)
        z[i] = desired[i].Z;
    }
  }
  vpColVector v_applied(6, 0.0);
  double e_px_initial = -1.0;

  auto stop = [&](RunStatus status, const std::string &reason) {
    sum.status = status;
    sum.reason = reason;
  };

  bool finished = false;
  for (unsigned int it = 0; it < sc.servo.iterations && !finished; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse();

    // Projection, visibility, noise.
    bool visible = true;
    for (std::size_t i = 0; i < n && visible; ++i) {
      vpPoint P = target[i];
      P.track(cMo);
      if (!circle)
        z_true[i] = P.get_Z();
      const std::array<double, 2> g = noise.next();
      if (!(P.get_Z() > 0.0)) {
        stop(RunStatus::Diverged,
             fmtReason(what + std::to_string(i + 1) + " is behind the camera (Z = " + formatNumber(P.get_Z()) + " m)",
                       it));
        visible = false;
        break;
      }
      const double u = sc.camera.u0 + sx * P.get_x(), v = sc.camera.v0 + sy * P.get_y();
      if (!(u >= 0.0 && u < sc.camera.width && v >= 0.0 && v < sc.camera.height)) {
        stop(RunStatus::Diverged, fmtReason(what + std::to_string(i + 1) + " left the image (u = " + formatNumber(u) +
                                                ", v = " + formatNumber(v) + " px)",
                                            it));
        visible = false;
        break;
      }
      const double um = u + sc.noise.sigma_px * g[0], vm = v + sc.noise.sigma_px * g[1];
      xy[i] = {(um - sc.camera.u0) / sx, (vm - sc.camera.v0) / sy};
    }
    if (!visible)
      break;

    if (circle) {
      // s: the ellipse fitted to the noisy contour; L, H at the true pose (depth "desired": set before the loop).
      try {
        state.s = fitEllipseFeatures(xy);
      } catch (const Exception &e) {
        stop(RunStatus::Diverged, fmtReason("the ellipse fit failed (" + e.getStringMessage() + ")", it));
        break;
      }
      z_true[0] = centreDepth(sc.circle, cMo);
      if (sc.depth == DepthMode::True) {
        try { // the stencils probe poses up to 2 h away, where the ellipse may already be degenerate
          const FeatureDerivatives fc = differentiateFeatures(ellipse, cMo, diff);
          state.L = fc.L;
          state.H = fc.H;
        } catch (const Exception &e) {
          stop(RunStatus::Diverged, fmtReason("the numerical derivatives failed (" + e.getStringMessage() + ")", it));
          break;
        }
        z[0] = z_true[0];
      }
    } else {
      // Depths.
      if (sc.depth == DepthMode::True) {
        z = z_true;
      } else if (sc.depth == DepthMode::Pose) {
        if (it == 0)
          estimator->initialize(xy, cdMo);
        else
          estimator->update(v_applied, dt, xy);
        z = estimator->depths();
      }
      bool depth_ok = z.size() == n;
      for (std::size_t i = 0; i < z.size() && depth_ok; ++i)
        if (!std::isfinite(z[i]) || z[i] <= 0.0) {
          stop(RunStatus::Diverged,
               fmtReason("the depth estimate of point " + std::to_string(i + 1) + " is " +
                             (std::isfinite(z[i]) ? formatNumber(z[i]) : std::string("not finite")),
                         it));
          depth_ok = false;
        }
      if (!depth_ok)
        break;

      for (std::size_t i = 0; i < n; ++i)
        current[i] = {xy[i][0], xy[i][1], z[i]};
      const PointFeatures fc = stackPointFeatures(current);
      state.s = fc.s; // assigned in place: same sizes at every iteration, no allocation
      state.L = fc.L;
      state.H = fc.H;
    }

    const LawResult res = law.compute(state);
    bool finite = res.v.size() == 6;
    for (unsigned int k = 0; k < res.v.size() && finite; ++k)
      finite = std::isfinite(res.v[k]);
    if (!finite) {
      stop(RunStatus::Diverged, fmtReason("the law returned a non-finite twist", it));
      break;
    }

    // Row.
    row.iter = it;
    for (unsigned int k = 0; k < 6; ++k)
      row.v[k] = res.v[k];
    double e2 = 0.0, epx2 = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      row.e[i] = state.s[static_cast<unsigned int>(i)] - state.s_star[static_cast<unsigned int>(i)];
      e2 += row.e[i] * row.e[i];
      const double p = row.e[i] * pixel_scale[i];
      epx2 += p * p;
    }
    row.e_norm = std::sqrt(e2);
    row.e_px = std::sqrt(epx2 / static_cast<double>(k));
    row.rank = res.rank;
    row.sv.fill(0.0);
    for (unsigned int k = 0; k < std::min(6u, res.singular_values.size()); ++k)
      row.sv[k] = res.singular_values[k];
    poseErrors(sc, cdMo, cMo, row.t_err_mm, row.r_err_deg);
    for (std::size_t i = 0; i < nz; ++i) {
      row.Z[i] = z[i];
      row.Z_err[i] = z[i] - z_true[i];
      sum.max_depth_err_mm = std::max(sum.max_depth_err_mm, 1000.0 * std::fabs(row.Z_err[i]));
    }

    // Saturation, exactly as vpSimulatorCamera::setVelocity(); any component a rounding above its limit
    // is clamped so that the simulator's own saturation is the identity (and prints nothing).
    vpColVector v_sat = vpRobot::saturateVelocities(res.v, v_max, false);
    for (unsigned int k = 0; k < 6; ++k)
      if (std::fabs(v_sat[k]) > v_max[k])
        v_sat[k] = std::copysign(v_max[k], v_sat[k]);
    row.saturated = false;
    for (unsigned int k = 0; k < 6; ++k)
      row.saturated = row.saturated || std::fabs(res.v[k]) > v_max[k];

    // Summary.
    sum.iterations = it + 1;
    sum.t_err_mm = row.t_err_mm;
    sum.r_err_deg = row.r_err_deg;
    sum.e_norm = row.e_norm;
    sum.e_px = row.e_px;
    sum.rank6_iterations += row.rank == 6 ? 1 : 0;
    sum.saturated_iterations += row.saturated ? 1 : 0;
    sum.peak_v_mps =
        std::max(sum.peak_v_mps, std::sqrt(row.v[0] * row.v[0] + row.v[1] * row.v[1] + row.v[2] * row.v[2]));
    sum.peak_w_dps = std::max(sum.peak_w_dps,
                              vpMath::deg(std::sqrt(row.v[3] * row.v[3] + row.v[4] * row.v[4] + row.v[5] * row.v[5])));
    if (on_row)
      on_row(row);

    // Classification.
    if (e_px_initial < 0.0)
      e_px_initial = row.e_px;
    const double blow_up = std::max(options.criteria.diverge_factor * e_px_initial, options.criteria.diverge_floor_px);
    if (row.e_px > blow_up) {
      stop(RunStatus::Diverged, fmtReason("the image error grew to " + formatNumber(row.e_px) + " px (bound " +
                                              formatNumber(blow_up) + " px)",
                                          it));
      break;
    }
    tracker.push(row.t_err_mm, row.r_err_deg, row.e_px);
    if (options.stop_early) {
      const RunStatus s = tracker.decided();
      if (s != RunStatus::MaxIterations) {
        stop(s, fmtReason("stopped early: " + toString(s), it));
        finished = true;
        break;
      }
    }

    robot.setVelocity(vpRobot::CAMERA_FRAME, v_sat);
    v_applied = v_sat;
  }
  if (sum.status != RunStatus::Diverged && !finished)
    sum.status = tracker.final();
  return sum;
}

// ---------------------------------------------------------------------------------------------------
std::string formatNumber(double value)
{
  if (value == 0.0)
    return "0";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::general, 10);
  return std::string(buf, res.ptr); // as printf("%.10g"): no trailing zeros
}

std::string csvHeader(const Scenario &sc)
{
  const std::size_t n_features = featureCount(sc), n_points = depthCount(sc);
  std::string h = "iter,vx,vy,vz,wx,wy,wz";
  for (std::size_t k = 1; k <= n_features; ++k)
    h += ",e" + std::to_string(k);
  h += ",rank,t_err_mm,r_err_deg";
  for (int k = 1; k <= 6; ++k)
    h += ",sv" + std::to_string(k);
  for (std::size_t k = 1; k <= n_points; ++k)
    h += ",Z" + std::to_string(k);
  for (std::size_t k = 1; k <= n_points; ++k)
    h += ",Zerr" + std::to_string(k);
  h += ",saturated,e_norm,e_px";
  return h;
}

std::string csvRow(const IterationRow &r)
{
  std::string s = std::to_string(r.iter);
  auto add = [&](double x) {
    s += ',';
    s += formatNumber(x);
  };
  for (double x : r.v)
    add(x);
  for (double x : r.e)
    add(x);
  s += ',' + std::to_string(r.rank);
  add(r.t_err_mm);
  add(r.r_err_deg);
  for (double x : r.sv)
    add(x);
  for (double x : r.Z)
    add(x);
  for (double x : r.Z_err)
    add(x);
  s += r.saturated ? ",1" : ",0";
  add(r.e_norm);
  add(r.e_px);
  return s;
}

std::string summaryCsvHeader()
{
  return "status,iterations,t_err_mm,r_err_deg,e_norm,e_px,rank6_iterations,saturated_iterations,peak_v_mps,"
         "peak_w_dps,max_depth_err_mm";
}

std::string summaryCsvFields(const RunSummary &m)
{
  return toString(m.status) + "," + std::to_string(m.iterations) + "," + formatNumber(m.t_err_mm) + "," +
         formatNumber(m.r_err_deg) + "," + formatNumber(m.e_norm) + "," + formatNumber(m.e_px) + "," +
         std::to_string(m.rank6_iterations) + "," + std::to_string(m.saturated_iterations) + "," +
         formatNumber(m.peak_v_mps) + "," + formatNumber(m.peak_w_dps) + "," + formatNumber(m.max_depth_err_mm);
}

// ---------------------------------------------------------------------------------------------------
AtomicFile::AtomicFile(const std::string &path) : path_(path)
{
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  const std::string ext = dot == std::string::npos || dot == 0 ? "" : name.substr(dot);
  std::string templ = dir + "." + name + ".tmp-XXXXXX" + ext;
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = mkstemps(buf.data(), static_cast<int>(ext.size()));
  if (fd < 0)
    throw Exception(vpException::ioError,
                    path + ": cannot create a temporary file in its folder (" + std::strerror(errno) + ")");
  // mkstemps creates the file 0600; give it the mode an ordinary new file would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  temp_ = buf.data();
}

AtomicFile::~AtomicFile()
{
  if (!done_)
    std::remove(temp_.c_str());
}

void AtomicFile::commit()
{
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw Exception(vpException::ioError,
                    path_ + ": cannot rename " + temp_ + " onto it (" + std::strerror(errno) + ")");
  done_ = true;
}

void writeFileAtomically(const std::string &path, const std::string &text)
{
  AtomicFile f(path);
  {
    std::ofstream out(f.tempPath(), std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out)
      throw Exception(vpException::ioError, path + ": write failed");
  }
  f.commit();
}

} // namespace hvs
