// A robot's dynamics (velocity_loop.h) and hvs::ReachTask on them (reach_task.h), linking halleyvs::core only:
//   - hvs::VelocityLoop against the closed form of a delayed first-order lag (a translation, a rotation about one
//     axis) and against a fine integration of a general twist; its lag applied once per frame against the closed
//     form of the discrete lag's geometric sum;
//   - ReachTask in a user's loop on a lab arm that the test models on its own (a command executed L frames late
//     through a first-order lag, integrated at the midpoints of 200 substeps; a constant execution scale error;
//     encoders whose increments carry a constant kinematic error): with the arm's measured pose it reaches the goal and
//     its filter's NEES stays in its band; with the dynamics declared it reaches the goal; undeclared, it is never
//     reported reached away from the goal, and the innovation monitor says why;
//   - every new error path names its value.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/reach_task.h>
#include <halleyvs/velocity_loop.h>
#include "exception_message.h"
#include "lab_arm.h"

namespace {

// The closed form of the lag from rest under a constant command u switched on at s = 0: the travelled distance
// int_0^s u (1 - exp(-r / tau)) dr = u (s - tau (1 - exp(-s / tau))).
double lagDistance(double u, double s, double tau)
{
  return tau == 0.0 ? u * s : u * (s - tau * (1.0 - std::exp(-s / tau)));
}

vpColVector twist(double vx, double vy, double vz, double wx, double wy, double wz)
{
  return vpColVector({vx, vy, vz, wx, wy, wz});
}

} // namespace

// A constant translation command from rest, 3 frames of latency and tau = 0.1 s: nothing moves for 3 periods, then the
// travelled distance follows u (s - tau (1 - exp(-s / tau))) to 1e-15 m at every period, whatever the substeps.
TEST(VelocityLoop, ATranslationFollowsTheClosedFormOfTheDelayedLag)
{
  const double dt = 0.04, tau = 0.1;
  for (unsigned int substeps : {1u, 3u, 8u}) {
    hvs::VelocityLoop loop(3, tau, dt, substeps);
    const vpColVector u = twist(0.02, -0.01, 0.03, 0, 0, 0);
    vpHomogeneousMatrix wMc;
    for (int n = 0; n < 40; ++n) {
      wMc = wMc * loop.step(u);
      const double s = std::max(0.0, (n + 1 - 3) * dt); // time since the command reached the joints
      for (unsigned int k = 0; k < 3; ++k)
        EXPECT_NEAR(wMc[k][3], lagDistance(u[k], s, tau), 1e-15) << "substeps " << substeps << ", period " << n;
      for (unsigned int k = 0; k < 3; ++k) // the executed twist at the period's end: u (1 - exp(-s / tau))
        EXPECT_NEAR(loop.executed()[k], u[k] * (1.0 - std::exp(-s / tau)), 1e-15);
    }
  }
}

// A rotation about one fixed axis: the angle turned follows the same closed form (rotations about one axis commute).
TEST(VelocityLoop, ARotationAboutOneAxisFollowsTheClosedForm)
{
  const double dt = 0.04, tau = 0.08, w = vpMath::rad(5);
  hvs::VelocityLoop loop(2, tau, dt);
  const vpColVector axis = twist(0, 0, 0, 2.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0);
  vpHomogeneousMatrix wMc;
  for (int n = 0; n < 30; ++n) {
    wMc = wMc * loop.step(w * axis);
    const double s = std::max(0.0, (n + 1 - 2) * dt);
    const vpColVector xi = vpExponentialMap::inverse(wMc, 1.0); // theta u, no translation
    for (unsigned int k = 0; k < 3; ++k) {
      EXPECT_NEAR(xi[k], 0.0, 1e-15);
      EXPECT_NEAR(xi[k + 3], axis[k + 3] * lagDistance(w, s, tau), 1e-14) << "period " << n;
    }
  }
}

