// The simulation's occlusions (scenario key occlusions, issue 37): the frames a dot is hidden are exactly the key's,
// for the point sensor (the scenario says so) and under the image chain (the tracker says so, from a frame painted
// with an occluder); until the first occlusion a run is the run without one, row for row; a hidden point is not
// measured (its last point held); Reach carries on to the goal; the other laws refuse partial frames.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/laws.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/simulation/dot_renderer.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>

#include "exception_message.h"

namespace {

// The issue's occlusions: dot 2 for 15 frames on the way (iterations 60-74), every dot for 8 frames later (150-157).
std::vector<hvs::Occlusion> issueOcclusions()
{
  return {{2, 60, 15}, {0, 150, 8}};
}

// Whether dot i (0-based) is hidden at iteration `it` by issueOcclusions(), written out here from the key's meaning
// (not from hvs::Occlusion::hides()).
bool hiddenByTheIssue(std::size_t i, unsigned int it)
{
  return (i == 1 && it >= 60 && it <= 74) || (it >= 150 && it <= 157);
}

struct ServoRun {
  hvs::RunSummary summary;
  std::vector<hvs::IterationRow> rows;
  hvs::ReachVisibility visibility;
};

// The apps' Reach (hvs::makeController(), as hvs-servo --law Reach runs it).
ServoRun runReach(const hvs::Scenario &sc)
{
  const std::unique_ptr<hvs::Controller> controller = hvs::makeController("Reach", sc);
  ServoRun r;
  r.summary = hvs::runServo(sc, *controller, {}, [&r](const hvs::IterationRow &row) { r.rows.push_back(row); });
  r.visibility = dynamic_cast<const hvs::ReachController &>(*controller).task().getVisibility();
  return r;
}

// Every row's visibility is the issue's occlusions, exactly; the counts of the summary and of the task agree.
void expectTheIssuesFrames(const ServoRun &r)
{
  ASSERT_GT(r.rows.size(), 158u) << "the run ended before the last occlusion";
  unsigned int partial = 0, blind = 0;
  for (const hvs::IterationRow &row : r.rows) {
    ASSERT_EQ(row.visible.size(), 3u);
    bool any = false, all = true;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(row.visible[i], !hiddenByTheIssue(i, row.iter)) << "iteration " << row.iter << ", dot " << i + 1;
      any = any || !row.visible[i];
      all = all && !row.visible[i];
    }
    partial += any ? 1 : 0;
    blind += all ? 1 : 0;
  }
  EXPECT_EQ(partial, 23u);
  EXPECT_EQ(blind, 8u);
  EXPECT_EQ(r.summary.hidden_frames, (std::vector<unsigned int>{8, 23, 8}));
  EXPECT_EQ(r.summary.partial_frames, 23u);
  // The task was given them: its own counts of the frames it saw partially and blind.
  EXPECT_EQ(r.visibility.partial_frames, 23u);
  EXPECT_EQ(r.visibility.blind_total, 8u);
}

// The run reached the goal and said so: within 1 mm and 0.1 deg, reported reached (not a false reached).
void expectReached(const ServoRun &r)
{
  EXPECT_EQ(r.summary.status, hvs::RunStatus::Converged) << r.summary.reason;
  EXPECT_LE(r.summary.t_err_mm, 1.0);
  EXPECT_LE(r.summary.r_err_deg, 0.1);
  EXPECT_EQ(r.summary.reason.rfind("the task reported the goal reached", 0), 0u) << r.summary.reason;
}

// Rows before `until` equal, column for column (CSV text), but the visibility columns of `b`.
void expectSameRowsUntil(const ServoRun &a, const ServoRun &b, unsigned int until)
{
  ASSERT_GE(a.rows.size(), until);
  ASSERT_GE(b.rows.size(), until);
  for (unsigned int k = 0; k < until; ++k) {
    hvs::IterationRow rb = b.rows[k];
    rb.visible.clear();
    ASSERT_EQ(hvs::csvRow(a.rows[k]), hvs::csvRow(rb)) << "row " << k;
  }
}

} // namespace

