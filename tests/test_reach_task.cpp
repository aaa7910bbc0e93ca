// hvs::ReachTask (reach_task.h) in loops written as a ViSP user writes them, with ViSP's vpSimulatorCamera and
// vpPoint's projection, linking halleyvs::core only: it reaches a singular goal of an equilateral three-point target
// and the goal of ViSP's four-point tutorial noise-free; its pixel and normalized inputs agree; every bad input throws
// hvs::Exception naming the value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <iostream>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/reach_task.h>
#include "exception_message.h"

#include "known_camera.h"

namespace {

using hvs_test::knownCamera;

const vpCameraParameters kCam(800, 800, 320, 240);

// An equilateral triangle of circumradius 5 cm in the plane Z = 0, centred at the origin.
std::vector<vpPoint> equilateral()
{
  std::vector<vpPoint> pts;
  for (int k = 0; k < 3; ++k) {
    const double a = vpMath::rad(90.0 + 120.0 * k);
    pts.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), 0.0);
  }
  return pts;
}

// The pose where the target is parallel to the image plane at 0.5 m and point 1 is on the optical axis.
vpHomogeneousMatrix pointOnAxis(const std::vector<vpPoint> &pts)
{
  return vpHomogeneousMatrix(-pts[0].get_oX(), -pts[0].get_oY(), 0.5, 0, 0, 0);
}

// The rank of the stacked point interaction matrix at cMo (relative threshold 1e-4, as the paper's).
unsigned int rankAt(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cMo)
{
  std::vector<hvs::ImagePoint> ip;
  for (vpPoint p : pts) {
    p.track(cMo);
    ip.push_back({p.get_x(), p.get_y(), p.get_Z()});
  }
  vpMatrix L = hvs::stackPointFeatures(ip).L;
  vpColVector sv;
  vpMatrix V;
  L.svd(sv, V);
  double smax = 0.0;
  for (unsigned int i = 0; i < sv.size(); ++i)
    smax = std::max(smax, sv[i]);
  unsigned int rank = 0;
  for (unsigned int i = 0; i < sv.size(); ++i)
    rank += sv[i] > 1e-4 * smax ? 1 : 0;
  return rank;
}

// The exact projection of the points at cMo, normalized (vpPoint::track), as the task's vpFeaturePoint input.
std::vector<vpFeaturePoint> projected(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cMo)
{
  std::vector<vpFeaturePoint> fp(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    vpPoint q = pts[i];
    q.track(cMo);
    fp[i].set_x(q.get_x());
    fp[i].set_y(q.get_y());
  }
  return fp;
}

struct LoopEnd {
  double t_mm = 0.0, r_deg = 0.0;
  hvs::ReachStage stage = hvs::ReachStage::Rest;
};

// The user's loop: vpSimulatorCamera, the centroids of the projected points in pixels, the task's twist.
LoopEnd runLoop(hvs::ReachTask &task, const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cMo0,
                const vpHomogeneousMatrix &cdMo, unsigned int iterations)
{
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  const vpHomogeneousMatrix wMo; // the object at the world's origin
  robot.setPosition(wMo * cMo0.inverse());
  for (unsigned int it = 0; it < iterations; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    std::vector<vpImagePoint> cogs(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      vpPoint p = pts[i];
      p.track(cMo);
      vpMeterPixelConversion::convertPoint(kCam, p.get_x(), p.get_y(), cogs[i]);
    }
    const vpColVector v = task.computeControlLaw(cogs);
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  const vpHomogeneousMatrix cdMc = cdMo * (robot.getPosition().inverse() * wMo).inverse();
  const vpColVector e = vpExponentialMap::inverse(cdMc, 1.0);
  LoopEnd end;
  std::cout << "after " << iterations << " iterations: " << 1e3 * cdMc.getTranslationVector().frobeniusNorm() << " mm, "
            << vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])) << " deg from the goal\n";
  end.t_mm = 1e3 * cdMc.getTranslationVector().frobeniusNorm();
  end.r_deg = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
  end.stage = task.getStage();
  return end;
}

hvs::ReachTask configured(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cdMo)
{
  hvs::ReachTask task(knownCamera());
  task.setTarget(pts);
  task.setCameraParameters(kCam);
  task.setImageNoise(0.01); // the filter's model; the images are exact
  task.setSamplingTime(0.04);
  task.setDesiredPose(cdMo);
  return task;
}

// The paper's initial offset from the goal: (2.2, 1, 1) mm and (0.8, 0.4, 0.6) deg.
vpHomogeneousMatrix nearby(const vpHomogeneousMatrix &cdMo)
{
  return vpHomogeneousMatrix(0.0022, 0.001, 0.001, vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)) * cdMo;
}

} // namespace

