// The pose filter's calibration blocks (pose_estimator.h): the camera's focal scale c and the encoders' time offset
// delta, against exact images of a known truth, the closed form of the first frame's correlation (a focal error is
// a depth error), and the structural fact that c is not observable at rest. And hvs::DeclaredDynamics
// (declared_dynamics.h) against the closed form of a first-order lag's response to a step.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

#include <halleyvs/declared_dynamics.h>
#include <halleyvs/exception.h>
#include <halleyvs/pose_estimator.h>

#include "pose_harness.h"

namespace {

using hvs_pose::Points2;

const std::vector<vpPoint> kTarget = {vpPoint(0, 0, 0), vpPoint(0.1, 0, 0), vpPoint(0, 0.08, 0.02),
                                      vpPoint(0.07, 0.09, -0.01)};

// The normalized points of the target at M as a camera whose focal length is c times the told one measures them.
Points2 imageOf(const vpHomogeneousMatrix &M, double c)
{
  Points2 xy;
  for (vpPoint q : kTarget) {
    q.track(M);
    xy.push_back({c * q.get_x(), c * q.get_y()});
  }
  return xy;
}

hvs::PoseEstimatorParams exactParams()
{
  hvs::PoseEstimatorParams p;
  p.sigma_image = 1e-7;
  p.init_samples = 20;
  p.process_noise_t = p.process_noise_r = 1e-9;
  p.process_noise_rel = 0.0; // the motion is measured exactly
  return p;
}

// The twist of step k: each component in turn, back and forth (the camera stays near its start).
vpColVector twistOf(int k)
{
  vpColVector v(6, 0.0);
  const int j = (k / 50) % 6;
  v[static_cast<unsigned int>(j)] = (j < 3 ? 0.03 : vpMath::rad(3.0)) * ((k / 25) % 2 == 0 ? 1 : -1);
  return v;
}

TEST(CalibrationState, FocalScaleAndTimeOffsetAreRecoveredFromExactImages)
{
  // The truth: the camera's focal length 1.2 % longer than the told one, each frame exposed 30 ms before the pose the
  // motion is measured at, the exposure's pose that pose moved back by delta along the step's twist.
  const double c_true = 1.012, delta = 0.03, dt = 0.04;
  vpHomogeneousMatrix cMo(0.02, -0.03, 0.5, vpMath::rad(10), vpMath::rad(-15), vpMath::rad(5));
  hvs::PoseEstimatorParams p = exactParams();
  p.focal_prior = 0.02;
  p.time_offset_prior = 0.05;
  hvs::ThreePointPoseEstimator filter(kTarget, p);
  filter.initialize(imageOf(cMo, c_true), cMo); // at rest: the exposure's pose is the encoders'
  EXPECT_EQ(filter.focalScale(), 1.0);
  EXPECT_NEAR(filter.focalScaleSigma(), 0.02, 1e-12);
  EXPECT_NEAR(filter.timeOffsetSigma(), 0.05, 1e-12);
  for (int k = 0; k < 600; ++k) {
    const vpColVector v = twistOf(k);
    cMo = vpExponentialMap::direct(v, dt).inverse() * cMo;
    const vpHomogeneousMatrix exposed = vpExponentialMap::direct(v, delta) * cMo; // exp(delta v) cMo
    filter.update(v, dt, imageOf(exposed, c_true));
  }
  EXPECT_NEAR(filter.focalScale(), c_true, 1e-6);
  EXPECT_NEAR(filter.timeOffset(), delta, 1e-5);
  EXPECT_LT(filter.focalScaleSigma(), 1e-4);
  EXPECT_LT(filter.timeOffsetSigma(), 1e-3);
  const std::array<double, 2> e = hvs_pose::poseError(filter.cMo(), cMo);
  EXPECT_LT(e[0], 1e-6);
  EXPECT_LT(e[1], 1e-6);
}

TEST(CalibrationState, TheTimeOffsetOfARobotPacedByTheExposuresIsFound)
{
  // A motion that is not the model's: the robot's twist v_k constant over each period [k dt, (k + 1) dt) between two
  // exposures, following the test's command through a lag of 0.1 s applied once per period (a robot's velocity
  // loop), its encoders read 25 ms after each exposure. The increment they measure then mixes two periods' twists,
  // and the model (the frame exposed delta before, along that increment's twist) is off where the twist changes.
  const double delta = 0.025, dt = 0.04, a = 1.0 - std::exp(-dt / 0.1);
  vpHomogeneousMatrix C(0.01, 0.02, 0.45, vpMath::rad(-5), vpMath::rad(8), vpMath::rad(3)); // cMo at the exposure
  hvs::PoseEstimatorParams p = exactParams();
  p.sigma_image = 1e-5;
  p.time_offset_prior = 0.05;
  hvs::ThreePointPoseEstimator filter(kTarget, p);
  filter.initialize(imageOf(C, 1.0), C);
  vpHomogeneousMatrix E = C; // cMo at the encoders' reading (at rest so far)
  vpColVector v(6, 0.0);
  for (int k = 0; k < 600; ++k) {
    v += a * ((k < 5 ? vpColVector(6, 0.0) : twistOf(k - 5)) - v); // the twist of [t_k, t_k+1); at rest first
    const vpHomogeneousMatrix En = vpExponentialMap::direct(v, delta).inverse() * C; // delta after exposure k
    const vpColVector measured = vpExponentialMap::inverse(E * En.inverse(), dt);
    E = En;
    filter.update(measured, dt, imageOf(C, 1.0));      // frame k, with the increment read since the last one
    C = vpExponentialMap::direct(v, dt).inverse() * C; // exposure k + 1
  }
  EXPECT_NEAR(filter.timeOffset(), delta, 1e-3);
}

TEST(CalibrationState, TheFirstFrameCorrelatesDepthWithTheFocalScale)
{
  // A focal length known to s is a depth known to about s Z: a target of known size seen c times larger is 1 / c
  // times nearer. With three points (six measurements, seven unknowns) nothing else is learnt of c at rest. (Four
  // points out of a plane reveal it in one image: their perspective is not a scale.)
  const std::vector<vpPoint> paper = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  const vpHomogeneousMatrix cMo(0.0, 0.0, 0.5, vpMath::rad(2), vpMath::rad(-3), 0.0);
  const auto image = [&]() {
    Points2 xy;
    for (vpPoint q : paper) {
      q.track(cMo);
      xy.push_back({q.get_x(), q.get_y()});
    }
    return xy;
  };
  hvs::PoseEstimatorParams p = exactParams();
  p.focal_prior = 0.01;
  hvs::ThreePointPoseEstimator filter(paper, p);
  filter.initialize(image(), cMo);
  const double Z = cMo[2][3];
  EXPECT_NEAR(std::sqrt(filter.covariance()[2][2]), 0.01 * Z, 0.05 * 0.01 * Z);
  for (int k = 0; k < 200; ++k)
    filter.update(vpColVector(6, 0.0), 0.04, image());
  EXPECT_NEAR(filter.focalScaleSigma(), 0.01, 1e-4) << "at rest the scale is not observable";
  EXPECT_NEAR(std::sqrt(filter.covariance()[2][2]), 0.01 * Z, 0.05 * 0.01 * Z);
}

TEST(CalibrationState, TheExposuresJitterIsInTheInnovationsCovariance)
{
  // Each frame exposed a random j ~ N(0, 3 ms) before its motion's reading (a new j every frame): the filter told
  // time_jitter 3 ms has a mean NIS of 2N per frame (chi-square, 8 degrees of freedom for 4 points; 600 frames: the
  // mean within 8 +- 0.8, about 6.9 of its standard errors of 0.115); told none, it is far beyond that band (above
  // 8 + 13 standard errors).
  const double dt = 0.04, j = 0.003;
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0.0, j), pixel(0.0, 1e-4);
  const auto meanNis = [&](double told) {
    vpHomogeneousMatrix cMo(0.02, -0.03, 0.5, vpMath::rad(10), vpMath::rad(-15), vpMath::rad(5));
    hvs::PoseEstimatorParams p = exactParams();
    p.sigma_image = 1e-4;
    p.time_jitter = told;
    hvs::ThreePointPoseEstimator filter(kTarget, p);
    filter.initialize(imageOf(cMo, 1.0), cMo);
    double sum = 0.0;
    for (int k = 0; k < 600; ++k) {
      const vpColVector v = twistOf(k);
      cMo = vpExponentialMap::direct(v, dt).inverse() * cMo;
      Points2 xy = imageOf(vpExponentialMap::direct(v, jitter(rng)) * cMo, 1.0);
      for (auto &q : xy)
        for (double &c : q)
          c += pixel(rng);
      filter.update(v, dt, xy);
      sum += filter.lastUpdate().nis;
    }
    return sum / 600;
  };
  EXPECT_NEAR(meanNis(j), 8.0, 0.8);
  EXPECT_GT(meanNis(0.0), 9.5);
}