// The point sensor (exact projection + 0.1 px): dot 2 hidden at 60-74, every dot at 150-157. The rows say exactly
// those frames; the hidden point's feature is its last measured one (held: its error e constant over the gap, equal to
// the row before); the run equals the run without occlusions until iteration 60 (the hidden points' noise is drawn
// all the same); Reach reaches the goal within the tolerances and reports it.
TEST(Occlusions, PointSensorHidesExactlyTheKeysFramesAndHoldsTheLastPoint)
{
  hvs::Scenario sc;
  sc.noise.seed = 9001;
  const ServoRun plain = runReach(sc);
  EXPECT_TRUE(plain.summary.hidden_frames.empty());
  for (const hvs::IterationRow &row : plain.rows)
    ASSERT_TRUE(row.visible.empty());
  sc.occlusions = issueOcclusions();
  const ServoRun hidden = runReach(sc);
  expectTheIssuesFrames(hidden);
  expectSameRowsUntil(plain, hidden, 60);
  EXPECT_NE(plain.rows[60].e[2], hidden.rows[60].e[2]); // dot 2 not measured at 60: its point held
  for (unsigned int it = 60; it <= 74; ++it) {          // dot 2 held at its last measured point (row 59's)
    EXPECT_EQ(hidden.rows[it].e[2], hidden.rows[59].e[2]) << it;
    EXPECT_EQ(hidden.rows[it].e[3], hidden.rows[59].e[3]) << it;
    EXPECT_NE(hidden.rows[it].e[0], hidden.rows[59].e[0]) << it; // dot 1 measured (noise)
  }
  for (unsigned int it = 150; it <= 157; ++it)
    for (std::size_t k = 0; k < 6; ++k)
      EXPECT_EQ(hidden.rows[it].e[k], hidden.rows[149].e[k]) << it;
  // Blind, the task holds still: a zero twist at 150-157 (holding), none at the frames that saw a dot.
  for (unsigned int it = 150; it <= 157; ++it)
    for (double v : hidden.rows[it].v)
      EXPECT_EQ(v, 0.0) << it;
  expectReached(hidden);
  EXPECT_LE(hidden.summary.iterations, plain.summary.iterations + 40u);
  // The CSV's last columns.
  const std::string header = hvs::csvHeader(sc, true);
  EXPECT_EQ(header.substr(header.size() - 27), ",visible1,visible2,visible3");
  EXPECT_EQ(hvs::csvRow(hidden.rows[60]).substr(hvs::csvRow(hidden.rows[60]).size() - 6), ",1,0,1");
  EXPECT_EQ(hvs::csvRow(hidden.rows[150]).substr(hvs::csvRow(hidden.rows[150]).size() - 6), ",0,0,0");
  EXPECT_EQ(hvs::csvHeader(hvs::Scenario{}, true).find("visible"), std::string::npos);
}

// With rest frames (servo.rest_frames 5) the iterations count from the servo's first frame: the same frames hidden.
TEST(Occlusions, TheIterationsCountFromTheServosFirstFrame)
{
  hvs::Scenario sc;
  sc.noise.seed = 9002;
  sc.servo.rest_frames = 5;
  sc.occlusions = issueOcclusions();
  expectTheIssuesFrames(runReach(sc));
}