// The singular goal of an equilateral target (point 1 on the optical axis, the target parallel): L* has rank 5, and
// the task, in the user's loop, ends there within 1e-3 mm and 1e-4 deg, noise-free, at the user's waypoint of issue 13
// (plan_waypoint false: 0.3 m from the plane, 2/3 of the way to the danger cylinder's axis). The planned waypoint
// aims at the tolerance, not at exactness: for the floor noise (0.01 px) it is 1/6 of the way at the goal's depth,
// the shortest trip, where exact frames leave 0.02 mm along the null twist after 500 frames
// (ReachTask.APlannedWaypointReachesTheGoalWithinItsOwnThreeSigma).
TEST(ReachTask, ReachesTheSingularGoalOfAnEquilateralTarget)
{
  const std::vector<vpPoint> pts = equilateral();
  const vpHomogeneousMatrix cdMo = pointOnAxis(pts);
  ASSERT_EQ(rankAt(pts, cdMo), 5U); // the goal is singular
  hvs::ReachTask task = configured(pts, cdMo);
  hvs::ReachParams p = knownCamera();
  p.plan_waypoint = false;
  task.setParams(p);
  const LoopEnd end = runLoop(task, pts, nearby(cdMo), cdMo, 2000);
  EXPECT_EQ(end.stage, hvs::ReachStage::Reached);
  EXPECT_LT(end.t_mm, 1e-3);
  EXPECT_LT(end.r_deg, 1e-4);
  EXPECT_TRUE(task.hasPoseEstimate());
}

// ViSP's tutorial-ibvs-4pts target (four coplanar points, a 0.2 m square) and its goal, from its initial pose, the
// filter on all four points: within 1e-3 mm, noise-free.
TEST(ReachTask, ReachesTheGoalOfFourCoplanarPoints)
{
  const std::vector<vpPoint> pts = {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0), vpPoint(0.1, 0.1, 0),
                                    vpPoint(-0.1, 0.1, 0)};
  const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  ASSERT_EQ(rankAt(pts, cdMo), 6U);
  hvs::ReachParams p = knownCamera();
  p.waypoint_depth = 0.5; // the square stays in a 640 x 480 image
  hvs::ReachTask task(p);
  task.setTarget(pts);
  task.setCameraParameters(kCam);
  task.setImageNoise(0.01);
  task.setDesiredPose(cdMo);
  const vpHomogeneousMatrix cMo0(0.05, -0.05, 0.8, vpMath::rad(3), vpMath::rad(-3), vpMath::rad(10));
  const LoopEnd end = runLoop(task, pts, cMo0, cdMo, 3000);
  EXPECT_EQ(end.stage, hvs::ReachStage::Reached);
  EXPECT_LT(end.t_mm, 1e-3);
  EXPECT_LT(end.r_deg, 1e-4);
  EXPECT_EQ(task.getDepths().size(), 4U);
}

// Its stages in order, at rest (v = 0 exactly) for rest_frames frames, and its covariance: 6 x 6, symmetric, with
// positive variances.
TEST(ReachTask, RestsThenGoesThroughItsStagesInOrder)
{
  const std::vector<vpPoint> pts = equilateral();
  const vpHomogeneousMatrix cdMo = pointOnAxis(pts);
  hvs::ReachTask task = configured(pts, cdMo);
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setPosition(nearby(cdMo).inverse());
  std::vector<hvs::ReachStage> seen;
  for (unsigned int it = 0; it < 2000; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse();
    const std::vector<vpFeaturePoint> fp = projected(pts, cMo);
    EXPECT_EQ(task.hasPoseEstimate(), it >= task.getParams().rest_frames);
    const vpColVector v = task.computeControlLaw(fp);
    if (it + 1 < task.getParams().rest_frames) {
      EXPECT_EQ(v.frobeniusNorm(), 0.0) << it;
    }
    if (seen.empty() || seen.back() != task.getStage())
      seen.push_back(task.getStage());
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  const std::vector<hvs::ReachStage> order = {hvs::ReachStage::Rest, hvs::ReachStage::ToWaypoint,
                                              hvs::ReachStage::Dwell, hvs::ReachStage::ToGoal,
                                              hvs::ReachStage::Reached};
  EXPECT_EQ(seen, order);
  const vpMatrix P = task.getPoseCovariance();
  ASSERT_EQ(P.getRows(), 6U);
  ASSERT_EQ(P.getCols(), 6U);
  for (unsigned int i = 0; i < 6; ++i) {
    EXPECT_GT(P[i][i], 0.0);
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_NEAR(P[i][j], P[j][i], 1e-12 * (P[i][i] + P[j][j]));
  }
  EXPECT_EQ(task.getFrames(), 2000U);
  EXPECT_EQ(hvs::toString(hvs::ReachStage::Dwell), "dwell");
  EXPECT_EQ(hvs::toString(hvs::ReachStage::Reached), "reached");
  EXPECT_EQ(hvs::toString(hvs::ReachStage::DwellLimit), "dwell-limit");
  EXPECT_EQ(hvs::toString(hvs::ReachStage::Arrived), "arrived");
  EXPECT_TRUE(task.canConfirm()); // told its camera exactly (knownCamera())
  EXPECT_EQ(task.getStageText(), "reached");
}

namespace {

// The frames the task dwells at the waypoint in the user's loop, noise-free images, until it leaves (or `limit`).
struct Dwell {
  unsigned int frames = 0;
  hvs::ReachStage stage = hvs::ReachStage::Rest;
  hvs::PoseSigma predicted;
  double waypoint_mm = 0.0; // distance of the true camera to the waypoint at the end
  bool confirmable = true;  // canConfirm() at the end
  std::string note;         // getConfirmNote()
};

Dwell dwellOf(const hvs::ReachParams &p, double sigma_px, unsigned int limit)
{
  // The paper's target, goal and initial pose (Section V).
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0);
  hvs::ReachTask task(p);
  task.setTarget(pts);
  task.setCameraParameters(kCam);
  task.setImageNoise(sigma_px);
  task.setDesiredPose(cdMo);
  vpHomogeneousMatrix cMo = nearby(cdMo);
  Dwell d;
  for (unsigned int it = 0; it < limit; ++it) {
    const std::vector<vpFeaturePoint> fp = projected(pts, cMo);
    const vpColVector v = task.computeControlLaw(fp);
    if (task.getStage() == hvs::ReachStage::ToGoal || task.getStage() == hvs::ReachStage::DwellLimit)
      break;
    cMo = vpExponentialMap::direct(v, 0.04).inverse() * cMo;
  }
  d.frames = task.getDwellFrames();
  d.stage = task.getStage();
  d.predicted = task.getPredictedError();
  d.waypoint_mm = 1e3 * (task.getWaypoint() * cMo.inverse()).getTranslationVector().frobeniusNorm();
  d.confirmable = task.canConfirm();
  d.note = task.getConfirmNote();
  return d;
}

} // namespace

