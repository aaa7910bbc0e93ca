// Partial frames (issue 37): a dot hidden for a moment, in the pose filter (ThreePointPoseEstimator::update(v, dt, xy,
// visible)) and in hvs::ReachTask (computeControlLaw(cogs, visible[, fMc])), linking halleyvs::core only. No tracker:
// the true camera moves (exactly, or as a lab arm with latency and lag, tests/lab_arm.h) and the frames are noisy
// projections of the model (vpPoint::track), a hidden dot's centroid given as NaN or far off.
//   - the filter's partial correction against a Kalman step written here with ViSP's interaction matrix and
//     projection; its prediction alone against ViSP's twist transformation; its NEES over a gap, under a random
//     execution error it models, within the chi-square bounds (and outside them with the covariance not grown);
//   - all dots visible: the twists of the old overloads, bit for bit; a hidden dot's centroid never changes a result;
//   - dots hidden on the way, at the waypoint and at the goal, one or all at once: the goal reached within 1 mm and
//     0.1 deg, never reported reached on a partial frame, the twist zero while blind, the dwell counted by what it
//     saw, the monitor's degrees of freedom the rows used;
//   - bad visibilities name their sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/reach_task.h>
#include "exception_message.h"
#include "lab_arm.h"

#include "known_camera.h"

namespace {

using hvs_test::knownCamera;

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Points2 = std::vector<std::array<double, 2>>;

const vpCameraParameters kCam(800, 800, 320, 240);
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The regularized lower incomplete gamma function P(a, x) (series below a + 1, Lentz's continued fraction above),
// for the chi-square CDF P(k / 2, x / 2): written here, apart from the task's Wilson-Hilferty approximation.
double gammaP(double a, double x)
{
  if (x <= 0.0)
    return 0.0;
  const double lg = std::lgamma(a);
  if (x < a + 1.0) {
    double sum = 1.0 / a, term = sum;
    for (int n = 1; n < 100000 && std::fabs(term) > 1e-16 * std::fabs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return sum * std::exp(-x + a * std::log(x) - lg);
  }
  double b = x + 1.0 - a, c = 1e300, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = std::fabs(d) < 1e-300 ? 1e-300 : d;
    c = b + an / c;
    c = std::fabs(c) < 1e-300 ? 1e-300 : c;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-16)
      break;
  }
  return 1.0 - std::exp(-x + a * std::log(x) - lg) * h;
}

// The q-quantile of the chi-square distribution with k degrees of freedom, by bisection on gammaP.
double chi2Quantile(double k, double q)
{
  double lo = 0.0, hi = k + 50.0 * std::sqrt(2.0 * k) + 100.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gammaP(0.5 * k, 0.5 * mid) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Mat6 toEigen(const vpMatrix &M)
{
  Mat6 E;
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      E(i, j) = M[i][j];
  return E;
}

// e^T P^-1 e of the estimate against the truth (the filter's error twist: truth = exp(e)^-1 est).
double nees(const vpHomogeneousMatrix &est, const vpMatrix &P, const vpHomogeneousMatrix &truth)
{
  const vpColVector ev = vpExponentialMap::inverse(est * truth.inverse());
  Vec6 e;
  for (unsigned int k = 0; k < 6; ++k)
    e[k] = ev[k];
  return e.dot(toEigen(P).ldlt().solve(e));
}

double traceOf(const vpMatrix &M)
{
  double t = 0.0;
  for (unsigned int i = 0; i < M.getRows(); ++i)
    t += M[i][i];
  return t;
}

Points2 project(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo)
{
  Points2 xy;
  for (vpPoint p : target) {
    p.track(cMo);
    xy.push_back({p.get_x(), p.get_y()});
  }
  return xy;
}

// A square of four coplanar points, 0.2 m across, seen from a generic pose (not near a danger cylinder).
std::vector<vpPoint> square()
{
  return {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0), vpPoint(0.1, 0.1, 0), vpPoint(-0.1, 0.1, 0)};
}
const vpHomogeneousMatrix kSquarePose(0.02, -0.01, 0.6, vpMath::rad(10), vpMath::rad(-15), vpMath::rad(5));

} // namespace

