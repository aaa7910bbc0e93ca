// The three-point pose estimator: exact recovery without noise, boundedness and consistency under
// noise on the paper's trajectory to its singular desired pose, comparison with re-solving each frame,
// and every error path. Closed-loop numbers come from tests/pose_harness.h (also used by pose_study).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

#include <halleyvs/exception.h>
#include <halleyvs/pose_estimator.h>
#include "exception_message.h"

#include "pose_harness.h"

namespace {

using hvs_pose::Points2;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

hvs::PoseEstimatorParams noiseFreeParams()
{
  hvs::PoseEstimatorParams p;
  p.sigma_image = 1e-9; // the filter needs sigma > 0; the data are exact
  p.init_samples = 20;
  return p;
}

double maxDepthError(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &truth)
{
  const std::vector<double> a = hvs_pose::depthsOf(est, hvs_pose::paperTarget());
  const std::vector<double> b = hvs_pose::depthsOf(truth, hvs_pose::paperTarget());
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

void expectPoseNear(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &truth, double tol_m, double tol_rad)
{
  const std::array<double, 2> e = hvs_pose::poseError(est, truth);
  EXPECT_LT(e[0], tol_m);
  EXPECT_LT(e[1], tol_rad);
  EXPECT_LT(maxDepthError(est, truth), tol_m);
}

// ---------------------------------------------------------------------------------------------
// Noise-free recovery

TEST(PoseInit, NoiseFreeRecoversThePaperInitialPose)
{
  const vpHomogeneousMatrix truth = hvs_pose::paperInitial();
  hvs::ThreePointPoseEstimator f(hvs_pose::paperTarget(), noiseFreeParams());
  const vpHomogeneousMatrix est =
      f.initialize(hvs_pose::projectAll(truth, hvs_pose::paperTarget()), hvs_pose::paperDesired());
  expectPoseNear(est, truth, 1e-6, 1e-6);
  EXPECT_GE(f.initInfo().p3p_solutions, 1u);
}

TEST(PoseInit, NoiseFreeRecoversTheSingularDesiredPose)
{
  const vpHomogeneousMatrix truth = hvs_pose::paperDesired();
  hvs::ThreePointPoseEstimator f(hvs_pose::paperTarget(), noiseFreeParams());
  // The prior is the paper's initial pose: 2.4 mm and 1.1 deg away.
  const vpHomogeneousMatrix est =
      f.initialize(hvs_pose::projectAll(truth, hvs_pose::paperTarget()), hvs_pose::paperInitial());
  expectPoseNear(est, truth, 1e-6, 1e-5);
}

TEST(PoseInit, NoiseFreeRecoversAGenericPoseFromARoughPrior)
{
  const vpHomogeneousMatrix truth = hvs_pose::pose(0.05, -0.03, 0.8, 10.0, -20.0, 15.0);
  const vpHomogeneousMatrix prior = hvs_pose::pose(0.07, -0.01, 0.75, 14.0, -15.0, 10.0);
  hvs::ThreePointPoseEstimator f(hvs_pose::paperTarget(), noiseFreeParams());
  const vpHomogeneousMatrix est = f.initialize(hvs_pose::projectAll(truth, hvs_pose::paperTarget()), prior);
  expectPoseNear(est, truth, 1e-6, 1e-6);
  EXPECT_FALSE(f.initInfo().from_prior);
  EXPECT_GE(f.initInfo().consistent, 1u);
}

TEST(PoseInit, P3PSolutionsReprojectAndOneIsTheTruth)
{
  const std::vector<vpPoint> target = hvs_pose::paperTarget();
  const vpHomogeneousMatrix truth = hvs_pose::pose(0.05, -0.03, 0.8, 10.0, -20.0, 15.0);
  const Points2 xy = hvs_pose::projectAll(truth, target);
  const std::vector<vpHomogeneousMatrix> sols = hvs::p3pSolutions(target, xy);
  ASSERT_GE(sols.size(), 1u);
  ASSERT_LE(sols.size(), 4u);
  double closest = 1e9;
  for (const vpHomogeneousMatrix &S : sols) {
    // OpenCV 4.6's AP3P is not exact to machine precision (measured: up to 4e-5 here, 0.03 px at 800 px);
    // the estimator refines every solution by Gauss-Newton before using it.
    const Points2 h = hvs_pose::projectAll(S, target);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(h[i][0], xy[i][0], 1e-4);
      EXPECT_NEAR(h[i][1], xy[i][1], 1e-4);
    }
    closest = std::min(closest, hvs_pose::poseError(S, truth)[0]);
  }
  std::printf("closest AP3P solution: %.3g m from the truth\n", closest);
  EXPECT_LT(closest, 1e-3);
}

TEST(PoseInit, AveragingFramesAtRestEqualsTheMeanFrame)
{
  const vpHomogeneousMatrix truth = hvs_pose::paperInitial();
  const std::vector<vpPoint> target = hvs_pose::paperTarget();
  hvs::PoseEstimatorParams p;
  p.init_samples = 50;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, p.sigma_image);
  std::vector<Points2> frames(25, hvs_pose::projectAll(truth, target));
  Points2 mean(3, {0.0, 0.0});
  for (Points2 &fr : frames)
    for (std::size_t i = 0; i < 3; ++i)
      for (int c = 0; c < 2; ++c) {
        fr[i][c] += g(rng);
        mean[i][c] += fr[i][c] / 25.0;
      }
  hvs::ThreePointPoseEstimator many(target, p);
  const vpHomogeneousMatrix a = many.initialize(frames, hvs_pose::paperDesired());
  hvs::PoseEstimatorParams p1 = p;
  p1.sigma_image = p.sigma_image / 5.0;
  hvs::ThreePointPoseEstimator one(target, p1);
  const vpHomogeneousMatrix b = one.initialize(mean, hvs_pose::paperDesired());
  expectPoseNear(a, b, 1e-12, 1e-12);
  const vpMatrix Pa = many.covariance(), Pb = one.covariance();
  for (unsigned int i = 0; i < 6; ++i)
    EXPECT_NEAR(Pa[i][i], Pb[i][i], 1e-9 * Pb[i][i]);
}