// The dwell ends on the covariance: the information of N frames at noise sigma is N / sigma^2, so with the noise
// halved the filter predicts the goal as well after about a quarter of the frames. The frames at rest and on the way
// count too, so the dwell is F (sigma / 0.1 px)^2 - E frames (measured: F = 649, E = 205 equivalent frames; 462,
// 2391 and 10181 frames at 0.1, 0.2 and 0.4 px): at 0.4 and 0.2 px, where E is small, the ratio is about 4. The
// task leaves when 3 sigma is within the tolerance, not before.
TEST(ReachTask, TheDwellEndsOnTheCovarianceFourTimesSoonerWithHalfTheNoise)
{
  for (const double odometry : {0.0, 0.005}) {
    hvs::ReachParams p = knownCamera();
    p.plan_waypoint = false; // the same waypoint at both noises (the planner's depends on the noise)
    p.odometry_error = odometry;
    const Dwell a = dwellOf(p, 0.4, 40000), b = dwellOf(p, 0.2, 40000);
    ASSERT_EQ(a.stage, hvs::ReachStage::ToGoal);
    ASSERT_EQ(b.stage, hvs::ReachStage::ToGoal);
    const double ratio = static_cast<double>(a.frames) / b.frames;
    std::cout << "odometry " << odometry << ": dwell " << a.frames << " frames at 0.4 px, " << b.frames
              << " at 0.2 px (ratio " << ratio << "); predicted 1 sigma at the goal " << a.predicted.t_mm << " mm, "
              << a.predicted.r_deg << " deg\n";
    EXPECT_GT(ratio, 3.6);
    EXPECT_LT(ratio, 4.4);
    for (const Dwell &d : {a, b}) {
      EXPECT_LE(3.0 * d.predicted.t_mm, 1.0);
      EXPECT_LE(3.0 * d.predicted.r_deg, 0.1);
      EXPECT_GT(3.0 * std::max(d.predicted.t_mm / 1.0, d.predicted.r_deg / 0.1), 0.9); // left as soon as it could
    }
  }
}

// A covariance that never shrinks to the tolerance (noise-free frames, but a filter that forgets as fast as it
// learns: a random walk of 0.1 mm and 0.1 mrad per frame) dwells until dwell_max: the dwell then shows that the
// tolerance cannot be confirmed, the task says so (canConfirm(), the reason naming the limit and the prediction) and
// leaves the waypoint for its best estimate of the goal (issue 43; before, it stayed at the waypoint, DwellLimit).
// (An odometry error cannot do it on the paper's trip back, which has no rotation: its scale errors move the camera
// by pure translations, which the goal's image sees entirely; test_goal_prediction.)
TEST(ReachTask, ACovarianceThatNeverShrinksLeavesAtTheDwellLimitWithoutConfirmingIt)
{
  hvs::ReachParams p = knownCamera();
  p.process_noise_t = 1e-4;
  p.process_noise_r = 1e-4;
  p.dwell_max = 3000;
  const Dwell d = dwellOf(p, 0.1, 5000);
  EXPECT_EQ(d.stage, hvs::ReachStage::ToGoal);
  EXPECT_EQ(d.frames, 3000U);
  EXPECT_GT(3.0 * std::max(d.predicted.t_mm / 1.0, d.predicted.r_deg / 0.1), 1.0);
  EXPECT_LT(d.waypoint_mm, 0.5); // it leaves on this frame
  EXPECT_FALSE(d.confirmable);
  EXPECT_EQ(d.note.rfind("the dwell reached dwell_max (3000 frames) with the goal predicted to ", 0), 0U) << d.note;
}

