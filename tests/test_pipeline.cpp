// The parts of the loop (target.h, sensor.h, depth_source.h, controller.h, robot.h), each against an independent
// reference: ViSP's own projection, interaction matrix and saturation, and the laws themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpRobot.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/simulation/controller.h>
#include <halleyvs/simulation/depth_source.h>
#include <halleyvs/simulation/gaussian_point_sensor.h>
#include <halleyvs/laws.h>
#include <halleyvs/simulation/point_target.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/simulation/robot.h>
#include <halleyvs/simulation/sensor.h>
#include <halleyvs/simulation/simulation.h>

namespace {

vpHomogeneousMatrix randomPose(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> t(-0.03, 0.03), r(-0.15, 0.15);
  return vpHomogeneousMatrix(t(rng), t(rng), 0.5 + t(rng), r(rng), r(rng), r(rng));
}

// ViSP's own projection of the points at cMo, the reference of the parts below: (x_i, y_i) and Z_i by vpPoint::track.
struct ViSPProjection {
  vpColVector s;
  std::vector<double> Z;
};
ViSPProjection vispProjection(const std::vector<std::array<double, 3>> &points, const vpHomogeneousMatrix &cMo)
{
  ViSPProjection out{vpColVector(static_cast<unsigned int>(2 * points.size())), {}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    vpPoint P(points[i][0], points[i][1], points[i][2]);
    P.track(cMo);
    out.s[static_cast<unsigned int>(2 * i)] = P.get_x();
    out.s[static_cast<unsigned int>(2 * i + 1)] = P.get_y();
    out.Z.push_back(P.get_Z());
  }
  return out;
}

} // namespace

// PointTarget: features and depths as vpPoint::track, L as vpFeaturePoint::interaction().
TEST(Pipeline, PointTargetIsViSPsProjectionAndInteractionMatrix)
{
  const hvs::Scenario sc;
  const hvs::PointTarget target(sc.target_points);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 50; ++k) {
    const vpHomogeneousMatrix cMo = randomPose(rng);
    hvs::Measurement m;
    m.s = target.features(cMo);
    hvs::DepthEstimate d;
    target.depths(cMo, d.Z);
    hvs::ServoState state;
    ASSERT_FALSE(target.linearize(m, d, true, state));
    for (std::size_t i = 0; i < 3; ++i) {
      vpPoint P(sc.target_points[i][0], sc.target_points[i][1], sc.target_points[i][2]);
      P.track(cMo);
      EXPECT_EQ(m.s[2 * i], P.get_x());
      EXPECT_EQ(m.s[2 * i + 1], P.get_y());
      EXPECT_EQ(d.Z[i], P.get_Z());
      vpFeaturePoint p;
      vpFeatureBuilder::create(p, P);
      const vpMatrix L = p.interaction();
      for (unsigned int r = 0; r < 2; ++r)
        for (unsigned int c = 0; c < 6; ++c)
          EXPECT_NEAR(state.L[2 * i + r][c], L[r][c], 1e-12 * (1 + std::fabs(L[r][c])));
    }
  }
}

// GaussianPointSensor without noise is the projection; with noise its errors have the scenario's sigma (in px).
TEST(Pipeline, GaussianSensorAddsItsSigmaToTheProjection)
{
  hvs::Scenario sc;
  sc.noise.sigma_px = 0.0;
  const hvs::PointTarget target(sc.target_points);
  const vpHomogeneousMatrix cMo = sc.initial_pose.matrix();
  hvs::GaussianPointSensor exact(sc, target, 0);
  hvs::Measurement m;
  ASSERT_FALSE(exact.measure(cMo, m));
  const vpColVector s = vispProjection(sc.target_points, cMo).s;
  for (unsigned int k = 0; k < 6; ++k) // through u = u0 + px x and back: equal to rounding
    EXPECT_NEAR(m.s[k], s[k], 1e-15);
  sc.noise.sigma_px = 0.5;
  hvs::GaussianPointSensor noisy(sc, target, 0);
  double ss = 0.0;
  const int frames = 2000;
  for (int f = 0; f < frames; ++f) {
    ASSERT_FALSE(noisy.measure(cMo, m));
    for (unsigned int k = 0; k < 6; ++k)
      ss += std::pow((m.s[k] - s[k]) * 800.0, 2);
  }
  const double sd = std::sqrt(ss / (6.0 * frames)), half = 1.96 / std::sqrt(2.0 * 6.0 * frames);
  EXPECT_NEAR(sd, 0.5, 0.5 * 2 * half); // within twice the half-width of its 95 % interval
}

