// The Reach controller (reach.h): exact convergence without noise, its blindness to the truth (the true pose and
// the applied twist), repeatability; and makeController() (controllers.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/reach_task.h>
#include <halleyvs/simulation/simulation.h>
#include "exception_message.h"

namespace {

// Records the states the loop gives a controller and the twists it returns.
class Recording final : public hvs::Controller
{
public:
  explicit Recording(hvs::Controller &c) : c_(c) {}
  hvs::LawResult step(const hvs::ServoState &s) override
  {
    states.push_back(s);
    hvs::LawResult r = c_.step(s);
    twists.push_back(r.v);
    return r;
  }
  bool usesHessians() const override { return c_.usesHessians(); }
  std::string name() const override { return c_.name(); }
  std::optional<hvs::Stop> finished() const override { return c_.finished(); }
  std::optional<double> plannedImageError() const override { return c_.plannedImageError(); }
  std::vector<hvs::ServoState> states;
  std::vector<vpColVector> twists;

private:
  hvs::Controller &c_;
};

hvs::Scenario noiseFree()
{
  hvs::Scenario sc;
  sc.noise.sigma_px = 0.0;
  sc.depth = hvs::DepthMode::Pose;
  return sc;
}

} // namespace

// Noise-free, perfect odometry: Reach goes through its waypoint to the singular goal, and the run ends when the task
// reports it reached: the estimate held within a tenth of the tolerance for `hold` frames, so the camera is within
// 0.1 mm and 0.01 deg; its filter is exact there (within 1e-3 mm of the true pose).
TEST(Reach, NoiseFreeEndsAtTheGoal)
{
  const hvs::Scenario sc = noiseFree();
  hvs::ReachController reach(sc);
  vpHomogeneousMatrix last;
  const hvs::RunSummary m = hvs::runServo(sc, reach, {}, [&](const hvs::IterationRow &r) { last = r.cMo; });
  EXPECT_EQ(m.status, hvs::RunStatus::Converged) << m.reason;
  EXPECT_LT(m.iterations, sc.servo.iterations);
  EXPECT_NE(m.reason.find("the task reported the goal reached"), std::string::npos) << m.reason;
  EXPECT_LT(m.t_err_mm, 0.1);
  EXPECT_LT(m.r_err_deg, 0.01);
  EXPECT_EQ(reach.stage(), static_cast<int>(hvs::ReachStage::Reached));
  const vpHomogeneousMatrix d = reach.estimate() * last.inverse();
  EXPECT_LT(1e3 * d.getTranslationVector().frobeniusNorm(), 1e-3);
  EXPECT_GT(m.time_to_goal_s, 0.0);
  EXPECT_LT(m.time_to_goal_s, m.iterations * sc.servo.sampling_time);
}

// The CSV of a Reach run ends with the task's predicted 1 sigma at the goal, pred_t_mm and pred_r_deg: NaN while it
// rests (no estimate yet), then finite and positive; the laws' CSVs have no such columns.
TEST(Reach, CsvHasThePredictedErrors)
{
  hvs::Scenario sc;
  sc.servo.iterations = 200;
  const auto reach = hvs::makeController("Reach", sc);
  const auto c = hvs::makeController("C", sc);
  ASSERT_TRUE(reach->predicts());
  ASSERT_FALSE(c->predicts());
  const std::string h = hvs::csvHeader(sc, reach->predicts());
  const std::string tail = ",pred_t_mm,pred_r_deg";
  EXPECT_EQ(h.substr(h.size() - tail.size()), tail);
  EXPECT_EQ(hvs::csvHeader(sc, c->predicts()), hvs::csvHeader(sc));
  std::vector<hvs::IterationRow> rows;
  hvs::runServo(sc, *reach, {}, [&](const hvs::IterationRow &r) { rows.push_back(r); });
  const unsigned int rest = hvs::ReachParams{}.rest_frames;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_TRUE(rows[k].predicted.has_value());
    const std::vector<double> v = hvs::csvValues(rows[k]);
    ASSERT_EQ(v.size(), static_cast<std::size_t>(std::count(h.begin(), h.end(), ',') + 1));
    for (const double x : {v[v.size() - 2], v.back()})
      if (k + 1 < rest)
        EXPECT_TRUE(std::isnan(x)) << "row " << k;
      else
        EXPECT_GT(x, 0.0) << "row " << k;
  }
}