// The centroids in pixels and the same points in normalized coordinates give the same twists (to the rounding of
// the pixel conversion), and reset() starts the run again from rest.
TEST(ReachTask, PixelAndNormalizedInputsAgree)
{
  const std::vector<vpPoint> pts = equilateral();
  const vpHomogeneousMatrix cdMo = pointOnAxis(pts);
  hvs::ReachTask a = configured(pts, cdMo), b = configured(pts, cdMo);
  vpHomogeneousMatrix cMo = nearby(cdMo);
  for (unsigned int it = 0; it < 200; ++it) {
    std::vector<vpImagePoint> cogs(3);
    std::vector<vpFeaturePoint> fp(3);
    for (std::size_t i = 0; i < 3; ++i) {
      vpPoint q = pts[i];
      q.track(cMo);
      fp[i].set_x(q.get_x());
      fp[i].set_y(q.get_y());
      vpMeterPixelConversion::convertPoint(kCam, q.get_x(), q.get_y(), cogs[i]);
    }
    const vpColVector va = a.computeControlLaw(cogs), vb = b.computeControlLaw(fp);
    for (unsigned int k = 0; k < 6; ++k)
      ASSERT_NEAR(va[k], vb[k], 1e-9) << "iteration " << it << ", component " << k;
    cMo = vpExponentialMap::direct(va, 0.04).inverse() * cMo;
  }
  EXPECT_NE(a.getStage(), hvs::ReachStage::Rest);
  a.reset();
  EXPECT_EQ(a.getStage(), hvs::ReachStage::Rest);
  EXPECT_EQ(a.getFrames(), 0U);
  EXPECT_FALSE(a.hasPoseEstimate());
}

// A target of a million points (issue 30): refused at once, naming the bound, before the N^2 / 2 pairs are checked;
// the bound itself is a target. The pose filter has the same bound.
TEST(ReachTask, ATargetOfMorePointsThanItsBoundIsRefused)
{
  using hvs_test::exceptionMessage;
  std::vector<vpPoint> pts;
  for (int i = 0; i < 1000; ++i) // on a helix: no two coincide, the first three are not collinear
    pts.emplace_back(0.1 * std::cos(0.1 * i), 0.1 * std::sin(0.1 * i), 0.001 * i);
  hvs::ReachTask t(knownCamera());
  t.setTarget(pts);
  EXPECT_NO_THROW(hvs::ThreePointPoseEstimator(pts, {}));
  pts.resize(1000000, vpPoint(0.5, 0.5, 0.5));
  EXPECT_EQ(exceptionMessage([&] { t.setTarget(pts); }),
            "hvs::ReachTask::setTarget: at most 1000 points (the work of one frame), got 1000000");
  EXPECT_EQ(
      exceptionMessage([&] { hvs::ThreePointPoseEstimator(pts, {}); }),
      "hvs::ThreePointPoseEstimator::ThreePointPoseEstimator: at most 1000 target points (the work of one frame), "
      "got 1000000");
}