// The image chain: the renderer paints a black disc over each hidden dot, and the tracker (then a lab's, lost_frames
// 25) reports what it measured. Every occluded frame is reported hidden, and no other but the first after the blind
// gap: dot 2 hidden alone exactly at 60-74 (found again at 75 where dots 1 and 3 put it); after the 8 blind frames
// every dot seen again at 158, or one of them at 159 (the tracker re-acquires the dots together and checks them
// against the target's rigidity; measured with hvs-servo over seeds 9001-9020: one dot one frame late in 3 runs,
// docs/reach.md). Until the first occluder the run is the run without occlusions, row for row; Reach reaches the goal.
// Seeds 9001 (a dot one frame late after the gap), 9002 and 9003 (exactly the occluded frames).
TEST(Occlusions, ImageChainReportsTheOccludedFramesHidden)
{
  for (std::uint64_t seed : {9001u, 9002u, 9003u}) {
    SCOPED_TRACE(seed);
    hvs::Scenario sc;
    sc.measurement = hvs::MeasurementMode::Image;
    sc.noise.seed = seed;
    const ServoRun plain = runReach(sc);
    sc.occlusions = issueOcclusions();
    const ServoRun hidden = runReach(sc);
    ASSERT_GT(hidden.rows.size(), 160u);
    unsigned int late = 0;
    for (const hvs::IterationRow &row : hidden.rows)
      for (std::size_t i = 0; i < 3; ++i) {
        if (hiddenByTheIssue(i, row.iter)) {
          EXPECT_FALSE(row.visible[i]) << "iteration " << row.iter << ", dot " << i + 1 << ": occluded, seen";
        } else if (!row.visible[i]) {
          EXPECT_EQ(row.iter, 158u) << "dot " << i + 1 << " hidden, not occluded";
          ++late;
        }
      }
    EXPECT_LE(late, 1u);
    EXPECT_EQ(late != 0, seed == 9001u);
    EXPECT_EQ(hidden.summary.partial_frames, 23u + late);
    EXPECT_EQ(hidden.visibility.partial_frames, 23u + late);
    EXPECT_EQ(hidden.visibility.blind_total, 8u);
    expectSameRowsUntil(plain, hidden, 60);
    expectReached(hidden);
  }
}

// The occluder itself, noise and blur off: the frame differs from the unoccluded one only within the disc about the
// hidden dot's projection (its radius the bound f R (1 + |x| + |y|) / (Z - R) + 2 px), where it is black, and the dot
// is gone from the frame; the other dots are untouched.
TEST(Occlusions, TheOccluderIsABlackDiscOverTheHiddenDotOnly)
{
  hvs::Scenario sc;
  sc.measurement = hvs::MeasurementMode::Image;
  sc.image.intensity_sigma = 0.0;
  const vpHomogeneousMatrix cMo = sc.initial_pose.matrix();
  hvs::DotRenderer renderer(sc, 0);
  vpImage<unsigned char> shown, occluded;
  renderer.render(cMo, 0, shown);
  const std::vector<bool> visible{true, false, true};
  renderer.render(cMo, 0, occluded, false, &visible);
  vpPoint P(sc.target_points[1][0], sc.target_points[1][1], sc.target_points[1][2]);
  P.track(cMo);
  double u = 0, v = 0;
  vpMeterPixelConversion::convertPoint(vpCameraParameters(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0),
                                       P.get_x(), P.get_y(), u, v);
  const double R = sc.image.dot_radius;
  const double r = 800.0 * R * (1.0 + std::fabs(P.get_x()) + std::fabs(P.get_y())) / (P.get_Z() - R) + 2.0;
  const double dot_r = 800.0 * R / P.get_Z(); // the dot's imaged radius, about 6 px
  unsigned int lit_under = 0, changed = 0;
  for (unsigned int i = 0; i < shown.getHeight(); ++i)
    for (unsigned int j = 0; j < shown.getWidth(); ++j) {
      const double d = std::hypot(j - u, i - v);
      if (d <= r) {
        EXPECT_EQ(occluded[i][j], 0) << i << ", " << j;
        lit_under += shown[i][j] > 0 ? 1 : 0;
      } else {
        EXPECT_EQ(occluded[i][j], shown[i][j]) << i << ", " << j;
      }
      changed += occluded[i][j] != shown[i][j] ? 1 : 0;
      if (shown[i][j] > 0 && std::hypot(j - u, i - v) < 3.0 * dot_r) { // every lit pixel of dot 2 under the disc
        EXPECT_LE(d, r) << i << ", " << j;
      }
    }
  EXPECT_GT(lit_under, static_cast<unsigned int>(3.0 * dot_r * dot_r)); // the dot was there: about pi r^2 pixels
  EXPECT_EQ(changed, lit_under);
  // With the noise, the next frame rendered into the same image once the occluder is gone is a fresh render's (the
  // renderer clears only what it wrote), and a frame under the occluder differs from the plain one only in the disc.
  hvs::Scenario noisy = sc;
  noisy.image.intensity_sigma = 50.0;
  hvs::DotRenderer a(noisy, 0), b(noisy, 0);
  vpImage<unsigned char> reused, fresh, plain;
  a.render(cMo, 7, reused, false, &visible);
  b.render(cMo, 7, plain);
  for (unsigned int i = 0; i < plain.getHeight(); ++i)
    for (unsigned int j = 0; j < plain.getWidth(); ++j)
      if (std::hypot(j - u, i - v) > r) {
        ASSERT_EQ(reused[i][j], plain[i][j]) << i << ", " << j;
      }
  a.render(cMo, 8, reused);
  b.render(cMo, 8, fresh);
  EXPECT_TRUE(reused == fresh);
}