// A controller that reports the goal reached ends the run, and the truth decides: converged only if the tolerances
// held for the last `hold` rows, else wrong-pose with the controller's reason and the true errors.
TEST(Reach, AGoalReportedReachedIsJudgedByTheTruth)
{
  struct Claims final : hvs::Controller {
    unsigned int at, n = 0;
    explicit Claims(unsigned int at_iteration) : at(at_iteration) {}
    hvs::LawResult step(const hvs::ServoState &) override
    {
      ++n;
      hvs::LawResult r;
      r.v = vpColVector(6, 0.0);
      return r;
    }
    bool usesHessians() const override { return false; }
    std::string name() const override { return "Claims"; }
    std::optional<hvs::Stop> finished() const override
    {
      return n > at ? std::optional<hvs::Stop>(hvs::Stop{hvs::RunStatus::Converged, "claimed"}) : std::nullopt;
    }
  };
  hvs::Scenario at_goal;
  at_goal.initial_pose = at_goal.desired_pose; // at rest at the goal: within the tolerances from the start
  Claims c1(60);
  hvs::RunSummary m = hvs::runServo(at_goal, c1);
  EXPECT_EQ(m.status, hvs::RunStatus::Converged) << m.reason;
  EXPECT_EQ(m.iterations, 61U);
  EXPECT_EQ(m.reason, "claimed at iteration 60");
  const hvs::Scenario away; // the paper's initial pose, 8.1 mm away
  Claims c2(60);
  m = hvs::runServo(away, c2);
  EXPECT_EQ(m.status, hvs::RunStatus::WrongPose);
  EXPECT_EQ(m.reason.rfind("claimed; the true error is 8.1", 0), 0U) << m.reason;
}

// A dwell that cannot end on the covariance (noise-free frames, which the task takes for 0.01 px, and a filter that
// forgets as fast as it learns, a random walk of 1 mm and 1 mrad per frame; test_reach_task) dwells dwell_max frames,
// then, unable to confirm the tolerance, goes to its best estimate of the goal and ends there, arrived: the run's
// reason names the limit and the bound it promises, and the truth classifies it (issue 43: before, the run ended
// `dwell-limit` at the waypoint, some centimetres away).
TEST(Reach, TheDwellLimitSendsTheCameraToItsEstimateOfTheGoalUnconfirmed)
{
  const hvs::Scenario sc = noiseFree();
  hvs::ReachParams p;
  p.process_noise_t = 1e-3;
  p.process_noise_r = 1e-3;
  p.dwell_max = 300;
  hvs::ReachController reach(sc, p);
  const hvs::RunSummary m = hvs::runServo(sc, reach);
  EXPECT_EQ(reach.task().getStage(), hvs::ReachStage::Arrived) << m.reason;
  EXPECT_FALSE(reach.task().canConfirm());
  EXPECT_EQ(m.reason.rfind("the task arrived at its best estimate of the goal without confirming it (the dwell "
                           "reached dwell_max (300 frames) with the goal predicted to ",
                           0),
            0U)
      << m.reason;
  EXPECT_NE(m.reason.find("); it promises "), std::string::npos) << m.reason;
  EXPECT_EQ(reach.task().getDwellFrames(), 300U);
  EXPECT_TRUE(m.status == hvs::RunStatus::Converged || m.status == hvs::RunStatus::WrongPose) << m.reason;
  // At the goal as estimated (noise-free frames: the estimate is the image's), not at the waypoint.
  const double waypoint_mm =
      1e3 * (reach.waypoint() * sc.desired_pose.matrix().inverse()).getTranslationVector().frobeniusNorm();
  EXPECT_GT(waypoint_mm, 10.0);
  EXPECT_LT(m.t_err_mm, 1.0) << m.reason;
}