// Every broken contract throws hvs::Exception whose message names the value.
TEST(ReachTask, BadInputNamesTheValue)
{
  using hvs_test::exceptionMessage;
  const std::vector<vpPoint> pts = equilateral();
  const vpHomogeneousMatrix cdMo = pointOnAxis(pts);
  hvs::ReachTask t(knownCamera());
  EXPECT_EQ(exceptionMessage([&] {
              t.setTarget({vpPoint(0, 0, 0), vpPoint(0.1, 0, 0)});
            }),
            "hvs::ReachTask::setTarget: needs at least 3 points, got 2");
  EXPECT_EQ(exceptionMessage([&] {
              t.setTarget({vpPoint(0, 0, 0), vpPoint(0.1, NAN, 0), vpPoint(0, 0.1, 0)});
            }),
            "hvs::ReachTask::setTarget: point 2: coordinate Y is not finite, got nan");
  EXPECT_EQ(exceptionMessage([&] {
              t.setTarget({vpPoint(0, 0, 0), vpPoint(0.1, 0, 0), vpPoint(0.2, 0, 0)});
            }),
            "hvs::ReachTask::setTarget: points 1, 2 and 3 are collinear (twice their triangle's area 0 m^2, extent "
            "0.2 m): their danger cylinder is undefined");
  EXPECT_EQ(exceptionMessage([&] {
              t.setTarget({vpPoint(0, 0, 0), vpPoint(0.1, 0, 0), vpPoint(0, 0.1, 0), vpPoint(0.1, 0, 0)});
            }),
            "hvs::ReachTask::setTarget: points 2 and 4 coincide (distance 0 m)");
  EXPECT_EQ(exceptionMessage([&] { t.setImageNoise(0.0); }),
            "hvs::ReachTask::setImageNoise: the noise must be a finite number > 0 (px), got 0");
  EXPECT_EQ(exceptionMessage([&] { t.setImageNoise(-0.1); }),
            "hvs::ReachTask::setImageNoise: the noise must be a finite number > 0 (px), got -0.1");
  EXPECT_EQ(exceptionMessage([&] { t.setSamplingTime(0.0); }),
            "hvs::ReachTask::setSamplingTime: the sampling time must be a finite number > 0 (s), got 0");
  EXPECT_EQ(exceptionMessage([&] { t.setSamplingTime(-0.04); }),
            "hvs::ReachTask::setSamplingTime: the sampling time must be a finite number > 0 (s), got -0.04");
  EXPECT_EQ(exceptionMessage([&] { t.setCameraParameters(vpCameraParameters(-800, 800, 320, 240)); }),
            "hvs::ReachTask::setCameraParameters: px and py must be finite and > 0, u0 and v0 finite, got px -800, py "
            "800, u0 320, v0 240");
  hvs::ReachParams bad;
  bad.dwell_min = 10;
  bad.process_noise_r = -1.0;
  EXPECT_EQ(exceptionMessage([&] { t.setParams(bad); }),
            "hvs::ReachTask::setParams: process_noise_r must be a finite number >= 0, got -1");
  bad = {};
  bad.dwell_max = 5;
  EXPECT_EQ(exceptionMessage([&] { t.setParams(bad); }),
            "hvs::ReachTask::setParams: dwell_max must be >= dwell_min, got 5 < 25");
  bad = {};
  bad.sigmas = 0.0;
  EXPECT_EQ(exceptionMessage([&] { t.setParams(bad); }),
            "hvs::ReachTask::setParams: sigmas must be finite and > 0, got 0");
  bad = {};
  bad.goal_frames = 0;
  EXPECT_EQ(exceptionMessage([&] { t.setParams(bad); }), "hvs::ReachTask::setParams: goal_frames must be >= 1, got 0");
  bad = {};
  bad.odometry_error = NAN;
  EXPECT_EQ(exceptionMessage([&] { t.setParams(bad); }),
            "hvs::ReachTask::setParams: odometry_error must be a finite number >= 0, got nan");

  // computeControlLaw before the target, the camera or the goal.
  const std::vector<vpImagePoint> cogs(3, vpImagePoint(240, 320));
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(cogs); }),
            "hvs::ReachTask::computeControlLaw: no camera parameters: call setCameraParameters() first");
  t.setCameraParameters(kCam);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(cogs); }),
            "hvs::ReachTask::computeControlLaw: no target: call setTarget() first");
  t.setTarget(pts);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(cogs); }),
            "hvs::ReachTask::computeControlLaw: no desired pose: call setDesiredPose() (or teachDesiredPose()) first");
  EXPECT_EQ(exceptionMessage([&] { t.getWaypoint(); }),
            "hvs::ReachTask::getWaypoint: no desired pose: call setDesiredPose() first");
  t.setDesiredPose(cdMo);
  EXPECT_EQ(exceptionMessage([&] { t.getPoseEstimate(); }),
            "hvs::ReachTask::getPoseEstimate: no estimate yet: the filter starts after 25 frames at rest, 0 so far");

  // The measurements: their number and finiteness.
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(std::vector<vpImagePoint>(2, vpImagePoint(240, 320))); }),
            "hvs::ReachTask::computeControlLaw: expected 3 points (one per target point), got 2");
  std::vector<vpImagePoint> nan_cogs = cogs;
  nan_cogs[1].set_u(NAN);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(nan_cogs); }),
            "hvs::ReachTask::computeControlLaw: centroid 2 is not finite, got (nan, 240) px");
  std::vector<vpFeaturePoint> inf_points(3);
  inf_points[2].set_y(INFINITY);
  EXPECT_EQ(exceptionMessage([&] { t.computeControlLaw(inf_points); }),
            "hvs::ReachTask::computeControlLaw: point 3 is not finite, got (0, inf)");

  // A goal with the target behind the camera, and settings changed while under way.
  hvs::ReachTask behind = configured(pts, vpHomogeneousMatrix(0, 0, -0.5, 0, 0, 0));
  EXPECT_EQ(exceptionMessage([&] { behind.computeControlLaw(cogs); }),
            "hvs::ReachTask::computeControlLaw: target point 1 is behind the camera at the desired pose (Z = -0.5 m)");
  t.computeControlLaw(cogs);
  EXPECT_EQ(exceptionMessage([&] { t.setImageNoise(0.2); }),
            "hvs::ReachTask::setImageNoise: the task is under way (frames so far: 1); call reset() first");
  EXPECT_EQ(exceptionMessage([&] { t.setVelocityLimits(vpColVector(6, 0.0)); }),
            "hvs::ReachTask::setVelocityLimits: the task is under way (frames so far: 1); call reset() first");
  t.reset();
  EXPECT_EQ(exceptionMessage([&] { t.setVelocityLimits(vpColVector(5, 1.0)); }),
            "hvs::ReachTask::setVelocityLimits: expected 6 limits, got 5");
}

