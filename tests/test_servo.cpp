// hvs::Servo against ViSP 3.5's vpServo itself, on ViSP's tutorial-ibvs-4pts scene: both tasks read the same
// vpFeaturePoints at every iteration, the simulated camera moves with vpServo's twist, and hvs::Servo must give
// vpServo's twist (to 1e-12 relative), error (bit for bit), rank and singular values. Then the second-order laws
// on the same scene, the Hessians the servo hands to them, and every error path with its message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/point_features.h>
#include <halleyvs/servo.h>
#include "exception_message.h"

namespace {

constexpr unsigned int kIterations = 150; // the tutorial's
constexpr double kPeriod = 0.040;         // the tutorial's sampling time (s)
constexpr double kTwistTol = 1e-12;       // relative, |v - v_ref| <= kTwistTol |v_ref|

// ViSP's tutorial-ibvs-4pts scene: four points at +-0.1 m, the desired and initial poses, the simulated camera.
struct TutorialScene {
  vpPoint point[4];
  vpFeaturePoint p[4], pd[4];
  vpSimulatorCamera robot;
  vpHomogeneousMatrix wMo;

  TutorialScene()
  {
    const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
    const vpHomogeneousMatrix cMo(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));
    point[0].setWorldCoordinates(-0.1, -0.1, 0);
    point[1].setWorldCoordinates(0.1, -0.1, 0);
    point[2].setWorldCoordinates(0.1, 0.1, 0);
    point[3].setWorldCoordinates(-0.1, 0.1, 0);
    for (unsigned int i = 0; i < 4; ++i) {
      point[i].track(cdMo);
      vpFeatureBuilder::create(pd[i], point[i]);
      point[i].track(cMo);
      vpFeatureBuilder::create(p[i], point[i]);
    }
    robot.setSamplingTime(kPeriod);
    wMo = robot.getPosition() * cMo;
  }

  vpHomogeneousMatrix cMo() const { return robot.getPosition().inverse() * wMo; }

  // The tutorial's loop body before computeControlLaw(): the current features at the current pose.
  void update()
  {
    const vpHomogeneousMatrix c = cMo();
    for (unsigned int i = 0; i < 4; ++i) {
      point[i].track(c);
      vpFeatureBuilder::create(p[i], point[i]);
    }
  }
};

double relativeDifference(const vpColVector &a, const vpColVector &ref)
{
  const double d = (a - ref).frobeniusNorm();
  return d == 0.0 ? 0.0 : d / ref.frobeniusNorm();
}

// One case of the lockstep comparison: the same settings given to vpServo and to hvs::Servo.
struct Case {
  const char *name;
  vpServo::vpServoIteractionMatrixType type;
  vpServo::vpServoInversionType inversion;
  bool adaptive;    // vpAdaptiveGain(4, 0.4, 30), else setLambda(0.5)
  bool sequencing;  // computeControlLaw(t), t = (iteration mod 100) * period (restarts at 0 at iteration 100)
  bool select_x;    // the first point contributes x only (vpFeaturePoint::selectX())
  double threshold; // setPseudoInverseThreshold(threshold) on both, 0: not called (vpServo's default)
  bool expect_drop; // the threshold makes the rank drop at some iteration
  double mu;        // setMu(mu) on both, 0: not called (vpServo's default 4)
};

void PrintTo(const Case &c, std::ostream *os)
{
  *os << c.name;
}

template <class Task> void configure(Task &task, TutorialScene &scene, const Case &c)
{
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(c.type, c.inversion);
  if (c.adaptive)
    task.setLambda(vpAdaptiveGain(4, 0.4, 30));
  else
    task.setLambda(0.5);
  if (c.threshold > 0)
    task.setPseudoInverseThreshold(c.threshold);
  if (c.mu > 0)
    task.setMu(c.mu);
  for (unsigned int i = 0; i < 4; ++i)
    task.addFeature(scene.p[i], scene.pd[i], (c.select_x && i == 0) ? vpFeaturePoint::selectX() : 0xffffu);
}