// The correction of a partial frame against a Kalman step written here: the visible points' rows of ViSP's point
// interaction matrix (vpFeaturePoint::interaction(), at vpPoint::track's x, y, Z of the prediction) and of the
// projection, R = sigma^2 I on those rows only; one Gauss-Newton iteration is the EKF step d = K (z - h), Joseph form.
// The camera at rest with no process noise, so that P- = P. The estimate within 1e-14, the covariance within 1e-12 of
// its scale, the NIS within 1e-9 relative and its rows 2 x visible; a hidden point's NaN is never read.
TEST(PoseFilterPartialFrame, CorrectsWithTheVisibleRowsAsAKalmanStepWrittenHere)
{
  const std::vector<vpPoint> target = square();
  const double sigma = 0.3 / 800.0;
  hvs::PoseEstimatorParams p;
  p.sigma_image = sigma;
  p.process_noise_t = p.process_noise_r = p.process_noise_rel = 0.0;
  std::mt19937 rng(37);
  std::normal_distribution<double> n(0.0, sigma);
  const auto noisy = [&](const vpHomogeneousMatrix &M) {
    Points2 xy = project(target, M);
    for (auto &q : xy)
      q = {q[0] + n(rng), q[1] + n(rng)};
    return xy;
  };
  for (const std::vector<bool> &visible :
       {std::vector<bool>{true, false, true, true}, {false, true, false, true}, {false, false, true, false}}) {
    hvs::ThreePointPoseEstimator f(target, p);
    f.initialize(noisy(kSquarePose), kSquarePose);
    const vpHomogeneousMatrix M0 = f.cMo();
    const Mat6 P0 = toEigen(f.covariance());
    Points2 xy = noisy(kSquarePose);
    // The reference step.
    std::vector<int> rows;
    for (std::size_t i = 0; i < target.size(); ++i)
      if (visible[i])
        rows.push_back(static_cast<int>(i));
    const auto m = static_cast<Eigen::Index>(2 * rows.size());
    Eigen::MatrixXd L(m, 6);
    Eigen::VectorXd innov(m);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      vpPoint q = target[static_cast<std::size_t>(rows[r])];
      q.track(M0);
      vpFeaturePoint fp;
      fp.buildFrom(q.get_x(), q.get_y(), q.get_Z());
      const vpMatrix Lr = fp.interaction();
      for (unsigned int c = 0; c < 6; ++c) {
        L(static_cast<Eigen::Index>(2 * r), c) = Lr[0][c];
        L(static_cast<Eigen::Index>(2 * r + 1), c) = Lr[1][c];
      }
      innov[static_cast<Eigen::Index>(2 * r)] = xy[static_cast<std::size_t>(rows[r])][0] - q.get_x();
      innov[static_cast<Eigen::Index>(2 * r + 1)] = xy[static_cast<std::size_t>(rows[r])][1] - q.get_y();
    }
    const Eigen::MatrixXd S = L * P0 * L.transpose() + sigma * sigma * Eigen::MatrixXd::Identity(m, m);
    const Eigen::MatrixXd K = P0 * L.transpose() * S.inverse();
    const Vec6 d = K * innov;
    const Mat6 IKL = Mat6::Identity() - K * L;
    const Mat6 P1 = IKL * P0 * IKL.transpose() + sigma * sigma * K * K.transpose();
    vpColVector dv(6);
    for (unsigned int k = 0; k < 6; ++k)
      dv[k] = d[k];
    const vpHomogeneousMatrix M1 = vpExponentialMap::direct(dv).inverse() * M0;
    for (std::size_t i = 0; i < xy.size(); ++i)
      if (!visible[i])
        xy[i] = {kNaN, kNaN}; // never read
    f.update(vpColVector(6, 0.0), 0.04, xy, visible);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        EXPECT_NEAR(f.cMo()[i][j], M1[i][j], 1e-14);
    const Mat6 Pf = toEigen(f.covariance());
    EXPECT_LT((Pf - P1).cwiseAbs().maxCoeff(), 1e-12 * P1.cwiseAbs().maxCoeff());
    EXPECT_NEAR(f.lastUpdate().nis, innov.dot(S.inverse() * innov), 1e-9 * f.lastUpdate().nis);
    EXPECT_EQ(f.lastUpdate().rows, 2 * rows.size());
    EXPECT_EQ(f.lastUpdate().iterations, 1U);
  }
}