// Teaching by showing in the user's loop (teachDesiredPose()): the camera stands at the paper's singular goal, the
// task rests there, goes to its waypoint, dwells and comes back. Noise-free frames and a camera that executes the
// twists exactly: the learnt goal equals cdMo to 1e-6 mm (its null twist learnt at the waypoint and carried back by
// the exact odometry); saved and loaded, it is the same to the last bit; reset() then reaches it from the paper's
// initial pose.
TEST(ReachTask, ATaughtGoalNoiseFreeWithPerfectOdometryIsTheDesiredPose)
{
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0);
  ASSERT_EQ(rankAt(pts, cdMo), 5U);
  hvs::ReachTask task(knownCamera());
  task.setTarget(pts);
  task.setCameraParameters(kCam);
  task.setImageNoise(0.1);
  // A rough guess, 17 mm and 3.7 deg off: the prior that picks among the image's P3P roots (taught_goal.h).
  task.teachDesiredPose(vpHomogeneousMatrix(0.01, -0.01, 0.01, vpMath::rad(3), vpMath::rad(-2), vpMath::rad(1)) * cdMo);
  EXPECT_TRUE(task.isTeaching());
  EXPECT_EQ(hvs_test::exceptionMessage([&] { task.getDesiredPose(); }),
            "hvs::ReachTask::getDesiredPose: the goal is not learnt yet (stage rest)");
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setPosition(cdMo.inverse());
  std::vector<hvs::ReachStage> seen;
  for (unsigned int it = 0; it < 20000 && task.getStage() != hvs::ReachStage::Taught; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse();
    const std::vector<vpFeaturePoint> fp = projected(pts, cMo);
    robot.setVelocity(vpRobot::CAMERA_FRAME, task.computeControlLaw(fp));
    if (seen.empty() || seen.back() != task.getStage())
      seen.push_back(task.getStage());
  }
  const std::vector<hvs::ReachStage> order = {hvs::ReachStage::Rest, hvs::ReachStage::ToWaypoint,
                                              hvs::ReachStage::Dwell, hvs::ReachStage::ToGoal, hvs::ReachStage::Taught};
  ASSERT_EQ(seen, order);
  const hvs::TaughtGoal g = task.getTaughtGoal();
  const vpHomogeneousMatrix d = g.cdMo * cdMo.inverse();
  const vpColVector e = vpExponentialMap::inverse(d, 1.0);
  const double t_mm = 1e3 * d.getTranslationVector().frobeniusNorm();
  const double r_deg = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
  std::cout << "taught in " << task.getFrames() << " frames: " << t_mm << " mm, " << r_deg << " deg from cdMo\n";
  EXPECT_LT(t_mm, 1e-6);
  EXPECT_LT(r_deg, 1e-7);
  EXPECT_EQ(g.frames, task.getParams().teach_frames);
  const hvs::PoseSigma s = hvs::poseSigma(g.covariance); // what it claims: within the teaching's margin
  EXPECT_LE(3.0 * s.t_mm, 0.5);
  EXPECT_LE(3.0 * s.r_deg, 0.05);

  const std::string path = ::testing::TempDir() + "taught-goal.json";
  hvs::saveTaughtGoal(path, g);
  const hvs::TaughtGoal back = hvs::loadTaughtGoal(path);
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(back.cdMo[i][j], g.cdMo[i][j]);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_EQ(back.covariance[i][j], g.covariance[i][j]);
  EXPECT_EQ(back.frames, g.frames);

  task.reset(); // now a run to the learnt goal
  EXPECT_FALSE(task.isTeaching());
  const LoopEnd end = runLoop(task, pts, nearby(cdMo), cdMo, 3000);
  EXPECT_EQ(end.stage, hvs::ReachStage::Reached);
  EXPECT_LT(end.t_mm, 1e-3);
  EXPECT_LT(end.r_deg, 1e-4);
}

// A taught goal's file: what is wrong in it is named, with the path and the key; nothing is written half.
TEST(ReachTask, ATaughtGoalFileNamesWhatIsWrong)
{
  const std::string dir = ::testing::TempDir();
  const auto write = [&](const std::string &name, const std::string &text) {
    const std::string path = dir + name;
    std::FILE *f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  };
  using hvs_test::exceptionMessage;
  const std::string missing = dir + "no-such-goal.json";
  EXPECT_EQ(exceptionMessage([&] { hvs::loadTaughtGoal(missing); }),
            "hvs::loadTaughtGoal: " + missing + ": cannot read the taught goal");
  const std::string no_cov =
      write("no-cov.json", "{\"cdMo\": {\"type_id\": \"opencv-matrix\", \"rows\": 4, \"cols\": 4, \"dt\": \"d\", "
                           "\"data\": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1]}}");
  EXPECT_EQ(exceptionMessage([&] { hvs::loadTaughtGoal(no_cov); }),
            "hvs::loadTaughtGoal: " + no_cov + ": key 'covariance' is missing");
  const std::string skew =
      write("skew.json", "{\"cdMo\": {\"type_id\": \"opencv-matrix\", \"rows\": 4, \"cols\": 4, \"dt\": \"d\", "
                         "\"data\": [1, 0.1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1]}}");
  EXPECT_EQ(exceptionMessage([&] {
              hvs::loadTaughtGoal(skew);
            }).rfind("hvs::loadTaughtGoal: " + skew + ": key 'cdMo' is not a rigid transformation", 0),
            0U);
  hvs::TaughtGoal g;
  g.cdMo = vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0);
  EXPECT_EQ(exceptionMessage([&] { hvs::saveTaughtGoal(dir + "no-such-folder/goal.json", g); }),
            "hvs::saveTaughtGoal: " + dir +
                "no-such-folder/goal.json: cannot create a temporary file in its folder (No such file or directory)");
}

