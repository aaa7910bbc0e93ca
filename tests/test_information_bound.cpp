// The Cramer-Rao bound (information_bound.h) against a Monte Carlo of the pose filter at rest off the danger
// cylinder, where the filter with no process noise is the recursive least-squares estimate and reaches the bound;
// and against the figures at the paper's singular goal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <halleyvs/exception.h>
#include <halleyvs/information_bound.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/simulation/scenario.h>
#include "exception_message.h"

namespace {

// RMS translation (mm) and rotation (deg) errors of `runs` filters, each fed `frames` noisy frames at rest at cMo.
std::array<double, 2> filterAtRest(const hvs::Scenario &sc, const vpHomogeneousMatrix &cMo, double sigma_px,
                                   unsigned int frames, unsigned int runs)
{
  std::vector<vpPoint> target;
  for (const auto &p : sc.target_points)
    target.emplace_back(p[0], p[1], p[2]);
  hvs::PoseEstimatorParams ep;
  ep.sigma_image = sigma_px / sc.camera.px;
  ep.process_noise_t = ep.process_noise_r = ep.process_noise_rel = 0.0; // at rest: the pose does not change
  ep.init_samples = 0;                                                  // P0 from the information
  ep.prior_sigma_t = ep.prior_sigma_r = 10.0;                           // a prior that does not count
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, ep.sigma_image);
  std::vector<std::array<double, 2>> xy(target.size());
  double t2 = 0.0, r2 = 0.0;
  for (unsigned int run = 0; run < runs; ++run) {
    auto frame = [&] {
      for (std::size_t i = 0; i < target.size(); ++i) {
        vpPoint P = target[i];
        P.track(cMo);
        xy[i] = {P.get_x() + n(rng), P.get_y() + n(rng)};
      }
      return xy;
    };
    hvs::ThreePointPoseEstimator f(target, ep);
    f.initialize(frame(), cMo);
    for (unsigned int k = 1; k < frames; ++k)
      f.update(vpColVector(6, 0.0), 0.04, frame());
    const vpColVector e = vpExponentialMap::inverse(f.cMo() * cMo.inverse(), 1.0);
    for (unsigned int k = 0; k < 3; ++k) {
      t2 += e[k] * e[k];
      r2 += e[k + 3] * e[k + 3];
    }
  }
  return {1e3 * std::sqrt(t2 / runs), vpMath::deg(std::sqrt(r2 / runs))};
}

} // namespace

// A well-conditioned pose off the cylinder: 0.2 m from the triangle's centroid, looking at it tilted by 30 deg
// (sigma_6 of L = 0.055; at 0.5 m the weakest direction of a 6 cm target is so weak that a single 0.1 px frame
// leaves some 20 mm along it, where the linearisation no longer holds).
static vpHomogeneousMatrix wellConditioned()
{
  const vpRotationMatrix R(vpThetaUVector(vpMath::rad(30.0), 0.0, 0.0));
  const vpColVector t = vpColVector({0.0, 0.0, 0.2}) - vpMatrix(R) * vpColVector({0.02, 0.02, 0.0});
  return vpHomogeneousMatrix(vpTranslationVector(t[0], t[1], t[2]), R);
}

// There L has rank 6, and the filter at rest reaches the bound for 1 and for 100 frames. 400 runs: the RMS of each
// estimate has a relative standard deviation of at most sqrt(1 / (2 * 400)) = 3.5 %, so 12 % is 3.4 of them; a bound
// off by sqrt(N), a wrong sigma or a missing pseudo-inverse would be off by far more.
TEST(InformationBound, PoseFilterAtRestOffTheCylinderReachesIt)
{
  const hvs::Scenario sc;
  const vpHomogeneousMatrix cMo = wellConditioned();
  for (unsigned int frames : {1u, 100u}) {
    const hvs::InformationBound b =
        hvs::informationBound(hvs::targetPoints(sc), cMo, hvs::cameraParameters(sc), 0.1, frames);
    EXPECT_EQ(b.rank, 6u);
    const std::array<double, 2> mc = filterAtRest(sc, cMo, 0.1, frames, 400);
    EXPECT_NEAR(mc[0] / b.t_mm, 1.0, 0.12) << frames << " frames: filter " << mc[0] << " mm, bound " << b.t_mm;
    EXPECT_NEAR(mc[1] / b.r_deg, 1.0, 0.12) << frames << " frames: filter " << mc[1] << " deg, bound " << b.r_deg;
  }
}

// The closed form: C = sigma^2 / N (L^T L)^+, so the 1-sigma bounds scale as sigma / sqrt(N).
TEST(InformationBound, ScalesAsSigmaOverSqrtN)
{
  const hvs::Scenario sc;
  const vpHomogeneousMatrix cMo(-0.03, -0.03, 0.5, 0.0, 0.0, 0.0);
  const hvs::InformationBound a = hvs::informationBound(hvs::targetPoints(sc), cMo, hvs::cameraParameters(sc), 0.1, 1),
                              b = hvs::informationBound(hvs::targetPoints(sc), cMo, hvs::cameraParameters(sc), 0.5,
                                                        100);
  EXPECT_NEAR(b.t_mm / a.t_mm, 0.5, 1e-12);
  EXPECT_NEAR(b.r_deg / a.r_deg, 0.5, 1e-12);
}

// At the paper's singular goal L* has rank 5; its weakest kept direction has sigma_5 = 9.1e-3 (issue 13), and the
// bound of 1500 frames at 0.1 px is about 0.16 mm and 0.018 deg (the figures, computed independently).
TEST(InformationBound, AtThePapersSingularGoal)
{
  const hvs::Scenario sc;
  const hvs::InformationBound b =
      hvs::informationBound(hvs::targetPoints(sc), sc.desired_pose.matrix(), hvs::cameraParameters(sc), 0.1, 1500);
  EXPECT_EQ(b.rank, 5u);
  EXPECT_NEAR(b.smallest_kept, 9.1e-3, 0.05e-3);
  EXPECT_NEAR(b.t_mm, 0.16, 0.005);
  EXPECT_NEAR(b.r_deg, 0.018, 0.0005);
}

TEST(InformationBound, BadInputIsNamed)
{
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::informationBound(vpMatrix(6, 5), 1e-4, 1); }),
            "hvs::informationBound: L must be k x 6, got 6 x 5");
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::informationBound(vpMatrix(6, 6), -1.0, 1); }),
            "hvs::informationBound: sigma must be a finite number > 0, got -1");
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::informationBound(vpMatrix(6, 6), 1e-4, 0); }),
            "hvs::informationBound: frames must be >= 1, got 0");
}