// With every point visible the partial update is the full one, bit for bit; with none it only predicts: cMo- =
// exp(v dt)^-1 cMo and P- = Ad P Ad^T + Q, Ad ViSP's vpVelocityTwistMatrix of exp(v dt)^-1, Q = diag(qt^2 I, qr^2 I)
// with qt^2 = process_noise_t^2 + (process_noise_rel |v_t| dt)^2 (pose_estimator.h); nis 0 and rows 0. The odometry's
// scale errors in the state: none visible leaves them unchanged.
TEST(PoseFilterPartialFrame, AllVisibleIsTheFullUpdateAndNoneVisibleOnlyPredicts)
{
  const std::vector<vpPoint> target = square();
  hvs::PoseEstimatorParams p;
  p.sigma_image = 0.1 / 800.0;
  const Points2 xy0 = project(target, kSquarePose);
  const vpColVector v({0.02, -0.01, 0.03, 0.05, -0.02, 0.04});
  const vpHomogeneousMatrix M1 = vpExponentialMap::direct(v, 0.04).inverse() * kSquarePose;
  const Points2 xy1 = project(target, M1);
  for (const double scale_prior : {0.0, 0.005}) {
    p.scale_prior = scale_prior;
    hvs::ThreePointPoseEstimator a(target, p), b(target, p), c(target, p);
    for (hvs::ThreePointPoseEstimator *f : {&a, &b, &c})
      f->initialize(xy0, kSquarePose);
    a.update(v, 0.04, xy1);
    b.update(v, 0.04, xy1, std::vector<bool>(4, true));
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        EXPECT_EQ(a.cMo()[i][j], b.cMo()[i][j]);
    const vpMatrix Pa = a.covariance(), Pb = b.covariance();
    for (unsigned int i = 0; i < 6; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        EXPECT_EQ(Pa[i][j], Pb[i][j]);
    EXPECT_EQ(a.lastUpdate().nis, b.lastUpdate().nis);
    EXPECT_EQ(a.lastUpdate().rows, 8U);
    EXPECT_EQ(b.lastUpdate().rows, 8U);

    const vpHomogeneousMatrix M = c.cMo();
    const Mat6 P = toEigen(c.covariance());
    const Points2 nan(4, {kNaN, kNaN});
    c.update(v, 0.04, nan, std::vector<bool>(4, false));
    const vpHomogeneousMatrix Einv = vpExponentialMap::direct(v, 0.04).inverse();
    const vpHomogeneousMatrix pred = Einv * M;
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        EXPECT_NEAR(c.cMo()[i][j], pred[i][j], 1e-15);
    const vpVelocityTwistMatrix V(Einv);
    Mat6 Ad;
    for (unsigned int i = 0; i < 6; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        Ad(i, j) = V[i][j];
    const double dt_t = 0.04 * std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double dt_r = 0.04 * std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
    const double qt = std::pow(p.process_noise_t, 2) + std::pow(p.process_noise_rel * dt_t, 2);
    const double qr = std::pow(p.process_noise_r, 2) + std::pow(p.process_noise_rel * dt_r, 2);
    Mat6 Pp = Ad * P * Ad.transpose();
    if (scale_prior > 0.0) { // the scale errors' part: diag(v dt) eps, eps's prior N(0, scale_prior^2), no cross term
      for (unsigned int k = 0; k < 6; ++k)
        Pp(k, k) += std::pow(v[k] * 0.04 * scale_prior, 2);
    }
    for (int k = 0; k < 3; ++k) {
      Pp(k, k) += qt;
      Pp(k + 3, k + 3) += qr;
    }
    EXPECT_LT((toEigen(c.covariance()) - Pp).cwiseAbs().maxCoeff(), 1e-12 * Pp.cwiseAbs().maxCoeff());
    EXPECT_EQ(c.lastUpdate().nis, 0.0);
    EXPECT_EQ(c.lastUpdate().rows, 0U);
    for (double e : c.scaleEstimate())
      EXPECT_EQ(e, 0.0);
  }
}

// Over a gap the filter stays consistent: the true camera moves with a random execution error that the filter models
// (process_noise_t, process_noise_r), 40 frames without any point and 40 with point 2 hidden; the NEES at the end of
// each gap, summed over 100 seeds, is within the 0.1 % and 99.9 % chi-square quantiles of 6 x 100 degrees of freedom
// (and so is the NEES before the gaps: the reference). The test can fail: with the covariance from before the blind
// gap, not grown over it, the same sum is far above the upper quantile.
TEST(PoseFilterPartialFrame, TheNeesOverAGapStaysWithinTheChiSquareBounds)
{
  const std::vector<vpPoint> target = square();
  const double sigma = 0.1 / 800.0, qt = 1e-4, qr = 2e-4;
  hvs::PoseEstimatorParams p;
  p.sigma_image = sigma;
  p.process_noise_t = qt;
  p.process_noise_r = qr;
  p.process_noise_rel = 0.0;
  const unsigned int seeds = 100;
  double before = 0.0, blind = 0.0, partial = 0.0, frozen = 0.0;
  for (unsigned int seed = 1; seed <= seeds; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    vpHomogeneousMatrix cMo = kSquarePose;
    const auto noisy = [&](const vpHomogeneousMatrix &M) {
      Points2 xy = project(target, M);
      for (auto &q : xy)
        q = {q[0] + sigma * n(rng), q[1] + sigma * n(rng)};
      return xy;
    };
    hvs::ThreePointPoseEstimator f(target, p);
    f.initialize(noisy(cMo), cMo);
    const vpColVector v({0.01, 0.005, -0.01, 0.02, -0.01, 0.01});
    vpMatrix P_frozen;
    for (unsigned int k = 1; k <= 200; ++k) {
      cMo = vpExponentialMap::direct(v, 0.04).inverse() * cMo;
      vpColVector w(6);
      for (unsigned int j = 0; j < 6; ++j)
        w[j] = (j < 3 ? qt : qr) * n(rng);
      cMo = vpExponentialMap::direct(w).inverse() * cMo; // the execution error, in the new camera frame
      std::vector<bool> visible(4, true);
      if (k > 80 && k <= 120)
        visible.assign(4, false);
      if (k > 150 && k <= 190)
        visible[1] = false;
      Points2 xy = noisy(cMo);
      for (std::size_t i = 0; i < 4; ++i)
        if (!visible[i])
          xy[i] = {kNaN, kNaN};
      f.update(v, 0.04, xy, visible);
      if (k == 80) {
        before += nees(f.cMo(), f.covariance(), cMo);
        P_frozen = f.covariance();
      }
      if (k == 120) {
        blind += nees(f.cMo(), f.covariance(), cMo);
        frozen += nees(f.cMo(), P_frozen, cMo);
      }
      if (k == 190)
        partial += nees(f.cMo(), f.covariance(), cMo);
    }
  }
  const double k = 6.0 * seeds, lo = chi2Quantile(k, 0.001), hi = chi2Quantile(k, 0.999);
  std::cout << "NEES summed over " << seeds << " seeds: before the gaps " << before << ", after 40 blind frames "
            << blind << ", after 40 frames with point 2 hidden " << partial << "; bounds [" << lo << ", " << hi
            << "]; the blind gap with the covariance not grown: " << frozen << "\n";
  for (const double s : {before, blind, partial}) {
    EXPECT_GT(s, lo);
    EXPECT_LT(s, hi);
  }
  EXPECT_GT(frozen, 3.0 * hi);
}

namespace {

// The paper's target and singular goal (Section V); the paper's initial offset from it.
std::vector<vpPoint> paperTarget()
{
  return {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
}
const vpHomogeneousMatrix kGoal(0, 0, 0.5, 0, 0, 0);
vpHomogeneousMatrix paperInitial()
{
  return vpHomogeneousMatrix(0.0022, 0.001, 0.001, vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)) * kGoal;
}

// Where an occlusion starts: the `offset`-th frame of a stage, or the first frame of ToGoal with the true camera
// within 0.5 mm of the goal (the rule of Reached counting its `hold` frames then).
enum class When { OnTheWay, AtTheWaypoint, ToTheGoal, AtTheGoal };

struct Occlusion {
  int dot;             ///< 0-based; -1: every dot
  When when;           ///< where it starts
  unsigned int offset; ///< frames into the stage
  unsigned int frames; ///< how long
};

enum class Robot {
  Exact, ///< the camera executes each twist exactly (vpSimulatorCamera's motion); the task told nothing else
  Arm    ///< tests/lab_arm.h: 3 frames of latency, a 0.1 s lag, 0.5 % scale error; its measured pose given to the task
};

// Which centroid a hidden dot is given: the truth, NaN, or a point far off.
enum class Hidden { Truth, NaN, FarOff };

struct OccludedRun {
  hvs::ReachStage stage = hvs::ReachStage::Rest;
  double t_mm = 0.0, r_deg = 0.0;
  unsigned int frames = 0, hidden = 0, blind = 0;
  bool reached_on_partial = false; // Reached first reported on a frame with a dot hidden, or one among its hold
  bool moved_blind = false;        // a blind frame whose twist was not exactly zero, or not reported holding
  bool dwell_miscounted = false;   // getDwellFrames() not the dots seen over the frames dwelt / N, rounded down
  bool dof_miscounted = false;     // the monitor's dof not 2 x the dots seen over its last window
  std::vector<double> gap_nees;    // the NEES at the last frame of each occlusion
  std::vector<vpColVector> twists;
  bool consistent = true;
};

// The user's loop: noisy projections (sigma_px) of the target at the true pose; visible flags from the occlusions;
// the task's twist to the camera; until reached (or unconfirmed, arrived, dwell-limit) or max_frames.
// dry: the occlusions start and end as they would, but hide nothing (the reference of the NEES at their ends).
OccludedRun runOccluded(const std::vector<Occlusion> &occlusions, Robot robot, unsigned int seed,
                        Hidden hidden = Hidden::NaN, bool dry = false, double sigma_px = 0.1,
                        unsigned int max_frames = 6000)
{
  const std::vector<vpPoint> target = paperTarget();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_px);
  hvs::ReachParams p = knownCamera();
  if (robot == Robot::Arm)
    p.encoder_error = 0.002; // the arm's kinematic error (its encoders)
  hvs::ReachTask task(p);
  task.setTarget(target);
  task.setCameraParameters(kCam);
  task.setImageSize(640, 480);
  task.setImageNoise(sigma_px);
  task.setDesiredPose(kGoal);
  vpHomogeneousMatrix cMo = paperInitial();
  hvs_test::LabArm arm(cMo, 3, 0.1, 0.005, 0.002, rng);
  std::vector<int> start(occlusions.size(), -1); // the frame each occlusion starts
  unsigned int in_stage = 0;
  hvs::ReachStage last = hvs::ReachStage::Rest;
  std::deque<bool> full_history; // whether each frame saw every dot
  std::deque<unsigned int> rows; // the rows of the frames the monitor saw, last first
  unsigned long dwell_dots = 0;  // the dots seen over the frames dwelt
  OccludedRun run;
  for (unsigned int f = 0; f < max_frames; ++f) {
    if (robot == Robot::Arm)
      cMo = arm.cMo();
    // The occlusions: which start at this frame (from the stage after the last one), which hide a dot now.
    for (std::size_t o = 0; o < occlusions.size(); ++o) {
      const Occlusion &oc = occlusions[o];
      if (start[o] >= 0)
        continue;
      const vpColVector e = vpExponentialMap::inverse(cMo * kGoal.inverse(), 1.0);
      const bool fire = (oc.when == When::OnTheWay && last == hvs::ReachStage::ToWaypoint && in_stage == oc.offset) ||
                        (oc.when == When::AtTheWaypoint && last == hvs::ReachStage::Dwell && in_stage == oc.offset) ||
                        (oc.when == When::ToTheGoal && last == hvs::ReachStage::ToGoal && in_stage == oc.offset) ||
                        (oc.when == When::AtTheGoal && last == hvs::ReachStage::ToGoal &&
                         1e3 * e.extract(0, 3).frobeniusNorm() < 0.5);
      if (fire)
        start[o] = static_cast<int>(f);
    }
    std::vector<bool> visible(3, true);
    bool gap_ends = false;
    for (std::size_t o = 0; o < occlusions.size(); ++o)
      if (start[o] >= 0 && f >= static_cast<unsigned int>(start[o]) &&
          f < static_cast<unsigned int>(start[o]) + occlusions[o].frames) {
        for (int i = 0; i < 3; ++i)
          if (!dry && (occlusions[o].dot < 0 || occlusions[o].dot == i))
            visible[static_cast<std::size_t>(i)] = false;
        gap_ends = gap_ends || f + 1 == static_cast<unsigned int>(start[o]) + occlusions[o].frames;
      }
    const auto seen = static_cast<unsigned int>(std::count(visible.begin(), visible.end(), true));
    std::vector<vpImagePoint> cogs;
    for (std::size_t i = 0; i < 3; ++i) {
      vpPoint q = target[i];
      q.track(cMo);
      vpImagePoint ip;
      vpMeterPixelConversion::convertPoint(kCam, q.get_x(), q.get_y(), ip);
      ip.set_uv(ip.get_u() + noise(rng), ip.get_v() + noise(rng));
      if (!visible[i] && hidden == Hidden::NaN)
        ip.set_uv(kNaN, kNaN);
      if (!visible[i] && hidden == Hidden::FarOff)
        ip.set_uv(1e6, -1e6);
      cogs.push_back(ip);
    }
    const bool moving = task.hasPoseEstimate(); // after the rest: the filter updates (and the monitor sees the frame)
    const vpColVector v =
        robot == Robot::Arm ? task.computeControlLaw(cogs, visible, arm.fMc()) : task.computeControlLaw(cogs, visible);
    run.twists.push_back(v);
    const hvs::ReachStage stage = task.getStage();
    run.frames = f + 1;
    run.hidden += seen < 3 ? 1 : 0;
    run.blind += seen == 0 ? 1 : 0;
    if (seen == 0 && (v.frobeniusNorm() != 0.0 || !task.getVisibility().holding))
      run.moved_blind = true;
    full_history.push_back(seen == 3);
    if (full_history.size() > task.getParams().hold)
      full_history.pop_front();
    if (stage == hvs::ReachStage::Reached && last != hvs::ReachStage::Reached)
      run.reached_on_partial = full_history.size() < task.getParams().hold ||
                               !std::all_of(full_history.begin(), full_history.end(), [](bool b) { return b; });
    if (stage == hvs::ReachStage::Dwell || last == hvs::ReachStage::Dwell)
      dwell_dots += seen;
    if (task.getDwellFrames() != dwell_dots / 3)
      run.dwell_miscounted = true;
    if (moving && seen > 0) {
      rows.push_front(2 * seen);
      if (rows.size() > task.getParams().consistency_window)
        rows.pop_back();
      unsigned long dof = 0;
      for (unsigned int r : rows)
        dof += r;
      if (rows.size() == task.getParams().consistency_window && task.getConsistency().dof != dof)
        run.dof_miscounted = true;
    }
    if (gap_ends && task.hasPoseEstimate())
      run.gap_nees.push_back(nees(task.getPoseEstimate(), task.getPoseCovariance(), cMo));
    in_stage = stage == last ? in_stage + 1 : 1;
    last = stage;
    if (stage == hvs::ReachStage::Reached || stage == hvs::ReachStage::Unconfirmed ||
        stage == hvs::ReachStage::DwellLimit || stage == hvs::ReachStage::Arrived)
      break;
    if (robot == Robot::Arm)
      arm.send(v);
    else
      cMo = vpExponentialMap::direct(v, 0.04).inverse() * cMo;
  }
  if (robot == Robot::Arm)
    cMo = arm.cMo();
  const vpColVector e = vpExponentialMap::inverse(cMo * kGoal.inverse(), 1.0);
  run.t_mm = 1e3 * e.extract(0, 3).frobeniusNorm();
  run.r_deg = vpMath::deg(e.extract(3, 3).frobeniusNorm());
  run.stage = task.getStage();
  run.consistent = task.getConsistency().consistent;
  return run;
}

bool within(const OccludedRun &r)
{
  return r.t_mm <= 1.0 && r.r_deg <= 0.1;
}

struct Case {
  const char *name;
  std::vector<Occlusion> occlusions;
};

// The cases of issue 37: one dot hidden on the way, at the waypoint, on the way to the goal and at the goal; every
// dot at once on the way and at the goal; and the bar (one dot for 15 frames on the way, every dot for 8
// later).
std::vector<Case> cases()
{
  return {{"dot 2 for 15 frames on the way", {{1, When::OnTheWay, 30, 15}}},
          {"dot 1 for 15 frames at the waypoint", {{0, When::AtTheWaypoint, 5, 15}}},
          {"dot 3 for 15 frames on the way to the goal", {{2, When::ToTheGoal, 20, 15}}},
          {"dot 1 for 15 frames at the goal", {{0, When::AtTheGoal, 0, 15}}},
          {"every dot for 8 frames on the way", {{-1, When::OnTheWay, 30, 8}}},
          {"every dot for 8 frames at the goal", {{-1, When::AtTheGoal, 0, 8}}},
          {"dot 2 for 15 on the way, every dot for 8 to the goal",
           {{1, When::OnTheWay, 30, 15}, {-1, When::ToTheGoal, 20, 8}}}};
}

// Every case on one robot over `seeds` seeds: each run reaches the goal within 1 mm and 0.1 deg and reports it, never
// on a partial frame (nor with one among its `hold` frames), holds still while blind, counts its dwell and its
// monitor's degrees of freedom as the frames' dots say, and its monitor stays consistent. The NEES at the end of every
// gap, summed, is below the 99.9 % chi-square quantile of 6 per gap: the covariance is not overconfident over a gap.
// (Below the 0.1 % quantile is what the task's covariance is on these runs with or without occlusions: the same runs
// with nothing hidden, at the same moments, printed as the reference; the task adds the odometry error it is told,
// 0.5 % of each trip, which the exact camera does not have, and the arm's kinematic error as a constant.)
void checkCases(Robot robot, unsigned int seeds)
{
  std::vector<double> all_nees;
  double dry_sum = 0.0;
  std::size_t dry_count = 0;
  std::cout
      << "| case | within 1 mm / 0.1 deg | reported reached | false reached | frames with a dot hidden | median t "
         "(mm) | median frames to reached (nothing hidden) |\n|---|---|---|---|---|---|---|\n";
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
  };
  for (const Case &c : cases()) {
    unsigned int within_tol = 0, reported = 0, false_reached = 0, hidden = 0;
    std::vector<double> t_mm, frames, dry_frames;
    for (unsigned int seed = 1; seed <= seeds; ++seed) {
      const OccludedRun r = runOccluded(c.occlusions, robot, 3700 + seed);
      const std::string what = std::string(c.name) + ", seed " + std::to_string(seed);
      EXPECT_EQ(r.stage, hvs::ReachStage::Reached) << what;
      EXPECT_TRUE(within(r)) << what << ": " << r.t_mm << " mm, " << r.r_deg << " deg";
      EXPECT_FALSE(r.reached_on_partial) << what;
      EXPECT_FALSE(r.moved_blind) << what;
      EXPECT_FALSE(r.dwell_miscounted) << what;
      EXPECT_FALSE(r.dof_miscounted) << what;
      EXPECT_TRUE(r.consistent) << what;
      std::size_t gaps = 0;
      for (const Occlusion &o : c.occlusions)
        gaps += o.frames > 0 ? 1 : 0;
      EXPECT_EQ(r.gap_nees.size(), gaps) << what; // every occlusion happened
      within_tol += within(r) ? 1 : 0;
      reported += r.stage == hvs::ReachStage::Reached ? 1 : 0;
      false_reached += r.stage == hvs::ReachStage::Reached && !within(r) ? 1 : 0;
      hidden += r.hidden;
      t_mm.push_back(r.t_mm);
      frames.push_back(r.frames);
      all_nees.insert(all_nees.end(), r.gap_nees.begin(), r.gap_nees.end());
      const OccludedRun dry = runOccluded(c.occlusions, robot, 3700 + seed, Hidden::NaN, true);
      EXPECT_EQ(dry.hidden, 0U);
      for (double x : dry.gap_nees)
        dry_sum += x;
      dry_count += dry.gap_nees.size();
      dry_frames.push_back(dry.frames);
    }
    std::cout << "| " << c.name << " | " << within_tol << "/" << seeds << " | " << reported << "/" << seeds << " | "
              << false_reached << " | " << hidden << " | " << median(t_mm) << " | " << median(frames) << " ("
              << median(dry_frames) << ") |\n";
  }
  double sum = 0.0;
  for (double x : all_nees)
    sum += x;
  const double k = 6.0 * static_cast<double>(all_nees.size());
  const double lo = chi2Quantile(k, 0.001), hi = chi2Quantile(k, 0.999);
  std::cout << "NEES at the end of the " << all_nees.size() << " gaps: mean " << sum / all_nees.size()
            << " (chi-square: 6), sum " << sum << "; quantiles 0.1 % " << lo << ", 99.9 % " << hi
            << "; the same runs with nothing hidden, at the same moments: mean " << dry_sum / dry_count << " over "
            << dry_count << "\n";
  EXPECT_LT(sum, hi);
}

} // namespace