class AgainstVpServo : public ::testing::TestWithParam<Case>
{
};

TEST_P(AgainstVpServo, SameTwistErrorAndRankAtEveryIteration)
{
  const Case &c = GetParam();
  TutorialScene scene;
  vpServo ref;
  hvs::Servo servo;
  configure(ref, scene, c);
  configure(servo, scene, c);

  double worst = 0.0, e0 = 0.0, e_end = 0.0;
  bool dropped = false;
  for (unsigned int it = 0; it < kIterations; ++it) {
    scene.update();
    const double t = (it % 100) * kPeriod;
    const vpColVector v_ref = c.sequencing ? ref.computeControlLaw(t) : ref.computeControlLaw();
    const vpColVector v = c.sequencing ? servo.computeControlLaw(t) : servo.computeControlLaw();
    ASSERT_EQ(v.getRows(), 6u);
    const double d = relativeDifference(v, v_ref);
    worst = std::max(worst, d);
    ASSERT_LE(d, kTwistTol) << "iteration " << it << ": hvs " << v.t() << " vpServo " << v_ref.t();
    const vpColVector e = servo.getError(), e_ref = ref.getError();
    ASSERT_EQ(e.getRows(), e_ref.getRows()) << "iteration " << it;
    for (unsigned int i = 0; i < e.getRows(); ++i)
      ASSERT_EQ(e[i], e_ref[i]) << "iteration " << it << ", e[" << i << "]";
    ASSERT_EQ(servo.getTaskRank(), ref.getTaskRank()) << "iteration " << it;
    dropped = dropped || ref.getTaskRank() < 6;
    if (c.inversion == vpServo::PSEUDO_INVERSE) { // vpServo updates them with its pseudo-inverse only
      ASSERT_LE(relativeDifference(servo.getTaskSingularValues(), ref.getTaskSingularValues()), kTwistTol)
          << "iteration " << it;
    }
    if (it == 0)
      e0 = e_ref.frobeniusNorm();
    e_end = e_ref.frobeniusNorm();
    scene.robot.setVelocity(vpRobot::CAMERA_FRAME, v_ref);
  }
  ref.kill();
  EXPECT_EQ(servo.getPseudoInverseThreshold(), ref.getPseudoInverseThreshold());
  EXPECT_EQ(dropped, c.expect_drop) << "the case does not test what it says";
  // The scene really moved towards the goal: the comparison was made along a servo, not at rest (the slowest
  // cases, G and the dropped rank, end at half the initial error).
  EXPECT_LT(e_end, 0.75 * e0);
  std::cout << "[ servo    ] " << c.name << ": largest relative twist difference " << worst << ", |e| " << e0 << " -> "
            << e_end << std::endl;
}

const Case kCases[] = {
    {"C", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, false, false, false, 0, false, 0},
    {"D", vpServo::DESIRED, vpServo::PSEUDO_INVERSE, false, false, false, 0, false, 0},
    {"M", vpServo::MEAN, vpServo::PSEUDO_INVERSE, false, false, false, 0, false, 0},
    {"C_adaptive", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, true, false, false, 0, false, 0},
    {"D_adaptive", vpServo::DESIRED, vpServo::PSEUDO_INVERSE, true, false, false, 0, false, 0},
    {"M_adaptive", vpServo::MEAN, vpServo::PSEUDO_INVERSE, true, false, false, 0, false, 0},
    {"C_sequencing", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, false, true, false, 0, false, 0},
    {"D_sequencing", vpServo::DESIRED, vpServo::PSEUDO_INVERSE, false, true, false, 0, false, 0},
    {"M_sequencing", vpServo::MEAN, vpServo::PSEUDO_INVERSE, false, true, false, 0, false, 0},
    {"C_adaptive_sequencing", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, true, true, false, 0, false, 0},
    {"C_sequencing_mu1", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, false, true, false, 0, false, 1.0},
    {"C_selectX", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, false, false, true, 0, false, 0},
    {"D_selectX", vpServo::DESIRED, vpServo::PSEUDO_INVERSE, false, false, true, 0, false, 0},
    {"M_selectX_adaptive_sequencing", vpServo::MEAN, vpServo::PSEUDO_INVERSE, true, true, true, 0, false, 0},
    {"C_transpose_is_G", vpServo::CURRENT, vpServo::TRANSPOSE, false, false, false, 0, false, 0},
    {"C_threshold_drops_rank", vpServo::CURRENT, vpServo::PSEUDO_INVERSE, false, false, false, 0.3, true, 0},
};

