// hvs::ReachTask told a little wrong (issue 36), in a loop as a user writes it, on the lab arm of tests/lab_arm.h (3
// frames of latency, a 0.1 s lag integrated in 200 substeps, a 0.5 % execution error, encoders with a 0.05 %
// kinematic error): the focal length told 1 % too long, the measured pose read one frame after each exposure. The
// truths are the test's (the camera's true focal length, the encoders' true delay); the task never sees them. On a
// target and goal the project's scenarios never use. And without the measured pose: the task told its focal length
// to 1 % goes to its estimate of the goal and ends Arrived (issue 43), never reporting a goal it cannot know to 1 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>

#include <halleyvs/reach_task.h>

#include "lab_arm.h"

namespace {

const vpCameraParameters kCam(800, 800, 320, 240); // the true camera

std::vector<vpPoint> target()
{
  return {vpPoint(0, 0, 0), vpPoint(0.07, 0, 0), vpPoint(0, 0.05, 0)};
}

vpHomogeneousMatrix goal() // point 1 on the optical axis: a singular goal
{
  return vpHomogeneousMatrix(0, 0, 0.48, vpMath::rad(-8), vpMath::rad(5), 0);
}

struct End {
  hvs::ReachStage stage = hvs::ReachStage::Rest;
  double t_mm = 0.0, r_deg = 0.0;
  unsigned int dwelt = 0;
  hvs::ReachCalibration calibration;
};

// `focal_error`: the task told px, py (1 + focal_error) times the camera's; `late`: the measured pose given with each
// frame read one frame after its exposure (the frame reaches the task a frame late); `measured`: fMc given at all.
End run(double focal_error, bool late, bool measured, unsigned int seed, const hvs::ReachParams &p = {})
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  const vpHomogeneousMatrix cMo0 =
      vpHomogeneousMatrix(0.005, 0.004, -0.008, vpMath::rad(-0.6), vpMath::rad(0.9), vpMath::rad(0.4)) * goal();
  hvs_test::LabArm arm(cMo0, 3, 0.1, 0.005, 0.0005, rng);
  hvs::ReachTask task(p);
  task.setTarget(target());
  const double k = 1.0 + focal_error;
  task.setCameraParameters(vpCameraParameters(k * kCam.get_px(), k * kCam.get_py(), kCam.get_u0(), kCam.get_v0()));
  task.setImageNoise(0.1);
  task.setDesiredPose(goal());
  std::deque<std::vector<vpImagePoint>> frames; // exposed, not yet given
  End end;
  for (unsigned int f = 0; f < 8000; ++f) {
    frames.push_back(hvs_test::noisyCentroids(target(), arm.cMo(), kCam, noise, rng));
    if (late && frames.size() < 2) { // the first frame reaches the task at the next one
      arm.send(vpColVector(6, 0.0));
      continue;
    }
    const std::vector<vpImagePoint> given = frames.front();
    frames.pop_front();
    const vpColVector v = measured ? task.computeControlLaw(given, arm.fMc()) : task.computeControlLaw(given);
    const hvs::ReachStage s = task.getStage();
    if (s == hvs::ReachStage::Reached || s == hvs::ReachStage::Unconfirmed || s == hvs::ReachStage::DwellLimit ||
        s == hvs::ReachStage::Arrived)
      break;
    arm.send(v);
  }
  end.stage = task.getStage();
  const vpColVector e = vpExponentialMap::inverse(arm.cMo() * goal().inverse(), 1.0);
  end.t_mm = 1e3 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  end.r_deg = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
  end.dwelt = task.getDwellFrames();
  end.calibration = task.getCalibration();
  return end;
}

hvs::ReachParams encoders()
{
  hvs::ReachParams p;
  // The arm's kinematic error (LabArm's kappa 0.0005), told as it is: a calibrated arm. (The default since issue 43,
  // 0.005, is an arm not calibrated, with which the focal scale is learnt too little to confirm 1 mm.)
  p.encoder_error = 0.0005;
  return p;
}

} // namespace