// A twist whose direction changes (a translation and a rotation, and a new command every period): equation (3)
// converges to a fine integration of v(s) = u + (v_n - u) exp(-s / tau) (20000 substeps at the midpoints) as the
// substeps grow, and is within 1e-7 m and 1e-7 rad of it at 8 substeps after a second.
TEST(VelocityLoop, AGeneralTwistConvergesToAFineIntegration)
{
  const double dt = 0.04, tau = 0.1;
  const auto command = [](int n) {
    return twist(0.03 * std::cos(0.3 * n), 0.02, -0.01 * std::sin(0.2 * n), vpMath::rad(4),
                 vpMath::rad(-3 * std::cos(0.1 * n)), vpMath::rad(2));
  };
  // The reference: its own integration, one command per period, latency 1.
  vpHomogeneousMatrix ref;
  {
    vpColVector v(6, 0.0), u_prev(6, 0.0);
    const int fine = 20000;
    const double h = dt / fine;
    for (int n = 0; n < 25; ++n) {
      const vpColVector u = u_prev; // latency 1: the previous command
      u_prev = command(n);
      for (int k = 0; k < fine; ++k) {
        const vpColVector vm = u + std::exp(-0.5 * h / tau) * (v - u); // at the substep's midpoint
        ref = ref * vpExponentialMap::direct(vm, h);
        v = u + std::exp(-h / tau) * (v - u);
      }
    }
  }
  double previous = 1.0;
  for (unsigned int substeps : {1u, 2u, 8u, 32u}) {
    hvs::VelocityLoop loop(1, tau, dt, substeps);
    vpHomogeneousMatrix M;
    for (int n = 0; n < 25; ++n)
      M = M * loop.step(command(n));
    const vpColVector e = vpExponentialMap::inverse(M * ref.inverse(), 1.0);
    const double err = e.frobeniusNorm();
    std::cout << substeps << " substeps: " << err << " from the fine integration\n";
    EXPECT_LT(err, previous) << substeps;
    if (substeps == 8) {
      EXPECT_LT(err, 1e-7);
    }
    previous = err;
  }
}

// The lag applied once per frame (equation (4)), a constant translation from rest, 2 frames of latency, tau = 0.1 s:
// after m periods of the command's execution, the twist is u (1 - a^m), a = exp(-dt / tau), the continuous lag's at
// that time, and the distance travelled u dt (m - a (1 - a^m) / (1 - a)) (the geometric sum of the held twists), to
// 1e-15 m; with a rotation about one axis the angle turned follows the same sum.
TEST(VelocityLoop, ALagAppliedPerFrameFollowsItsClosedForm)
{
  const double dt = 0.04, tau = 0.1, a = std::exp(-dt / tau);
  hvs::VelocityLoop loop(2, tau, dt, 8, hvs::LagModel::PerFrame);
  EXPECT_EQ(loop.lagModel(), hvs::LagModel::PerFrame);
  EXPECT_FALSE(loop.ideal());
  const vpColVector u = twist(0.02, -0.01, 0.03, 0, 0, 0);
  vpHomogeneousMatrix wMc;
  for (int n = 0; n < 40; ++n) {
    wMc = wMc * loop.step(u);
    const double m = std::max(0, n + 1 - 2); // periods the command has been executed
    const double distance = dt * (m - a * (1.0 - std::pow(a, m)) / (1.0 - a));
    for (unsigned int k = 0; k < 3; ++k) {
      EXPECT_NEAR(wMc[k][3], u[k] * distance, 1e-15) << "period " << n;
      EXPECT_NEAR(loop.executed()[k], u[k] * (1.0 - std::exp(-m * dt / tau)), 1e-15) << "period " << n;
    }
    if (m >= 1) { // ahead of the continuous lag (lagDistance) by a part of a period's motion
      EXPECT_GT(wMc[2][3], lagDistance(u[2], m * dt, tau) + 1e-6);
    }
  }
  const double w = vpMath::rad(5);
  const vpColVector axis = twist(0, 0, 0, 2.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0);
  hvs::VelocityLoop turn(0, tau, dt, 8, hvs::LagModel::PerFrame);
  vpHomogeneousMatrix R;
  for (int n = 1; n <= 30; ++n) {
    R = R * turn.step(w * axis);
    const vpColVector xi = vpExponentialMap::inverse(R, 1.0);
    for (unsigned int k = 0; k < 3; ++k)
      EXPECT_NEAR(xi[k + 3], axis[k + 3] * w * dt * (n - a * (1.0 - std::pow(a, n)) / (1.0 - a)), 1e-14);
  }
  EXPECT_STREQ(hvs::toString(hvs::LagModel::PerFrame), "per_frame");
  EXPECT_STREQ(hvs::toString(hvs::LagModel::Continuous), "continuous");
}