// Told its focal length to 1 % (reach.focal_sigma) without the measured pose, the task cannot learn it, and 1 % of
// 0.5 m alone is beyond the tolerance: it says so at the first frame, dwells what it can learn and goes on to its
// estimate of the goal, where the run ends, the status the truth's (here within the tolerance: the camera is exact),
// the reason naming the focal length (issue 43; issue 36 stopped it at the waypoint).
TEST(Reach, AFocalLengthThatCannotBeLearntIsSaidAtOnceAndTheGoalApproached)
{
  hvs::Scenario sc = noiseFree();
  sc.reach.focal_sigma = 0.01;
  hvs::ReachController reach(sc);
  const hvs::RunSummary m = hvs::runServo(sc, reach);
  EXPECT_EQ(m.status, hvs::RunStatus::Converged) << m.reason;
  EXPECT_EQ(reach.task().getStage(), hvs::ReachStage::Arrived);
  EXPECT_EQ(m.reason.rfind("the task arrived at its best estimate of the goal without confirming it (the focal length "
                           "told to 1 % (focal_sigma), which cannot be learnt without the measured pose, alone "
                           "predicts the goal to ",
                           0),
            0U)
      << m.reason;
  EXPECT_GE(reach.task().getDwellFrames(), hvs::ReachParams{}.dwell_min);
  EXPECT_LE(m.t_err_mm, 1.0);
  EXPECT_LE(m.r_err_deg, 0.1);
}

// Reach starts at rest: for its first rest_frames iterations it commands exactly zero, so the camera does not move,
// and its filter starts from the mean of those frames.
TEST(Reach, RestsForItsFirstFrames)
{
  hvs::Scenario sc;
  sc.noise.sigma_px = 0.1;
  hvs::ReachParams p;
  hvs::ReachController reach(sc, p);
  sc.servo.iterations = p.rest_frames + 5;
  std::vector<hvs::IterationRow> rows;
  hvs::runServo(sc, reach, {}, [&](const hvs::IterationRow &r) { rows.push_back(r); });
  ASSERT_EQ(rows.size(), p.rest_frames + 5u);
  const vpHomogeneousMatrix start = sc.initial_pose.matrix();
  for (unsigned int k = 0; k < p.rest_frames; ++k) {
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_EQ(rows[k].v[j], 0.0) << "iteration " << k << ", component " << j;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        EXPECT_NEAR(rows[k].cMo[i][j], start[i][j], 1e-15) << "iteration " << k;
  }
  double moved = 0.0;
  for (unsigned int j = 0; j < 6; ++j)
    moved += std::fabs(rows[p.rest_frames].v[j]);
  EXPECT_GT(moved, 0.0); // then it goes
  EXPECT_EQ(reach.stage(), 1);
}

// Reach never reads the true pose nor the applied twist: the twists it returns are a function of the states the
// loop gives it. A run against a robot with a 2 % odometry scale error and a 0.5 deg hand-eye error (which moves
// the camera elsewhere than commanded), replayed to a fresh controller built from a scenario whose initial pose,
// odometry and seed are different, gives the same twists bit for bit; and the run still converges.
TEST(Reach, NeverReadsTheTruth)
{
  hvs::Scenario sc = noiseFree();
  sc.robot.odometry.scale_error = 0.02;
  sc.robot.odometry.hand_eye_deg = 0.5;
  sc.noise.seed = 7;
  hvs::ReachController reach(sc);
  Recording rec(reach);
  const hvs::RunSummary m = hvs::runServo(sc, rec);
  EXPECT_EQ(m.status, hvs::RunStatus::Converged) << m.reason;

  hvs::Scenario other = sc;
  other.initial_pose.t = {0.01, -0.01, 0.49};
  other.initial_pose.thetau_deg = {-2.0, 1.0, 0.0};
  other.robot.odometry = {};
  other.noise.seed = 99;
  hvs::ReachController replay(other);
  ASSERT_EQ(rec.states.size(), rec.twists.size());
  for (std::size_t i = 0; i < rec.states.size(); ++i)
    ASSERT_EQ(replay.step(rec.states[i]).v, rec.twists[i]) << "iteration " << i;
  // The applied twists differ from the commanded ones: the same controller with perfect odometry ends elsewhere.
  hvs::Scenario perfect = sc;
  perfect.robot.odometry = {};
  hvs::ReachController reach2(perfect);
  Recording rec2(reach2);
  hvs::runServo(perfect, rec2);
  EXPECT_NE(rec2.twists[100], rec.twists[100]);
}

