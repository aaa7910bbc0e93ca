// Closed-loop runs: the baseline of every law (noise-free, true depths), the paper's structural facts,
// determinism of the noise, the classification of constructed cases, and the atomic output files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/simulation.h>

namespace {

hvs::Scenario noiseFreeTrue(unsigned int iterations)
{
  hvs::Scenario s;
  s.noise.sigma_px = 0.0;
  s.depth = hvs::DepthMode::True;
  s.servo.iterations = iterations;
  return s;
}

struct BaselineRow {
  double t, r, e;
  unsigned int rank;
};

// data/baseline-true-depth.csv: law,iter -> values (see ./data/make-baseline.sh).
std::map<std::pair<std::string, unsigned int>, BaselineRow> readBaseline()
{
  std::ifstream in(HVS_DATA_DIR "/baseline-true-depth.csv");
  std::map<std::pair<std::string, unsigned int>, BaselineRow> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("law,", 0) == 0)
      continue;
    std::stringstream ss(line);
    std::string law, f[5];
    std::getline(ss, law, ',');
    for (auto &x : f)
      std::getline(ss, x, ',');
    out[{law, static_cast<unsigned int>(std::stoul(f[0]))}] = {std::stod(f[1]), std::stod(f[2]), std::stod(f[3]),
                                                               static_cast<unsigned int>(std::stoul(f[4]))};
  }
  return out;
}

// Every law against the stored baseline. The run is deterministic; what may differ between machines is
// rounding in the SVDs and libm, which a contracting loop keeps at ~1e-12 relative. The tolerance, 1e-6
// relative (plus 1e-9 absolute for e, whose final values are ~1e-5), is far above that and far below any
// change of behaviour (a different law or gain moves these values by more than 1e-2 relative).
TEST(Simulation, EveryLawMatchesTheTrueDepthBaseline)
{
  const auto baseline = readBaseline();
  ASSERT_EQ(baseline.size(), hvs::lawNames().size() * 6u)
      << "data/baseline-true-depth.csv: expected every law of hvs::lawNames() x 6 iterations (./data/make-baseline.sh)";
  const hvs::Scenario s = noiseFreeTrue(300);
  for (const auto &name : hvs::lawNames()) {
    const auto law = hvs::makeLaw(name, hvs::lawParams(s));
    unsigned int checked = 0;
    const hvs::RunSummary m = hvs::runServo(s, *law, {}, [&](const hvs::IterationRow &row) {
      const auto it = baseline.find({name, row.iter});
      if (it == baseline.end())
        return;
      ++checked;
      const BaselineRow &b = it->second;
      EXPECT_NEAR(row.t_err_mm, b.t, 1e-6 * b.t) << name << " iteration " << row.iter;
      EXPECT_NEAR(row.r_err_deg, b.r, 1e-6 * b.r) << name << " iteration " << row.iter;
      EXPECT_NEAR(row.e_norm, b.e, 1e-6 * b.e + 1e-9) << name << " iteration " << row.iter;
      EXPECT_EQ(row.rank, b.rank) << name << " iteration " << row.iter;
    });
    EXPECT_EQ(checked, 6u) << name;
    EXPECT_EQ(m.iterations, 300u) << name;
    EXPECT_NE(m.status, hvs::RunStatus::Diverged) << name << ": " << m.reason;
  }
}

TEST(Simulation, DHasRank5AtEveryIterationAndCStartsAtRank6)
{
  hvs::Scenario s = noiseFreeTrue(300);
  for (double sigma : {0.0, 0.1}) {
    s.noise.sigma_px = sigma;
    const auto D = hvs::makeLaw("D", hvs::lawParams(s));
    unsigned int rows = 0;
    hvs::runServo(s, *D, {}, [&](const hvs::IterationRow &row) {
      ++rows;
      EXPECT_EQ(row.rank, 5u) << "D, sigma " << sigma << ", iteration " << row.iter;
    });
    EXPECT_EQ(rows, 300u);
    const auto C = hvs::makeLaw("C", hvs::lawParams(s));
    std::vector<unsigned int> ranks;
    hvs::runServo(s, *C, {}, [&](const hvs::IterationRow &row) { ranks.push_back(row.rank); });
    ASSERT_FALSE(ranks.empty());
    EXPECT_EQ(ranks.front(), 6u) << "C, sigma " << sigma;
    EXPECT_EQ(ranks.back(), 5u) << "C, sigma " << sigma; // near the singular goal, rank 5
  }
}