// The displacement within the last period (lastStepUntil(s)): a constant translation from rest through 1 frame of
// latency and a lag of 0.1 s applied continuously, at s = 0, 0.3 dt, 0.5 dt, 0.77 dt and dt of each period, follows the
// closed form u (t - tau (1 - exp(-t / tau))) at t = the time since the command reached the joints (to 1e-15 m, with
// 1, 3 or 8 substeps: a translation keeps its direction); per frame, it is the held twist times s; without a lag the
// command times s. At s = dt it is step()'s displacement exactly.
TEST(VelocityLoop, TheDisplacementWithinAPeriodFollowsTheClosedForm)
{
  const double dt = 0.04, tau = 0.1, a = std::exp(-dt / tau);
  const vpColVector u = twist(0.02, -0.01, 0.03, 0, 0, 0);
  for (unsigned int substeps : {1u, 3u, 8u}) {
    hvs::VelocityLoop loop(1, tau, dt, substeps), per_frame(1, tau, dt, substeps, hvs::LagModel::PerFrame),
        none(1, 0.0, dt);
    vpHomogeneousMatrix wMc, wMc_per_frame;
    for (int n = 0; n < 12; ++n) {
      const vpHomogeneousMatrix D = loop.step(u);
      per_frame.step(u);
      none.step(u);
      const double start = std::max(0, n - 1) * dt; // the time since the command reached the joints, at t_n
      for (double f : {0.0, 0.3, 0.5, 0.77, 1.0}) {
        const vpHomogeneousMatrix M = wMc * loop.lastStepUntil(f * dt);
        const double t = n >= 1 ? start + f * dt : 0.0;
        const double m = std::max(0, n - 1);                         // periods executed before this one, per frame
        const double held = n >= 1 ? 1.0 - std::pow(a, m + 1) : 0.0; // the twist held over this period, over u
        const vpHomogeneousMatrix P = wMc_per_frame * per_frame.lastStepUntil(f * dt);
        const vpHomogeneousMatrix E = none.lastStepUntil(f * dt);
        for (unsigned int k = 0; k < 3; ++k) {
          EXPECT_NEAR(M[k][3], lagDistance(u[k], t, tau), 1e-15) << "substeps " << substeps << ", period " << n;
          EXPECT_NEAR(P[k][3] - wMc_per_frame[k][3], u[k] * held * f * dt, 1e-15) << "period " << n;
          EXPECT_NEAR(E[k][3], n >= 1 ? u[k] * f * dt : 0.0, 1e-15) << "period " << n;
        }
      }
      const vpHomogeneousMatrix whole = loop.lastStepUntil(dt);
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = 0; j < 4; ++j)
          EXPECT_EQ(whole[i][j], D[i][j]);
      wMc = wMc * D;
      wMc_per_frame = wMc_per_frame * per_frame.lastStepUntil(dt);
    }
  }
  hvs::VelocityLoop loop(0, tau, dt);
  EXPECT_MESSAGE(loop.lastStepUntil(-0.01), "time into the period must be in [0, 0.04] (s), got -0.01");
  EXPECT_MESSAGE(loop.lastStepUntil(0.05), "got 0.05");
}

// Without a lag the per-frame model is the continuous one: each command executed as it is, L frames late.
TEST(VelocityLoop, PerFrameWithoutALagIsTheDelayedCommand)
{
  hvs::VelocityLoop a(1, 0.0, 0.04, 8, hvs::LagModel::PerFrame), b(1, 0.0, 0.04);
  const vpColVector u = twist(0.01, 0.02, -0.03, 0.1, -0.2, 0.05);
  for (int n = 0; n < 3; ++n) {
    const vpHomogeneousMatrix D = a.step(u), E = b.step(u);
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        EXPECT_EQ(D[i][j], E[i][j]);
  }
}