INSTANTIATE_TEST_SUITE_P(TutorialIbvs4pts, AgainstVpServo, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case> &info) { return std::string(info.param.name); });

// Nothing set but the servo type: vpServo's defaults (DESIRED, its default vpAdaptiveGain, threshold 1e-6).
TEST(Servo, DefaultsAreVpServos)
{
  TutorialScene scene;
  vpServo ref;
  hvs::Servo servo;
  ref.setServo(vpServo::EYEINHAND_CAMERA);
  servo.setServo(vpServo::EYEINHAND_CAMERA);
  for (unsigned int i = 0; i < 4; ++i) {
    ref.addFeature(scene.p[i], scene.pd[i]);
    servo.addFeature(scene.p[i], scene.pd[i]);
  }
  EXPECT_EQ(servo.getLaw(), "D");
  EXPECT_EQ(servo.getPseudoInverseThreshold(), ref.getPseudoInverseThreshold());
  for (unsigned int it = 0; it < kIterations; ++it) {
    scene.update();
    const vpColVector v_ref = ref.computeControlLaw();
    const vpColVector v = servo.computeControlLaw();
    ASSERT_LE(relativeDifference(v, v_ref), kTwistTol) << "iteration " << it;
    ASSERT_EQ(servo.getTaskRank(), ref.getTaskRank());
    scene.robot.setVelocity(vpRobot::CAMERA_FRAME, v_ref);
  }
  ref.kill();
}

// Whichever setting is called last decides: setLaw("C", params) then setLambda and setPseudoInverseThreshold
// override params.lambda and params.svd_threshold, and setInteractionMatrixType after setLaw overrides the law.
TEST(Servo, LastCallDecides)
{
  TutorialScene scene;
  scene.update();
  hvs::Servo a, b;
  for (hvs::Servo *s : {&a, &b}) {
    s->setServo(vpServo::EYEINHAND_CAMERA);
    for (unsigned int i = 0; i < 4; ++i)
      s->addFeature(scene.p[i], scene.pd[i]);
  }
  a.setInteractionMatrixType(vpServo::CURRENT);
  a.setLambda(0.7);
  a.setPseudoInverseThreshold(1e-5);
  hvs::LawParams params;
  params.lambda = 2.0;
  params.svd_threshold = 1e-3;
  b.setLaw("Ki", params);
  b.setInteractionMatrixType(vpServo::CURRENT);
  b.setLambda(0.7);
  b.setPseudoInverseThreshold(1e-5);
  EXPECT_EQ(b.getLaw(), "C");
  EXPECT_EQ(b.getPseudoInverseThreshold(), 1e-5);
  const vpColVector va = a.computeControlLaw(), vb = b.computeControlLaw();
  for (unsigned int i = 0; i < 6; ++i)
    EXPECT_EQ(va[i], vb[i]);

  // And the other way round: setLaw last sets the gain and the threshold from its params.
  a.setLaw("C", params);
  EXPECT_EQ(a.getPseudoInverseThreshold(), 1e-3);
  const vpColVector vc = a.computeControlLaw();
  for (unsigned int i = 0; i < 6; ++i)
    EXPECT_NEAR(vc[i], va[i] * 2.0 / 0.7, 1e-14 * std::fabs(va[i] * 2.0 / 0.7));
}