// Told a focal length 1 % too long, with the measured pose: every run reaches within 1 mm and 0.1 deg and reports it,
// the focal scale learnt within 3 sigma of its truth 1 / 1.01. Before issue 36 each was reported reached 5 mm away.
TEST(ReachCalibration, AFocalLengthToldOnePercentTooLongIsLearntFromTheMeasuredMotion)
{
  for (unsigned int seed = 1; seed <= 5; ++seed) {
    const End e = run(0.01, false, true, seed, encoders());
    EXPECT_EQ(e.stage, hvs::ReachStage::Reached) << "seed " << seed;
    EXPECT_LE(e.t_mm, 1.0) << "seed " << seed;
    EXPECT_LE(e.r_deg, 0.1) << "seed " << seed;
    EXPECT_TRUE(e.calibration.focal_estimated);
    EXPECT_NEAR(e.calibration.focal_scale, 1.0 / 1.01, 3.0 * e.calibration.focal_scale_sigma) << "seed " << seed;
    EXPECT_LT(e.calibration.focal_scale_sigma, 0.001) << "seed " << seed;
  }
}

// The measured pose read one frame (40 ms) after each exposure: reached within the tolerance, the offset learnt within
// 3 sigma of 40 ms. Before issue 36 the innovation monitor refused such runs.
TEST(ReachCalibration, EncodersOneFrameLateAreLearnt)
{
  for (unsigned int seed = 11; seed <= 15; ++seed) {
    const End e = run(0.0, true, true, seed, encoders());
    EXPECT_EQ(e.stage, hvs::ReachStage::Reached) << "seed " << seed;
    EXPECT_LE(e.t_mm, 1.0) << "seed " << seed;
    EXPECT_LE(e.r_deg, 0.1) << "seed " << seed;
    EXPECT_TRUE(e.calibration.offset_estimated);
    EXPECT_NEAR(e.calibration.time_offset, 0.04, 3.0 * e.calibration.time_offset_sigma + 1e-4) << "seed " << seed;
  }
}

// Without the measured pose the focal scale cannot be learnt: told it to 1 % (the default), the task says at the
// first frame that it cannot confirm the tolerance (1 % of 0.48 m alone is beyond 1 mm), goes to its estimate of the
// goal and ends Arrived there, never Reached (issue 43; issue 36 stopped it at its dwell). The arm's dynamics are
// declared (undeclared, its latency makes the innovation monitor refuse the run on the way: Unconfirmed). Told the
// focal length exactly (focal_sigma 0), the same camera reaches its goal.
TEST(ReachCalibration, WithoutTheMeasuredPoseAFocalToldToOnePercentNeverClaimsTheGoal)
{
  hvs::ReachParams declared;
  declared.latency_frames = 3; // the arm's dynamics
  declared.time_constant = 0.1;
  const End told = run(0.0, false, false, 21, declared);
  EXPECT_EQ(told.stage, hvs::ReachStage::Arrived);
  EXPECT_GE(told.dwelt, hvs::ReachParams{}.dwell_min);
  EXPECT_FALSE(told.calibration.focal_estimated);
  EXPECT_EQ(told.calibration.focal_scale_sigma, 0.01);
  hvs::ReachParams exact;
  exact.focal_sigma = 0.0;
  exact.latency_frames = 3; // the arm's dynamics, declared
  exact.time_constant = 0.1;
  const End known = run(0.0, false, false, 21, exact);
  EXPECT_EQ(known.stage, hvs::ReachStage::Reached);
  EXPECT_LE(known.t_mm, 1.0);
}

TEST(ReachCalibration, BadCalibrationParametersAreRefusedByName)
{
  const auto message = [](void (*set)(hvs::ReachParams &)) {
    hvs::ReachParams p;
    set(p);
    try {
      hvs::ReachTask t(p);
    } catch (const std::exception &e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([](hvs::ReachParams &p) { p.focal_sigma = 0.6; }).find("focal_sigma"), std::string::npos);
  EXPECT_NE(message([](hvs::ReachParams &p) { p.encoder_error = -1; }).find("encoder_error"), std::string::npos);
  EXPECT_NE(message([](hvs::ReachParams &p) { p.time_offset_sigma = 2; }).find("time_offset_sigma"), std::string::npos);
  EXPECT_NE(message([](hvs::ReachParams &p) { p.dynamics_error = 1; }).find("dynamics_error"), std::string::npos);
}
