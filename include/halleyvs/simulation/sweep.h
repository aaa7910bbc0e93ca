/**
 * @file sweep.h
 * @brief Monte Carlo sweep of the convergence domain: initial poses sampled in shells around the desired
 *        pose, every law from each, one CSV row per run, sharding and merging, and the summary statistics.
 *
 * Shells: each shell is one (translation radius r mm, rotation angle a deg) pair, radius-major
 * (shell = i_radius * n_angles + i_angle). A pose of a shell displaces the camera from its desired pose
 * by cdMc = (t = r u, R = exp(a w)), u and w two independent directions uniform on the unit sphere, so the
 * initial pose errors are exactly r and a: cMo = cdMc^-1 cdMo.
 *
 * Random streams (independent of threads and shards): the pose (shell, p) draws from a splitmix64
 * sequence whose state starts at splitmix64(splitmix64(splitmix64(seed) ^ shell) ^ p); a direction takes
 * two 53-bit uniforms z in [-1, 1) and phi in [0, 2 pi): (sqrt(1 - z^2) cos phi, sqrt(1 - z^2) sin phi, z);
 * u first, then w. The noise of the run (shell, p, k) is the stream noise_stream = 1 + (shell * poses + p)
 * * seeds + k of simulation.h with the scenario's noise.seed: all laws of one (shell, p, k) see the same
 * noise, and the same pose.
 *
 * Runs, in this fixed order: index = ((shell * poses + p) * seeds + k) * n_laws + law. Shard i/n (1 <= i
 * <= n) holds the runs with index % n == i - 1.
 *
 * CSV file: line 1 is the metadata "# hvs-sweep 1; runs N; ..." (every parameter and a hash of the
 * scenario), shard files have "# shard i/n" as line 2, then the header sweepCsvHeader() and one row per
 * run in index order; a shard file ends with "# end of shard i/n: R rows, fnv1a64 H" (R its rows, H the FNV-1a
 * hash of every byte above that line). Merging the n shards gives, byte for byte, the file of the unsharded sweep.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/simulation.h>

namespace hvs {

// ---- Statistics (also used by hvs-fig2) ----

/// Percentile p in [0, 1] by linear interpolation between order statistics (R's type 7).
/// Precondition: values not empty, p in [0, 1]; throws hvs::Exception otherwise.
double percentile(std::vector<double> values, double p);

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0; ///< lower bound
  double hi = 0.0; ///< upper bound
};

/// Wilson score interval of a binomial proportion successes / trials, z = 1.96 (95 %): centre
/// (k + z^2/2) / (n + z^2), half width z sqrt(k (n - k) / n + z^2/4) / (n + z^2). [0, 1] when trials = 0.
/// Precondition: successes <= trials; throws hvs::Exception otherwise.
Interval wilsonInterval(std::size_t successes, std::size_t trials, double z = 1.959963984540054);

// ---- The sweep ----

/// What to sweep. The scenario gives everything else (depth source, noise level, iterations, gains).
struct SweepConfig {
  std::vector<std::string> laws;       ///< law names (makeLaw()), in output order, >= 1, no repeats
  std::vector<double> radii_mm{1.0};   ///< translation radii (mm), finite, >= 0, >= 1 of them
  std::vector<double> angles_deg{0.5}; ///< rotation angles (deg), finite, in [0, 180), >= 1 of them
  unsigned int poses = 4;              ///< initial poses per shell, >= 1
  unsigned int seeds = 1;              ///< noise seeds per pose, >= 1
  std::uint64_t seed = 1;              ///< seed of the poses (the noise uses the scenario's noise.seed)
  StatusCriteria criteria;             ///< classification thresholds (the tolerances of `converged`)
  /// Stop each run once its status is decided (RunOptions::stop_early). Off (the default): every run goes to the
  /// scenario's iterations, and its status and errors are those at the end (slow drifts included). On is faster
  /// but biased wherever noise moves the camera in and out of the tolerance: on the paper's scenario (true depth,
  /// 1280 runs) it counted C `converged` in 26 of 160 runs against 7 at the end, K 27 against 1; at the centered
  /// circle under threshold 1e-6, M 13 of 80 against 65 (docs/sweep/README.md).
  bool stop_early = false;
};

/// The most runs one sweep may hold (validateSweepConfig()): 1e8 runs are some 18 CPU-days at 16 ms a run.
constexpr double kMaxSweepRuns = 1e8;

/// The largest sweep file (a part, a whole sweep) that hvs-sweep merge reads (bytes): 512 MiB, some 9 million rows
/// of about 55 bytes.
constexpr std::size_t kMaxSweepFileBytes = std::size_t{1} << 29;

/// Checks a configuration; throws hvs::Exception naming the field (as the app's option) and the value.
void validateSweepConfig(const SweepConfig &config);

/// One shell: the initial pose errors of its poses.
struct Shell {
  double radius_mm = 0.0; ///< translation error (mm)
  double angle_deg = 0.0; ///< rotation error (deg)
};

/// The shells, radius-major.
std::vector<Shell> sweepShells(const SweepConfig &config);

/// The initial camera pose cMo of pose `pose` of shell `shell` (see the file comment).
vpHomogeneousMatrix sampleInitialPose(const vpHomogeneousMatrix &cdMo, const Shell &s, std::uint64_t seed,
                                      std::size_t shell, std::size_t pose);

/// One run of the sweep, decoded from its index.
struct SweepRun {
  std::size_t index = 0; ///< run index (see the file comment)
  std::size_t shell = 0; ///< shell index
  unsigned int pose = 0; ///< pose within the shell
  unsigned int seed = 0; ///< noise seed within the pose, 0 .. seeds - 1
  std::size_t law = 0;   ///< index into SweepConfig::laws
};

/// Number of runs: shells x poses x seeds x laws.
std::size_t sweepRunCount(const SweepConfig &config);
/// Decodes a run index. Precondition: index < sweepRunCount(); throws hvs::Exception otherwise.
SweepRun sweepRun(const SweepConfig &config, std::size_t index);

/// One CSV row: a run and how it ended.
struct SweepRow {
  std::size_t run = 0;                         ///< run index
  std::size_t shell = 0;                       ///< shell index
  double radius_mm = 0.0;                      ///< initial translation error (mm)
  double angle_deg = 0.0;                      ///< initial rotation error (deg)
  unsigned int pose = 0;                       ///< pose within the shell
  unsigned int seed = 0;                       ///< noise seed within the pose
  std::string law;                             ///< law name
  RunStatus status = RunStatus::MaxIterations; ///< classification (StatusCriteria of the config)
  unsigned int iterations = 0; ///< iterations run (fewer if it diverged or, with stop_early, was decided)
  double t_err_mm = 0.0;       ///< final translation error (mm)
  double r_err_deg = 0.0;      ///< final rotation error (deg)
  double e_px = 0.0;           ///< final RMS image error (px)
  double peak_v_mps = 0.0;     ///< peak |(vx, vy, vz)| (m/s), before saturation
  double peak_w_dps = 0.0;     ///< peak |(wx, wy, wz)| (deg/s), before saturation
  double rank6_s = 0.0;        ///< time the control matrix had rank 6 (s)
  unsigned int saturated = 0;  ///< iterations whose twist was saturated
};

/// Called at every iteration of every run, on the thread running it; what it throws stops the run (and the sweep).
/// The apps pass their interrupt check (SIGINT, SIGTERM) here.
using SweepCheck = std::function<void()>;

/// Runs one run of the sweep (runServo() with the config's stop_early and criteria; `check` at every iteration).
SweepRow runSweepRun(const Scenario &scenario, const SweepConfig &config, std::size_t index,
                     const SweepCheck &check = {});

/// Part i of n of a sweep (1 <= index <= count); 1/1 is the whole sweep.
struct Shard {
  unsigned int index = 1; ///< which part, from 1
  unsigned int count = 1; ///< number of parts, >= 1
};

/// Parses "i/n" with 1 <= i <= n. Throws hvs::Exception "--shard: expected i/n with 1 <= i <= n, got '...'".
Shard parseShard(const std::string &text);
/// Whether run `index` belongs to the shard.
inline bool inShard(std::size_t index, const Shard &shard)
{
  return index % shard.count == shard.index - 1;
}

/// Called from the thread that called runSweep(), about 5 times a second and once at the end.
using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;

/**
 * @brief Runs the shard's runs on `threads` std::thread workers (>= 1) that pull run indices; returns the
 *        rows in index order. The rows do not depend on `threads`.
 *
 * The first exception (of a run, of `check` or of `progress`) stops the sweep: the other workers abandon their
 * runs at their next iteration, all are joined, and that exception is rethrown; no rows are returned.
 */