// The laws hvs::Servo runs get the Hessians of the selected rows: the servo's twist is the law's own on a state
// stacked by hand from the analytic Hessians (point 0 x only, point 1 y only, points 2 and 3 both).
TEST(Servo, PointHessiansHonourSelect)
{
  TutorialScene scene;
  scene.update();
  const unsigned int select[4] = {vpFeaturePoint::selectX(), vpFeaturePoint::selectY(), 0xffffu, 0xffffu};
  for (const char *law : {"K", "Ks", "Ki", "N", "KDLS", "KiDLS"}) {
    hvs::Servo servo;
    servo.setServo(vpServo::EYEINHAND_CAMERA);
    for (unsigned int i = 0; i < 4; ++i)
      servo.addFeature(scene.p[i], scene.pd[i], select[i]);
    servo.setLaw(law);
    const vpColVector v = servo.computeControlLaw();

    hvs::ServoState state;
    for (unsigned int i = 0; i < 4; ++i) {
      const hvs::PointFeatures cur =
          hvs::stackPointFeatures({{scene.p[i].get_x(), scene.p[i].get_y(), scene.p[i].get_Z()}});
      const hvs::PointFeatures des =
          hvs::stackPointFeatures({{scene.pd[i].get_x(), scene.pd[i].get_y(), scene.pd[i].get_Z()}});
      for (unsigned int r = 0; r < 2; ++r) {
        if ((select[i] & (1u << r)) == 0)
          continue;
        state.s.stack(cur.s[r]);
        state.s_star.stack(des.s[r]);
        state.L.stack(cur.L.getRow(r));
        state.L_star.stack(des.L.getRow(r));
        state.H.push_back(cur.H[r]);
        state.H_star.push_back(des.H[r]);
      }
    }
    ASSERT_EQ(state.s.getRows(), 6u);
    const hvs::LawResult expected = hvs::makeLaw(law)->compute(state);
    EXPECT_LE(relativeDifference(v, expected.v), kTwistTol) << "law " << law;
    EXPECT_EQ(servo.getLastResult().rank, expected.rank) << "law " << law;
    // The Hessians matter here: the first-order law on the same state gives another twist.
    const hvs::LawResult first_order = hvs::makeLaw("C")->compute(state);
    EXPECT_GT(relativeDifference(v, first_order.v), 1e-6) << "law " << law;
  }
}

// K and Ki, given to the tutorial loop with one setLaw() line, bring the camera to the desired pose.
TEST(Servo, HalleyLawsConvergeOnTheTutorialScene)
{
  for (const char *law : {"K", "Ki"}) {
    TutorialScene scene;
    hvs::Servo servo;
    servo.setServo(vpServo::EYEINHAND_CAMERA);
    servo.setInteractionMatrixType(vpServo::CURRENT);
    servo.setLambda(0.5);
    for (unsigned int i = 0; i < 4; ++i)
      servo.addFeature(scene.p[i], scene.pd[i]);
    servo.setLaw(law);
    double e0 = 0, e = 0;
    const unsigned int iterations = 500; // 20 s, ten time constants of 1/lambda
    for (unsigned int it = 0; it < iterations; ++it) {
      scene.update();
      const vpColVector v = servo.computeControlLaw();
      e = servo.getError().frobeniusNorm();
      if (it == 0)
        e0 = e;
      ASSERT_EQ(servo.getTaskRank(), 6u) << law << " iteration " << it;
      scene.robot.setVelocity(vpRobot::CAMERA_FRAME, v);
    }
    const vpHomogeneousMatrix cdMc = vpHomogeneousMatrix(0, 0, 0.75, 0, 0, 0) * scene.cMo().inverse();
    const double t_mm = cdMc.getTranslationVector().frobeniusNorm() * 1000;
    const double r_deg = vpMath::deg(vpThetaUVector(cdMc.getRotationMatrix()).getTheta());
    std::cout << "[ servo    ] " << law << ": |e| " << e0 << " -> " << e << " after " << iterations
              << " iterations, pose error " << t_mm << " mm, " << r_deg << " deg" << std::endl;
    EXPECT_LT(e, 1e-3 * e0) << law;
    EXPECT_LT(t_mm, 0.1) << law;
    EXPECT_LT(r_deg, 0.01) << law;
  }
}

