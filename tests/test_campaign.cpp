// The campaign (campaign.h): the envelope's refusals, every drawn value inside the envelope, the draws' independence
// of order and of the other members, the bounds against their closed forms, the shards' merge and the summary.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/campaign.h>
#include <halleyvs/simulation/scenario_keys.h>

#include "property_count.h"

namespace {

std::string refusal(const std::string &envelope)
{
  try {
    hvs::parseEnvelope(envelope, "envelope e.json");
  } catch (const hvs::Exception &e) {
    return e.getStringMessage();
  }
  return "(accepted)";
}

TEST(Campaign, TheEnvelopesRefusalsNameTheMemberAndTheValue)
{
  EXPECT_EQ(refusal("[1]"),
            "envelope e.json: expected a JSON object of scenario key paths and campaign members, got [1]");
  EXPECT_EQ(refusal("{\"robot.latency\": [0, 4]}"),
            "envelope e.json: robot.latency: not a scenario key of the table (docs/scenario.md) nor a campaign "
            "member (docs/campaign.md)");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": [0, 2000]}"),
            "envelope e.json: robot.latency_frames: the range [0, 2000] is outside the key's own range "
            "(robot.latency_frames: must be an integer in [0, 1000], got 2000)");
  EXPECT_EQ(refusal("{\"image.intensity_sigma\": [-1, 6]}"),
            "envelope e.json: image.intensity_sigma: the range [-1, 6] is outside the key's own range "
            "(image.intensity_sigma: must be a finite number >= 0, got -1)");
  EXPECT_EQ(refusal("{\"image.card_margin\": {\"choices\": [0, 0.5]}}"),
            "envelope e.json: image.card_margin: the choice 0.5 is outside the key's own range (image.card_margin: "
            "must be a finite number in [0, 0.1] (m), got 0.5)");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": [0.5, 2]}"),
            "envelope e.json: robot.latency_frames: the range [0.5, 2] is outside the key's own range "
            "(robot.latency_frames: must be an integer, got 0.5)");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": [4, 0]}"),
            "envelope e.json: robot.latency_frames: expected a range [lo, hi] with lo <= hi, got [4,0]");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": [0, 1, 2]}"),
            "envelope e.json: robot.latency_frames: expected a range [lo, hi] of two numbers or {\"choices\": "
            "[...]}, got [0,1,2]");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": 3}"),
            "envelope e.json: robot.latency_frames: expected a range [lo, hi] or {\"choices\": [...]}, got 3");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": {\"choices\": []}}"),
            "envelope e.json: robot.latency_frames: \"choices\" must be a non-empty array, got []");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": {\"choices\": [\"a\"]}}"),
            "envelope e.json: robot.latency_frames: a choice must be a number or a range [lo, hi], got \"a\"");
  EXPECT_EQ(refusal("{\"robot.lag_model\": {\"choices\": [\"continuous\", \"stepped\"]}}"),
            "envelope e.json: robot.lag_model: the choice 'stepped' is not one of its names (continuous, per_frame)");
  EXPECT_EQ(refusal("{\"robot.lag_model\": [0, 1]}"),
            "envelope e.json: robot.lag_model: a name key takes {\"choices\": [names]}, got [0,1]");
  EXPECT_EQ(refusal("{\"robot.lag_model\": {\"choices\": [1]}}"),
            "envelope e.json: robot.lag_model: a choice of a name key must be one of its names, got 1");
  EXPECT_EQ(refusal("{\"desired_pose.t\": [0, 1]}"),
            "envelope e.json: desired_pose.t: a vector3 key cannot be drawn (an envelope draws numbers, integers, "
            "names and occlusions)");
  EXPECT_EQ(refusal("{\"occlusions\": [0, 2]}"),
            "envelope e.json: occlusions: expected {\"count\": [lo, hi], \"from\": [lo, hi], \"frames\": [lo, hi]} "
            "of integers, got [0,2]");
  EXPECT_EQ(refusal("{\"occlusions\": {\"count\": [0, 2], \"from\": [0, 9], \"frames\": [5, 15]}}"),
            "envelope e.json: occlusions.from: expected integers >= 1, got [0,9]");
  EXPECT_EQ(refusal("{\"scene.dots\": [3, 5]}"),
            "envelope e.json: scene.dots: [3,5] is outside the member's own range: it takes integers in [3, 4]");
  EXPECT_EQ(refusal("{\"scene.size_m\": {\"choices\": [0.5]}}"),
            "envelope e.json: scene.size_m: 0.5 is outside the member's own range: it takes numbers in [0.02, 0.2] "
            "(m)");
  EXPECT_EQ(refusal("{\"robot.latency_frames\": [0, 1"), refusal("{\"robot.latency_frames\": [0, 1")); // stable
  EXPECT_EQ(refusal("{\"robot.latency_frames\": [0, 1").rfind("envelope e.json: not JSON (", 0), 0u);
}