std::vector<SweepRow> runSweep(const Scenario &scenario, const SweepConfig &config, const Shard &shard = {},
                               unsigned int threads = 1, const SweepProgress &progress = {},
                               const SweepCheck &check = {});

/// The metadata line (without "\n"): "# hvs-sweep 1; runs N; laws ...; ...; scenario fnv1a64 <hex>".
std::string sweepMetadata(const Scenario &scenario, const SweepConfig &config);
/// run,shell,radius_mm,angle_deg,pose,seed,law,status,iterations,t_err_mm,r_err_deg,e_px,peak_v_mps,
/// peak_w_dps,rank6_s,saturated_iterations
std::string sweepCsvHeader();
/// One row in the order of sweepCsvHeader() (no newline).
std::string sweepCsvRow(const SweepRow &row);
/// Parses a row. Throws hvs::Exception "<where>: ..." on a malformed row.
SweepRow parseSweepCsvRow(const std::string &line, const std::string &where);

/// The CSV file of a (part of a) sweep: metadata, the shard line unless 1/1, header, rows.
std::string sweepCsv(const std::string &metadata, const Shard &shard, const std::vector<SweepRow> &rows);

/// A sweep CSV file read back.
struct SweepFile {
  std::string metadata;           ///< line 1
  std::size_t runs = 0;           ///< N of the metadata
  Shard shard;                    ///< 1/1 when there is no shard line
  bool has_shard_line = false;    ///< whether line 2 is "# shard i/n"
  std::vector<std::string> lines; ///< the rows, as text
  std::vector<SweepRow> rows;     ///< the rows, parsed
};