// A seed gives the same CSV byte for byte (noise, odometry error and all).
TEST(Reach, RepeatableCsv)
{
  hvs::Scenario sc;
  sc.servo.iterations = 400;
  sc.robot.odometry.scale_error = 0.005;
  auto csv = [&] {
    std::string out;
    auto c = hvs::makeController("Reach", sc);
    hvs::runServo(sc, *c, {}, [&](const hvs::IterationRow &r) { out += hvs::csvRow(r) + "\n"; });
    return out;
  };
  const std::string a = csv(), b = csv();
  EXPECT_EQ(a.size() > 1000, true);
  EXPECT_EQ(a, b);
}

// makeController: the laws by their names, the same runs as the law itself; unknown names listed.
TEST(Reach, MakeControllerBuildsLawsAndReach)
{
  hvs::Scenario sc;
  sc.servo.iterations = 60;
  const auto names = hvs::controllerNames();
  EXPECT_EQ(names.back(), "PBVS");
  auto c = hvs::makeController("C", sc);
  EXPECT_EQ(c->name(), "C");
  const auto law = hvs::makeLaw("C", hvs::lawParams(sc));
  const hvs::RunSummary a = hvs::runServo(sc, *c), b = hvs::runServo(sc, *law);
  EXPECT_EQ(a.t_err_mm, b.t_err_mm);
  EXPECT_EQ(hvs::makeController("Reach", sc)->name(), "Reach");
  try {
    hvs::makeController("X", sc);
    FAIL();
  } catch (const hvs::Exception &e) {
    EXPECT_NE(e.getStringMessage().find("unknown controller 'X' (expected D, C,"), std::string::npos);
  }
}

// Reach reads only the measured points, never the depths or the interaction matrices the loop puts in ServoState
// (which come from the true pose with depth "true"): with true, desired and pose depth its twists are bit for bit the
// same, through the rest, the way to the waypoint and the dwell.
TEST(Reach, TwistsDoNotDependOnTheDepthMode)
{
  std::vector<std::vector<std::array<double, 6>>> twists;
  for (const hvs::DepthMode d : {hvs::DepthMode::True, hvs::DepthMode::Desired, hvs::DepthMode::Pose}) {
    hvs::Scenario sc;
    sc.depth = d;
    sc.servo.iterations = 300;
    sc.robot.odometry.scale_error = 0.005;
    hvs::ReachController reach(sc);
    twists.emplace_back();
    hvs::runServo(sc, reach, {}, [&](const hvs::IterationRow &r) { twists.back().push_back(r.v); });
  }
  ASSERT_EQ(twists[0].size(), 300u);
  EXPECT_EQ(twists[0], twists[1]);
  EXPECT_EQ(twists[0], twists[2]);
}

// Bad parameters are refused with the parameter and its value named; PBVS has no waypoint.
TEST(Reach, BadParametersAreNamed)
{
  const hvs::Scenario sc;
  const auto message = [&](auto change) {
    hvs::ReachParams p;
    change(p);
    return hvs_test::exceptionMessage([&] { hvs::ReachController c(sc, p); });
  };
  EXPECT_EQ(message([](hvs::ReachParams &p) { p.rest_frames = 0; }),
            "hvs::ReachTask::setParams: rest_frames must be >= 1, got 0");
  EXPECT_EQ(message([](hvs::ReachParams &p) { p.arrive_mm = 0.0; }),
            "hvs::ReachTask::setParams: arrive_mm must be finite and > 0, got 0");
  EXPECT_EQ(message([](hvs::ReachParams &p) { p.max_speed = -1.0; }),
            "hvs::ReachTask::setParams: lambda, max_speed and max_rot_deg must be > 0, got 2, -1, 10");
  EXPECT_EQ(message([](hvs::ReachParams &p) { p.waypoint_depth = -0.1; }),
            "hvs::ReachTask::setParams: waypoint_fraction must be finite and waypoint_depth finite and >= 0, got "
            "0.6666666667, -0.1");
  // 1 cm from the plane the triangle of 6 cm legs does not fit in the image.
  EXPECT_NE(message([](hvs::ReachParams &p) {
              p.plan_waypoint = false; // the user's waypoint
              p.waypoint_depth = 0.01;
            }).find("is outside the image"),
            std::string::npos);
  const auto pbvs = hvs::makeController("PBVS", sc);
  const auto *r = dynamic_cast<const hvs::ReachController *>(pbvs.get());
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->waypoint(), sc.desired_pose.matrix());
}