// A point out of the image stops the run as diverged, naming the point and its pixel coordinates.
TEST(Pipeline, GaussianSensorStopsWhenAPointLeavesTheImage)
{
  const hvs::Scenario sc;
  const hvs::PointTarget target(sc.target_points);
  hvs::GaussianPointSensor sensor(sc, target, 0);
  hvs::Measurement m;
  const auto stop = sensor.measure(vpHomogeneousMatrix(0.3, 0, 0.5, 0, 0, 0), m);
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, hvs::RunStatus::Diverged);
  EXPECT_NE(stop->reason.find("point 1 left the image (u = 800"), std::string::npos) << stop->reason;
}

// Depth sources: "true" is the truth, "desired" the desired depths at every call, "pose" never reads the truth.
TEST(Pipeline, DepthSourcesGiveTheirDepths)
{
  hvs::Scenario sc;
  const hvs::PointTarget target(sc.target_points);
  const vpHomogeneousMatrix cMo = sc.initial_pose.matrix(), cdMo = sc.desired_pose.matrix();
  hvs::Measurement m;
  m.s = target.features(cMo);
  for (unsigned int i = 0; i < 3; ++i)
    m.xy.push_back({m.s[2 * i], m.s[2 * i + 1]});
  const vpColVector v0(6, 0.0);
  const std::vector<double> z_true = vispProjection(sc.target_points, cMo).Z,
                            z_star = vispProjection(sc.target_points, cdMo).Z;
  hvs::DepthEstimate d;
  hvs::TrueDepth truth(target);
  ASSERT_FALSE(truth.estimate(0, m, cMo, v0, d));
  EXPECT_EQ(d.Z, z_true);
  hvs::DesiredDepth desired(target, cdMo);
  ASSERT_FALSE(desired.estimate(5, m, cMo, v0, d));
  EXPECT_EQ(d.Z, z_star);
  EXPECT_TRUE(d.at_desired);
  // The filter, given a wrong "true" pose, gives the same depths: it does not read it.
  hvs::PoseFilterDepth f1(sc, target), f2(sc, target);
  hvs::DepthEstimate d1, d2;
  ASSERT_FALSE(f1.estimate(0, m, cMo, v0, d1));
  ASSERT_FALSE(f2.estimate(0, m, vpHomogeneousMatrix(1, 2, 3, 0, 0, 0), v0, d2));
  EXPECT_EQ(d1.Z, d2.Z);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(d1.Z[i], z_true[i], 2e-3); // noise-free first frame: P3P on the exact points
}