// Latency 0 and no lag: the ideal robot, D = exp(dt u) exactly (vpExponentialMap::direct, as vpSimulatorCamera).
TEST(VelocityLoop, TheIdealLoopIsTheExponentialOfTheCommand)
{
  hvs::VelocityLoop loop(0, 0.0, 0.04);
  EXPECT_TRUE(loop.ideal());
  const vpColVector u = twist(0.01, 0.02, -0.03, 0.1, -0.2, 0.05);
  const vpHomogeneousMatrix D = loop.step(u), E = vpExponentialMap::direct(u, 0.04);
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(D[i][j], E[i][j]);
  EXPECT_FALSE(hvs::VelocityLoop(1, 0.0, 0.04).ideal());
  EXPECT_FALSE(hvs::VelocityLoop(0, 0.01, 0.04).ideal());
}

TEST(VelocityLoop, BadInputNamesTheValue)
{
  EXPECT_MESSAGE(hvs::VelocityLoop(0, -0.1, 0.04), "time constant must be a finite number >= 0 (s), got -0.1");
  EXPECT_MESSAGE(hvs::VelocityLoop(0, std::nan(""), 0.04), "got nan");
  EXPECT_MESSAGE(hvs::VelocityLoop(0, 0.1, 0.0), "period must be a finite number > 0 (s), got 0");
  EXPECT_MESSAGE(hvs::VelocityLoop(0, 0.1, 0.04, 0), "substeps must be >= 1, got 0");
  EXPECT_MESSAGE(hvs::VelocityLoop(0, 0.1, 0.04, 8, static_cast<hvs::LagModel>(7)), "unknown lag model 7");
  hvs::VelocityLoop loop(1, 0.1, 0.04);
  EXPECT_MESSAGE(loop.step(vpColVector(5, 0.0)), "expected a twist of 6 components, got 5");
  EXPECT_MESSAGE(loop.step(twist(0, 0, std::nan(""), 0, 0, 0)), "component 3 of the command is not finite");
}