TEST(PoseFilter, NoiseFreeAlongTheTrajectoryKeepsDepthErrorBelowAMicrometre)
{
  for (hvs_pose::Profile profile : {hvs_pose::Profile::Geodesic, hvs_pose::Profile::LawC}) {
    hvs_pose::RunConfig cfg;
    cfg.sigma_px = 0.0;
    cfg.steps = 300;
    cfg.profile = profile;
    cfg.params.init_samples = 20;
    const hvs_pose::RunResult r = hvs_pose::run(hvs_pose::Method::Filter, cfg);
    EXPECT_LT(r.init_depth_err, 1e-6);
    EXPECT_LT(hvs_pose::quantile(r.depth_err, 1.0), 1e-6);
    if (profile == hvs_pose::Profile::Geodesic) {
      EXPECT_LT(r.final_goal_t, 1e-4); // the trajectory does reach the singular pose
    }
  }
}

TEST(PoseFilter, NoiseFreeGenericTrajectoryWithLargeMotion)
{
  hvs_pose::RunConfig cfg;
  cfg.sigma_px = 0.0;
  cfg.steps = 200;
  cfg.cMo_initial = hvs_pose::pose(0.05, -0.03, 0.8, 10.0, -20.0, 15.0);
  cfg.cdMo = hvs_pose::pose(-0.02, 0.01, 0.6, -5.0, 10.0, 30.0);
  cfg.prior_is_desired = false;
  cfg.prior = hvs_pose::pose(0.07, -0.01, 0.75, 14.0, -15.0, 10.0);
  cfg.params.init_samples = 20;
  const hvs_pose::RunResult r = hvs_pose::run(hvs_pose::Method::Filter, cfg);
  EXPECT_LT(hvs_pose::quantile(r.depth_err, 1.0), 1e-6);
  EXPECT_LT(hvs_pose::quantile(r.r_err, 1.0), 1e-6);
}