// servo.rest_frames: the filter is initialised from the frames at rest and iteration 0's frame, as
// ThreePointPoseEstimator::initialize(frames) of the same frames (its mean-frame initialisation).
TEST(Pipeline, PoseFilterStartsFromTheFramesAtRest)
{
  hvs::Scenario sc;
  sc.servo.rest_frames = 4;
  const hvs::PointTarget target(sc.target_points);
  const vpHomogeneousMatrix cMo = sc.initial_pose.matrix();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.1 / 800);
  std::vector<hvs::Measurement> frames(4);
  std::vector<std::vector<std::array<double, 2>>> xy;
  const vpColVector s = target.features(cMo);
  for (auto &m : frames) {
    m.s = s;
    for (unsigned int i = 0; i < 3; ++i)
      m.xy.push_back({s[2 * i] + n(rng), s[2 * i + 1] + n(rng)});
    xy.push_back(m.xy);
  }
  hvs::PoseFilterDepth f(sc, target);
  for (std::size_t k = 0; k + 1 < frames.size(); ++k)
    f.atRest(frames[k]);
  hvs::DepthEstimate d;
  ASSERT_FALSE(f.estimate(0, frames.back(), cMo, vpColVector(6, 0.0), d));
  hvs::PoseEstimatorParams ep;
  ep.sigma_image = 0.1 / 800;
  hvs::ThreePointPoseEstimator ref(target.imagedPoints(), ep);
  const vpHomogeneousMatrix r = ref.initialize(xy, sc.desired_pose.matrix());
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(d.cMo[i][j], r[i][j]);
  // And the loop measures them: 25 frames at rest start the servo from another image noise draw than 1.
  hvs::Scenario a;
  a.servo.iterations = 1;
  hvs::Scenario b = a;
  b.servo.rest_frames = 25;
  std::vector<double> ea, eb;
  hvs::runServo(a, *hvs::makeLaw("C"), {}, [&](const hvs::IterationRow &row) { ea = row.e; });
  hvs::runServo(b, *hvs::makeLaw("C"), {}, [&](const hvs::IterationRow &row) { eb = row.e; });
  EXPECT_NE(ea, eb);
}

// LawController is the law.
TEST(Pipeline, LawControllerIsItsLaw)
{
  const hvs::Scenario sc;
  const hvs::PointTarget target(sc.target_points);
  hvs::ServoState state;
  target.linearizeDesired(target.features(sc.desired_pose.matrix()), sc.desired_pose.matrix(), state);
  hvs::Measurement m;
  m.s = target.features(sc.initial_pose.matrix());
  hvs::DepthEstimate d;
  target.depths(sc.initial_pose.matrix(), d.Z);
  state.s = m.s;
  ASSERT_FALSE(target.linearize(m, d, true, state));
  for (const auto &name : hvs::lawNames()) {
    const auto law = hvs::makeLaw(name);
    hvs::LawController controller(*law);
    const vpColVector a = controller.step(state).v, b = law->compute(state).v;
    for (unsigned int k = 0; k < 6; ++k)
      EXPECT_EQ(a[k], b[k]) << name;
    EXPECT_EQ(controller.usesHessians(), law->usesHessians());
  }
}

// SimulatedRobot saturates as vpRobot::saturateVelocities and moves as vpSimulatorCamera.
TEST(Pipeline, RobotIsTheSimulatorBehindItsSaturation)
{
  const hvs::Scenario sc;
  hvs::SimulatedRobot robot(sc);
  vpSimulatorCamera ref;
  ref.setSamplingTime(sc.servo.sampling_time);
  ref.setPosition(sc.initial_pose.matrix().inverse());
  const vpColVector v({2.0, -0.5, 0.1, 0.2, 3.0, -0.1}); // over the 1 m/s and 90 deg/s limits
  const hvs::SaturatedTwist s = robot.saturate(v);
  EXPECT_TRUE(s.saturated);
  vpColVector v_max(6);
  for (unsigned int i = 0; i < 3; ++i) {
    v_max[i] = 1.0;
    v_max[i + 3] = vpMath::rad(90);
  }
  const vpColVector expected = vpRobot::saturateVelocities(v, v_max, false);
  for (unsigned int k = 0; k < 6; ++k)
    EXPECT_NEAR(s.v[k], expected[k], 1e-15);
  EXPECT_FALSE(robot.saturate(vpColVector(6, 0.01)).saturated);
  robot.apply(s.v);
  ref.setVelocity(vpRobot::CAMERA_FRAME, expected);
  const vpHomogeneousMatrix a = robot.cMo(), b = ref.getPosition().inverse();
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_NEAR(a[i][j], b[i][j], 1e-14);
}

