// The closed form of teach_by_showing.h against its reference (tests/teach_fit.h): the pose that best fits a taught
// s*_N at the paper's singular goal, found along the null twist over ViSP's projection, for noise drawn here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/teach_by_showing.h>
#include "exception_message.h"

#include "property_count.h"
#include "teach_fit.h"

namespace {

vpColVector toVp(const Eigen::VectorXd &v)
{
  vpColVector r(static_cast<unsigned int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    r[static_cast<unsigned int>(i)] = v[i];
  return r;
}

struct Goal {
  hvs::Scenario sc;
  vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  std::vector<vpPoint> pts = hvs_teach::target(sc.target_points);
  hvs::TeachingAmbiguity amb = hvs::teachingAmbiguity(hvs::targetPoints(sc), sc.desired_pose.matrix());
  Eigen::VectorXd sv;
  hvs_teach::Vector6 n = hvs_teach::nullTwist(pts, cdMo, &sv);
  Eigen::Matrix<double, 6, 5> V = hvs_teach::rangeTwists(pts, cdMo);
  Eigen::VectorXd s_star = hvs_teach::featuresAt(pts, cdMo, hvs_teach::Vector6::Zero());
};

} // namespace

// n is ViSP's null vector of L* (vpFeaturePoint::interaction, an SVD of our own), and h_i = n^T H_i n is the second
// difference of ViSP's projection along exp(t n): (s(t) + s(-t) - 2 s*) / t^2 = h + O(t^2) (the odd terms cancel).
TEST(TeachByShowing, NullTwistAndItsSecondOrderAreViSPs)
{
  const Goal g;
  EXPECT_LT(g.sv[5], 1e-12 * g.sv[0]);
  EXPECT_NEAR(g.amb.smallest_kept, g.sv[4], 1e-12);
  double dot = 0.0;
  for (unsigned int i = 0; i < 6; ++i)
    dot += g.n[i] * g.amb.null_twist[i];
  EXPECT_NEAR(dot, 1.0, 1e-12);
  for (double t : {1e-3, 2e-3}) {
    const Eigen::VectorXd d2 = (hvs_teach::featuresAt(g.pts, g.cdMo, t * g.n) +
                                hvs_teach::featuresAt(g.pts, g.cdMo, -t * g.n) - 2.0 * g.s_star) /
                               (t * t);
    for (unsigned int i = 0; i < 6; ++i)
      EXPECT_NEAR(d2[i], g.amb.h[i], 1e-5) << "t " << t << ", feature " << i; // O(t^2) ~ 1e-6, rounding 1e-10
  }
  // The tilt about point 1, at 0.5 m: the camera centre moves 0.5 m per rad of tilt sideways (plus 0.042 m per rad
  // along the optical axis: 0.5018 m per rad in all).
  EXPECT_NEAR(g.amb.translation_per_alpha / g.amb.tilt_per_alpha, 0.5, 0.005);
}

// M draws of the teaching error w at N = 100 and N = 10000 frames of 0.1 px (the same standard-normal draws z at both
// N: w = sigma / sqrt(N) z), each fitted along the null twist (teach_fit.h):
// - per draw, the leading order alpha_cf = sqrt(teachingAlphaSquared(w)) is within 0.15 c of the fit's |alpha|: the
//   next-order terms are not all in closed form, so this bound is the measured worst case with a margin (sstar_study,
//   0.1 px, N = 100: at most 0.087 c in 1000 draws, 0.1 c in 1000 more; here 0.050 c), and the error shrinks with N as
//   next-order terms do (by 100^-1/4 = 0.32 or faster; here 0.16);
// - the next order alpha_2 (teachingAlphaSquaredNextOrder(), the quadratic term of beta) is closer: its worst error at
//   N = 100 is below a third of the leading order's (sstar_study: 0.007 c against 0.087 c; here 0.0053 c against
//   0.050 c);
// - mean |alpha| scales by 100^-1/4 from N = 100 to 10000: exactly so at leading order on the same draws; the
//   next-order terms move |alpha| by less than 0.1 c per draw (above), and on average far less: 10 % of the mean
//   (0.04 c) allowed, where an N^-1/2 scaling would give a ratio of 10 and none a ratio of 1;
// - the fits' |alpha| / c follow |alpha| = c sqrt(max(0, z)): mean 0.4111 (sd of |alpha| / c: 0.48, so 4 standard
//   errors are 1.92 / sqrt(M)) and P(|alpha| < 0.1 c) = Phi(0.01) = 0.504 (4 SE: 2 / sqrt(M)).
TEST(TeachByShowing, BestFitFollowsTheClosedForm)
{
  const Goal g;
  const int M = hvs_test::propertyCount(200);
  const double sigma = 0.1 / g.sc.camera.px;
  std::mt19937_64 rng(13);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::array<double, 2> mean_alpha{0.0, 0.0}, zero{0.0, 0.0}, worst_leading{0.0, 0.0}, worst_next{0.0, 0.0};
  for (int m = 0; m < M; ++m) {
    Eigen::VectorXd z(6);
    for (Eigen::Index i = 0; i < 6; ++i)
      z[i] = unit(rng);
    for (std::size_t j = 0; j < 2; ++j) {
      const unsigned int frames = j == 0 ? 100u : 10000u;
      const double c = hvs::teachingAlphaScale(g.amb, sigma, frames);
      const Eigen::VectorXd w = z * (sigma / std::sqrt(static_cast<double>(frames)));
      const vpColVector wv = toVp(w);
      const hvs_teach::Fit fit = hvs_teach::fitAlongNull(g.pts, g.cdMo, g.s_star + w, g.n, g.V, 4.0 * c);
      ASSERT_FALSE(fit.at_edge) << "draw " << m << ", N " << frames;
      const double a = std::fabs(fit.alpha) / c;
      const double cf = std::sqrt(hvs::teachingAlphaSquared(g.amb, wv)) / c;
      const double a2 = std::sqrt(hvs::teachingAlphaSquaredNextOrder(g.amb, wv)) / c;
      EXPECT_NEAR(a, cf, 0.15) << "draw " << m << ", N " << frames;
      worst_leading[j] = std::max(worst_leading[j], std::fabs(a - cf));
      worst_next[j] = std::max(worst_next[j], std::fabs(a - a2));
      mean_alpha[j] += a / M;
      zero[j] += (a < 0.1 ? 1.0 : 0.0) / M;
    }
  }
  if (M < 100)
    return; // HVS_PROPERTY_COUNT below 100: the per-draw bound only (a few draws reach neither the worst cases nor
            // the statistics below)
  EXPECT_LT(worst_leading[1], std::pow(100.0, -0.25) * worst_leading[0])
      << "N = 100: " << worst_leading[0] << " c, N = 10000: " << worst_leading[1] << " c";
  EXPECT_LT(3.0 * worst_next[0], worst_leading[0])
      << "next order " << worst_next[0] << " c, leading " << worst_leading[0] << " c";
  const double c_ratio = hvs::teachingAlphaScale(g.amb, sigma, 100) / hvs::teachingAlphaScale(g.amb, sigma, 10000);
  EXPECT_NEAR(c_ratio, std::pow(100.0, 0.25), 1e-12);
  const double ratio = mean_alpha[0] / mean_alpha[1] * c_ratio; // mean |alpha| at N = 100 over that at N = 10000
  EXPECT_NEAR(ratio / std::pow(100.0, 0.25), 1.0, 0.1) << "the N^-1/4 scaling, on the same draws: " << ratio;
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_NEAR(mean_alpha[j], hvs::teachingAlphaMean(), 1.92 / std::sqrt(M)) << "N index " << j;
    EXPECT_NEAR(zero[j], 0.5 * std::erfc(-0.01 / std::sqrt(2.0)), 2.0 / std::sqrt(M)) << "N index " << j;
  }
}