std::string csvOf(const hvs::Scenario &s, const std::string &law_name)
{
  const auto law = hvs::makeLaw(law_name, hvs::lawParams(s));
  std::string text = hvs::csvHeader(s) + "\n";
  hvs::runServo(s, *law, {}, [&](const hvs::IterationRow &row) { text += hvs::csvRow(row) + "\n"; });
  return text;
}

TEST(Simulation, SameSeedSameCsvByteForByte)
{
  hvs::Scenario s;
  s.servo.iterations = 200;
  for (auto mode : {hvs::DepthMode::True, hvs::DepthMode::Pose}) {
    s.depth = mode;
    const std::string a = csvOf(s, "Ki"), b = csvOf(s, "Ki");
    EXPECT_EQ(a, b) << hvs::toString(mode);
    EXPECT_EQ(a.find("nan"), std::string::npos);
    hvs::Scenario other = s;
    other.noise.seed = s.noise.seed + 1;
    EXPECT_NE(a, csvOf(other, "Ki")) << "another seed must give other noise";
  }
}

TEST(Simulation, NoiseHasTheRequestedSpread)
{
  // At the desired pose with a law that does not move, e is the noise alone: its RMS in px is sigma.
  hvs::Scenario s;
  s.initial_pose = s.desired_pose;
  s.noise.sigma_px = 0.5;
  s.depth = hvs::DepthMode::True;
  s.servo.iterations = 2000;
  class Still : public hvs::ControlLaw
  {
  public:
    hvs::LawResult compute(const hvs::ServoState &) const override
    {
      hvs::LawResult r;
      r.v = vpColVector(6, 0.0);
      r.rank = 5;
      return r;
    }
    std::string name() const override { return "still"; }
  } still;
  double sum = 0.0, sum2 = 0.0;
  unsigned int n = 0;
  hvs::runServo(s, still, {}, [&](const hvs::IterationRow &row) {
    for (double e : row.e) {
      sum += e * 800.0;
      sum2 += e * e * 640000.0;
      ++n;
    }
  });
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // 12000 samples: the standard error of the sd is 0.5 / sqrt(2 * 12000) = 0.0032 px; allow 5 of them.
  EXPECT_NEAR(sd, 0.5, 0.016);
  EXPECT_NEAR(mean, 0.0, 5 * 0.5 / std::sqrt(12000.0));
}

// ---- classification ----

class ConstantLaw : public hvs::ControlLaw
{
public:
  explicit ConstantLaw(std::array<double, 6> v) : v_(v) {}
  hvs::LawResult compute(const hvs::ServoState &) const override
  {
    hvs::LawResult r;
    r.v.resize(6);
    for (unsigned int k = 0; k < 6; ++k)
      r.v[k] = v_[k];
    r.rank = 6;
    return r;
  }
  std::string name() const override { return "constant"; }

private:
  std::array<double, 6> v_;
};

TEST(Simulation, AStillCameraAwayFromTheGoalIsALocalMinimum)
{
  hvs::Scenario s;
  s.depth = hvs::DepthMode::True;
  s.servo.iterations = 400;
  const ConstantLaw zero({0, 0, 0, 0, 0, 0});
  const hvs::RunSummary m = hvs::runServo(s, zero);
  EXPECT_EQ(m.status, hvs::RunStatus::LocalMinimum);
  hvs::RunOptions early;
  early.stop_early = true;
  const hvs::RunSummary e = hvs::runServo(s, zero, early);
  EXPECT_EQ(e.status, hvs::RunStatus::LocalMinimum);
  EXPECT_EQ(e.iterations, early.criteria.window); // decided as soon as the window is full
}

TEST(Simulation, ACameraFlyingAwayDivergesAndStops)
{
  hvs::Scenario s;
  s.depth = hvs::DepthMode::True;
  const ConstantLaw away({0.5, 0, 0, 0, 0, 0});
  unsigned int rows = 0;
  const hvs::RunSummary m = hvs::runServo(s, away, {}, [&](const hvs::IterationRow &) { ++rows; });
  EXPECT_EQ(m.status, hvs::RunStatus::Diverged);
  EXPECT_LT(m.iterations, 100u);
  EXPECT_EQ(rows, m.iterations);
  EXPECT_NE(m.reason.find("iteration"), std::string::npos) << m.reason;
}