// The odometry error: perfect odometry applies the commanded twist itself; with errors, the applied twist is
// blockdiag(R, R) diag(1 + eps) v with |eps| of the order of scale_error and R a rotation of hand_eye_deg, the same
// for a seed, another for another stream, and independent of the image noise's stream.
TEST(Pipeline, RobotAppliesItsOdometryError)
{
  hvs::Scenario sc;
  const vpColVector v({0.01, -0.02, 0.005, 0.03, -0.01, 0.02});
  EXPECT_EQ(hvs::SimulatedRobot(sc).distort(v), v);
  sc.robot.odometry.scale_error = 0.02;
  const vpColVector a = hvs::SimulatedRobot(sc, 0).distort(v), b = hvs::SimulatedRobot(sc, 0).distort(v),
                    c = hvs::SimulatedRobot(sc, 1).distort(v);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (unsigned int k = 0; k < 6; ++k) {
    EXPECT_NE(a[k], v[k]);
    EXPECT_LT(std::fabs(a[k] / v[k] - 1.0), 6 * 0.02) << k; // a 6-sigma bound on each eps_j
  }
  // Scale only: each component scaled by its own factor, the same for every twist.
  const vpColVector ones(6, 1.0), a1 = hvs::SimulatedRobot(sc, 0).distort(ones);
  for (unsigned int k = 0; k < 6; ++k)
    EXPECT_NEAR(a[k], a1[k] * v[k], 1e-17);
  // Hand-eye only: the norms of the translation and rotation parts kept, their angle to the commanded 0.5 deg at most.
  sc.robot.odometry.scale_error = 0.0;
  sc.robot.odometry.hand_eye_deg = 0.5;
  const vpColVector h = hvs::SimulatedRobot(sc, 3).distort(v);
  for (unsigned int part = 0; part < 2; ++part) {
    vpColVector p(3), q(3);
    for (unsigned int k = 0; k < 3; ++k) {
      p[k] = v[3 * part + k];
      q[k] = h[3 * part + k];
    }
    EXPECT_NEAR(q.frobeniusNorm(), p.frobeniusNorm(), 1e-15);
    const double angle = std::acos(std::min(1.0, vpColVector::dotProd(p, q) / (p.frobeniusNorm() * q.frobeniusNorm())));
    EXPECT_LE(vpMath::deg(angle), 0.5 + 1e-9);
    EXPECT_GT(vpMath::deg(angle), 0.0);
  }
  // The robot moves by the distorted twist.
  sc.robot.odometry.scale_error = 0.02;
  hvs::SimulatedRobot robot(sc, 5);
  vpSimulatorCamera ref;
  ref.setSamplingTime(sc.servo.sampling_time);
  ref.setPosition(sc.initial_pose.matrix().inverse());
  ref.setVelocity(vpRobot::CAMERA_FRAME, robot.distort(v));
  robot.apply(v);
  const vpHomogeneousMatrix m1 = robot.cMo(), m2 = ref.getPosition().inverse();
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_NEAR(m1[i][j], m2[i][j], 1e-15);
}

// The robot's dynamics (robot.latency_frames, robot.time_constant_s): a constant translation command from rest is not
// executed for L periods, then the camera travels u (s - tau (1 - exp(-s / tau))) (the closed form of the delayed
// first-order lag, s the time since execution began) to 1e-13 m; at 0 and 0 it moves exactly as vpSimulatorCamera.
TEST(Pipeline, RobotExecutesLateThroughItsLag)
{
  hvs::Scenario sc;
  sc.robot.latency_frames = 2;
  sc.robot.time_constant_s = 0.1;
  hvs::SimulatedRobot robot(sc);
  const vpHomogeneousMatrix wMc0 = sc.initial_pose.matrix().inverse();
  const vpColVector u({0.02, -0.01, 0.015, 0, 0, 0});
  for (int n = 0; n < 20; ++n) {
    robot.apply(u);
    const vpHomogeneousMatrix c0Mc = wMc0.inverse() * robot.cMo().inverse(); // the displacement in the first frame
    const double s = std::max(0.0, (n + 1 - 2) * sc.servo.sampling_time), tau = 0.1;
    for (unsigned int k = 0; k < 3; ++k)
      EXPECT_NEAR(c0Mc[k][3], u[k] * (s - tau * (1.0 - std::exp(-s / tau))), 1e-13) << "period " << n;
  }
}