// The camera executes each twist exactly; the task is told nothing else (commanded odometry), 20 seeds per case.
TEST(ReachPartialFrames, HiddenDotsStillReachTheGoalOnAnExactCamera)
{
  checkCases(Robot::Exact, 20);
}

// The lab arm of tests/lab_arm.h with 3 frames of latency and a 0.1 s lag, its measured pose given to the task
// (computeControlLaw(cogs, visible, fMc)): the conditions without the tracker, 20 seeds per case.
TEST(ReachPartialFrames, HiddenDotsStillReachTheGoalOnAnArmWithLatencyAndLag)
{
  checkCases(Robot::Arm, 20);
}

namespace {
// A ReachTask on the paper's target, camera and goal, 0.1 px of image noise, the defaults otherwise.
hvs::ReachTask paperTask()
{
  hvs::ReachTask t(knownCamera());
  t.setTarget(paperTarget());
  t.setCameraParameters(kCam);
  t.setImageNoise(0.1);
  t.setDesiredPose(kGoal);
  return t;
}
} // namespace

// Every dot visible: the twists of computeControlLaw(cogs) and computeControlLaw(cogs, fMc) (pixels) and of the
// vpFeaturePoint forms, bit for bit, over a whole noisy run to reached; the estimate and covariance too.
TEST(ReachPartialFrames, AllVisibleGivesTheOldOverloadsTwistsBitForBit)
{
  const std::vector<vpPoint> target = paperTarget();
  for (const bool measured : {false, true}) {
    std::mt19937 rng(3737);
    std::normal_distribution<double> noise(0.0, 0.1);
    hvs::ReachTask a = paperTask(), b = paperTask(), c = paperTask(), d = paperTask();
    // The arm with latency and lag for the measured pose; for the commanded odometry an exact one (no latency, lag
    // nor errors: each twist executed for one period).
    hvs_test::LabArm arm = measured ? hvs_test::LabArm(paperInitial(), 3, 0.1, 0.005, 0.002, rng)
                                    : hvs_test::LabArm(paperInitial(), 0, 0.0, 0.0, 0.0, rng);
    const std::vector<bool> all(3, true);
    unsigned int f = 0;
    for (; f < 3000 && a.getStage() != hvs::ReachStage::Reached; ++f) {
      std::vector<vpImagePoint> cogs;
      std::vector<vpFeaturePoint> fp(3);
      for (std::size_t i = 0; i < 3; ++i) {
        vpPoint q = target[i];
        q.track(arm.cMo());
        vpImagePoint ip;
        vpMeterPixelConversion::convertPoint(kCam, q.get_x() + noise(rng) / 800, q.get_y() + noise(rng) / 800, ip);
        cogs.push_back(ip);
        fp[i].set_x(q.get_x() + noise(rng) / 800);
        fp[i].set_y(q.get_y() + noise(rng) / 800);
      }
      const vpColVector va = measured ? a.computeControlLaw(cogs, arm.fMc()) : a.computeControlLaw(cogs);
      const vpColVector vb = measured ? b.computeControlLaw(cogs, all, arm.fMc()) : b.computeControlLaw(cogs, all);
      const vpColVector vc = measured ? c.computeControlLaw(fp, arm.fMc()) : c.computeControlLaw(fp);
      const vpColVector vd = measured ? d.computeControlLaw(fp, all, arm.fMc()) : d.computeControlLaw(fp, all);
      for (unsigned int k = 0; k < 6; ++k) {
        ASSERT_EQ(va[k], vb[k]) << "frame " << f << ", component " << k;
        ASSERT_EQ(vc[k], vd[k]) << "frame " << f << ", component " << k;
      }
      arm.send(va);
    }
    std::cout << (measured ? "measured pose" : "commanded") << ": " << hvs::toString(a.getStage()) << " after " << f
              << " frames, the same twists\n";
    EXPECT_EQ(a.getStage(), hvs::ReachStage::Reached);
    EXPECT_EQ(b.getStage(), a.getStage());
    EXPECT_EQ(a.getVisibility().partial_frames, 0U);
    for (const auto &[x, y] : {std::make_pair(&a, &b), std::make_pair(&c, &d)}) {
      const vpHomogeneousMatrix Mx = x->getPoseEstimate(), My = y->getPoseEstimate();
      const vpMatrix Px = x->getPoseCovariance(), Py = y->getPoseCovariance();
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = 0; j < 4; ++j)
          EXPECT_EQ(Mx[i][j], My[i][j]);
      for (unsigned int i = 0; i < 6; ++i)
        for (unsigned int j = 0; j < 6; ++j)
          EXPECT_EQ(Px[i][j], Py[i][j]);
      EXPECT_EQ(x->getConsistency().window_nis, y->getConsistency().window_nis);
      EXPECT_EQ(x->getDwellFrames(), y->getDwellFrames());
    }
  }
}