/// Parses a sweep CSV (`name` prefixes the messages). Checks the metadata (its run count is its grid's), shard
/// line, header, that the rows are exactly the shard's run indices in order, that each row's shell, radius_mm,
/// angle_deg, pose, seed and law are its run's in the grid of line 1, and a shard file's last line (row count and
/// hash). Throws hvs::Exception naming the file and the first line that does not belong.
SweepFile parseSweepCsv(const std::string &text, const std::string &name);

/**
 * @brief Joins the shard files (name, text) into the file of the unsharded sweep. Every input must be a
 *        shard file of the same sweep (same metadata, same n), each part 1..n exactly once; with shards > 0,
 *        n must also equal `shards` (the size of the job array that wrote them). Throws hvs::Exception naming
 *        the file and the problem (not a shard, corrupt, different sweep, other n, overlap, missing part).
 */
std::string mergeSweepCsvs(const std::vector<std::pair<std::string, std::string>> &files, unsigned int shards = 0);

/**
 * @brief Summary per law and shell (laws in the order they first appear, shells in index order): runs,
 *        count of each status, convergence rate (status converged) with its 95 % Wilson interval, image rate
 *        (converged or wrong-pose: the image error ended at the noise level, wherever the camera is) with its
 *        interval, median and 90th percentile of the final translation and rotation errors over all runs.
 */
std::string sweepSummaryCsv(const std::vector<SweepRow> &rows);

} // namespace hvs