TEST(Simulation, ANonFiniteTwistDivergesWithoutWritingIt)
{
  hvs::Scenario s;
  s.depth = hvs::DepthMode::True;
  const ConstantLaw nan({std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0, 0});
  unsigned int rows = 0;
  const hvs::RunSummary m = hvs::runServo(s, nan, {}, [&](const hvs::IterationRow &) { ++rows; });
  EXPECT_EQ(m.status, hvs::RunStatus::Diverged);
  EXPECT_EQ(rows, 0u);
  EXPECT_EQ(m.reason, "the law returned a non-finite twist at iteration 0");
}

TEST(Simulation, SaturationScalesTheWholeTwistAsTheSimulator)
{
  hvs::Scenario s;
  s.depth = hvs::DepthMode::True;
  s.servo.iterations = 2;
  s.initial_pose = s.desired_pose;
  s.noise.sigma_px = 0;
  const ConstantLaw fast({4.0, 0, 0, 0, 0, 0}); // 4 m/s: scaled to 1 m/s, 4 cm in one step
  std::vector<hvs::IterationRow> rows;
  hvs::runServo(s, fast, {}, [&](const hvs::IterationRow &r) { rows.push_back(r); });
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].saturated);
  EXPECT_EQ(rows[0].v[0], 4.0); // the row holds the twist before saturation
  EXPECT_NEAR(rows[1].t_err_mm, 1000.0 * 1.0 * 0.04, 1e-9);
}

TEST(StatusTracker, ConstructedSequences)
{
  const hvs::StatusCriteria c;
  {
    hvs::StatusTracker t(c, 0.1);
    for (unsigned int k = 0; k < c.hold - 1; ++k)
      t.push(0.5, 0.05, 0.05);
    EXPECT_EQ(t.decided(), hvs::RunStatus::MaxIterations); // not yet held long enough
    t.push(0.5, 0.05, 0.05);
    EXPECT_EQ(t.decided(), hvs::RunStatus::Converged);
  }
  {
    hvs::StatusTracker t(c, 0.1); // image at noise level, pose stuck 5 mm away
    for (unsigned int k = 0; k < c.window; ++k)
      t.push(5.0, 0.5, 0.15);
    EXPECT_EQ(t.decided(), hvs::RunStatus::WrongPose);
  }
  {
    hvs::StatusTracker t(c, 0.1); // image error stuck at 2 px
    for (unsigned int k = 0; k < c.window; ++k)
      t.push(5.0, 0.5, 2.0);
    EXPECT_EQ(t.decided(), hvs::RunStatus::LocalMinimum);
  }
  {
    hvs::StatusTracker t(c, 0.1); // still decreasing by 1 % per iteration: undecided
    double e = 10.0;
    for (unsigned int k = 0; k < c.window; ++k, e *= 0.99)
      t.push(5.0 * e, 0.5 * e, e);
    EXPECT_EQ(t.decided(), hvs::RunStatus::MaxIterations);
  }
  EXPECT_NEAR(hvs::StatusTracker(c, 0.2).imageTolerancePx(), 3 * 0.2 + 0.1, 1e-15);
}

// ---- images and files ----

TEST(Render, DotsAtTheProjections)
{
  const hvs::Scenario s;
  const vpImage<unsigned char> I = hvs::renderDots(s, s.desired_pose.matrix(), 0.004);
  ASSERT_EQ(I.getWidth(), 640u);
  ASSERT_EQ(I.getHeight(), 480u);
  EXPECT_EQ(I[240][320], 255); // point 1 at the principal point
  EXPECT_EQ(I[240][416], 255); // point 2: u = 320 + 800 * 0.06 / 0.5
  EXPECT_EQ(I[336][320], 255); // point 3
  EXPECT_EQ(I[100][100], 0);
  double sum = 0.0;
  for (unsigned int i = 0; i < I.getHeight(); ++i)
    for (unsigned int j = 0; j < I.getWidth(); ++j)
      sum += I[i][j] / 255.0;
  const double r = 800.0 * 0.004 / 0.5;                        // 6.4 px
  EXPECT_NEAR(sum, 3 * M_PI * r * r, 0.03 * 3 * M_PI * r * r); // area within the 4 x 4 supersampling error
}

TEST(Format, NumbersAreShortAndLocaleFree)
{
  EXPECT_EQ(hvs::formatNumber(-0.0), "0");
  EXPECT_EQ(hvs::formatNumber(0.0022), "0.0022");
  EXPECT_EQ(hvs::formatNumber(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(hvs::formatNumber(-1.5e-7), "-1.5e-07");
}

} // namespace