// A hidden dot's centroid never changes a result: the same run with the hidden dots given their true (noisy)
// centroid, NaN, or (1e6, -1e6) px gives the same twists bit for bit, on both robots, with occlusions at rest
// (frames 5-14: the rest waits for full frames), on the way, at the waypoint and at the goal.
TEST(ReachPartialFrames, AHiddenDotsCentroidNeverChangesTheResult)
{
  for (const Robot robot : {Robot::Exact, Robot::Arm}) {
    const std::vector<Occlusion> occ = {{1, When::OnTheWay, 20, 15},
                                        {-1, When::OnTheWay, 60, 8},
                                        {2, When::AtTheWaypoint, 3, 30},
                                        {0, When::AtTheGoal, 0, 15}};
    const OccludedRun truth = runOccluded(occ, robot, 11, Hidden::Truth);
    const OccludedRun with_nan = runOccluded(occ, robot, 11, Hidden::NaN);
    const OccludedRun far_off = runOccluded(occ, robot, 11, Hidden::FarOff);
    ASSERT_EQ(truth.stage, hvs::ReachStage::Reached);
    EXPECT_GT(truth.hidden, 60U);
    ASSERT_EQ(with_nan.twists.size(), truth.twists.size());
    ASSERT_EQ(far_off.twists.size(), truth.twists.size());
    for (std::size_t f = 0; f < truth.twists.size(); ++f)
      for (unsigned int k = 0; k < 6; ++k) {
        ASSERT_EQ(with_nan.twists[f][k], truth.twists[f][k]) << "frame " << f;
        ASSERT_EQ(far_off.twists[f][k], truth.twists[f][k]) << "frame " << f;
      }
    EXPECT_EQ(with_nan.t_mm, truth.t_mm);
    EXPECT_EQ(far_off.t_mm, truth.t_mm);
  }
}