// The law's constants against a Monte Carlo of |alpha| / c = sqrt(max(0, z)), 200000 draws. 4 standard errors: of the
// mean 4 x 0.48 / sqrt(M) = 0.0043; of the RMS 4 sqrt(var(max(0, z)^2) / M) / (2 RMS), var = 1/2 - 1/(2 pi):
// 0.0041; of the quantiles sqrt(p (1 - p) / M) / f(q) x 4, largest
// at p = 0.6 (density f = 0.389): 0.0113, so 0.012 is allowed.
TEST(TeachByShowing, LawConstantsMatchTheirDefinition)
{
  std::mt19937_64 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  const int M = 200000;
  std::vector<double> a(M);
  double sum = 0.0, sum2 = 0.0;
  for (double &x : a) {
    x = std::sqrt(std::max(0.0, unit(rng)));
    sum += x;
    sum2 += x * x;
  }
  std::sort(a.begin(), a.end());
  EXPECT_NEAR(sum / M, hvs::teachingAlphaMean(), 4.0 * 0.48 / std::sqrt(M));
  const double rms_se = std::sqrt((0.5 - 1.0 / (4.0 * std::acos(0.0))) / M) / (2.0 * hvs::teachingAlphaRms());
  EXPECT_NEAR(std::sqrt(sum2 / M), hvs::teachingAlphaRms(), 4.0 * rms_se);
  EXPECT_NEAR(hvs::teachingAlphaMean(), 0.4111, 5e-5);
  EXPECT_NEAR(hvs::teachingAlphaRms(), 0.6316, 5e-5);
  EXPECT_EQ(hvs::teachingAlphaQuantile(0.5), 0.0);
  EXPECT_EQ(hvs::teachingAlphaQuantile(0.25), 0.0);
  for (double p : {0.6, 0.75, 0.95})
    EXPECT_NEAR(a[static_cast<std::size_t>(p * M)], hvs::teachingAlphaQuantile(p), 0.012) << "p " << p;
}