// The encoders (measuredPose()): without a kinematic error the reading is fMw wMc exactly (in the base frame, not the
// world); with one, each increment's twist is read scaled by a constant diag(1 + kappa), |kappa_j| of the order of
// kinematic_error, the same at every frame, from its own stream (the executed motion is unchanged by it).
TEST(Pipeline, RobotEncodersReportThePoseWithTheirKinematicError)
{
  hvs::Scenario sc;
  const vpColVector v({0.01, -0.02, 0.005, 0.03, -0.01, 0.02});
  hvs::SimulatedRobot exact(sc);
  for (int n = 0; n < 5; ++n) {
    exact.apply(v);
    const vpHomogeneousMatrix a = exact.measuredPose(), b = hvs::baseFrame() * exact.cMo().inverse();
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        EXPECT_NEAR(a[i][j], b[i][j], 1e-15);
  }
  sc.robot.odometry.kinematic_error = 0.01;
  hvs::SimulatedRobot robot(sc, 0), same(sc, 0);
  hvs::SimulatedRobot ideal(hvs::Scenario{}, 0);
  std::vector<double> ratio(6, 0.0);
  for (int n = 0; n < 4; ++n) {
    const vpHomogeneousMatrix f0 = robot.measuredPose(), c0 = robot.cMo();
    robot.apply(v);
    same.apply(v);
    ideal.apply(v);
    const vpColVector measured = vpExponentialMap::inverse(f0.inverse() * robot.measuredPose(), 1.0);
    const vpColVector truth = vpExponentialMap::inverse(c0 * robot.cMo().inverse(), 1.0);
    for (unsigned int k = 0; k < 6; ++k) {
      const double r = measured[k] / truth[k];
      EXPECT_LT(std::fabs(r - 1.0), 6 * 0.01) << k; // a 6-sigma bound on kappa_j
      EXPECT_NE(r, 1.0) << k;
      if (n > 0) {
        EXPECT_NEAR(r, ratio[k], 1e-9) << "kappa_" << k + 1 << " is constant";
      }
      ratio[k] = r;
    }
    EXPECT_EQ(robot.measuredPose(), same.measuredPose());
    EXPECT_EQ(robot.cMo(), ideal.cMo()); // the reading's error is not the motion's
  }
}