namespace {

const vpCameraParameters kCam(800, 800, 320, 240);

// A right isosceles target of legs 8 cm (not the paper's), its point 1 on the optical axis at 0.45 m, the target
// turned 12 deg about the camera's x axis: a singular goal the project's scenarios never use.
std::vector<vpPoint> target()
{
  return {vpPoint(0, 0, 0), vpPoint(0.08, 0, 0), vpPoint(0, 0.08, 0)};
}

vpHomogeneousMatrix goal()
{
  return vpHomogeneousMatrix(0, 0, 0.45, vpMath::rad(12), 0, 0);
}

enum class Odometry { Measured, Declared, Undeclared };

struct RunEnd {
  hvs::ReachStage stage = hvs::ReachStage::Rest;
  double t_mm = 0.0, r_deg = 0.0;
  double nees_sum = 0.0; // the filter's NEES, every 10th frame after the rest
  unsigned int nees_count = 0;
  bool consistent = true;
  unsigned int frames = 0;
};

double poseDistanceMm(const vpHomogeneousMatrix &a, const vpHomogeneousMatrix &b, double &r_deg)
{
  const vpColVector e = vpExponentialMap::inverse(a * b.inverse(), 1.0);
  r_deg = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
  return 1e3 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

// The user's loop: the arm's encoders and the image at each exposure, the task's twist sent to the arm, until the task
// reports reached, unconfirmed or dwell-limit, or `frames` frames.
RunEnd runOnArm(Odometry odometry, unsigned int latency, double tau, unsigned int seed, double sigma_px = 0.1,
                unsigned int frames = 8000)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_px);
  const vpHomogeneousMatrix cMo0 =
      vpHomogeneousMatrix(0.006, -0.004, 0.01, vpMath::rad(1.0), vpMath::rad(-0.7), vpMath::rad(0.5)) * goal();
  hvs_test::LabArm arm(cMo0, latency, tau, 0.005, 0.002, rng);
  hvs::ReachParams p;
  p.odometry_error = 0.005;
  p.encoder_error = 0.002; // the arm's kinematic error (kappa), told as it is
  p.focal_sigma = 0.0;     // the camera is known exactly (test_reach_calibration.cpp: told a little wrong)
  if (odometry == Odometry::Declared) {
    p.latency_frames = latency;
    p.time_constant = tau;
  }
  hvs::ReachTask task(p);
  task.setTarget(target());
  task.setCameraParameters(kCam);
  task.setImageNoise(sigma_px);
  task.setSamplingTime(0.04);
  task.setDesiredPose(goal());
  RunEnd end;
  for (unsigned int f = 0; f < frames; ++f) {
    const std::vector<vpImagePoint> cogs = hvs_test::noisyCentroids(target(), arm.cMo(), kCam, noise, rng);
    const vpColVector v =
        odometry == Odometry::Measured ? task.computeControlLaw(cogs, arm.fMc()) : task.computeControlLaw(cogs);
    if (task.hasPoseEstimate() && f % 10 == 0) {
      const vpColVector e = vpExponentialMap::inverse(task.getPoseEstimate() * arm.cMo().inverse(), 1.0);
      end.nees_sum += vpColVector::dotProd(e, task.getPoseCovariance().inverseByLU() * e);
      ++end.nees_count;
    }
    end.frames = f + 1;
    const hvs::ReachStage s = task.getStage();
    if (s == hvs::ReachStage::Reached || s == hvs::ReachStage::Unconfirmed || s == hvs::ReachStage::DwellLimit ||
        s == hvs::ReachStage::Arrived)
      break;
    arm.send(v);
  }
  end.stage = task.getStage();
  end.t_mm = poseDistanceMm(arm.cMo(), goal(), end.r_deg);
  end.consistent = task.getConsistency().consistent;
  return end;
}

bool within(const RunEnd &e)
{
  return e.t_mm <= 1.0 && e.r_deg <= 0.1;
}

// runOnArm(), printed; never reported reached away from the goal.
RunEnd reported(Odometry odometry, unsigned int latency, double tau, unsigned int seed)
{
  const RunEnd e = runOnArm(odometry, latency, tau, seed);
  std::cout << "seed " << seed << ": " << hvs::toString(e.stage) << " after " << e.frames << " frames, " << e.t_mm
            << " mm, " << e.r_deg << " deg; mean NEES " << e.nees_sum / e.nees_count << "\n";
  EXPECT_FALSE(e.stage == hvs::ReachStage::Reached && !within(e)) << "seed " << seed << ": reported reached away";
  return e;
}

} // namespace

// With the arm's measured pose, 3 frames of latency and a lag of 0.1 s: every one of 10 runs reports reached, each
// within 1 mm and 0.1 deg of the goal; the filter's mean NEES over the runs is within [2, 12] about its expected 6
// (chi-square with 6 dof; frames 10 apart are correlated, so the band is the spread of the per-run means seen).
TEST(ReachOnARobot, TheMeasuredPoseReachesTheGoalDespiteLatencyAndLag)
{
  unsigned int reached = 0;
  double nees = 0.0;
  unsigned int count = 0;
  for (unsigned int seed = 1; seed <= 10; ++seed) {
    const RunEnd e = reported(Odometry::Measured, 3, 0.1, seed);
    reached += e.stage == hvs::ReachStage::Reached && within(e);
    nees += e.nees_sum;
    count += e.nees_count;
  }
  EXPECT_EQ(reached, 10u);
  std::cout << "mean NEES " << nees / count << "\n";
  EXPECT_GT(nees / count, 2.0);
  EXPECT_LT(nees / count, 12.0);
}

