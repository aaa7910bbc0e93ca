// hvs::ReachTask when the tolerance cannot be confirmed with what it is told (issue 43; reach_task.h, "A goal that
// cannot be confirmed"): it says so at once (canConfirm(), getConfirmNote(), getStageText()), still leaves the
// waypoint, goes to its best estimate of the goal and ends Arrived with the bound it can promise
// (getAchievedBound()), never Reached. In a loop as a user writes it (linked with halleyvs::core alone), on the lab
// arm of tests/lab_arm.h and on a target and goal of this file only: the truths (the arm's execution and encoder
// errors, its camera) are the test's, the task never sees them.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

#include <halleyvs/exception.h>
#include <halleyvs/reach_task.h>

#include "lab_arm.h"

namespace {

const vpCameraParameters kCam(820, 820, 320, 240); // the true camera, and the one the task is told

std::vector<vpPoint> target() // a scalene triangle of dots some 6 cm across
{
  return {vpPoint(0, 0, 0), vpPoint(0.055, 0.012, 0), vpPoint(-0.008, 0.062, 0)};
}

vpHomogeneousMatrix goal() // point 1 on the optical axis, 0.45 m away: a singular goal
{
  return vpHomogeneousMatrix(0, 0, 0.45, vpMath::rad(6), vpMath::rad(-4), vpMath::rad(10));
}

struct End {
  hvs::ReachStage stage = hvs::ReachStage::Rest;
  bool ever_reached = false;        // the task reported Reached at some frame
  bool confirmable_at_first = true; // canConfirm() after the first frame
  bool confirmable_at_end = true;   // canConfirm() at the end
  std::string note, text;           // getConfirmNote(), getStageText() at the end
  double t_mm = 0.0, r_deg = 0.0;   // the true error at the end
  hvs::PoseSigma bound;             // getAchievedBound() at the end
  unsigned int frames = 0;
  hvs::ReachCalibration calibration; // getCalibration() at the end
  bool consistent = true;            // getConsistency().consistent at the end
};

// The user's loop: the arm (latency, lag, execution error eps, encoders' error kappa) at 0.1 px, the task at `p`,
// given the measured pose or not (`older`: the pose read that many frames before the frame's exposure, a robot state
// that arrives late), until it ends (Reached, Arrived, Unconfirmed) or 12000 frames.
End run(const hvs::ReachParams &p, bool measured, unsigned int latency, double tau, double eps, double kappa,
        unsigned int seed, unsigned int older = 0)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  const vpHomogeneousMatrix cMo0 =
      vpHomogeneousMatrix(-0.006, 0.005, 0.007, vpMath::rad(0.7), vpMath::rad(-0.5), vpMath::rad(0.6)) * goal();
  hvs_test::LabArm arm(cMo0, latency, tau, eps, kappa, rng);
  hvs::ReachTask task(p);
  task.setTarget(target());
  task.setCameraParameters(kCam);
  task.setImageNoise(0.1);
  task.setDesiredPose(goal());
  End end;
  std::deque<vpHomogeneousMatrix> readings; // the encoders' last readings, newest last
  for (unsigned int f = 0; f < 12000; ++f) {
    const std::vector<vpImagePoint> cogs = hvs_test::noisyCentroids(target(), arm.cMo(), kCam, noise, rng);
    readings.push_back(arm.fMc());
    if (readings.size() > older + 1)
      readings.pop_front();
    // Before the run's first frames the arm was at rest where it starts: its oldest reading.
    const vpColVector v = measured ? task.computeControlLaw(cogs, readings.front()) : task.computeControlLaw(cogs);
    if (f == 0)
      end.confirmable_at_first = task.canConfirm();
    const hvs::ReachStage s = task.getStage();
    end.ever_reached = end.ever_reached || s == hvs::ReachStage::Reached;
    if (s == hvs::ReachStage::Reached || s == hvs::ReachStage::Unconfirmed || s == hvs::ReachStage::Arrived)
      break;
    arm.send(v);
  }
  end.stage = task.getStage();
  end.frames = task.getFrames();
  end.confirmable_at_end = task.canConfirm();
  end.note = task.getConfirmNote();
  end.text = task.getStageText();
  end.bound = task.getAchievedBound();
  end.calibration = task.getCalibration();
  end.consistent = task.getConsistency().consistent;
  const vpColVector e = vpExponentialMap::inverse(arm.cMo() * goal().inverse(), 1.0);
  end.t_mm = 1e3 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  end.r_deg = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
  return end;
}

} // namespace

// A user's loop with ReachParams at its defaults, an exact camera and no measured pose (the commanded twists,
// executed 0.5 % off per component): the focal length told to 1 % cannot be learnt without the metric motion, and 1 %
// of 0.45 m alone is beyond 1 mm, so the task says at the first frame that it cannot confirm the tolerance. It still
// goes to its estimate of the goal, within 1 mm and 0.1 deg of the truth here, and ends Arrived, promising what the
// stated 1 % leaves (some 4.5 mm at 3 sigma), never Reached.
TEST(ReachArrived, TheUsersLoopWithDefaultsGoesToTheGoalAndReportsArrivedNotReached)
{
  for (unsigned int seed = 1; seed <= 3; ++seed) {
    const End e = run(hvs::ReachParams{}, false, 0, 0.0, 0.005, 0.0, seed);
    EXPECT_FALSE(e.confirmable_at_first) << "seed " << seed;
    EXPECT_FALSE(e.confirmable_at_end) << "seed " << seed;
    EXPECT_EQ(e.stage, hvs::ReachStage::Arrived) << "seed " << seed << ": " << e.text;
    EXPECT_FALSE(e.ever_reached) << "seed " << seed;
    EXPECT_LE(e.t_mm, 1.0) << "seed " << seed;
    EXPECT_LE(e.r_deg, 0.1) << "seed " << seed;
    EXPECT_EQ(e.note.rfind("the focal length told to 1 % (focal_sigma), which cannot be learnt without the measured "
                           "pose, alone predicts the goal to ",
                           0),
              0U)
        << e.note;
    EXPECT_EQ(e.text.rfind("arrived (cannot confirm 1 mm, 0.1 deg at 3 sigma: the focal length told to 1 %", 0), 0U)
        << e.text;
    // The bound: 3 sigma of 1 % of the goal's depth along the optical axis, and more than the tolerance.
    EXPECT_GT(e.bound.t_mm, 1.0) << "seed " << seed;
    EXPECT_NEAR(e.bound.t_mm, 3.0 * 0.01 * 450.0, 1.5) << "seed " << seed;
  }
}