TEST(CalibrationState, BadPriorsAreRefusedByName)
{
  for (const double bad : {-1.0, std::nan("")}) {
    hvs::PoseEstimatorParams p;
    p.focal_prior = bad;
    EXPECT_THROW(hvs::ThreePointPoseEstimator(kTarget, p), hvs::Exception);
    try {
      hvs::ThreePointPoseEstimator f(kTarget, p);
    } catch (const hvs::Exception &e) {
      EXPECT_NE(std::string(e.what()).find("focal_prior"), std::string::npos) << e.what();
    }
    p.focal_prior = 0.0;
    p.time_offset_prior = bad;
    try {
      hvs::ThreePointPoseEstimator f(kTarget, p);
      ADD_FAILURE() << "time_offset_prior " << bad << " accepted";
    } catch (const hvs::Exception &e) {
      EXPECT_NE(std::string(e.what()).find("time_offset_prior"), std::string::npos) << e.what();
    }
  }
}

// The mean over the first period, from rest, of a first-order lag of tau under a step u applied at once: the closed
// form u (1 - (tau / dt) (1 - exp(-dt / tau))).
double firstPeriodMean(double u, double tau, double dt)
{
  return u * (1.0 - (tau / dt) * (1.0 - std::exp(-dt / tau)));
}