namespace {

// The paper's target, goal and camera, told `sigma_px`, in a 640 x 480 image; `radii` its dots' (empty: points).
hvs::ReachTask paperTask(double sigma_px, const std::vector<double> &radii = {},
                         const hvs::ReachParams &p = knownCamera())
{
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  hvs::ReachTask task(p);
  if (radii.empty())
    task.setTarget(pts);
  else
    task.setTarget(pts, radii);
  task.setCameraParameters(kCam);
  task.setImageSize(640, 480);
  task.setImageNoise(sigma_px);
  task.setDesiredPose(vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0));
  return task;
}

vpColVector opticalCentre(const vpHomogeneousMatrix &cMo)
{
  return -1.0 * (cMo.getRotationMatrix().t() * vpColVector(cMo.getTranslationVector()));
}

} // namespace

// The planned path, checked by ViSP's own projection at 200 poses from the goal to the waypoint (the optical centre on
// the straight segment, the goal's rotation): every point at least the margin (20 px) inside the 640 x 480 image, and
// each dot of radius 3.75 mm at most max_dot_px (60 px) across, its size measured as the largest distance between the
// projections of 360 points of its rim. The planner's own numbers (printed) agree with these measurements.
TEST(WaypointPlan, EveryDotStaysInsideTheImageAndSmallEnoughAlongThePlannedPath)
{
  for (const double sigma : {0.1, 0.5}) {
    for (const bool discs : {false, true}) {
      const double r = 0.00375;
      const hvs::ReachTask task = paperTask(sigma, discs ? std::vector<double>(3, r) : std::vector<double>{});
      const hvs::WaypointPlan w = task.getWaypointPlan();
      ASSERT_TRUE(w.feasible);
      EXPECT_EQ(task.getWaypoint(), w.cwMo);
      std::cout << sigma << " px, " << (discs ? "discs" : "points") << ": fraction " << w.fraction << ", depth "
                << w.depth << " m, dwell " << w.dwell_frames << " frames, " << w.time_s << " s, peak error "
                << w.peak_image_error_px << " px, largest dot " << w.largest_dot_px << " px (" << w.feasible_count
                << " of " << w.candidates << " candidates feasible)\n";
      const vpHomogeneousMatrix cdMo = task.getDesiredPose();
      const vpColVector c0 = opticalCentre(cdMo), c1 = opticalCentre(w.cwMo);
      double largest = 0.0, nearest_border = 1e9;
      for (int s = 0; s <= 200; ++s) {
        const vpColVector c = c0 + (s / 200.0) * (c1 - c0);
        const vpRotationMatrix R = cdMo.getRotationMatrix();
        const vpColVector t = -1.0 * (vpMatrix(R) * c);
        const vpHomogeneousMatrix cMo(vpTranslationVector(t[0], t[1], t[2]), R);
        for (const vpPoint &p0 : {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)}) {
          std::vector<vpImagePoint> rim;
          for (int k = 0; k < (discs ? 360 : 1); ++k) {
            const double a = vpMath::rad(k);
            vpPoint q(p0.get_oX() + (discs ? r * std::cos(a) : 0.0), p0.get_oY() + (discs ? r * std::sin(a) : 0.0), 0);
            q.track(cMo);
            ASSERT_GT(q.get_Z(), 0.0);
            vpImagePoint ip;
            vpMeterPixelConversion::convertPoint(kCam, q.get_x(), q.get_y(), ip);
            nearest_border = std::min({nearest_border, ip.get_u(), 639.0 - ip.get_u(), ip.get_v(), 479.0 - ip.get_v()});
            rim.push_back(ip);
          }
          for (const vpImagePoint &a : rim)
            for (const vpImagePoint &b : rim)
              largest = std::max(largest, vpImagePoint::distance(a, b));
        }
      }
      std::cout << "  measured: nearest border " << nearest_border << " px, largest dot " << largest << " px\n";
      EXPECT_GE(nearest_border, 20.0 - 1e-9);
      if (discs) {
        EXPECT_LE(largest, 60.0 + 1e-6);
        EXPECT_NEAR(largest, w.largest_dot_px, 0.01 * largest);
      }
    }
  }
}

// More noise asks more frames, so the plan goes nearer the target, where a frame tells more: at 0.5 px the waypoint is
// nearer the plane than at 0.1 px, and its predicted dwell (equation (1) of waypoint_plan.h) is what the task dwells
// there, a little more since the frames of the way are not counted (measured in the loop below, printed).
TEST(WaypointPlan, MoreNoiseGoesNearerAndThePredictedDwellBoundsTheTasks)
{
  const hvs::WaypointPlan a = paperTask(0.1).getWaypointPlan(), b = paperTask(0.5).getWaypointPlan();
  EXPECT_LT(b.depth, a.depth);
  EXPECT_GT(b.dwell_frames, a.dwell_frames);
  // The task's own dwell there, with exact images and the filter told 0.5 px (what it knows is the same).
  hvs::ReachTask task = paperTask(0.5);
  vpHomogeneousMatrix cMo = nearby(task.getDesiredPose());
  for (unsigned int it = 0; it < 5000 && task.getStage() != hvs::ReachStage::ToGoal; ++it)
    cMo =
        vpExponentialMap::direct(
            task.computeControlLaw(projected({vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)}, cMo)), 0.04)
            .inverse() *
        cMo;
  std::cout << "planned dwell " << b.dwell_frames << " frames at 0.5 px, the task dwelt " << task.getDwellFrames()
            << "\n";
  ASSERT_EQ(task.getStage(), hvs::ReachStage::ToGoal);
  EXPECT_LE(task.getDwellFrames(), b.dwell_frames);
  EXPECT_GE(task.getDwellFrames(), b.dwell_frames / 2);
}