// Told the same camera exactly (focal_sigma 0), the same loop can confirm the tolerance, and reaches.
TEST(ReachArrived, TheSameLoopToldItsCameraExactlyReaches)
{
  hvs::ReachParams p;
  p.focal_sigma = 0.0; // the camera is the one the frames are projected with
  const End e = run(p, false, 0, 0.0, 0.005, 0.0, 1);
  EXPECT_TRUE(e.confirmable_at_end) << e.note;
  EXPECT_EQ(e.stage, hvs::ReachStage::Reached) << e.text;
  EXPECT_LE(e.t_mm, 1.0);
  EXPECT_LE(e.r_deg, 0.1);
  EXPECT_EQ(e.text, "reached");
  EXPECT_LE(e.bound.t_mm, 1.0);
  EXPECT_LE(e.bound.r_deg, 0.1);
}

// Before the first frame the task can confirm (it does not know yet whether it will be given the measured pose); the
// bound needs the filter.
TEST(ReachArrived, BeforeTheFirstFrameTheTaskCanConfirmAndHasNoBound)
{
  hvs::ReachTask task;
  EXPECT_TRUE(task.canConfirm());
  EXPECT_EQ(task.getConfirmNote(), "");
  EXPECT_EQ(task.getStageText(), "rest");
  EXPECT_THROW(task.getAchievedBound(), hvs::Exception);
  EXPECT_EQ(hvs::toString(hvs::ReachStage::Arrived), "arrived");
}

// The lab arm (3 frames of latency, a 0.1 s lag, a 0.5 % execution error) whose encoders read each increment 0.5 % off
// per component (an arm's kinematics not calibrated), the measured pose given, ReachParams at its defaults (encoders
// of 0.5 %, the camera told to 1 %; the camera is exact): the encoders' depth scale cannot be told from the focal
// scale, which the trip teaches only to some 0.3 %, so the task cannot confirm 1 mm. It never reports Reached away
// from the goal, and ends Arrived within 5 mm. (Told encoders of 0.05 %, the default before issue 43, the same loop
// reported Reached up to 3 mm away: docs/reach.md, "Defaults".)
TEST(ReachArrived, AtItsDefaultsAnArmWithHalfPercentEncodersIsNeverReportedReachedFalsely)
{
  for (unsigned int seed = 1; seed <= 3; ++seed) {
    const End e = run(hvs::ReachParams{}, true, 3, 0.1, 0.005, 0.005, seed);
    EXPECT_FALSE(e.ever_reached && !(e.t_mm <= 1.0 && e.r_deg <= 0.1)) << "seed " << seed << ": " << e.t_mm << " mm";
    EXPECT_EQ(e.stage, hvs::ReachStage::Arrived) << "seed " << seed << ": " << e.text;
    EXPECT_LE(e.t_mm, 5.0) << "seed " << seed;
    EXPECT_LE(e.t_mm, e.bound.t_mm) << "seed " << seed;     // within what it promised
    EXPECT_TRUE(e.confirmable_at_first) << "seed " << seed; // the measured motion could have taught the scale
    EXPECT_EQ(e.note.rfind("the focal scale learnt from the measured motion to ", 0), 0U) << e.note;
  }
}
// The measured pose one frame older than its frame (a robot state that arrives late, issue 43), on the lab arm with
// a calibrated arm's encoders (0.05 %, told as they are: at the default 0.5 % the focal scale could not be confirmed)
// and the camera told to 1 % (the default): each exposure is a frame ahead of the reading given with it, where the
// filter extrapolates the measured motion (pose_estimator.h). The offset is learnt, -40 ms within 3 sigma, and the
// goal reached within the tolerance. (With the last step's twist held, the innovations were biased while the arm
// accelerated through its lag, and every such run was refused: unconfirmed.)
TEST(ReachArrived, APoseOneFrameOlderThanItsFrameIsReached)
{
  hvs::ReachParams p;
  p.encoder_error = 0.0005; // the arm's kinematic error (kappa below), told as it is
  for (unsigned int seed = 11; seed <= 13; ++seed) {
    const End e = run(p, true, 3, 0.1, 0.005, 0.0005, seed, 1);
    EXPECT_EQ(e.stage, hvs::ReachStage::Reached) << "seed " << seed << ": " << e.text;
    EXPECT_TRUE(e.consistent) << "seed " << seed;
    EXPECT_LE(e.t_mm, 1.0) << "seed " << seed;
    EXPECT_LE(e.r_deg, 0.1) << "seed " << seed;
    EXPECT_TRUE(e.calibration.offset_estimated);
    EXPECT_NEAR(e.calibration.time_offset, -0.04, 3.0 * e.calibration.time_offset_sigma + 1e-4) << "seed " << seed;
  }
}