// A vpFeatureEllipse with an attached FeatureFunction: the servo differentiates it at the given poses; its twist is
// the law's own on s, L from vpFeatureEllipse::interaction() and H from differentiateFeatures() at those poses.
TEST(Servo, FeatureFunctionGivesTheHessiansOfOtherFeatures)
{
  vpCircle circle(0, 0, 1, 0, 0, 0, 0.1); // plane z = 0 of the object, centre at the origin, radius 0.1 m
  const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  const vpHomogeneousMatrix cMo(0.05, -0.03, 0.9, vpMath::rad(5), vpMath::rad(-4), vpMath::rad(10));
  vpFeatureEllipse s, s_star;
  circle.track(cdMo);
  vpFeatureBuilder::create(s_star, circle);
  circle.track(cMo);
  vpFeatureBuilder::create(s, circle);
  const hvs::FeatureFunction f = hvs::circleFeatures(circle);

  for (const char *law : {"Ki", "Ks"}) {
    hvs::Servo servo;
    servo.setServo(vpServo::EYEINHAND_CAMERA);
    servo.addFeature(s, s_star);
    servo.setFeatureFunction(s, f);
    servo.setCameraPose(cMo);
    servo.setDesiredCameraPose(cdMo);
    servo.setLaw(law);
    const vpColVector v = servo.computeControlLaw();

    hvs::ServoState state;
    state.s = s.error(s_star);
    state.s_star.resize(5, true);
    state.L = s.interaction();
    state.L_star = s_star.interaction();
    state.H = hvs::differentiateFeatures(f, cMo).H;
    state.H_star = hvs::differentiateFeatures(f, cdMo).H;
    const vpColVector expected = hvs::makeLaw(law)->compute(state).v;
    for (unsigned int i = 0; i < 6; ++i)
      EXPECT_EQ(v[i], expected[i]) << law << " v[" << i << "]";
  }
}

// D, C, M, G, DLS and LM need no Hessian: they run on features that have none (position-based servo features).
TEST(Servo, FirstOrderLawsRunOnAnyFeature)
{
  const vpHomogeneousMatrix cdMc(0.1, -0.05, 0.2, vpMath::rad(10), vpMath::rad(5), vpMath::rad(-20));
  vpFeatureTranslation t(vpFeatureTranslation::cdMc), t_star(vpFeatureTranslation::cdMc);
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc), tu_star(vpFeatureThetaU::cdRc);
  t.buildFrom(cdMc);
  tu.buildFrom(cdMc);
  vpServo ref;
  ref.setServo(vpServo::EYEINHAND_CAMERA);
  ref.setInteractionMatrixType(vpServo::CURRENT);
  ref.setLambda(1);
  ref.addFeature(t, t_star);
  ref.addFeature(tu, tu_star);
  const vpColVector v_ref = ref.computeControlLaw();
  ref.kill();
  for (const char *law : {"D", "C", "M", "G", "DLS", "LM"}) {
    hvs::Servo servo;
    servo.setServo(vpServo::EYEINHAND_CAMERA);
    servo.addFeature(t, t_star);
    servo.addFeature(tu, tu_star);
    hvs::LawParams params;
    params.lambda = 1;
    params.svd_threshold = 1e-6;
    servo.setLaw(law, params);
    const vpColVector v = servo.computeControlLaw();
    ASSERT_EQ(v.getRows(), 6u) << law;
    for (unsigned int i = 0; i < 6; ++i)
      EXPECT_TRUE(std::isfinite(v[i])) << law;
    if (std::string(law) == "C") {
      EXPECT_LE(relativeDifference(v, v_ref), kTwistTol);
    }
  }
}