// The same arm without its measured pose but with its latency (2 frames) and lag (0.08 s) declared: reached within
// the tolerance in at least 9 of 10 runs, none reported reached away.
TEST(ReachOnARobot, DeclaredDynamicsReachTheGoal)
{
  unsigned int reached = 0;
  for (unsigned int seed = 11; seed <= 20; ++seed) {
    const RunEnd e = reported(Odometry::Declared, 2, 0.08, seed);
    reached += e.stage == hvs::ReachStage::Reached && within(e);
  }
  EXPECT_GE(reached, 9u);
}

// Undeclared, the same arm is not what the filter assumes: its mean NEES is far above its band, the monitor flags the
// run, and no run is reported reached away from the goal (the task ends unconfirmed instead).
TEST(ReachOnARobot, UndeclaredDynamicsAreNeverReportedReachedAway)
{
  unsigned int flagged = 0;
  for (unsigned int seed = 21; seed <= 30; ++seed) {
    const RunEnd e = reported(Odometry::Undeclared, 2, 0.08, seed);
    flagged += !e.consistent;
  }
  EXPECT_GE(flagged, 9u);
}

// The ideal robot the task assumes by default (no latency, no lag) at 0.1, 0.25 and 0.5 px: the monitor never flags,
// and every run reports reached within the tolerance.
TEST(ReachOnARobot, TheMonitorIsQuietWhereTheModelHolds)
{
  for (double sigma : {0.1, 0.25, 0.5})
    for (unsigned int seed = 31; seed <= 35; ++seed) {
      const RunEnd e = runOnArm(Odometry::Undeclared, 0, 0.0, seed, sigma, 30000);
      std::cout << sigma << " px, seed " << seed << ": " << hvs::toString(e.stage) << " after " << e.frames
                << " frames, " << e.t_mm << " mm\n";
      EXPECT_TRUE(e.consistent) << sigma << " px, seed " << seed;
      EXPECT_EQ(e.stage, hvs::ReachStage::Reached) << sigma << " px, seed " << seed;
      EXPECT_TRUE(within(e)) << sigma << " px, seed " << seed;
    }
}

// Once a run has given fMc, a frame without it throws, naming the frames; a bad fMc names itself; reset() forgets.
TEST(ReachOnARobot, MeasuredPoseErrorsNameTheFrame)
{
  hvs::ReachTask task;
  task.setTarget(target());
  task.setCameraParameters(kCam);
  task.setDesiredPose(goal());
  std::vector<vpImagePoint> cogs;
  for (vpPoint q : target()) {
    q.track(goal());
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(kCam, q.get_x(), q.get_y(), ip);
    cogs.push_back(ip);
  }
  vpHomogeneousMatrix bad;
  bad[0][0] = 2.0;
  EXPECT_MESSAGE(task.computeControlLaw(cogs, bad), "fMc is not a finite homogeneous matrix");
  bad[0][0] = std::nan("");
  EXPECT_MESSAGE(task.computeControlLaw(cogs, bad), "fMc is not a finite homogeneous matrix");
  task.computeControlLaw(cogs); // frame 1 without
  task.computeControlLaw(cogs, vpHomogeneousMatrix());
  EXPECT_TRUE(task.usesMeasuredPose());
  EXPECT_MESSAGE(task.computeControlLaw(cogs),
                 "has given the robot's measured pose fMc (from frame 2 on): every later frame must give it too "
                 "(frame 3 did not)");
  task.reset();
  EXPECT_FALSE(task.usesMeasuredPose());
  task.computeControlLaw(cogs);
  hvs::ReachParams p;
  p.time_constant = -1.0;
  hvs::ReachTask other;
  EXPECT_MESSAGE(other.setParams(p), "time_constant must be a finite number >= 0, got -1");
  p = hvs::ReachParams{};
  p.latency_frames = 1001;
  EXPECT_MESSAGE(other.setParams(p), "latency_frames must be <= 1000, got 1001");
  p = hvs::ReachParams{};
  p.consistency_window = 0;
  EXPECT_MESSAGE(other.setParams(p), "consistency_window must be >= 1, got 0");
  p = hvs::ReachParams{};
  p.consistency_z = 0.0;
  EXPECT_MESSAGE(other.setParams(p), "consistency_z must be finite and > 0, got 0");
}