// With the scale errors in the state (scale_prior > 0): a robot that applies diag(1 + eps) v, eps known here but not
// to the filter, exact images of a generic target seen from a well-conditioned pose, every twist component excited
// in turn, no other process noise: the filter's scale estimate converges to eps (to 1e-6), and its pose to the truth.
// (With the default random walks, 1e-5 m and 5e-5 rad per step, part of the error goes to them: eps to 3e-3 of
// itself after the same 1200 steps.)
TEST(PoseFilter, ScaleErrorsInTheStateAreRecoveredFromExactImages)
{
  const std::vector<vpPoint> target = {vpPoint(0, 0, 0), vpPoint(0.1, 0, 0), vpPoint(0, 0.08, 0.02),
                                       vpPoint(0.07, 0.09, -0.01)};
  const std::array<double, 6> eps = {0.02, -0.01, 0.015, -0.02, 0.01, 0.005};
  vpHomogeneousMatrix cMo(0.02, -0.03, 0.5, vpMath::rad(10), vpMath::rad(-15), vpMath::rad(5));
  hvs::PoseEstimatorParams p;
  p.sigma_image = 1e-7;
  p.init_samples = 20;
  p.scale_prior = 0.05;
  p.process_noise_t = p.process_noise_r = p.process_noise_rel = 0.0; // the motion's only error is the scale
  hvs::ThreePointPoseEstimator filter(target, p);
  const auto project = [&](const vpHomogeneousMatrix &M) {
    Points2 xy;
    for (vpPoint q : target) {
      q.track(M);
      xy.push_back({q.get_x(), q.get_y()});
    }
    return xy;
  };
  filter.initialize(project(cMo), cMo);
  const double dt = 0.04;
  for (int k = 0; k < 1200; ++k) {
    vpColVector v(6, 0.0); // each component in turn, back and forth: the camera stays near its start
    const int j = (k / 50) % 6, sign = (k / 300) % 2 == 0 ? 1 : -1;
    v[static_cast<unsigned int>(j)] = sign * (j < 3 ? 0.02 : vpMath::rad(2.0)) * ((k / 25) % 2 == 0 ? 1 : -1);
    vpColVector applied = v;
    for (unsigned int c = 0; c < 6; ++c)
      applied[c] *= 1.0 + eps[c];
    cMo = vpExponentialMap::direct(applied, dt).inverse() * cMo;
    filter.update(v, dt, project(cMo));
  }
  const std::array<double, 6> est = filter.scaleEstimate();
  for (unsigned int c = 0; c < 6; ++c)
    EXPECT_NEAR(est[c], eps[c], 1e-6) << "component " << c;
  expectPoseNear(filter.cMo(), cMo, 1e-8, 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Noise: bounded depth errors at the singular goal, better than re-solving each frame

struct Pooled {
  std::vector<double> all, first, last;
  std::array<double, 3> nees{}; ///< filter: mean NEES over the seeds at steps 200, 500, 1000 (or the last)
};

Pooled pool(hvs_pose::Method m, double sigma_px, unsigned int seeds, unsigned int steps)
{
  Pooled p;
  for (unsigned int s = 0; s < seeds; ++s) {
    hvs_pose::RunConfig cfg;
    cfg.sigma_px = sigma_px;
    cfg.steps = steps;
    cfg.seed = 100 + s;
    cfg.init_frames = 25; // 1 s at rest before the servo starts, as recommended
    const hvs_pose::RunResult r = hvs_pose::run(m, cfg);
    p.all.insert(p.all.end(), r.depth_err.begin(), r.depth_err.end());
    p.first.insert(p.first.end(), r.depth_err.begin(), r.depth_err.begin() + 600); // 200 steps x 3 points
    p.last.insert(p.last.end(), r.depth_err.end() - 600, r.depth_err.end());
    if (!r.nees.empty())
      for (std::size_t k = 0; k < 3; ++k)
        p.nees[k] +=
            r.nees[std::min<std::size_t>(r.nees.size(), std::array<std::size_t, 3>{200, 500, 1000}[k]) - 1] / seeds;
  }
  return p;
}

TEST(PoseFilter, DepthErrorsStayBoundedAtTheSingularGoalUnderNoise)
{
  const Pooled f = pool(hvs_pose::Method::Filter, 0.1, 12, 1000);
  const double p95 = hvs_pose::quantile(f.all, 0.95);
  const double first = hvs_pose::quantile(f.first, 0.95), last = hvs_pose::quantile(f.last, 0.95);
  std::printf("filter, sigma 0.1 px: depth error p95 %.3f mm (first 200 steps %.3f, last 200 %.3f), max %.3f mm\n",
              1e3 * p95, 1e3 * first, 1e3 * last, 1e3 * hvs_pose::quantile(f.all, 1.0));
  // Measured (12 seeds): p95 0.54 mm, max 1.09 mm, first/last 200 steps p95 0.475 / 0.502 mm.
  EXPECT_LT(p95, 0.75e-3);
  EXPECT_LT(hvs_pose::quantile(f.all, 1.0), 2.0e-3);
  // No drift: a random walk along the unobservable direction would grow like sqrt(steps), 3x from the
  // first 200 steps to the last 200; the filter stays flat (measured ratio 1.06 here, 0.58 over 20 seeds).
  EXPECT_LT(last, 1.25 * first);
  std::printf("mean NEES over the seeds at steps 200, 500, 1000: %.2f %.2f %.2f\n", f.nees[0], f.nees[1], f.nees[2]);
  // At the singular goal the filter is consistent to slightly conservative (measured 5.47, 4.11, 3.65): never
  // overconfident beyond the 99% chi-square band of a 12-seed mean (upper 8.4), and not grossly pessimistic.
  for (double nees : f.nees) {
    EXPECT_LT(nees, 8.4);
    EXPECT_GT(nees, 3.0);
  }
}

TEST(PoseFilter, BeatsReSolvingEachFrame)
{
  const Pooled f = pool(hvs_pose::Method::Filter, 0.1, 4, 400);
  const Pooled n = pool(hvs_pose::Method::Naive, 0.1, 4, 400);
  const Pooled v = pool(hvs_pose::Method::Vvs1, 0.1, 4, 400);
  const double pf = hvs_pose::quantile(f.all, 0.95), pn = hvs_pose::quantile(n.all, 0.95);
  const double mf = hvs_pose::quantile(f.all, 0.5), mv = hvs_pose::quantile(v.all, 0.5);
  std::printf(
      "sigma 0.1 px, depth error p95: filter %.3f mm, naive AP3P %.3f mm; median: filter %.4f, pred+1vvs %.4f\n",
      1e3 * pf, 1e3 * pn, 1e3 * mf, 1e3 * mv);
  // Measured: p95 26x better than AP3P re-solving, median 5.8x better than prediction + one VVS step.
  EXPECT_GT(pn, 10.0 * pf);
  EXPECT_GT(mv, 3.0 * mf);
}

// ---------------------------------------------------------------------------------------------
// Consistency

TEST(PoseFilter, NeesIsChiSquareAwayFromTheCylinder)
{
  // Generic, well-conditioned trajectory; the true motion has the execution error the filter models.
  const unsigned int seeds = 20;
  std::vector<double> at_step(3, 0.0);
  const unsigned int steps[3] = {50, 100, 200};
  for (unsigned int s = 0; s < seeds; ++s) {
    hvs_pose::RunConfig cfg;
    cfg.sigma_px = 0.5;
    cfg.steps = 200;
    cfg.seed = 500 + s;
    cfg.cMo_initial = hvs_pose::pose(0.05, -0.03, 0.8, 10.0, -20.0, 15.0);
    cfg.cdMo = hvs_pose::pose(0.03, -0.02, 0.7, 5.0, -10.0, 10.0);
    cfg.prior_is_desired = false;
    cfg.prior = hvs_pose::pose(0.07, -0.01, 0.75, 14.0, -15.0, 10.0);
    cfg.params.init_samples = 100;
    cfg.params.process_noise_rel = 0.0;
    cfg.exec_noise_t = cfg.params.process_noise_t;
    cfg.exec_noise_r = cfg.params.process_noise_r;
    const hvs_pose::RunResult r = hvs_pose::run(hvs_pose::Method::Filter, cfg);
    for (int k = 0; k < 3; ++k)
      at_step[k] += r.nees[steps[k] - 1] / seeds;
  }
  // Mean of 20 chi-square(6) draws: 6 * chi2(120)/120, two-sided 99% band [4.2, 8.1].
  for (int k = 0; k < 3; ++k) {
    std::printf("mean NEES over %u seeds at step %u: %.2f\n", seeds, steps[k], at_step[k]);
    EXPECT_GT(at_step[k], 4.2);
    EXPECT_LT(at_step[k], 8.1);
  }
}

// ---------------------------------------------------------------------------------------------
// Error paths

TEST(PoseErrors, Construction)
{
  const std::vector<vpPoint> t3 = hvs_pose::paperTarget();
  EXPECT_MESSAGE(hvs::ThreePointPoseEstimator({vpPoint(0, 0, 0), vpPoint(1, 0, 0)}, {}),
                 "needs at least 3 target points, got 2");
  EXPECT_MESSAGE(hvs::ThreePointPoseEstimator({vpPoint(0, 0, 0), vpPoint(kNaN, 0, 0), vpPoint(0, 1, 0)}, {}),
                 "target point 1: coordinate X is not finite: nan");
  EXPECT_MESSAGE(hvs::ThreePointPoseEstimator({vpPoint(0, 0, 0), vpPoint(0.1, 0, 0), vpPoint(0.2, 0, 0)}, {}),
                 "target points are collinear or coincident");
  auto with = [&](auto change) {
    hvs::PoseEstimatorParams p;
    change(p);
    return [p, &t3] { hvs::ThreePointPoseEstimator f(t3, p); };
  };
  EXPECT_MESSAGE(with([](auto &p) { p.sigma_image = 0.0; })(), "sigma_image must be finite and > 0, got 0");
  EXPECT_MESSAGE(with([](auto &p) { p.sigma_image = -1e-4; })(), "sigma_image must be finite and > 0, got -0.0001");
  EXPECT_MESSAGE(with([](auto &p) { p.sigma_image = kInf; })(), "sigma_image must be finite and > 0, got inf");
  EXPECT_MESSAGE(with([](auto &p) { p.process_noise_t = -1.0; })(), "process_noise_t must be finite and >= 0, got -1");
  EXPECT_MESSAGE(with([](auto &p) { p.process_noise_r = kNaN; })(), "process_noise_r must be finite and >= 0, got nan");
  EXPECT_MESSAGE(with([](auto &p) { p.process_noise_rel = -0.5; })(), "process_noise_rel must be finite and >= 0");
  EXPECT_MESSAGE(with([](auto &p) { p.prior_sigma_t = 0.0; })(), "prior_sigma_t must be finite and > 0, got 0");
  EXPECT_MESSAGE(with([](auto &p) { p.prior_sigma_r = 0.0; })(), "prior_sigma_r must be finite and > 0, got 0");
  EXPECT_MESSAGE(with([](auto &p) { p.consistency_gate = 0.0; })(), "consistency_gate must be finite and > 0, got 0");
  EXPECT_MESSAGE(with([](auto &p) { p.iterations = 0; })(), "iterations must be >= 1, got 0");
  EXPECT_MESSAGE(with([](auto &p) { p.init_iterations = 0; })(), "init_iterations must be >= 1, got 0");
}

TEST(PoseErrors, InitializeAndUpdate)
{
  const std::vector<vpPoint> target = hvs_pose::paperTarget();
  const Points2 xy = hvs_pose::projectAll(hvs_pose::paperInitial(), target);
  hvs::PoseEstimatorParams p;
  p.init_samples = 10;
  hvs::ThreePointPoseEstimator f(target, p);
  const vpColVector v(6, 0.0);
  EXPECT_MESSAGE(f.update(v, 0.04, xy), "update: called before initialize()");
  EXPECT_MESSAGE(f.initialize(Points2(xy.begin(), xy.begin() + 2), hvs_pose::paperDesired()),
                 "initialize: expected 3 image points (one per target point), got 2");
  Points2 bad = xy;
  bad[2][1] = kNaN;
  EXPECT_MESSAGE(f.initialize(bad, hvs_pose::paperDesired()), "initialize: image point 2: y is not finite: nan");
  vpHomogeneousMatrix badPrior = hvs_pose::paperDesired();
  badPrior[1][3] = kInf;
  EXPECT_MESSAGE(f.initialize(xy, badPrior), "cMo_prior is not finite: entry (1,3) = inf");
  EXPECT_MESSAGE(f.initialize(std::vector<Points2>{}, hvs_pose::paperDesired()), "needs at least one frame, got 0");
  EXPECT_MESSAGE(f.initialize(std::vector<Points2>{xy, bad}, hvs_pose::paperDesired()),
                 "initialize (frame 1): image point 2: y is not finite");
  EXPECT_FALSE(f.initialized());

  f.initialize(xy, hvs_pose::paperDesired());
  ASSERT_TRUE(f.initialized());
  EXPECT_MESSAGE(f.update(vpColVector(5, 0.0), 0.04, xy), "v_applied must have 6 components");
  vpColVector vn = v;
  vn[4] = kNaN;
  EXPECT_MESSAGE(f.update(vn, 0.04, xy), "v_applied[4] is not finite: nan");
  EXPECT_MESSAGE(f.update(v, 0.0, xy), "dt must be finite and > 0 (s), got 0");
  EXPECT_MESSAGE(f.update(v, kNaN, xy), "dt must be finite and > 0 (s), got nan");
  EXPECT_MESSAGE(f.update(v, 0.04, Points2(4, {0.0, 0.0})), "expected 3 image points (one per target point), got 4");
  EXPECT_MESSAGE(f.update(v, 0.04, bad), "update: image point 2: y is not finite: nan");
  // A twist that carries the camera 2 m forward puts the target behind it.
  vpColVector far(6, 0.0);
  far[2] = 50.0;
  EXPECT_MESSAGE(f.update(far, 0.04, xy), "puts a target point behind the camera");
}

TEST(PoseErrors, P3PSolutions)
{
  const std::vector<vpPoint> target = hvs_pose::paperTarget();
  const Points2 xy = hvs_pose::projectAll(hvs_pose::paperInitial(), target);
  EXPECT_MESSAGE(hvs::p3pSolutions({vpPoint(0, 0, 0), vpPoint(1, 0, 0)}, Points2(2, {0.0, 0.0})),
                 "hvs::p3pSolutions: needs at least 3 target points, got 2");
  EXPECT_MESSAGE(hvs::p3pSolutions(target, Points2(2, {0.0, 0.0})), "expected 3 image points");
  Points2 bad = xy;
  bad[0][0] = kInf;
  EXPECT_MESSAGE(hvs::p3pSolutions(target, bad), "hvs::p3pSolutions: point 0 is not finite");
}

} // namespace