// An envelope of random ranges over every number and integer key the base scenario can take without relating keys,
// the name keys, the occlusions and the campaign's members: each value drawn lies in its range or among its choices,
// and the scenario holds it.
TEST(Campaign, EveryDrawnValueLiesInsideTheEnvelope)
{
  std::mt19937_64 g(45);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto range = [&](double lo, double hi) {
    double a = lo + u(g) * (hi - lo), b = lo + u(g) * (hi - lo);
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  const auto num = [](double v) { return hvs::formatNumber(v); };
  struct Entry {
    std::string path;
    double lo, hi;
    bool integer;
  };
  std::vector<Entry> ranges;
  const auto [tl, th] = range(0.0, 0.3);
  ranges.push_back({"robot.time_constant_s", tl, th, false});
  const auto [ol, oh] = range(0.0, 0.01);
  ranges.push_back({"robot.odometry.scale_error", ol, oh, false});
  const auto [kl, kh] = range(0.0, 0.01);
  ranges.push_back({"robot.odometry.kinematic_error", kl, kh, false});
  const auto [il, ih] = range(0.0, 20.0);
  ranges.push_back({"image.intensity_sigma", il, ih, false});
  const auto [fl, fh] = range(0.0, 0.02);
  ranges.push_back({"reach.focal_sigma", fl, fh, false});
  ranges.push_back({"robot.latency_frames", std::floor(u(g) * 3), 3 + std::floor(u(g) * 4), true});
  ranges.push_back({"image.room_gray", 100 + std::floor(u(g) * 50), 160 + std::floor(u(g) * 90), true});
  const auto [sl, sh] = range(0.05, 0.1);
  ranges.push_back({"scene.size_m", sl, sh, false});
  const auto [dl, dh] = range(0.4, 0.7);
  ranges.push_back({"scene.distance_m", dl, dh, false});
  const auto [al, ah] = range(-180, 180);
  ranges.push_back({"scene.turn_deg", al, ah, false});
  std::string text = "{";
  for (const Entry &e : ranges)
    text += "\"" + e.path + "\": [" + num(e.lo) + ", " + num(e.hi) + "], ";
  text += "\"scene.dots\": {\"choices\": [3, 4]}, \"image.blur_sigma_px\": {\"choices\": [0, [0.5, 1.5], 3]}, "
          "\"robot.lag_model\": {\"choices\": [\"per_frame\"]}, "
          "\"occlusions\": {\"count\": [1, 3], \"from\": [10, 50], \"frames\": [2, 9]}}";
  const hvs::Envelope env = hvs::parseEnvelope(text, "random envelope");
  const std::vector<std::string> columns = hvs::campaignColumns(env);
  ASSERT_EQ(columns.size(), ranges.size() + 4);
  const auto runs = static_cast<std::size_t>(hvs_test::propertyCount(300));
  std::set<double> blurs;
  for (std::size_t i = 0; i < runs; ++i) {
    const hvs::CampaignDraw d = hvs::drawCampaignRun(env, 99, i);
    ASSERT_EQ(d.values.size(), columns.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::string &v = d.values[c];
      for (const Entry &e : ranges)
        if (e.path == columns[c]) {
          const double x = std::stod(v);
          EXPECT_GE(x, e.lo) << e.path << " run " << i;
          EXPECT_LE(x, e.hi) << e.path << " run " << i;
          if (e.integer) {
            EXPECT_EQ(x, std::floor(x)) << e.path;
          }
        }
      if (columns[c] == "scene.dots") {
        EXPECT_TRUE(v == "3" || v == "4");
      }
      if (columns[c] == "image.blur_sigma_px") {
        const double x = std::stod(v);
        EXPECT_TRUE(x == 0 || x == 3 || (x >= 0.5 && x <= 1.5)) << x;
        blurs.insert(x == 0 || x == 3 ? x : 1.0);
        EXPECT_EQ(d.scenario.image.blur_sigma_px, x);
      }
      if (columns[c] == "robot.lag_model") {
        EXPECT_EQ(v, "per_frame");
      }
    }
    const hvs::Scenario &s = d.scenario;
    EXPECT_EQ(s.robot.lag_model, hvs::LagModel::PerFrame);
    EXPECT_GE(s.robot.time_constant_s, tl);
    EXPECT_LE(s.robot.time_constant_s, th);
    EXPECT_GE(s.occlusions.size(), 1u);
    EXPECT_LE(s.occlusions.size(), 3u);
    for (const hvs::Occlusion &o : s.occlusions) {
      EXPECT_GE(o.dot, 1u);
      EXPECT_LE(o.dot, s.target_points.size());
      EXPECT_GE(o.from, 10u);
      EXPECT_LE(o.from, 50u);
      EXPECT_GE(o.frames, 2u);
      EXPECT_LE(o.frames, 9u);
    }
    EXPECT_NEAR(s.desired_pose.t[2],
                std::stod(d.values[std::find(columns.begin(), columns.end(), "scene.distance_m") - columns.begin()]),
                0.0);
    // the scene: dot 1 on the optical axis at the goal, every dot on the circle of the drawn diameter
    const double size =
        std::stod(d.values[std::find(columns.begin(), columns.end(), "scene.size_m") - columns.begin()]);
    EXPECT_EQ(s.target_points[0][0], 0.0);
    for (const auto &p : s.target_points)
      EXPECT_NEAR(std::hypot(p[0] - 0.5 * size, p[1]), 0.5 * size, 1e-12);
    EXPECT_NO_THROW(hvs::validateScenario(s));
  }
  EXPECT_EQ(blurs.size(), 3u); // each choice drawn
}

TEST(Campaign, ARunsDrawDependsOnItsSeedAndIndexAloneAndEachMemberOnItsOwnStream)
{
  const hvs::Envelope a =
      hvs::parseEnvelope("{\"robot.latency_frames\": [0, 4], \"image.intensity_sigma\": [0, 6]}", "a");
  const hvs::Envelope b = hvs::parseEnvelope(
      "{\"robot.latency_frames\": [0, 4], \"image.intensity_sigma\": [0, 6], \"robot.time_constant_s\": [0, 0.2]}",
      "b");
  const std::string later = hvs::scenarioToJson(hvs::drawCampaignRun(a, 5, 17).scenario);
  for (std::size_t i = 0; i < 17; ++i)
    hvs::drawCampaignRun(a, 5, i);
  EXPECT_EQ(hvs::scenarioToJson(hvs::drawCampaignRun(a, 5, 17).scenario), later);
  for (std::size_t i = 0; i < 50; ++i) {
    const hvs::CampaignDraw da = hvs::drawCampaignRun(a, 5, i), db = hvs::drawCampaignRun(b, 5, i);
    EXPECT_EQ(da.values[0], db.values[0]); // robot.time_constant_s comes after in the table's order
    EXPECT_EQ(da.scenario.image.intensity_sigma, db.scenario.image.intensity_sigma);
    EXPECT_EQ(da.scenario.robot.latency_frames, db.scenario.robot.latency_frames);
    EXPECT_EQ(da.scenario.initial_pose.t, db.scenario.initial_pose.t);
    EXPECT_EQ(da.scenario.noise.seed, db.scenario.noise.seed);
  }
  EXPECT_NE(hvs::scenarioToJson(hvs::drawCampaignRun(a, 6, 17).scenario), later);
  // the envelope's hash (runs.csv's line 1): what is drawn, not its description nor its layout
  const hvs::Envelope c = hvs::parseEnvelope(
      "{\"description\": \"x\",\n \"image.intensity_sigma\": [0, 6], \"robot.latency_frames\": [0,4]}", "c");
  EXPECT_EQ(c.hash, a.hash);
  EXPECT_NE(b.hash, a.hash);
}

TEST(Campaign, TheBoundsAreTheirClosedForms)
{
  for (std::size_t n : {1u, 2u, 20u, 200u, 1000u}) {
    const double dn = static_cast<double>(n);
    EXPECT_NEAR(hvs::clopperPearsonUpper(0, n), 1.0 - std::pow(0.05, 1.0 / dn), 1e-15) << n;
    EXPECT_NEAR(hvs::clopperPearsonLower(n, n), std::pow(0.05, 1.0 / dn), 1e-15) << n;
    EXPECT_EQ(hvs::clopperPearsonLower(0, n), 0.0);
    EXPECT_EQ(hvs::clopperPearsonUpper(n, n), 1.0);
    if (n >= 2) {
      // P(X >= 1) = 1 - (1 - p)^n = 0.05; P(X <= n - 1) = 1 - p^n = 0.05
      EXPECT_NEAR(hvs::clopperPearsonLower(1, n), 1.0 - std::pow(0.95, 1.0 / dn), 1e-12) << n;
      EXPECT_NEAR(hvs::clopperPearsonUpper(n - 1, n), std::pow(0.95, 1.0 / dn), 1e-12) << n;
    }
  }
  EXPECT_NEAR(hvs::clopperPearsonUpper(0, 1000), 0.002991, 5e-7); // the 0.30 %
  EXPECT_NEAR(hvs::clopperPearsonUpper(0, 20), 0.1391, 5e-5);     // and its 14 %
  // k = 1: (1 - p)^n + n p (1 - p)^(n - 1) = 0.05 at the bound
  const double p = hvs::clopperPearsonUpper(1, 100);
  EXPECT_NEAR(std::pow(1 - p, 100) + 100 * p * std::pow(1 - p, 99), 0.05, 1e-12);
  EXPECT_THROW(hvs::clopperPearsonUpper(3, 2), hvs::Exception);
  EXPECT_THROW(hvs::clopperPearsonLower(0, 0), hvs::Exception);
}

hvs::CampaignRow fakeRow(std::size_t run, const std::string &outcome, double t, double time, bool bound)
{
  hvs::CampaignRow r;
  r.run = run;
  r.values = {std::to_string(run % 5)};
  r.outcome = outcome;
  r.stage = outcome == "error" ? "" : "reached";
  r.status = outcome == "error" ? "" : "converged";
  r.iterations = outcome == "error" ? 0 : 100 + static_cast<unsigned int>(run);
  r.t_err_mm = t;
  r.r_err_deg = 0.01;
  r.time_to_goal_s = time;
  r.has_bound = bound;
  r.bound_t_mm = 0.5;
  r.bound_r_deg = 0.05;
  return r;
}

TEST(Campaign, ShardsMergedAreTheUnshardedFileAndTheSummaryCountsIt)
{
  const hvs::Envelope env = hvs::parseEnvelope("{\"robot.latency_frames\": [0, 4]}", "e");
  const std::string outcomes[] = {"reached", "arrived", "arrived", "lost", "reached", "error", "unconfirmed"};
  std::vector<hvs::CampaignRow> all;
  for (std::size_t i = 0; i < 7; ++i)
    all.push_back(fakeRow(i, outcomes[i], i == 2 ? 0.7 : 0.3, outcomes[i] == "reached" ? 1.0 + i : -1.0,
                          outcomes[i] == "arrived" || outcomes[i] == "reached"));
  const std::string meta = hvs::campaignMetadata(env, 3, 7), header = hvs::campaignCsvHeader(env);
  EXPECT_EQ(header, "run,robot.latency_frames,outcome,stage,status,iterations,t_err_mm,r_err_deg,time_to_goal_s,"
                    "bound_t_mm,bound_r_deg");
  const std::string whole = hvs::campaignCsv(meta, header, {}, all);
  std::vector<std::pair<std::string, std::string>> parts;
  for (unsigned int k = 3; k >= 1; --k) {
    std::vector<hvs::CampaignRow> rows;
    for (const auto &r : all)
      if (hvs::inShard(r.run, {k, 3}))
        rows.push_back(r);
    parts.emplace_back("part" + std::to_string(k), hvs::campaignCsv(meta, header, {k, 3}, rows));
  }
  EXPECT_EQ(hvs::mergeCampaignCsvs(parts), whole);
  const auto refused = [](const std::vector<std::pair<std::string, std::string>> &p) {
    try {
      hvs::mergeCampaignCsvs(p);
    } catch (const hvs::Exception &e) {
      return e.getStringMessage();
    }
    return std::string("(merged)");
  };
  EXPECT_EQ(refused({parts[0], parts[1]}), "shard 1/3 is missing");
  EXPECT_EQ(refused({parts[0], parts[1], parts[1]}), "part2: shard 2/3 given twice");
  auto corrupt = parts;
  corrupt[2].second[corrupt[2].second.find(",reached,") + 1] = 'R';
  EXPECT_EQ(refused(corrupt).rfind("part1: corrupt: its last line does not match the rows above it", 0), 0u);
  EXPECT_EQ(refused({{"w", whole}}), "w: not a part of a campaign (its first lines are not \"# hvs-campaign 1; "
                                     "...\" and \"# shard K/M\")");
  // the summary of that file, counted here by hand: 2 reached (times 1 and 5: median 3), 2 arrived of which one
  // (0.3 <= 0.5 mm) within its bound, 1 lost, 1 error, 1 unconfirmed, none falsely reached
  const std::string s = hvs::campaignSummary(whole);
  const double up = 1.0 - std::pow(0.05, 1.0 / 7.0);
  const double lo = hvs::clopperPearsonLower(2, 7);
  // P(X >= 2 | 7, lo) = 0.05
  EXPECT_NEAR(1.0 - std::pow(1 - lo, 7) - 7 * lo * std::pow(1 - lo, 6), 0.05, 1e-12);
  for (const char *count :
       {"\"runs\": 7,", "\"reached\": 2,", "\"false_reached\": 0,", "\"arrived\": 2,", "\"unconfirmed\": 1,",
        "\"dwell_limit\": 0,", "\"lost\": 1,", "\"diverged\": 0,", "\"not_finished\": 0,", "\"errors\": 1,",
        "\"arrived_within_bound\": 1,", "\"median_time_s\": 3\n}"})
    EXPECT_NE(s.find(count), std::string::npos) << count << " in\n" << s;
  EXPECT_EQ(std::stod(s.substr(s.find("\"false_reached_upper95\": ") + 25)), up);
  EXPECT_EQ(std::stod(s.substr(s.find("\"reached_lower95\": ") + 19)), lo);
}

} // namespace