// At rest only full frames count: partial frames interleaved with the 25 rest frames leave the filter's start and
// every later twist as without them, bit for bit; the task waits (twist zero) and counts them in getFrames().
TEST(ReachPartialFrames, TheRestCountsOnlyFullFrames)
{
  const std::vector<vpPoint> target = paperTarget();
  hvs::ReachTask a = paperTask(), b = paperTask();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1 / 800);
  const vpHomogeneousMatrix cMo = paperInitial();
  for (unsigned int f = 0; f < 40; ++f) {
    std::vector<vpFeaturePoint> fp(3);
    for (std::size_t i = 0; i < 3; ++i) {
      vpPoint q = target[i];
      q.track(cMo);
      fp[i].set_x(q.get_x() + noise(rng));
      fp[i].set_y(q.get_y() + noise(rng));
    }
    if (f < 25 && f % 3 == 1) { // a partial frame at rest, to b only
      std::vector<bool> visible(3, true);
      visible[f % 2] = false;
      std::vector<vpFeaturePoint> junk = fp;
      junk[f % 2].set_x(kNaN);
      const vpColVector v = b.computeControlLaw(junk, visible);
      EXPECT_EQ(v.frobeniusNorm(), 0.0);
    }
    const vpColVector va = a.computeControlLaw(fp), vb = b.computeControlLaw(fp, std::vector<bool>(3, true));
    for (unsigned int k = 0; k < 6; ++k)
      ASSERT_EQ(va[k], vb[k]) << "frame " << f;
  }
  EXPECT_EQ(b.getFrames(), a.getFrames() + 8);
  EXPECT_EQ(b.getVisibility().partial_frames, 8U);
  const vpHomogeneousMatrix Ma = a.getPoseEstimate(), Mb = b.getPoseEstimate();
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(Ma[i][j], Mb[i][j]);
}