// A dot hidden longer than the tracker's lost_frames (25): the run ends lost-tracking at the 26th frame hidden,
// naming the dot and how long; with the point sensor (no tracker) the same occlusion is only a long gap.
TEST(Occlusions, AnOcclusionPastLostFramesEndsTheImageChainsRun)
{
  hvs::Scenario sc;
  sc.measurement = hvs::MeasurementMode::Image;
  sc.noise.seed = 9001;
  sc.occlusions = {{1, 60, 40}};
  const ServoRun r = runReach(sc);
  EXPECT_EQ(r.summary.status, hvs::RunStatus::LostTracking);
  EXPECT_NE(r.summary.reason.find("dot 1 hidden for 26 frames"), std::string::npos) << r.summary.reason;
  EXPECT_NE(r.summary.reason.find("at iteration 85"), std::string::npos) << r.summary.reason;
  EXPECT_EQ(r.rows.size(), 85u);
  sc.measurement = hvs::MeasurementMode::Gaussian;
  expectReached(runReach(sc));
}

// Every law but Reach and PBVS needs every point in every frame: makeController() and runServo() refuse a scenario
// with occlusions, naming the law and the key's value; Reach and PBVS take it.
TEST(Occlusions, TheLawsThatNeedEveryPointRefuseThem)
{
  hvs::Scenario sc;
  sc.occlusions = {{2, 60, 15}};
  const std::string refusal = "occlusions: law C needs every point in every frame; only Reach and PBVS take partial "
                              "frames (ReachTask::computeControlLaw(points, visible)): remove the occlusions or run "
                              "Reach, got [[2,60,15]]";
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::makeController("C", sc); }), refusal);
  for (const std::string &law : hvs::lawNames())
    EXPECT_NE(hvs_test::exceptionMessage([&] { hvs::makeController(law, sc); }).find("law " + law + " needs"),
              std::string::npos)
        << law;
  const auto c = hvs::makeLaw("C", hvs::lawParams(sc));
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::runServo(sc, *c); }), refusal);
  EXPECT_NO_THROW(hvs::makeController("Reach", sc));
  EXPECT_NO_THROW(hvs::makeController("PBVS", sc));
  EXPECT_NO_THROW(hvs::makeController("C", hvs::Scenario{}));
}

// The teaching of the goal (reach.goal taught) happens before the run and sees every dot: the same goal learnt with
// and without occlusions.
TEST(Occlusions, TheTeachingSeesEveryDot)
{
  hvs::Scenario sc;
  sc.reach.goal = hvs::GoalSource::Image;
  sc.reach.teach_frames = 50;
  hvs::ReachController plain(sc);
  sc.occlusions = {{0, 1, 60}};
  hvs::ReachController hidden(sc);
  ASSERT_TRUE(plain.teaching() && hidden.teaching());
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(plain.teaching()->goal.cdMo[i][j], hidden.teaching()->goal.cdMo[i][j]);
}