// hvs::ReachTask in a loop written as a user writes it, configured from plain values (no Scenario, no limits) and fed
// the points the simulation measured, gives runServo's Reach twists bit for bit, iteration by iteration: the
// simulation's Reach is an adapter and adds nothing to the task.
TEST(Reach, ReachTaskInAUserLoopGivesTheSimulationsTwists)
{
  hvs::Scenario sc;
  sc.depth = hvs::DepthMode::Pose;
  sc.noise.sigma_px = 0.1;
  sc.noise.seed = 7;
  sc.robot.odometry.scale_error = 0.005;
  sc.servo.iterations = 1200;
  hvs::ReachController reach(sc);
  Recording rec(reach);
  hvs::runServo(sc, rec);
  ASSERT_GT(rec.states.size(), 300u); // the run ends when the task reports the goal reached
  ASSERT_EQ(reach.stage(), static_cast<int>(hvs::ReachStage::Reached)); // the run went through every stage

  hvs::ReachParams told; // the user knows the camera exactly, as the scenario tells its task (reach.focal_sigma 0)
  told.focal_sigma = 0.0;
  told.time_offset_sigma = 0.0;
  hvs::ReachTask task(told);
  task.setTarget({vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)});
  task.setCameraParameters(vpCameraParameters(800, 800, 320, 240));
  task.setImageNoise(0.1);
  task.setSamplingTime(0.04);
  task.setDesiredPose(sc.desired_pose.matrix());
  std::vector<vpFeaturePoint> p(3);
  for (std::size_t n = 0; n < rec.states.size(); ++n) {
    for (unsigned int i = 0; i < 3; ++i) {
      p[i].set_x(rec.states[n].s[2 * i]);
      p[i].set_y(rec.states[n].s[2 * i + 1]);
    }
    const vpColVector v = task.computeControlLaw(p);
    for (unsigned int k = 0; k < 6; ++k)
      ASSERT_EQ(v[k], rec.twists[n][k]) << "iteration " << n << ", component " << k;
  }
  EXPECT_EQ(task.getStage(), hvs::ReachStage::Reached);
  EXPECT_EQ(task.getPoseEstimate(), reach.estimate());
}

// The goal taught by showing in the simulation (reach.goal taught, goal_teaching.h): noise-free frames and perfect
// odometry, the learnt goal is the desired pose to 1e-6 mm, and the run from the paper's initial pose converges to the
// true desired pose. From the image alone (reach.goal image) exact frames give the goal too (1.7e-4 mm measured: the
// image sees the null twist at second order, and the fit of exact frames converges from the rough guess 17 mm away);
// with noise the image alone fixes the null twist only to sigma^1/2 N^-1/4 (teach_by_showing.h; docs/reach.md's table).
TEST(Reach, ATaughtGoalNoiseFreeWithPerfectOdometryIsTheDesiredPose)
{
  hvs::Scenario sc = noiseFree();
  sc.reach.goal = hvs::GoalSource::Taught;
  hvs::ReachController taught(sc);
  ASSERT_TRUE(taught.teaching().has_value());
  const hvs::GoalTeaching &g = *taught.teaching();
  EXPECT_TRUE(g.done) << g.stage;
  EXPECT_EQ(g.stage, "taught");
  EXPECT_LT(g.t_err_mm, 1e-6);
  EXPECT_LT(g.r_err_deg, 1e-7);
  EXPECT_LT(g.iterations, sc.reach.teach_iterations);
  const hvs::RunSummary m = hvs::runServo(sc, taught);
  EXPECT_EQ(m.status, hvs::RunStatus::Converged) << m.reason;
  EXPECT_LT(m.t_err_mm, 0.1);

  sc.reach.goal = hvs::GoalSource::Image;
  const hvs::ReachController image(sc);
  ASSERT_TRUE(image.teaching().has_value());
  EXPECT_TRUE(image.teaching()->done);
  EXPECT_EQ(image.teaching()->iterations, sc.reach.teach_frames);
  std::cout << "noise-free: taught goal " << g.t_err_mm << " mm, image-only goal " << image.teaching()->t_err_mm
            << " mm, " << image.teaching()->r_err_deg << " deg from the desired pose\n";
  EXPECT_LT(image.teaching()->t_err_mm, 1e-3);
}