// Encoders read late (robot.odometry.delay_frames D, robot.h): the reading given as a frame reaches the controller is
// the true pose D periods after that frame's exposure. The ideal robot under a constant twist v (a translation and a
// rotation): the reading after period n is fMw wMc0 exp((n - 1 + f) dt v) (a constant twist's motions compose), to
// 1e-15, for D = 1.5 (f = 0.5) and 2.25; for a whole D it is measuredPose(). Through a latency and a continuous lag,
// a translation's reading follows the closed form u (s - tau (1 - exp(-s / tau))) at the reading's time. With a
// kinematic error, the reading within a period is diag(1 + kappa) of the true motion since the period's start, the
// same kappa as the increments between exposures.
TEST(Pipeline, RobotEncodersReadLateGiveThePoseAtThatTime)
{
  const vpColVector v({0.01, -0.02, 0.005, 0.03, -0.01, 0.02});
  for (double D : {1.5, 2.25, 2.0}) {
    SCOPED_TRACE(D);
    hvs::Scenario sc;
    sc.robot.odometry.delay_frames = D;
    hvs::SimulatedRobot robot(sc);
    EXPECT_EQ(robot.frameLatency(), static_cast<unsigned int>(std::ceil(D)));
    const double dt = sc.servo.sampling_time, f = D - std::floor(D);
    const vpHomogeneousMatrix wMc0 = sc.initial_pose.matrix().inverse();
    for (int n = 1; n <= 6; ++n) {
      robot.apply(v);
      const vpHomogeneousMatrix got = robot.delayedReading();
      const vpHomogeneousMatrix want =
          f == 0.0 ? robot.measuredPose() : hvs::baseFrame() * wMc0 * vpExponentialMap::direct(v, (n - 1 + f) * dt);
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = 0; j < 4; ++j)
          EXPECT_NEAR(got[i][j], want[i][j], 1e-15) << "period " << n;
    }
  }
  hvs::Scenario sc;
  sc.robot.odometry.delay_frames = 0.3;
  sc.robot.latency_frames = 1;
  sc.robot.time_constant_s = 0.1;
  hvs::SimulatedRobot lagged(sc);
  const vpHomogeneousMatrix fMc0 = lagged.measuredPose();
  const vpColVector u({0.02, -0.01, 0.015, 0, 0, 0});
  for (int n = 1; n <= 12; ++n) {
    lagged.apply(u);
    const vpHomogeneousMatrix c0Mc = fMc0.inverse() * lagged.delayedReading();
    const double s = std::max(0.0, (n - 1 + 0.3 - 1) * sc.servo.sampling_time), tau = 0.1;
    for (unsigned int k = 0; k < 3; ++k)
      EXPECT_NEAR(c0Mc[k][3], u[k] * (s - tau * (1.0 - std::exp(-s / tau))), 1e-15) << "period " << n;
  }
  sc = hvs::Scenario{};
  sc.robot.odometry.delay_frames = 0.5;
  sc.robot.odometry.kinematic_error = 0.01;
  hvs::SimulatedRobot robot(sc, 0);
  for (int n = 0; n < 3; ++n) {
    const vpHomogeneousMatrix f0 = robot.measuredPose(), c0 = robot.cMo();
    robot.apply(v);
    const vpColVector whole = vpExponentialMap::inverse(f0.inverse() * robot.measuredPose(), 1.0);
    const vpColVector half = vpExponentialMap::inverse(f0.inverse() * robot.delayedReading(), 1.0);
    const vpColVector truth = vpExponentialMap::inverse(c0 * robot.cMo().inverse(), 1.0);
    for (unsigned int k = 0; k < 6; ++k) {
      EXPECT_NEAR(half[k] / (0.5 * truth[k]), whole[k] / truth[k], 1e-9) << k;
      EXPECT_NE(half[k], 0.5 * truth[k]) << k;
    }
  }
}

// A pose older than its frame (robot.odometry.delay_frames D < 0, issue 43): the frame reaches the controller at once
// (frameLatency() 0) with the reading at t_n + D dt, the ideal robot under a constant twist v having been at rest
// before t_0: fMw wMc0 exp(max(0, n + D) dt v), to 1e-15, for D = -1, -1.5 and -2.25 (the fractional ones
// interpolated inside the period). With a kinematic error the reading of a whole D is the measured pose D periods
// before, exactly.
TEST(Pipeline, APoseOlderThanItsFrameIsTheReadingBeforeTheExposure)
{
  const vpColVector v({0.01, -0.02, 0.005, 0.03, -0.01, 0.02});
  for (double D : {-1.0, -1.5, -2.25}) {
    SCOPED_TRACE(D);
    hvs::Scenario sc;
    sc.robot.odometry.delay_frames = D;
    hvs::SimulatedRobot robot(sc);
    EXPECT_EQ(robot.frameLatency(), 0U);
    const double dt = sc.servo.sampling_time;
    const vpHomogeneousMatrix wMc0 = sc.initial_pose.matrix().inverse();
    for (int n = 0; n <= 6; ++n) {
      if (n > 0)
        robot.apply(v);
      const vpHomogeneousMatrix got = robot.delayedReading();
      const vpHomogeneousMatrix want =
          hvs::baseFrame() * wMc0 * vpExponentialMap::direct(v, std::max(0.0, (n + D) * dt));
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = 0; j < 4; ++j)
          EXPECT_NEAR(got[i][j], want[i][j], 1e-15) << "period " << n;
    }
  }
  hvs::Scenario sc;
  sc.robot.odometry.delay_frames = -2.0;
  sc.robot.odometry.kinematic_error = 0.01;
  hvs::SimulatedRobot robot(sc, 0);
  std::vector<vpHomogeneousMatrix> readings = {robot.measuredPose()};
  for (int n = 1; n <= 5; ++n) {
    robot.apply(v);
    readings.push_back(robot.measuredPose());
    EXPECT_EQ(robot.delayedReading(), readings[static_cast<std::size_t>(std::max(0, n - 2))]) << "period " << n;
  }
}