TEST(TeachByShowing, BadInputIsNamed)
{
  const Goal g;
  EXPECT_EQ(hvs_test::exceptionMessage(
                [] { hvs::teachingAmbiguity(vpMatrix(5, 6), std::vector<vpMatrix>(5, vpMatrix(6, 6))); }),
            "hvs::teachingAmbiguity: L must be k x 6 with k >= 6, got 5 x 6");
  EXPECT_EQ(hvs_test::exceptionMessage(
                [&] { hvs::teachingAmbiguity(g.amb.L_pinv.t(), std::vector<vpMatrix>(5, vpMatrix(6, 6))); }),
            "hvs::teachingAmbiguity: needs one Hessian per row of L (6), got 5");
  vpMatrix I(6, 6);
  I.eye();
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::teachingAmbiguity(I, std::vector<vpMatrix>(6, vpMatrix(6, 6))); }),
            "hvs::teachingAmbiguity: L must have rank 5 (one null twist), got rank 6 (threshold 0.0001, "
            "sigma_6 / sigma_1 1)");
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::teachingAlphaSquared(g.amb, vpColVector(4)); }),
            "hvs::teachingAlphaSquared: w must have 6 entries, got 4");
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::teachingPose(g.amb, vpColVector(6), 0); }),
            "hvs::teachingPose: branch must be +1 or -1, got 0");
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::teachingAlphaScale(g.amb, -1.0, 1); }),
            "hvs::teachingAlphaScale: sigma must be a finite number > 0, got -1");
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::teachingAlphaScale(g.amb, 1e-4, 0); }),
            "hvs::teachingAlphaScale: frames must be >= 1, got 0");
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::teachingAlphaQuantile(1.0); }),
            "hvs::teachingAlphaQuantile: p must be in [0, 1), got 1");
  // A goal whose L* has full rank has no null twist: the scenario's parallel pose over the circumcentre.
  hvs::Scenario off;
  off.desired_pose.t = {-0.03, -0.03, 0.5};
  EXPECT_EQ(hvs_test::exceptionMessage([&] {
              hvs::teachingAmbiguity(hvs::targetPoints(off), off.desired_pose.matrix());
            }).rfind("hvs::teachingAmbiguity: L must have rank 5", 0),
            0u);
}
