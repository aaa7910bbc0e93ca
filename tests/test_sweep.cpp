// The Monte Carlo sweep: statistics against published values, pose sampling against ViSP's own pose
// errors, run order, determinism across threads and shards, merge refusals, and the status of constructed
// runs (diverged, D's local minimum, converged).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/simulation/sweep.h>

#include "exception_message.h"

namespace {

void poseErrors(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm, double &r_deg)
{
  const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
  t_mm = 1000.0 * cdMc.getTranslationVector().frobeniusNorm();
  r_deg = vpMath::deg(cdMc.getThetaUVector().getTheta());
}

hvs::SweepConfig smallConfig()
{
  hvs::SweepConfig c;
  c.laws = {"D", "Ki"};
  c.radii_mm = {1.0, 5.0};
  c.angles_deg = {0.5};
  c.poses = 2;
  c.seeds = 2;
  c.seed = 7;
  return c;
}

hvs::Scenario smallScenario()
{
  hvs::Scenario s;
  s.servo.iterations = 260; // enough for the stagnation window (250): most runs are decided
  return s;
}

} // namespace

// ---- statistics ----

TEST(SweepStatistics, PercentileIsRsType7)
{
  // R: quantile(c(1, 2, 3, 4), c(0, 0.5, 0.9, 1), type = 7) = 1, 2.5, 3.7, 4.
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(hvs::percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(hvs::percentile(v, 0.5), 2.5);
  EXPECT_NEAR(hvs::percentile(v, 0.9), 3.7, 1e-15);
  EXPECT_DOUBLE_EQ(hvs::percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(hvs::percentile({5.0}, 0.9), 5.0);
  EXPECT_THROW(hvs::percentile({}, 0.5), hvs::Exception);
  EXPECT_THROW(hvs::percentile(v, 1.5), hvs::Exception);
}

TEST(SweepStatistics, WilsonIntervalMatchesPublishedValues)
{
  // The worked examples of Newcombe (1998), Statistics in Medicine 17:857, method 3 (score, no continuity correction):
  // 81/263: 0.2553-0.3662; 15/148: 0.0624-0.1605; 0/20: 0-0.1611; 1/29: 0.0061-0.1718.
  const struct {
    std::size_t k, n;
    double lo, hi;
  } cases[] = {{81, 263, 0.2553, 0.3662}, {15, 148, 0.0624, 0.1605}, {0, 20, 0.0, 0.1611}, {1, 29, 0.0061, 0.1718}};
  for (const auto &c : cases) {
    const hvs::Interval i = hvs::wilsonInterval(c.k, c.n);
    EXPECT_NEAR(i.lo, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(i.hi, c.hi, 5e-5) << c.k << "/" << c.n;
  }
  const hvs::Interval none = hvs::wilsonInterval(0, 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
  EXPECT_THROW(hvs::wilsonInterval(3, 2), hvs::Exception);
}

// ---- sampling and run order ----

TEST(Sweep, InitialPosesLieExactlyOnTheirShell)
{
  const vpHomogeneousMatrix cdMo = hvs::Scenario{}.desired_pose.matrix();
  std::set<std::string> seen;
  std::size_t shell = 0;
  for (double r : {0.0, 1.0, 20.0})
    for (double a : {0.0, 0.5, 5.0}) {
      ++shell;
      for (std::size_t p = 0; p < 50; ++p) {
        const vpHomogeneousMatrix cMo = hvs::sampleInitialPose(cdMo, {r, a}, 3, shell, p);
        double t_mm = 0, r_deg = 0;
        poseErrors(cdMo, cMo, t_mm, r_deg);
        EXPECT_NEAR(t_mm, r, 1e-9);
        EXPECT_NEAR(r_deg, a, 1e-9);
        const vpTranslationVector t = (cdMo * cMo.inverse()).getTranslationVector();
        if (r > 0)
          seen.insert(hvs::formatNumber(t[0]) + " " + hvs::formatNumber(t[1]));
      }
    }
  EXPECT_EQ(seen.size(), 2u * 3 * 50); // every pose its own direction
}

TEST(Sweep, PosesDependOnlyOnSeedShellAndIndex)
{
  const vpHomogeneousMatrix cdMo = hvs::Scenario{}.desired_pose.matrix();
  const vpHomogeneousMatrix a = hvs::sampleInitialPose(cdMo, {5.0, 1.0}, 11, 2, 3);
  for (std::size_t p = 0; p < 10; ++p) // other draws in between change nothing
    hvs::sampleInitialPose(cdMo, {5.0, 1.0}, 11, 2, p);
  const vpHomogeneousMatrix b = hvs::sampleInitialPose(cdMo, {5.0, 1.0}, 11, 2, 3);
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(a[i][j], b[i][j]);
  const vpHomogeneousMatrix other_seed = hvs::sampleInitialPose(cdMo, {5.0, 1.0}, 12, 2, 3);
  const vpHomogeneousMatrix other_shell = hvs::sampleInitialPose(cdMo, {5.0, 1.0}, 11, 1, 3);
  EXPECT_NE(a[0][3], other_seed[0][3]);
  EXPECT_NE(a[0][3], other_shell[0][3]);
}

TEST(Sweep, RunsAreInShellPoseSeedLawOrder)
{
  const hvs::SweepConfig c = smallConfig();
  ASSERT_EQ(hvs::sweepRunCount(c), 2u * 1 * 2 * 2 * 2);
  std::size_t i = 0;
  for (std::size_t shell = 0; shell < 2; ++shell)
    for (unsigned int pose = 0; pose < 2; ++pose)
      for (unsigned int seed = 0; seed < 2; ++seed)
        for (std::size_t law = 0; law < 2; ++law, ++i) {
          const hvs::SweepRun r = hvs::sweepRun(c, i);
          EXPECT_EQ(r.shell, shell);
          EXPECT_EQ(r.pose, pose);
          EXPECT_EQ(r.seed, seed);
          EXPECT_EQ(r.law, law);
        }
  EXPECT_THROW(hvs::sweepRun(c, i), hvs::Exception);
}

TEST(Sweep, ConfigErrorsNameTheOption)
{
  auto message = [](const hvs::SweepConfig &c) {
    try {
      hvs::validateSweepConfig(c);
    } catch (const hvs::Exception &e) {
      return e.getStringMessage();
    }
    return std::string("no error");
  };
  hvs::SweepConfig c = smallConfig();
  c.laws = {"D", "X"};
  EXPECT_EQ(message(c).rfind("--laws: unknown law 'X'", 0), 0u) << message(c);
  c = smallConfig();
  c.laws = {"D", "D"};
  EXPECT_EQ(message(c), "--laws: law 'D' given twice");
  c = smallConfig();
  c.radii_mm = {1.0, -2.0};
  EXPECT_EQ(message(c), "--radii-mm: each radius must be a finite number >= 0, got -2");
  c = smallConfig();
  c.angles_deg = {180.0};
  EXPECT_EQ(message(c), "--angles-deg: each angle must be a finite number in [0, 180), got 180");
  c = smallConfig();
  c.poses = 0;
  EXPECT_EQ(message(c), "--poses: must be an integer >= 1, got 0");
  EXPECT_EQ(message(smallConfig()), "no error");
  EXPECT_THROW(hvs::parseShard("0/3"), hvs::Exception);
  EXPECT_THROW(hvs::parseShard("4/3"), hvs::Exception);
  EXPECT_THROW(hvs::parseShard("1-3"), hvs::Exception);
  EXPECT_EQ(hvs::parseShard("2/3").index, 2u);
}

// ---- determinism, shards, merge ----

TEST(Sweep, SameCsvWithOneAndTwoThreadsAndAsThreeMergedShards)
{
  const hvs::Scenario s = smallScenario();
  const hvs::SweepConfig c = smallConfig();
  const std::string meta = hvs::sweepMetadata(s, c);
  const std::string one = hvs::sweepCsv(meta, {}, hvs::runSweep(s, c, {}, 1));
  const std::string two = hvs::sweepCsv(meta, {}, hvs::runSweep(s, c, {}, 2));
  EXPECT_EQ(one, two);
  std::vector<std::pair<std::string, std::string>> parts;
  for (unsigned int i : {3u, 1u, 2u}) { // any order
    const hvs::Shard shard{i, 3};
    parts.emplace_back("part" + std::to_string(i), hvs::sweepCsv(meta, shard, hvs::runSweep(s, c, shard, 2)));
  }
  EXPECT_EQ(hvs::mergeSweepCsvs(parts), one);
  // The file reads back to the same rows, and the rows are those of the runs one by one.
  const hvs::SweepFile f = hvs::parseSweepCsv(one, "one");
  ASSERT_EQ(f.rows.size(), hvs::sweepRunCount(c));
  EXPECT_EQ(hvs::sweepCsvRow(hvs::runSweepRun(s, c, 5)), f.lines[5]);
  // Not a test that cannot fail: the runs differ from each other (poses and noise are not all the same).
  std::set<std::string> errors;
  for (const auto &r : f.rows)
    errors.insert(hvs::formatNumber(r.t_err_mm));
  EXPECT_GT(errors.size(), f.rows.size() / 2);
}

TEST(Sweep, MergeRefusesBadInputs)
{
  hvs::Scenario s = smallScenario();
  hvs::SweepConfig c = smallConfig();
  c.laws = {"D"};
  c.radii_mm = {1.0};
  c.seeds = 1;
  c.poses = 3; // 3 runs
  s.servo.iterations = 5;
  const std::string meta = hvs::sweepMetadata(s, c);
  auto part = [&](unsigned int i, unsigned int n) {
    return hvs::sweepCsv(meta, {i, n}, hvs::runSweep(s, c, {i, n}, 1));
  };
  auto message = [](const std::vector<std::pair<std::string, std::string>> &files) {
    try {
      hvs::mergeSweepCsvs(files);
    } catch (const hvs::Exception &e) {
      return e.getStringMessage();
    }
    return std::string("merged");
  };
  const std::string p1 = part(1, 2), p2 = part(2, 2);
  EXPECT_EQ(message({{"a", p1}, {"b", p2}}), "merged");
  EXPECT_EQ(message({{"a", p1}}), "merge: missing shard 2/2");
  EXPECT_EQ(message({{"a", p1}, {"b", p1}, {"c", p2}}), "merge: overlap: a and b are both shard 1/2");
  EXPECT_EQ(message({{"a", p1}, {"b", part(2, 3)}}), "b: shard 2/3, but a is a part of 2");
  hvs::SweepConfig other = c;
  other.seed = 8;
  const std::string q2 = hvs::sweepCsv(hvs::sweepMetadata(s, other), {2, 2}, hvs::runSweep(s, other, {2, 2}, 1));
  EXPECT_EQ(message({{"a", p1}, {"b", q2}}), "b: a different sweep from a (line 1 differs)");
  const std::string whole = hvs::sweepCsv(meta, {}, hvs::runSweep(s, c, {}, 1));
  EXPECT_EQ(message({{"w", whole}}), "w: not a shard file (no '# shard i/n' line): it is already a whole sweep");
  // A truncated part: the last row cut, then the last line cut in the middle.
  auto without_lines = [](const std::string &text, int n) { // the last n lines removed
    std::size_t end = text.size() - 1;
    for (int k = 0; k < n; ++k)
      end = text.rfind('\n', end - 1);
    return text.substr(0, end + 1);
  };
  EXPECT_EQ(message({{"a", without_lines(p1, 2)}, {"b", p2}}),
            "a: line 5: run 2 is missing, the file ends after 1 rows of the shard's 2 (a truncated file?)");
  EXPECT_EQ(message({{"a", without_lines(p1, 1)}, {"b", p2}}),
            "a: no last line '# end of shard 1/2: ...' after the rows: the part was not completed by hvs-sweep (a "
            "truncated file?) or an older hvs-sweep wrote it");
  EXPECT_EQ(message({{"a", p1.substr(0, p1.size() - 3)}, {"b", p2}}),
            "a: the last line has no newline (a truncated file?)");
  // Rows of another shard, a wrong header, a file that is no sweep.
  std::string swapped = p1;
  swapped.replace(swapped.find("\n0,"), 3, "\n1,");
  EXPECT_EQ(message({{"a", swapped}, {"b", p2}}), "a: line 4: run 1, expected 0");
  std::string header = p1;
  header.replace(header.find("run,shell"), 3, "rum");
  EXPECT_EQ(message({{"a", header}, {"b", p2}}).rfind("a: line 3 is not the header", 0), 0u);
  EXPECT_EQ(message({{"x", "iter,vx\n"}}).rfind("x: not a hvs-sweep CSV", 0), 0u);
}

// Issue 24: a part whose header is right but whose rows were changed is refused, naming the file and the first row
// that does not belong (its run's shell, pose, seed and law are those of the grid in line 1), or, for a change the
// grid cannot see, the checksum that the part carries in its last line.
TEST(Sweep, MergeChecksEveryRowOfAPart)
{
  hvs::Scenario s = smallScenario();
  s.servo.iterations = 5;
  const hvs::SweepConfig c = smallConfig(); // 2 laws x 2 radii x 1 angle x 2 poses x 2 seeds = 16 runs
  const std::string meta = hvs::sweepMetadata(s, c);
  auto part = [&](const hvs::SweepConfig &cfg, unsigned int i) {
    return hvs::sweepCsv(hvs::sweepMetadata(s, cfg), {i, 2}, hvs::runSweep(s, cfg, {i, 2}, 1));
  };
  const std::string p1 = part(c, 1), p2 = part(c, 2);
  auto message = [&](const std::string &first) {
    return hvs_test::exceptionMessage([&] { hvs::mergeSweepCsvs({{"part-1.csv", first}, {"part-2.csv", p2}}); });
  };
  ASSERT_EQ(message(p1), "(no hvs::Exception)");
  // The last line: the rows counted and the hash of every byte above it (fnv1a64, computed here independently).
  const std::size_t last = p1.rfind('\n', p1.size() - 2) + 1;
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t k = 0; k < last; ++k) {
    h ^= static_cast<unsigned char>(p1[k]);
    h *= 0x100000001b3ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  EXPECT_EQ(p1.substr(last), "# end of shard 1/2: 8 rows, fnv1a64 " + std::string(hex) + "\n");

  // Row k of part 1 is run 2k: law k % 2 is D for every row of part 1 (2 laws, 2 shards), and run 2k's seed is k % 2.
  auto edited = [&](int row, int field, const std::string &value) { // field `field` of row `row` (0-based) replaced
    std::size_t at = p1.find("\nrun,shell");
    at = p1.find('\n', at + 1) + 1;
    for (int k = 0; k < row; ++k)
      at = p1.find('\n', at) + 1;
    for (int k = 0; k < field; ++k)
      at = p1.find(',', at) + 1;
    const std::size_t end = p1.find_first_of(",\n", at);
    return p1.substr(0, at) + value + p1.substr(end);
  };
  EXPECT_EQ(message(edited(2, 6, "Ki")),
            "part-1.csv: line 6: run 4 has law D in this sweep, the row says 'Ki' (the row is not this sweep's)");
  EXPECT_EQ(message(edited(1, 5, "0")),
            "part-1.csv: line 5: run 2 has seed 1 in this sweep, the row says '0' (the row is not this sweep's)");
  EXPECT_EQ(message(edited(3, 4, "0")),
            "part-1.csv: line 7: run 6 has pose 1 in this sweep, the row says '0' (the row is not this sweep's)");
  EXPECT_EQ(message(edited(4, 2, "1")),
            "part-1.csv: line 8: run 8 has radius_mm 5 in this sweep, the row says '1' (the row is not this sweep's)");
  // A value the grid cannot check (a final error) edited: the checksum.
  const std::string t_err = edited(0, 9, "0.5");
  ASSERT_NE(t_err, p1);
  EXPECT_EQ(message(t_err).rfind("part-1.csv: line 12: '# end of shard 1/2: 8 rows, fnv1a64 " + std::string(hex) +
                                     "', but the lines above give '# end of shard 1/2: 8 rows, fnv1a64 ",
                                 0),
            0u)
      << message(t_err);
  // The rows of another run of the same grid (another pose seed) pasted under this part's header: same runs, same
  // grid, other values.
  hvs::SweepConfig other = c;
  other.seed = 8;
  const std::string q1 = part(other, 1);
  const std::size_t rows_p = p1.find("\nrun,shell"), rows_q = q1.find("\nrun,shell");
  const std::string pasted = p1.substr(0, rows_p) + q1.substr(rows_q, q1.rfind('\n', q1.size() - 2) - rows_q) +
                             p1.substr(p1.rfind('\n', p1.size() - 2));
  ASSERT_NE(pasted, p1);
  EXPECT_NE(message(pasted).find("': the part was changed after hvs-sweep wrote it"), std::string::npos)
      << message(pasted);
  // A metadata line whose run count is not its grid's.
  std::string runs = p1;
  runs.replace(runs.find("runs 16"), 7, "runs 17");
  EXPECT_EQ(message(runs), "part-1.csv: line 1: runs 17, but its grid has 16 (2 shells x 2 poses x 2 seeds x 2 laws)");
  // A 1-MB field gives one short line.
  const std::string big = edited(0, 9, std::string(1 << 20, '7') + "x");
  const std::string m = message(big);
  EXPECT_EQ(m, "part-1.csv: line 4, t_err_mm: expected a finite number, got '" + std::string(60, '7') + "...'");
}

// ---- status of constructed runs ----

TEST(SweepStatus, APointLeavingTheImageOrAHugeGainDiverges)
{
  hvs::Scenario s;
  s.depth = hvs::DepthMode::True;
  s.initial_pose = {{0.25, 0.0, 0.5}, {0.0, 0.0, 0.0}}; // point 1 at x = 0.5, u = 720 px: out of the image
  hvs::RunOptions opt;
  opt.stop_early = true;
  const auto c = hvs::makeLaw("C", hvs::lawParams(s));
  // A run that cannot start is bad input (validateScenario()), not a run that diverged at iteration 0.
  try {
    hvs::runServo(s, *c, opt);
    ADD_FAILURE() << "a scenario starting with a point outside the image ran";
  } catch (const hvs::Exception &e) {
    EXPECT_EQ(e.getStringMessage().rfind("target.points[0]: outside the image at initial_pose (u = 720, v = 240", 0),
              0u)
        << e.getStringMessage();
  }
  // A point that leaves the image during the run: start and goal inside, a gain that overshoots 2 times per step.
  s.initial_pose = {{0.12, 0.0, 0.5}, {0.0, 0.0, 0.0}}; // point 2 at u = 320 + 800 * 0.18 / 0.5 = 608 px
  s.desired_pose = {{0.13, 0.0, 0.5}, {0.0, 0.0, 0.0}}; // u = 624 px; lambda dt = 3: the next u is about 656
  s.servo.lambda = 75.0;
  s.saturation = {1000.0, 1e6};
  const auto c2 = hvs::makeLaw("C", hvs::lawParams(s));
  const hvs::RunSummary out = hvs::runServo(s, *c2, opt);
  EXPECT_EQ(out.status, hvs::RunStatus::Diverged);
  EXPECT_GE(out.iterations, 1u);
  EXPECT_NE(out.reason.find("left the image"), std::string::npos) << out.reason;

  // Through the sweep: a gain of 500 / s at 25 Hz overshoots 20 times per step, the saturation lifted.
  s = hvs::Scenario{};
  s.servo.lambda = 500.0;
  s.saturation = {1000.0, 1e6};
  hvs::SweepConfig cfg;
  cfg.laws = {"C"};
  cfg.poses = 3;
  cfg.radii_mm = {5.0};
  cfg.angles_deg = {1.0};
  for (const auto &row : hvs::runSweep(s, cfg)) {
    EXPECT_EQ(row.status, hvs::RunStatus::Diverged) << "pose " << row.pose;
    EXPECT_LT(row.iterations, 10u);
  }
}

TEST(SweepStatus, DIsStuckInItsLocalMinimumAlongTheKernelOfLStar)
{
  // Start 150 mm from the singular goal along the kernel of L* (the twist D cannot see): the image error is of
  // second order there (0.9 px), mostly outside the range of L*, so D's twist -lambda L*^+ e cannot reduce it.
  // C, which uses the current L (of rank 6 there), brings the image to the goal from the same pose.
  hvs::Scenario s;
  s.depth = hvs::DepthMode::True;
  s.noise.sigma_px = 0.0;
  const vpHomogeneousMatrix cdMo = s.desired_pose.matrix();
  std::vector<hvs::ImagePoint> pd;
  for (const auto &p : s.target_points) {
    vpColVector c = cdMo * vpColVector({p[0], p[1], p[2], 1.0});
    pd.push_back({c[0] / c[2], c[1] / c[2], c[2]});
  }
  vpMatrix L = hvs::stackPointFeatures(pd).L, V;
  vpColVector w;
  L.svd(w, V);
  unsigned int k = 0;
  for (unsigned int i = 1; i < 6; ++i)
    if (w[i] < w[k])
      k = i;
  ASSERT_LT(w[k], 1e-10 * w.getMaxValue()); // the goal is singular
  vpColVector v = V.getCol(k);
  v /= std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const vpHomogeneousMatrix cdMc = vpExponentialMap::direct(0.15 * v, 1.0); // 150 mm of translation
  const vpHomogeneousMatrix cMo = cdMc.inverse() * cdMo;
  const vpTranslationVector t = cMo.getTranslationVector();
  const vpThetaUVector tu = cMo.getThetaUVector();
  for (unsigned int i = 0; i < 3; ++i) {
    s.initial_pose.t[i] = t[i];
    s.initial_pose.thetau_deg[i] = vpMath::deg(tu[i]);
  }
  hvs::RunOptions opt;
  opt.stop_early = true;
  const auto d = hvs::makeLaw("D", hvs::lawParams(s));
  const hvs::RunSummary m = hvs::runServo(s, *d, opt);
  EXPECT_EQ(m.status, hvs::RunStatus::LocalMinimum) << m.reason;
  EXPECT_GT(m.e_px, hvs::StatusTracker(opt.criteria, 0.0).imageTolerancePx());
  EXPECT_GT(m.t_err_mm, 100.0);
  const auto c = hvs::makeLaw("C", hvs::lawParams(s));
  const hvs::RunSummary mc = hvs::runServo(s, *c, opt);
  EXPECT_NE(mc.status, hvs::RunStatus::LocalMinimum) << mc.reason;
  EXPECT_LT(mc.e_px, 0.01);
  EXPECT_LT(mc.t_err_mm, 10.0);
}

TEST(SweepStatus, CConvergesToAGenericGoal)
{
  // The paper's target, a goal off the singular cylinder, no noise (with 0.1 px, the 6 cm target pins the pose
  // only to some mm even at a regular goal: its smallest singular value is small).
  hvs::Scenario s;
  s.desired_pose = {{-0.03, -0.02, 0.45}, {4.0, -3.0, 10.0}};
  s.depth = hvs::DepthMode::True;
  s.noise.sigma_px = 0.0;
  hvs::SweepConfig c;
  c.laws = {"C", "D"};
  c.poses = 3;
  c.radii_mm = {10.0};
  c.angles_deg = {2.0};
  // Full length (the default) and stopped early: converged both ways, and the early stop does stop.
  for (bool early : {false, true}) {
    c.stop_early = early;
    for (const auto &row : hvs::runSweep(s, c, {}, 2)) {
      EXPECT_EQ(row.status, hvs::RunStatus::Converged) << row.law << " pose " << row.pose;
      EXPECT_LT(row.t_err_mm, c.criteria.t_tol_mm);
      EXPECT_LT(row.r_err_deg, c.criteria.r_tol_deg);
      if (early) {
        EXPECT_LT(row.iterations, 1500u);
      } else {
        EXPECT_EQ(row.iterations, 1500u);
      }
    }
  }
}

TEST(Sweep, SummaryCountsAndRates)
{
  std::vector<hvs::SweepRow> rows(7);
  const hvs::RunStatus st[] = {hvs::RunStatus::Converged, hvs::RunStatus::Converged, hvs::RunStatus::WrongPose,
                               hvs::RunStatus::Diverged,  hvs::RunStatus::Converged, hvs::RunStatus::LostTracking,
                               hvs::RunStatus::DwellLimit};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].run = i;
    rows[i].law = i < 4 ? "C" : "D";
    rows[i].radius_mm = 2;
    rows[i].angle_deg = 1;
    rows[i].status = st[i];
    rows[i].t_err_mm = static_cast<double>(i + 1);
    rows[i].r_err_deg = 0.1 * static_cast<double>(i + 1);
  }
  const std::string sum = hvs::sweepSummaryCsv(rows);
  const hvs::Interval ci = hvs::wilsonInterval(2, 4), im = hvs::wilsonInterval(3, 4);
  const std::string c_row = "C,0,2,1,4,2,0,1,1,0,0,0,0.5," + hvs::formatNumber(ci.lo) + "," + hvs::formatNumber(ci.hi) +
                            ",0.75," + hvs::formatNumber(im.lo) + "," + hvs::formatNumber(im.hi) +
                            ",2.5,3.7,0.25,0.37\n";
  EXPECT_NE(sum.find("\n" + c_row), std::string::npos) << sum;
  // D: one run converged, one lost a dot (the lost-tracking column, issue 22), one dwelt its longest (issue 21).
  EXPECT_NE(sum.find("\nD,0,2,1,3,1,0,0,0,0,1,1,"), std::string::npos) << sum;
}

TEST(Sweep, MergeChecksTheNumberOfPartsGiven)
{
  hvs::Scenario s = smallScenario();
  hvs::SweepConfig c = smallConfig();
  c.laws = {"D"};
  c.radii_mm = {1.0};
  c.seeds = 1;
  c.poses = 3;
  s.servo.iterations = 5;
  const std::string meta = hvs::sweepMetadata(s, c);
  std::vector<std::pair<std::string, std::string>> parts;
  for (unsigned int i : {1u, 2u})
    parts.emplace_back("p" + std::to_string(i), hvs::sweepCsv(meta, {i, 2}, hvs::runSweep(s, c, {i, 2}, 1)));
  EXPECT_EQ(hvs::mergeSweepCsvs(parts, 2), hvs::mergeSweepCsvs(parts));
  try {
    hvs::mergeSweepCsvs(parts, 3);
    ADD_FAILURE() << "merged parts of 2 as parts of 3";
  } catch (const hvs::Exception &e) {
    EXPECT_EQ(e.getStringMessage(), "p1: shard 1/2, but --shards is 3 (the size of the job array)");
  }
}

TEST(Sweep, WhatTheCheckThrowsStopsTheSweepAndComesOut)
{
  // Runs far longer than the test: only the check can end them. It throws on the 5000th call (any thread).
  hvs::Scenario s = smallScenario();
  s.servo.iterations = 10000000; // the most one run may have
  const hvs::SweepConfig c = smallConfig();
  std::atomic<long> calls{0};
  const auto check = [&]() {
    if (++calls == 5000)
      throw hvs::Exception("stop here");
  };
  bool progress_at_end = false;
  try {
    hvs::runSweep(
        s, c, {}, 2, [&](std::size_t done, std::size_t total) { progress_at_end = done == total; }, check);
    ADD_FAILURE() << "runSweep returned";
  } catch (const hvs::Exception &e) {
    EXPECT_EQ(e.getStringMessage(), "stop here");
  }
  // That runSweep returned at all shows that the other worker abandoned its run (2e9 iterations) too.
  EXPECT_FALSE(progress_at_end); // no "all done" report for a stopped sweep
}
