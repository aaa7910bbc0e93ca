/**
 * @file campaign.h
 * @brief A safety campaign: N runs of Reach, each drawn at random from an envelope of labs (the scene, the start, the
 *        robot's, the camera's and the calibration's imperfections), counted and bounded (Clopper-Pearson), every
 *        failure kept as a scenario file that hvs-servo replays.
 *
 * The envelope (a JSON object, data/lab-envelope.json, its schema data/lab-envelope.schema.json from
 * envelopeSchema()) has two kinds of members:
 *   - a scenario key path of the table (scenario_keys.h), drawn for every run: a range `[lo, hi]` (uniform; an integer
 *     key draws an integer of [lo, hi], each as likely) or `{"choices": [a, b, ...]}` (one of them, each as likely;
 *     a choice of a number key may itself be a range `[lo, hi]`); a name key takes choices of its names only, the
 *     occlusions key `{"count": [lo, hi], "from": [lo, hi], "frames": [lo, hi]}` (that many occlusions, each of one
 *     dot drawn among the target's, from an iteration of `from`, for a number of frames of `frames`). Every bound and
 *     every choice must lie in the key's own range;
 *   - a member of the campaign's own table (envelopeMembers(): the scene, the start, the calibration's errors told
 *     relative to the truth), drawn the same way within its own range.
 * A key the envelope does not name keeps the campaign's base scenario (campaignBase()); a member it does not name keeps
 * its default. A new key of the scenario table is a new line of an envelope, nothing more.
 *
 * The draw of run i of seed S (drawCampaignRun()): each member and key draws from its own stream, the splitmix64
 * sequence started at splitmix64(r ^ fnv1a(name)) with r = splitmix64(splitmix64(S) ^ i): a run depends on (S, i)
 * only, never on threads or shards, and adding a member to an envelope changes no other member's draws. The scene is
 * drawn again (its stream goes on) until every dot lies kImageMargin px inside the image at the goal. The run's
 * noise.seed is splitmix64(r ^ fnv1a("noise.seed")).
 *
 * The scene: the dots (scene.dots) on a circle of diameter scene.size_m, dot 1 at the target frame's origin, the
 * others at angles drawn uniformly on the circle at least 40 deg apart from each other and from dot 1, numbered
 * counterclockwise seen from the camera (as the paper's target); the goal
 * cdMo is parallel to the target at scene.distance_m with dot 1 on the optical axis, turned about it by
 * scene.turn_deg: a singular goal (the camera's centre above a point of the dots' circle, Michel and Rives). The
 * start is start.translation_mm and start.rotation_deg from it (sampleInitialPose(), directions uniform).
 *
 * A run (runCampaignRun()) is runServo() of makeController("Reach") on the drawn scenario as scenarioToJson() writes
 * it and parseScenario() reads it back: exactly what `hvs-servo --scenario` runs from its failure file. Its outcome:
 * error (the scenario or the controller threw), reached (stage reached, the final errors within the task's
 * tolerance), false-reached (stage reached, outside it), arrived (the stage of that name: the task went to the goal it
 * could not confirm), unconfirmed, dwell-limit, lost (lost-tracking), diverged, or not-finished (anything else).
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/scenario_keys.h>
#include <halleyvs/simulation/sweep.h>

namespace hvs {

/// The least distance of every dot from the image's border at the goal (px).
constexpr double kImageMargin = 30.0;

/// A member of the envelope that is not a scenario key: one row of envelopeMembers().
struct EnvelopeMember {
  std::string name;               ///< "scene.size_m"
  KeyType type = KeyType::Number; ///< Number or Integer
  std::string unit;               ///< "m", "deg", "mm", "px", "" ...
  double lo = 0.0;                ///< its own range's lower end: a draw must lie in [lo, hi]
  double hi = 0.0;                ///< its own range's upper end
  double default_value = 0.0;     ///< its value when the envelope does not name it
  std::string help;               ///< one line
};

/// The campaign's own members, in the order of runs.csv's columns.
const std::vector<EnvelopeMember> &envelopeMembers();

/// One alternative of an envelope entry: a value, or a range [lo, hi] drawn uniformly.
struct EnvelopeChoice {
  bool range = false;   ///< [lo, hi]
  double lo = 0.0;      ///< the value (number, integer), or the range's lower bound
  double hi = 0.0;      ///< the range's upper bound
  std::string name;     ///< a name key's value
  bool is_name = false; ///< a name
};

/// One member of an envelope.
struct EnvelopeEntry {
  std::string path;                    ///< the key path or the member's name
  bool is_key = false;                 ///< a scenario key (else a member of envelopeMembers())
  std::vector<EnvelopeChoice> choices; ///< one range, or the choices
  std::array<double, 6> occlusions{};  ///< the occlusions key: count, from, frames, each [lo, hi]
};

/// An envelope read from its file.
struct Envelope {
  std::vector<EnvelopeEntry> entries; ///< members of envelopeMembers() in their order, then keys in the table's
  std::uint64_t hash = 0; ///< fnv1a64 of its JSON as nlohmann-json dumps it (whitespace-free), without "description"
};

/// Reads an envelope (`source` prefixes every message: "envelope data/x.json: robot.latency_frames: ..."). Throws
/// hvs::Exception naming the member and the value for a key not in the table, a member not known, a key that cannot
/// be drawn, a malformed entry, or a bound or a choice outside the key's own range.
Envelope parseEnvelope(const std::string &json_text, const std::string &source = "envelope");
/// parseEnvelope() of a file (hvs::readFileBounded()).
Envelope loadEnvelope(const std::string &path);

/// The JSON Schema (draft 2020-12) of an envelope file, made from the key table and envelopeMembers().
std::string envelopeSchema();

/// What every run starts from before the envelope: Scenario{} with measurement image and reach.odometry measured.
Scenario campaignBase();

/// A drawn run: its scenario and the drawn values, one per column of campaignColumns().
struct CampaignDraw {
  Scenario scenario;               ///< the drawn scenario, as scenarioToJson() then parseScenario() give it back
  std::vector<std::string> values; ///< the drawn values as text, in the order of campaignColumns()
};

/// The drawn columns: the envelope's entries in their order (the occlusions key as "occlusions", its value
/// "dot:from:frames" separated by spaces).
std::vector<std::string> campaignColumns(const Envelope &envelope);

/// Draws run `index` of seed `seed` (see the file comment). Throws hvs::Exception if no scene fits the image in 1000
/// draws.
CampaignDraw drawCampaignRun(const Envelope &envelope, std::uint64_t seed, std::size_t index);

/// How one run ended (a row of runs.csv).
struct CampaignRow {
  std::size_t run = 0;             ///< its index
  std::vector<std::string> values; ///< the drawn values (CampaignDraw::values)
  std::string outcome;             ///< see the file comment
  std::string stage;               ///< the task's stage (toString(ReachStage)); empty for an error
  std::string status;              ///< the run's status (toString(RunStatus)); empty for an error
  unsigned int iterations = 0;     ///< rows recorded
  double t_err_mm = 0.0;           ///< final translation error (mm)
  double r_err_deg = 0.0;          ///< final rotation error (deg)
  double time_to_goal_s = -1.0;    ///< RunSummary::time_to_goal_s (< 0: not within 1 mm, 0.1 deg at the end)
  bool has_bound = false;          ///< stage reached or arrived: the task promised a bound
  double bound_t_mm = 0.0;         ///< its promise: sigmas times the predicted sigma (mm)
  double bound_r_deg = 0.0;        ///< (deg)
  std::string reason;              ///< the run's reason, or the error's message (not a CSV column)
  std::string scenario_json;       ///< the drawn scenario (scenarioToJson()), what a failure file holds
  std::string iterations_csv;      ///< the per-iteration CSV hvs-servo --output writes (failures only, else empty)
};

/// Whether the outcome keeps a failure file: false-reached, lost, diverged, error.
bool isFailure(const std::string &outcome);

/// The failure file of a run: its scenario_json with a first member "description" saying what the run was and how
/// it ended ("hvs-campaign run 12 of seed 1: lost (...)"), which the scenario's reader ignores.
std::string failureFile(const CampaignRow &row, std::uint64_t seed);

/// Called at every iteration of every run (the apps' interrupt check); what it throws stops the campaign.
using CampaignCheck = std::function<void()>;

/// Runs run `index` (see the file comment); `keep_rows`: the per-iteration CSV of a failure is kept.
CampaignRow runCampaignRun(const Envelope &envelope, std::uint64_t seed, std::size_t index,
                           const CampaignCheck &check = {});

/// Runs the runs of the shard on `threads` workers, rows in index order (independent of `threads`); the first
/// exception of `check` or `progress` stops them all and is rethrown (a run's own exception is its outcome error).
std::vector<CampaignRow> runCampaign(const Envelope &envelope, std::uint64_t seed, std::size_t runs,
                                     const Shard &shard = {}, unsigned int threads = 1,
                                     const SweepProgress &progress = {}, const CampaignCheck &check = {});

/// "# hvs-campaign 1; runs N; seed S; envelope fnv1a64 H"
std::string campaignMetadata(const Envelope &envelope, std::uint64_t seed, std::size_t runs);
/// run, the drawn columns, outcome,stage,status,iterations,t_err_mm,r_err_deg,time_to_goal_s,bound_t_mm,bound_r_deg
std::string campaignCsvHeader(const Envelope &envelope);
/// runs.csv (or a shard's part: its "# shard K/M" line and its trailer "# end of shard K/M: R rows, fnv1a64 H").
std::string campaignCsv(const std::string &metadata, const std::string &header, const Shard &shard,
                        const std::vector<CampaignRow> &rows);

/// Joins the shard parts (name, text) of one campaign, each part once, into the unsharded runs.csv byte for byte.
/// Throws hvs::Exception naming the file and the problem.
std::string mergeCampaignCsvs(const std::vector<std::pair<std::string, std::string>> &files);

/// The one-sided 95 % Clopper-Pearson upper bound of a rate after k events in n trials: the p with
/// P(X <= k | n, p) = 0.05 (1 - 0.05^(1/n) for k = 0; 1 for k = n). Precondition k <= n, n >= 1.
double clopperPearsonUpper(std::size_t k, std::size_t n, double alpha = 0.05);
/// The one-sided lower bound: the p with P(X >= k | n, p) = alpha (0 for k = 0; alpha^(1/n) for k = n).
double clopperPearsonLower(std::size_t k, std::size_t n, double alpha = 0.05);

/// summary.json from runs.csv's text: runs, each outcome's count, arrived_within_bound, false_reached_upper95,
/// reached_lower95, median_time_s (of the reached runs; null if none). Throws hvs::Exception on a malformed file.
std::string campaignSummary(const std::string &runs_csv, const std::string &name = "runs.csv");

} // namespace hvs