// While blind the filter only predicts: the task holds still, so from the second blind frame on the covariance only
// grows (its trace, frame after frame: the random walk Q) and the predicted error with it; the twist is zero and
// getVisibility() counts the frames; the first frame that sees a dot again corrects (the trace drops) and moves.
TEST(ReachPartialFrames, BlindTheTaskHoldsAndItsCovarianceGrows)
{
  const std::vector<vpPoint> target = paperTarget();
  hvs::ReachTask task(knownCamera());
  task.setTarget(target);
  task.setCameraParameters(kCam);
  task.setImageNoise(0.1);
  task.setDesiredPose(kGoal);
  vpHomogeneousMatrix cMo = paperInitial();
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.1 / 800);
  const auto frame = [&](const std::vector<bool> &visible) {
    std::vector<vpFeaturePoint> fp(3);
    for (std::size_t i = 0; i < 3; ++i) {
      vpPoint q = target[i];
      q.track(cMo);
      fp[i].set_x(visible[i] ? q.get_x() + noise(rng) : kNaN);
      fp[i].set_y(visible[i] ? q.get_y() + noise(rng) : kNaN);
    }
    const vpColVector v = task.computeControlLaw(fp, visible);
    cMo = vpExponentialMap::direct(v, 0.04).inverse() * cMo;
    return v;
  };
  while (task.getStage() != hvs::ReachStage::ToWaypoint || task.getFrames() < 60)
    frame(std::vector<bool>(3, true));
  double trace = traceOf(task.getPoseCovariance());
  hvs::PoseSigma s = task.getPredictedError();
  for (unsigned int k = 1; k <= 10; ++k) {
    const vpColVector v = frame(std::vector<bool>(3, false));
    EXPECT_EQ(v.frobeniusNorm(), 0.0);
    EXPECT_TRUE(task.getVisibility().holding);
    EXPECT_EQ(task.getVisibility().blind_frames, k);
    EXPECT_EQ(task.getVisibility().visible, 0U);
    const double t = traceOf(task.getPoseCovariance());
    if (k > 1) { // (the first blind frame still predicts the last twist's motion, whose transport turns P)
      EXPECT_GT(t, trace) << "blind frame " << k;
      EXPECT_GE(task.getPredictedError().t_mm, s.t_mm);
    }
    trace = t;
    s = task.getPredictedError();
  }
  EXPECT_EQ(task.getStage(), hvs::ReachStage::ToWaypoint);
  const vpColVector v = frame({true, false, true});
  EXPECT_GT(v.frobeniusNorm(), 0.0);
  EXPECT_FALSE(task.getVisibility().holding);
  EXPECT_EQ(task.getVisibility().visible, 2U);
  EXPECT_EQ(task.getVisibility().blind_frames, 0U);
  EXPECT_EQ(task.getVisibility().blind_total, 10U);
  EXPECT_EQ(task.getVisibility().partial_frames, 11U);
  EXPECT_LT(traceOf(task.getPoseCovariance()), trace);
}