TEST(Servo, PrintShowsTheLawTheGainAndTheError)
{
  TutorialScene scene;
  scene.update();
  hvs::Servo servo;
  servo.setServo(vpServo::EYEINHAND_CAMERA);
  servo.addFeature(scene.p[0], scene.pd[0]);
  servo.setLaw("Ki");
  std::ostringstream before;
  servo.print(vpServo::ERROR_VECTOR, before);
  EXPECT_NE(before.str().find("not yet computed"), std::string::npos) << before.str();
  servo.computeControlLaw();
  std::ostringstream os;
  servo.print(vpServo::CONTROLLER, os);
  servo.print(vpServo::GAIN, os);
  servo.print(vpServo::ERROR_VECTOR, os);
  EXPECT_NE(os.str().find("hvs law Ki"), std::string::npos) << os.str();
  EXPECT_NE(os.str().find("Gain : "), std::string::npos) << os.str();
  EXPECT_EQ(os.str().find("not yet computed"), std::string::npos) << os.str();
}

// ---------------------------------------------------------------------------------------------
// Error paths: hvs::Exception with a message that names the value.

TEST(ServoErrors, SettingsNameTheBadValue)
{
  hvs::Servo s;
  EXPECT_MESSAGE(s.setServo(vpServo::EYEINHAND_L_cVe_eJe),
                 "hvs::Servo::setServo: only vpServo::EYEINHAND_CAMERA (1) is supported, got servo type 2");
  EXPECT_MESSAGE(s.setServo(vpServo::NONE), "got servo type 0");
  EXPECT_MESSAGE(s.setInteractionMatrixType(vpServo::USER_DEFINED),
                 "only CURRENT, DESIRED and MEAN are supported, got interaction matrix type 3");
  EXPECT_MESSAGE(s.setInteractionMatrixType(vpServo::DESIRED, vpServo::TRANSPOSE),
                 "TRANSPOSE is supported with CURRENT only (law G), got DESIRED");
  EXPECT_MESSAGE(s.setInteractionMatrixType(vpServo::MEAN, vpServo::TRANSPOSE), "got MEAN");
  EXPECT_MESSAGE(s.setLaw("X"), "unknown law name 'X'; valid names are D, C, M, G, N, K, Ks, Ki");
  hvs::LawParams bad;
  bad.lambda1 = -1;
  EXPECT_MESSAGE(s.setLaw("Ki", bad), "hvs::Servo::setLaw: lambda1 must be finite and > 0, got lambda1 = -1");
  EXPECT_MESSAGE(s.setLambda(0.0), "hvs::Servo::setLambda: lambda must be finite and > 0, got 0");
  EXPECT_MESSAGE(s.setLambda(std::numeric_limits<double>::quiet_NaN()), "got nan");
  EXPECT_MESSAGE(s.setLambda(0.4, 4, 30), "gain_at_zero = 0.40000000000000002, gain_at_infinity = 4");
  EXPECT_MESSAGE(s.setLambda(4, 0.4, 0), "slope_at_zero = 0");
  EXPECT_MESSAGE(s.setMu(-1), "hvs::Servo::setMu: mu must be finite and >= 0, got -1");
  EXPECT_MESSAGE(s.setPseudoInverseThreshold(0), "the threshold must be finite and in (0, 1), got 0");
  EXPECT_MESSAGE(s.setPseudoInverseThreshold(1), "got 1");
  vpFeaturePoint p;
  EXPECT_MESSAGE(s.setFeatureFunction(p, hvs::FeatureFunction()), "(vpFeaturePoint) was not added with addFeature()");
  // None of the failed calls changed a setting.
  EXPECT_EQ(s.getLaw(), "D");
  EXPECT_EQ(s.getPseudoInverseThreshold(), 1e-6);
}