// The workspace bounds the waypoint: with the optical centre kept 0.2 m or more from the target plane (object z at
// most -0.2 m here), the plan stays there and asks a longer dwell; a workspace that holds no candidate leaves no plan,
// and the task takes the user's waypoint (waypoint_fraction, waypoint_depth).
TEST(WaypointPlan, TheWorkspaceBoundsTheWaypoint)
{
  hvs::ReachParams p = knownCamera();
  const hvs::WaypointPlan free = paperTask(0.5, {}, p).getWaypointPlan();
  p.workspace_max[2] = -0.2;
  const hvs::WaypointPlan bounded = paperTask(0.5, {}, p).getWaypointPlan();
  ASSERT_TRUE(bounded.feasible);
  EXPECT_LE(opticalCentre(bounded.cwMo)[2], -0.2);
  EXPECT_GT(opticalCentre(free.cwMo)[2], -0.2); // the bound mattered
  EXPECT_GT(bounded.dwell_frames, free.dwell_frames);
  p.workspace_min[0] = 1.0;
  p.workspace_max[0] = 2.0;
  const hvs::ReachTask none = paperTask(0.5, {}, p);
  EXPECT_FALSE(none.getWaypointPlan().feasible);
  EXPECT_EQ(none.getWaypoint(),
            hvs::waypointPose(none.getDesiredPose(), {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)},
                              p.waypoint_fraction, p.waypoint_depth));
}

// The planned waypoint under noise: 0.5 px of Gaussian noise on every coordinate (seeded), an exact robot, the task
// reports the goal reached, and its own 3 sigma covers the true final error, within the tolerance.
TEST(ReachTask, APlannedWaypointReachesTheGoalWithinItsOwnThreeSigma)
{
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  hvs::ReachTask task = paperTask(0.5);
  const vpHomogeneousMatrix cdMo = task.getDesiredPose();
  vpHomogeneousMatrix cMo = nearby(cdMo);
  std::mt19937_64 rng(2929);
  std::normal_distribution<double> noise(0.0, 0.5 / 800.0);
  unsigned int it = 0;
  for (; it < 5000 && task.getStage() != hvs::ReachStage::Reached; ++it) {
    std::vector<vpFeaturePoint> fp = projected(pts, cMo);
    for (vpFeaturePoint &f : fp) {
      f.set_x(f.get_x() + noise(rng));
      f.set_y(f.get_y() + noise(rng));
    }
    cMo = vpExponentialMap::direct(task.computeControlLaw(fp), 0.04).inverse() * cMo;
  }
  ASSERT_EQ(task.getStage(), hvs::ReachStage::Reached);
  const vpColVector e = vpExponentialMap::inverse(cMo * cdMo.inverse(), 1.0);
  const double t_mm = 1e3 * e.extract(0, 3).frobeniusNorm(), r_deg = vpMath::deg(e.extract(3, 3).frobeniusNorm());
  const hvs::PoseSigma s = task.getPredictedError();
  std::cout << "reached after " << it << " frames (" << 0.04 * it << " s): " << t_mm << " mm, " << r_deg
            << " deg; 3 sigma " << 3 * s.t_mm << " mm, " << 3 * s.r_deg << " deg\n";
  EXPECT_LE(t_mm, 3 * s.t_mm);
  EXPECT_LE(r_deg, 3 * s.r_deg);
  EXPECT_LE(t_mm, 1.0);
  EXPECT_LE(r_deg, 0.1);
}

// setTarget(points, radii) and setImageSize() name what is wrong; the radii belong to the target they came with.
TEST(ReachTask, BadRadiiAndImageSizeAreNamed)
{
  using hvs_test::exceptionMessage;
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  hvs::ReachTask t(knownCamera());
  EXPECT_EQ(exceptionMessage([&] {
              t.setTarget(pts, {0.004, 0.004});
            }),
            "hvs::ReachTask::setTarget: expected 3 radii (one per point), got 2");
  EXPECT_EQ(exceptionMessage([&] {
              t.setTarget(pts, {0.004, NAN, 0.004});
            }),
            "hvs::ReachTask::setTarget: radius 2 must be a finite number >= 0 (m), got nan");
  EXPECT_EQ(exceptionMessage([&] { t.setImageSize(0, 480); }),
            "hvs::ReachTask::setImageSize: the image size must be at least 1 x 1 px, got 0 x 480");
  t.setTarget(pts, {0.004, 0.004, 0.004});
  EXPECT_EQ(t.getTargetRadii(), std::vector<double>(3, 0.004));
  t.setTarget(pts); // points again: no radii
  EXPECT_TRUE(t.getTargetRadii().empty());
}