// A wrong number of visibility flags names both sizes, in every form; a visible centroid that is not finite is named
// as before, a hidden one is not read.
TEST(ReachPartialFrames, BadVisibilityNamesTheSizes)
{
  using hvs_test::exceptionMessage;
  hvs::ReachTask t(knownCamera());
  EXPECT_EQ(t.getDwellFrames(), 0U); // no target yet: none (the count is per target point)
  EXPECT_EQ(t.getVisibility().visible, 0U);
  t.setTarget(paperTarget());
  t.setCameraParameters(kCam);
  t.setDesiredPose(kGoal);
  const std::vector<vpImagePoint> cogs = {vpImagePoint(240, 320), vpImagePoint(240, 416), vpImagePoint(336, 320)};
  const std::vector<vpFeaturePoint> fp(3);
  const vpHomogeneousMatrix fMc;
  const std::string two =
      "hvs::ReachTask::computeControlLaw: expected 3 visibility flags (one per target point), got 2";
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(cogs, std::vector<bool>(2, true)); }), two);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(cogs, std::vector<bool>(2, true), fMc); }), two);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(fp, std::vector<bool>(2, true)); }), two);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(fp, std::vector<bool>(4, false), fMc); }),
            "hvs::ReachTask::computeControlLaw: expected 3 visibility flags (one per target point), got 4");
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(fp, std::vector<bool>{}); }),
            "hvs::ReachTask::computeControlLaw: expected 3 visibility flags (one per target point), got 0");
  std::vector<vpImagePoint> nan = cogs;
  nan[1].set_u(kNaN);
  EXPECT_EQ(exceptionMessage([&] {
              t.computeControlLaw(nan, std::vector<bool>{true, true, true});
            }),
            "hvs::ReachTask::computeControlLaw: centroid 2 is not finite, got (nan, 240) px");
  EXPECT_EQ(t.getFrames(), 0U); // nothing was counted
  EXPECT_NO_THROW(t.computeControlLaw(nan, std::vector<bool>{true, false, true}));
  EXPECT_EQ(t.getFrames(), 1U);

  hvs::ThreePointPoseEstimator f(paperTarget());
  const Points2 xy = project(paperTarget(), kGoal);
  f.initialize(xy, kGoal);
  EXPECT_EQ(exceptionMessage([&] { f.update(vpColVector(6, 0.0), 0.04, xy, std::vector<bool>(2, true)); }),
            "hvs::ThreePointPoseEstimator::update: expected 3 visibility flags (one per target point), got 2");
  Points2 bad = xy;
  bad[2][1] = kNaN;
  EXPECT_EQ(exceptionMessage([&] {
              f.update(vpColVector(6, 0.0), 0.04, bad, {true, true, true});
            }),
            "hvs::ThreePointPoseEstimator::update: image point 2: y is not finite: nan");
  EXPECT_NO_THROW(f.update(vpColVector(6, 0.0), 0.04, bad, {true, true, false}));
}