TEST(DeclaredDynamics, TheVarianceOfAStepIsTheLargestDifferenceOfTheModels)
{
  const double tau = 0.1, dt = 0.04, r = 0.2, u = 0.05;
  hvs::DeclaredDynamics d(0, tau, dt, r);
  vpColVector cmd(6, 0.0);
  cmd[2] = u; // a translation along z keeps its direction: VelocityLoop's substeps are exact
  const hvs::DynamicsStep s = d.step(cmd);
  EXPECT_NEAR(s.twist[2], firstPeriodMean(u, tau, dt), 1e-12);
  const double per_frame = (1.0 - std::exp(-dt / tau)) * u; // equation (2): the lag once, held over the period
  const double expected =
      std::max({std::fabs(firstPeriodMean(u, tau * (1 + r), dt) - s.twist[2]),
                std::fabs(firstPeriodMean(u, tau * (1 - r), dt) - s.twist[2]), std::fabs(per_frame - s.twist[2])});
  EXPECT_NEAR(std::sqrt(s.variance[2]), dt * expected, 1e-12);
  for (unsigned int j : {0U, 1U, 3U, 4U, 5U})
    EXPECT_EQ(s.variance[j], 0.0);
}

TEST(DeclaredDynamics, TheIdealRobotAndALatencyAloneHaveNoModelError)
{
  vpColVector cmd(6, 0.0);
  cmd[0] = 0.02;
  cmd[4] = 0.1;
  hvs::DeclaredDynamics ideal;
  EXPECT_TRUE(ideal.ideal());
  const hvs::DynamicsStep s = ideal.step(cmd);
  for (unsigned int j = 0; j < 6; ++j) {
    EXPECT_NEAR(s.twist[j], cmd[j], 1e-12);
    EXPECT_EQ(s.variance[j], 0.0);
  }
  hvs::DeclaredDynamics late(2, 0.0, 0.04, 0.2);
  for (int k = 0; k < 4; ++k) {
    const hvs::DynamicsStep t = late.step(cmd);
    for (unsigned int j = 0; j < 6; ++j) {
      EXPECT_NEAR(t.twist[j], k < 2 ? 0.0 : cmd[j], 1e-12) << "step " << k;
      EXPECT_EQ(t.variance[j], 0.0);
    }
  }
}

TEST(DeclaredDynamics, BadRelativeErrorIsRefused)
{
  for (const double bad : {-0.1, 1.0, std::nan("")})
    EXPECT_THROW(hvs::DeclaredDynamics(1, 0.1, 0.04, bad), hvs::Exception) << bad;
}

} // namespace