// The loop with encoders read late (simulation.h): a controller that sends a constant twist v and records what it is
// given. Its k-th step gets the features of the exposure at t_k (ViSP's projection of the true pose then, no noise)
// and the encoders' pose at t_k + D dt, the robot having been sent nothing for the first ceil(D) periods:
// wMc(t) = wMc0 exp(max(0, t - ceil(D) dt) v). D = 1.5 and 1.
TEST(Pipeline, TheLoopGivesEachFrameLateWithThePoseReadThen)
{
  class Recorder final : public hvs::Controller
  {
  public:
    std::vector<vpColVector> s;
    std::vector<vpHomogeneousMatrix> fMc;
    vpColVector v{0.002, -0.001, 0.001, 0.004, -0.002, 0.003};
    hvs::LawResult step(const hvs::ServoState &state) override
    {
      s.push_back(state.s);
      hvs::LawResult r;
      r.v = v;
      r.control_matrix = state.L;
      return r;
    }
    bool usesHessians() const override { return false; }
    std::string name() const override { return "recorder"; }
    bool usesMeasuredPose() const override { return true; }
    void measurePose(const vpHomogeneousMatrix &m) override { fMc.push_back(m); }
  };
  for (double D : {1.5, 1.0}) {
    SCOPED_TRACE(D);
    hvs::Scenario sc;
    sc.noise.sigma_px = 0.0;
    sc.depth = hvs::DepthMode::True;
    sc.servo.iterations = 12;
    sc.robot.odometry.delay_frames = D;
    Recorder c;
    const hvs::RunSummary sum = hvs::runServo(sc, c);
    const unsigned int late = static_cast<unsigned int>(std::ceil(D));
    ASSERT_EQ(c.s.size(), 12u - late);
    ASSERT_EQ(sum.iterations, 12u);
    const double dt = sc.servo.sampling_time;
    const vpHomogeneousMatrix wMc0 = sc.initial_pose.matrix().inverse();
    const auto wMc = [&](double t) { return wMc0 * vpExponentialMap::direct(c.v, std::max(0.0, t - late * dt)); };
    for (std::size_t k = 0; k < c.s.size(); ++k) {
      const ViSPProjection p = vispProjection(sc.target_points, wMc(k * dt).inverse());
      for (unsigned int i = 0; i < p.s.size(); ++i)
        EXPECT_NEAR(c.s[k][i], p.s[i], 1e-14) << "frame " << k;
      const vpHomogeneousMatrix want = hvs::baseFrame() * wMc((k + D) * dt);
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = 0; j < 4; ++j)
          EXPECT_NEAR(c.fMc[k][i][j], want[i][j], 1e-14) << "frame " << k;
    }
  }
}

// CircleTarget: the image does not change with a turn about the axis, and its pose errors ignore that turn.
TEST(Pipeline, CircleTargetPoseErrorsIgnoreTheTurnAboutItsAxis)
{
  hvs::CircleSpec c;
  const hvs::CircleTarget target(c);
  const vpHomogeneousMatrix cdMo(0.01, 0, 0.5, 0, 0, 0);
  const vpHomogeneousMatrix turned = cdMo * vpHomogeneousMatrix(0, 0, 0, 0, 0, 0.7); // about the circle's z axis
  const vpColVector a = target.features(cdMo), b = target.features(turned);
  for (unsigned int k = 0; k < 5; ++k)
    EXPECT_NEAR(a[k], b[k], 1e-15);
  double t = 0, r = 0;
  target.poseErrors(cdMo, turned, t, r);
  EXPECT_LT(t, 1e-9);
  EXPECT_LT(r, 1e-9);
}