TEST(ServoErrors, ComputeNeedsAServoTypeAndFeatures)
{
  TutorialScene scene;
  scene.update();
  hvs::Servo s;
  s.addFeature(scene.p[0], scene.pd[0]);
  EXPECT_MESSAGE(s.computeControlLaw(), "no servo type: call setServo(vpServo::EYEINHAND_CAMERA) first");
  hvs::Servo empty;
  empty.setServo(vpServo::EYEINHAND_CAMERA);
  EXPECT_MESSAGE(empty.computeControlLaw(), "no feature: call addFeature() first");
  s.setServo(vpServo::EYEINHAND_CAMERA);
  EXPECT_MESSAGE(s.computeControlLaw(std::numeric_limits<double>::infinity()), "t must be finite, got inf");
  s.kill();
  EXPECT_MESSAGE(s.computeControlLaw(), "no feature");
}

TEST(ServoErrors, AGainThatIsNotPositiveThrowsAtTheIteration)
{
  TutorialScene scene;
  scene.update();
  hvs::Servo s;
  s.setServo(vpServo::EYEINHAND_CAMERA);
  s.addFeature(scene.p[0], scene.pd[0]);
  s.setLambda(vpAdaptiveGain(-1.0));
  EXPECT_MESSAGE(s.computeControlLaw(), "the gain lambda(|e1|_inf) must be finite and > 0, got -1");
}

// A law that reads Hessians, given a feature that has none, names the feature and the law; a throwing call changes
// nothing (the last error stays).
TEST(ServoErrors, MissingHessiansNameTheFeatureAndTheLaw)
{
  TutorialScene scene;
  scene.update();
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc), tu_star(vpFeatureThetaU::cdRc);
  tu.buildFrom(vpHomogeneousMatrix(0, 0, 0, 0.1, 0.2, 0.3));
  hvs::Servo s;
  s.setServo(vpServo::EYEINHAND_CAMERA);
  s.addFeature(scene.p[0], scene.pd[0]);
  s.addFeature(tu, tu_star);
  s.setInteractionMatrixType(vpServo::CURRENT);
  s.computeControlLaw(); // C needs no Hessian
  const vpColVector e = s.getError();
  ASSERT_EQ(e.getRows(), 5u);
  s.setLaw("Ki");
  EXPECT_MESSAGE(s.computeControlLaw(),
                 "hvs::Servo::computeControlLaw: law Ki reads the current Hessians, feature 1 (vpFeatureThetaU) has "
                 "none: attach a FeatureFunction with setFeatureFunction()");
  s.setLaw("Ks");
  EXPECT_MESSAGE(s.computeControlLaw(), "law Ks reads the desired Hessians, feature 1 (vpFeatureThetaU) has none");
  for (unsigned int i = 0; i < 5; ++i)
    EXPECT_EQ(s.getError()[i], e[i]);

  // Attached, but the poses were never given.
  s.setFeatureFunction(tu, [](const vpHomogeneousMatrix &cMo) {
    vpFeatureThetaU f(vpFeatureThetaU::cdRc);
    f.buildFrom(cMo);
    return f.get_s();
  });
  EXPECT_MESSAGE(s.computeControlLaw(),
                 "is differentiated at the desired pose, never given: call setDesiredCameraPose()");
  s.setLaw("K");
  EXPECT_MESSAGE(s.computeControlLaw(), "is differentiated at the current pose, never given: call setCameraPose()");
}

TEST(ServoErrors, AFeatureFunctionOfTheWrongSizeIsNamed)
{
  TutorialScene scene;
  scene.update();
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc), tu_star(vpFeatureThetaU::cdRc);
  hvs::Servo s;
  s.setServo(vpServo::EYEINHAND_CAMERA);
  s.addFeature(scene.p[0], scene.pd[0]);
  s.addFeature(scene.p[1], scene.pd[1]);
  s.addFeature(tu, tu_star);
  s.setFeatureFunction(tu, [](const vpHomogeneousMatrix &) { return vpColVector(2, 0.5); });
  s.setCameraPose(vpHomogeneousMatrix());
  s.setLaw("Ki");
  EXPECT_MESSAGE(s.computeControlLaw(),
                 "feature 2 (vpFeatureThetaU): its FeatureFunction gives 2 values, expected 3 (the dimension of the "
                 "feature)");
}

} // namespace
