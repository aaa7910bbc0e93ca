#include <halleyvs/simulation/sweep.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/control_law.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>

#include "splitmix.h"

namespace hvs {
namespace {

using detail::fnv1a;
using detail::hex64;
using detail::SplitMix;
using detail::splitmix64;

std::string joinNumbers(const std::vector<double> &v)
{
  std::string s;
  for (double x : v)
    s += (s.empty() ? "" : ",") + formatNumber(x);
  return s;
}

// The trailer of a part file: "# end of shard i/n: R rows, fnv1a64 <hash of every byte above this line>".
std::string shardTrailer(const Shard &shard, std::size_t rows, const std::string &above)
{
  return "# end of shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + ": " +
         std::to_string(rows) + " rows, fnv1a64 " + hex64(fnv1a(above));
}

// The grid a metadata line describes, each value as the rows write it (formatNumber()).
struct Grid {
  std::vector<std::string> laws, radii, angles;
  std::size_t poses = 0, seeds = 0;
};

RunStatus statusFromString(const std::string &s, const std::string &where)
{
  for (auto st : kRunStatuses)
    if (toString(st) == s)
      return st;
  throw Exception(where + ": unknown status '" + excerpt(s) + "'");
}

std::vector<std::string> splitOn(const std::string &s, char sep)
{
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = s.find(sep, start);
    out.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos)
      return out;
    start = p + 1;
  }
}

double toDouble(const std::string &s, const std::string &where)
{
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(s, &used);
  } catch (const std::exception &) {
    used = 0;
  }
  if (s.empty() || used != s.size() || !std::isfinite(x))
    throw Exception(where + ": expected a finite number, got '" + excerpt(s) + "'");
  return x;
}

unsigned long long toUnsigned(const std::string &s, const std::string &where)
{
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
    throw Exception(where + ": expected an unsigned integer, got '" + excerpt(s) + "'");
  return std::stoull(s);
}

// The grid of the metadata line (sweepMetadata()): laws, radii_mm, angles_deg, poses, seeds; N must be their product.
Grid gridOf(const std::string &metadata, std::size_t runs, const std::string &name)
{
  Grid g;
  bool poses = false, seeds = false;
  for (const std::string &field : splitOn(metadata, ';')) {
    const std::size_t from = field.find_first_not_of(' '), space = field.find(' ', from);
    if (from == std::string::npos || space == std::string::npos)
      continue;
    const std::string key = field.substr(from, space - from), value = field.substr(space + 1);
    if (key == "laws")
      g.laws = splitOn(value, ',');
    else if (key == "radii_mm")
      g.radii = splitOn(value, ',');
    else if (key == "angles_deg")
      g.angles = splitOn(value, ',');
    else if (key == "poses" && !poses)
      poses = true, g.poses = static_cast<std::size_t>(toUnsigned(value, name + ": line 1, poses"));
    else if (key == "seeds" && !seeds)
      seeds = true, g.seeds = static_cast<std::size_t>(toUnsigned(value, name + ": line 1, seeds"));
  }
  if (g.laws.empty() || g.radii.empty() || g.angles.empty() || g.poses == 0 || g.seeds == 0)
    throw Exception(name + ": line 1: expected laws, radii_mm, angles_deg, poses and seeds, got '" + excerpt(metadata) +
                    "'");
  const double product = static_cast<double>(g.laws.size()) * static_cast<double>(g.radii.size()) *
                         static_cast<double>(g.angles.size()) * static_cast<double>(g.poses) *
                         static_cast<double>(g.seeds);
  if (product != static_cast<double>(runs) ||
      g.laws.size() * g.radii.size() * g.angles.size() * g.poses * g.seeds != runs)
    throw Exception(name + ": line 1: runs " + std::to_string(runs) + ", but its grid has " + formatNumber(product) +
                    " (" + std::to_string(g.radii.size() * g.angles.size()) + " shells x " + std::to_string(g.poses) +
                    " poses x " + std::to_string(g.seeds) + " seeds x " + std::to_string(g.laws.size()) + " laws)");
  return g;
}

// Checks that the fields of a row that name its run (shell, radius_mm, angle_deg, pose, seed, law) are those of run
// `index` of the grid; throws "<where>: run <index> is ..., the row says ..." naming the first field that is not.
void checkRowInGrid(const std::vector<std::string> &f, const Grid &g, std::size_t index, const std::string &where)
{
  std::size_t rest = index;
  const std::size_t law = rest % g.laws.size();
  rest /= g.laws.size();
  const std::size_t seed = rest % g.seeds;
  rest /= g.seeds;
  const std::size_t pose = rest % g.poses, shell = rest / g.poses;
  const std::string expected[6] = {std::to_string(shell),
                                   g.radii[shell / g.angles.size()],
                                   g.angles[shell % g.angles.size()],
                                   std::to_string(pose),
                                   std::to_string(seed),
                                   g.laws[law]};
  static const char *const names[6] = {"shell", "radius_mm", "angle_deg", "pose", "seed", "law"};
  for (std::size_t k = 0; k < 6; ++k)
    if (f[k + 1] != expected[k])
      throw Exception(where + ": run " + std::to_string(index) + " has " + names[k] + " " + expected[k] +
                      " in this sweep, the row says '" + excerpt(f[k + 1]) + "' (the row is not this sweep's)");
}

} // namespace

// ---------------------------------------------------------------------------------------------------
double percentile(std::vector<double> v, double p)
{
  // Precondition: values not empty, p in [0, 1].
  if (v.empty() || !(p >= 0.0 && p <= 1.0))
    throw Exception("hvs::percentile: needs values and p in [0, 1], got " + std::to_string(v.size()) +
                    " values and p = " + formatNumber(p));
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const std::size_t lo = static_cast<std::size_t>(h);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Interval wilsonInterval(std::size_t k, std::size_t n, double z)
{
  // Precondition: successes <= trials.
  if (k > n)
    throw Exception("hvs::wilsonInterval: successes must be <= trials, got " + std::to_string(k) + " > " +
                    std::to_string(n));
  if (n == 0)
    return {0.0, 1.0};
  const double kn = static_cast<double>(k), nn = static_cast<double>(n), z2 = z * z;
  const double centre = (kn + z2 / 2.0) / (nn + z2);
  const double half = z * std::sqrt(kn * (nn - kn) / nn + z2 / 4.0) / (nn + z2);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// ---------------------------------------------------------------------------------------------------
void validateSweepConfig(const SweepConfig &c)
{
  if (c.laws.empty())
    throw Exception("--laws: needs at least one law, got none");
  const auto names = controllerNames();
  std::string list;
  for (const auto &n : names)
    list += (list.empty() ? "" : ", ") + n;
  for (std::size_t i = 0; i < c.laws.size(); ++i) {
    if (std::find(names.begin(), names.end(), c.laws[i]) == names.end())
      throw Exception("--laws: unknown law '" + excerpt(c.laws[i]) + "' (expected " + list + ")");
    const auto before = c.laws.begin() + static_cast<long>(i);
    if (std::find(c.laws.begin(), before, c.laws[i]) != before)
      throw Exception("--laws: law '" + excerpt(c.laws[i]) + "' given twice");
  }
  if (c.radii_mm.empty())
    throw Exception("--radii-mm: needs at least one radius, got none");
  for (double r : c.radii_mm)
    if (!std::isfinite(r) || r < 0.0)
      throw Exception("--radii-mm: each radius must be a finite number >= 0, got " + formatNumber(r));
  if (c.angles_deg.empty())
    throw Exception("--angles-deg: needs at least one angle, got none");
  for (double a : c.angles_deg)
    if (!std::isfinite(a) || a < 0.0 || a >= 180.0)
      throw Exception("--angles-deg: each angle must be a finite number in [0, 180), got " + formatNumber(a));
  if (c.poses < 1)
    throw Exception("--poses: must be an integer >= 1, got " + std::to_string(c.poses));
  if (c.seeds < 1)
    throw Exception("--seeds: must be an integer >= 1, got " + std::to_string(c.seeds));
  if (!(c.criteria.t_tol_mm > 0.0) || !std::isfinite(c.criteria.t_tol_mm))
    throw Exception("--t-tol-mm: must be a finite number > 0, got " + formatNumber(c.criteria.t_tol_mm));
  if (!(c.criteria.r_tol_deg > 0.0) || !std::isfinite(c.criteria.r_tol_deg))
    throw Exception("--r-tol-deg: must be a finite number > 0, got " + formatNumber(c.criteria.r_tol_deg));
  // Each factor is bounded, their product too (a product of bounded factors could still be 1e13 runs: days of
  // enumerating indices before the first run). In double: no overflow.
  const double runs = static_cast<double>(c.radii_mm.size()) * static_cast<double>(c.angles_deg.size()) *
                      static_cast<double>(c.poses) * static_cast<double>(c.seeds) * static_cast<double>(c.laws.size());
  if (runs > kMaxSweepRuns)
    throw Exception("--poses, --seeds: the sweep would have " + formatNumber(runs) + " runs (" +
                    std::to_string(c.radii_mm.size() * c.angles_deg.size()) + " shells x " + std::to_string(c.poses) +
                    " poses x " + std::to_string(c.seeds) + " seeds x " + std::to_string(c.laws.size()) +
                    " laws), more than " + formatNumber(kMaxSweepRuns) + ": split it into several sweeps");
}

std::vector<Shell> sweepShells(const SweepConfig &c)
{
  std::vector<Shell> s;
  for (double r : c.radii_mm)
    for (double a : c.angles_deg)
      s.push_back({r, a});
  return s;
}

vpHomogeneousMatrix sampleInitialPose(const vpHomogeneousMatrix &cdMo, const Shell &s, std::uint64_t seed,
                                      std::size_t shell, std::size_t pose)
{
  const std::uint64_t shell_stream = splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(shell));
  SplitMix rng(splitmix64(shell_stream ^ static_cast<std::uint64_t>(pose)));
  const std::array<double, 3> u = rng.direction(), w = rng.direction();
  const double r = s.radius_mm / 1000.0, a = vpMath::rad(s.angle_deg);
  const vpHomogeneousMatrix cdMc(vpTranslationVector(r * u[0], r * u[1], r * u[2]),
                                 vpThetaUVector(a * w[0], a * w[1], a * w[2]));
  return cdMc.inverse() * cdMo;
}

std::size_t sweepRunCount(const SweepConfig &c)
{
  return c.radii_mm.size() * c.angles_deg.size() * c.poses * c.seeds * c.laws.size();
}

SweepRun sweepRun(const SweepConfig &c, std::size_t index)
{
  // Precondition: index < sweepRunCount().
  if (index >= sweepRunCount(c))
    throw Exception("hvs::sweepRun: run index must be < " + std::to_string(sweepRunCount(c)) + ", got " +
                    std::to_string(index));
  SweepRun r;
  r.index = index;
  r.law = index % c.laws.size();
  index /= c.laws.size();
  r.seed = static_cast<unsigned int>(index % c.seeds);
  index /= c.seeds;
  r.pose = static_cast<unsigned int>(index % c.poses);
  r.shell = index / c.poses;
  return r;
}

SweepRow runSweepRun(const Scenario &scenario, const SweepConfig &c, std::size_t index, const SweepCheck &check)
{
  const SweepRun run = sweepRun(c, index);
  const Shell shell{c.radii_mm[run.shell / c.angles_deg.size()], c.angles_deg[run.shell % c.angles_deg.size()]};
  SweepRow row;
  row.run = index;
  row.shell = run.shell;
  row.radius_mm = shell.radius_mm;
  row.angle_deg = shell.angle_deg;
  row.pose = run.pose;
  row.seed = run.seed;
  row.law = c.laws[run.law];

  const vpHomogeneousMatrix cMo = sampleInitialPose(scenario.desired_pose.matrix(), shell, c.seed, run.shell, run.pose);
  // A point behind the camera at the start is a divergence of this run, not a broken contract.
  if (!targetInFront(scenario, cMo)) {
    row.status = RunStatus::Diverged;
    row.t_err_mm = shell.radius_mm;
    row.r_err_deg = shell.angle_deg;
    return row;
  }
  Scenario sc = scenario;
  const vpTranslationVector t = cMo.getTranslationVector();
  const vpThetaUVector tu = cMo.getThetaUVector();
  for (unsigned int k = 0; k < 3; ++k) {
    sc.initial_pose.t[k] = t[k];
    sc.initial_pose.thetau_deg[k] = vpMath::deg(tu[k]);
  }
  RunOptions opt;
  opt.criteria = c.criteria;
  opt.stop_early = c.stop_early;
  opt.noise_stream = 1 + (static_cast<std::uint64_t>(run.shell) * c.poses + run.pose) * c.seeds + run.seed;
  const auto law = makeController(row.law, sc);
  RowCallback on_row;
  if (check)
    on_row = [&check](const IterationRow &) { check(); };
  const RunSummary m = runServo(sc, *law, opt, on_row);
  row.status = m.status;
  row.iterations = m.iterations;
  row.t_err_mm = m.t_err_mm;
  row.r_err_deg = m.r_err_deg;
  row.e_px = m.e_px;
  row.peak_v_mps = m.peak_v_mps;
  row.peak_w_dps = m.peak_w_dps;
  row.rank6_s = m.rank6_iterations * sc.servo.sampling_time;
  row.saturated = m.saturated_iterations;
  if (m.iterations == 0) { // diverged at iteration 0: the initial errors
    row.t_err_mm = shell.radius_mm;
    row.r_err_deg = shell.angle_deg;
  }
  return row;
}

// ---------------------------------------------------------------------------------------------------
Shard parseShard(const std::string &text)
{
  const std::string msg = "--shard: expected i/n with 1 <= i <= n, got '" + excerpt(text) + "'";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw Exception(msg);
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  auto digits = [](const std::string &s) {
    return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(a) || !digits(b))
    throw Exception(msg);
  Shard s;
  s.index = static_cast<unsigned int>(std::stoul(a));
  s.count = static_cast<unsigned int>(std::stoul(b));
  if (s.index < 1 || s.index > s.count)
    throw Exception(msg);
  return s;
}

std::vector<SweepRow> runSweep(const Scenario &scenario, const SweepConfig &config, const Shard &shard,
                               unsigned int threads, const SweepProgress &progress, const SweepCheck &check)
{
  validateScenario(scenario);
  validateSweepConfig(config);
  std::vector<std::size_t> indices;
  for (std::size_t i = 0, n = sweepRunCount(config); i < n; ++i)
    if (inShard(i, shard))
      indices.push_back(i);
  std::vector<SweepRow> rows(indices.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr first; // the first exception, in time
  std::mutex first_mutex;
  auto fail = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(first_mutex);
    if (!first)
      first = std::move(e);
    stop = true;
  };
  struct Stopped { // thrown into the runs of the other workers once the sweep stops
  };
  const SweepCheck checked = [&]() {
    if (stop)
      throw Stopped{};
    if (check)
      check();
  };
  auto worker = [&]() {
    for (std::size_t k = next++; k < indices.size() && !stop; k = next++) {
      try {
        rows[k] = runSweepRun(scenario, config, indices[k], checked);
      } catch (const Stopped &) {
      } catch (...) {
        fail(std::current_exception());
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  const std::size_t wanted = std::min<std::size_t>(std::max(1u, threads), std::max<std::size_t>(1, indices.size()));
  const unsigned int n_threads = static_cast<unsigned int>(wanted);
  for (unsigned int t = 0; t < n_threads; ++t)
    pool.emplace_back(worker);
  auto last = std::chrono::steady_clock::now();
  while (done < indices.size() && !stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto now = std::chrono::steady_clock::now();
    if (progress && done < indices.size() && now - last >= std::chrono::milliseconds(200)) {
      try {
        progress(done, indices.size());
      } catch (...) {
        fail(std::current_exception());
      }
      last = now;
    }
  }
  for (auto &t : pool)
    t.join();
  if (first)
    std::rethrow_exception(first);
  if (progress)
    progress(indices.size(), indices.size());
  return rows;
}

// ---------------------------------------------------------------------------------------------------
std::string sweepMetadata(const Scenario &scenario, const SweepConfig &c)
{
  Scenario s = scenario;
  s.initial_pose = s.desired_pose; // the sweep's initial poses are its own
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(fnv1a(scenarioToJson(s))));
  std::string laws;
  for (const auto &l : c.laws)
    laws += (laws.empty() ? "" : ",") + l;
  return "# hvs-sweep 1; runs " + std::to_string(sweepRunCount(c)) + "; laws " + laws + "; radii_mm " +
         joinNumbers(c.radii_mm) + "; angles_deg " + joinNumbers(c.angles_deg) + "; poses " + std::to_string(c.poses) +
         "; seeds " + std::to_string(c.seeds) + "; seed " + std::to_string(c.seed) + "; t_tol_mm " +
         formatNumber(c.criteria.t_tol_mm) + "; r_tol_deg " + formatNumber(c.criteria.r_tol_deg) + "; stop_early " +
         (c.stop_early ? "1" : "0") + "; depth " + toString(s.depth) + "; noise_px " + formatNumber(s.noise.sigma_px) +
         "; noise_seed " + std::to_string(s.noise.seed) + "; iterations " + std::to_string(s.servo.iterations) +
         "; scenario fnv1a64 " + hash;
}

std::string sweepCsvHeader()
{
  return "run,shell,radius_mm,angle_deg,pose,seed,law,status,iterations,t_err_mm,r_err_deg,e_px,peak_v_mps,"
         "peak_w_dps,rank6_s,saturated_iterations";
}

std::string sweepCsvRow(const SweepRow &r)
{
  return std::to_string(r.run) + "," + std::to_string(r.shell) + "," + formatNumber(r.radius_mm) + "," +
         formatNumber(r.angle_deg) + "," + std::to_string(r.pose) + "," + std::to_string(r.seed) + "," + r.law + "," +
         toString(r.status) + "," + std::to_string(r.iterations) + "," + formatNumber(r.t_err_mm) + "," +
         formatNumber(r.r_err_deg) + "," + formatNumber(r.e_px) + "," + formatNumber(r.peak_v_mps) + "," +
         formatNumber(r.peak_w_dps) + "," + formatNumber(r.rank6_s) + "," + std::to_string(r.saturated);
}

SweepRow parseSweepCsvRow(const std::string &line, const std::string &where)
{
  const std::vector<std::string> f = splitOn(line, ',');
  if (f.size() != 16)
    throw Exception(where + ": expected 16 fields, got " + std::to_string(f.size()));
  SweepRow r;
  r.run = static_cast<std::size_t>(toUnsigned(f[0], where + ", run"));
  r.shell = static_cast<std::size_t>(toUnsigned(f[1], where + ", shell"));
  r.radius_mm = toDouble(f[2], where + ", radius_mm");
  r.angle_deg = toDouble(f[3], where + ", angle_deg");
  r.pose = static_cast<unsigned int>(toUnsigned(f[4], where + ", pose"));
  r.seed = static_cast<unsigned int>(toUnsigned(f[5], where + ", seed"));
  r.law = f[6];
  r.status = statusFromString(f[7], where);
  r.iterations = static_cast<unsigned int>(toUnsigned(f[8], where + ", iterations"));
  r.t_err_mm = toDouble(f[9], where + ", t_err_mm");
  r.r_err_deg = toDouble(f[10], where + ", r_err_deg");
  r.e_px = toDouble(f[11], where + ", e_px");
  r.peak_v_mps = toDouble(f[12], where + ", peak_v_mps");
  r.peak_w_dps = toDouble(f[13], where + ", peak_w_dps");
  r.rank6_s = toDouble(f[14], where + ", rank6_s");
  r.saturated = static_cast<unsigned int>(toUnsigned(f[15], where + ", saturated_iterations"));
  return r;
}

std::string sweepCsv(const std::string &metadata, const Shard &shard, const std::vector<SweepRow> &rows)
{
  std::string s = metadata + "\n";
  if (shard.count > 1)
    s += "# shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + "\n";
  s += sweepCsvHeader() + "\n";
  for (const auto &r : rows)
    s += sweepCsvRow(r) + "\n";
  if (shard.count > 1)
    s += shardTrailer(shard, rows.size(), s) + "\n";
  return s;
}

SweepFile parseSweepCsv(const std::string &text, const std::string &file)
{
  const std::string name = excerpt(file, kMaxQuotedPath); // as the messages name it
  if (text.empty())
    throw Exception(name + ": empty file");
  if (text.back() != '\n')
    throw Exception(name + ": the last line has no newline (a truncated file?)");
  std::vector<std::string> lines = splitOn(text.substr(0, text.size() - 1), '\n');
  SweepFile f;
  const std::string magic = "# hvs-sweep 1; runs ";
  if (lines[0].compare(0, magic.size(), magic) != 0)
    throw Exception(name + ": not a hvs-sweep CSV (line 1 does not start with '" + magic + "')");
  f.metadata = lines[0];
  const std::string runs = lines[0].substr(magic.size(), lines[0].find(';', magic.size()) - magic.size());
  f.runs = static_cast<std::size_t>(toUnsigned(runs, name + ": line 1, runs"));
  const Grid grid = gridOf(lines[0], f.runs, name);
  std::size_t next = 1;
  if (lines.size() > 1 && lines[1].compare(0, 8, "# shard ") == 0) {
    try {
      f.shard = parseShard(lines[1].substr(8));
    } catch (const Exception &) {
      throw Exception(name + ": line 2: expected '# shard i/n' with 1 <= i <= n, got '" + excerpt(lines[1]) + "'");
    }
    f.has_shard_line = true;
    next = 2;
  }
  if (lines.size() <= next || lines[next] != sweepCsvHeader())
    throw Exception(name + ": line " + std::to_string(next + 1) + " is not the header '" + sweepCsvHeader() + "'");
  // A part ends with its trailer (sweepCsv()): its row count and the hash of every byte above it.
  std::size_t end = lines.size();
  const std::string trailer = "# end of shard ";
  const bool has_trailer = f.has_shard_line && lines.back().compare(0, trailer.size(), trailer) == 0;
  if (has_trailer)
    --end;
  std::size_t expected = f.shard.index - 1;
  for (std::size_t i = next + 1; i < end; ++i, expected += f.shard.count) {
    const std::string where = name + ": line " + std::to_string(i + 1);
    if (lines[i].compare(0, trailer.size(), trailer) == 0)
      throw Exception(where + ": '" + excerpt(lines[i]) + "' before the last line");
    SweepRow r = parseSweepCsvRow(lines[i], where);
    if (r.run != expected || expected >= f.runs)
      throw Exception(where + ": run " + std::to_string(r.run) + ", expected " +
                      (expected >= f.runs ? std::string("no more rows (") + std::to_string(f.runs) + " runs)"
                                          : std::to_string(expected)));
    checkRowInGrid(splitOn(lines[i], ','), grid, expected, where);
    f.rows.push_back(std::move(r));
    f.lines.push_back(std::move(lines[i]));
  }
  if (expected < f.runs)
    throw Exception(name + ": line " + std::to_string(end + 1) + ": run " + std::to_string(expected) +
                    " is missing, the file ends after " + std::to_string(f.rows.size()) + " rows of the shard's " +
                    std::to_string((f.runs - (f.shard.index - 1) + f.shard.count - 1) / f.shard.count) +
                    " (a truncated file?)");
  if (f.has_shard_line) {
    if (!has_trailer)
      throw Exception(name + ": no last line '" + trailer + std::to_string(f.shard.index) + "/" +
                      std::to_string(f.shard.count) +
                      ": ...' after the rows: the part was not "
                      "completed by hvs-sweep (a truncated file?) or an older hvs-sweep wrote it");
    const std::size_t above = text.size() - 1 - lines.back().size();
    const std::string want = shardTrailer(f.shard, f.rows.size(), text.substr(0, above));
    if (lines.back() != want)
      throw Exception(name + ": line " + std::to_string(lines.size()) + ": '" + excerpt(lines.back(), 100) +
                      "', but the lines above give '" + want + "': the part was changed after hvs-sweep wrote it");
  }
  return f;
}

std::string mergeSweepCsvs(const std::vector<std::pair<std::string, std::string>> &files, unsigned int shards)
{
  if (files.empty())
    throw Exception("merge: no input files");
  std::vector<SweepFile> parts;
  const auto nameOf = [&files](std::size_t k) { return excerpt(files[k].first, kMaxQuotedPath); };
  for (const auto &[name, text] : files) {
    parts.push_back(parseSweepCsv(text, name));
    if (!parts.back().has_shard_line)
      throw Exception(excerpt(name, kMaxQuotedPath) +
                      ": not a shard file (no '# shard i/n' line): it is already a whole sweep");
  }
  const unsigned int n = parts[0].shard.count;
  if (shards > 0 && n != shards)
    throw Exception(nameOf(0) + ": shard " + std::to_string(parts[0].shard.index) + "/" + std::to_string(n) +
                    ", but --shards is " + std::to_string(shards) + " (the size of the job array)");
  // Shard index -> part. A map, not a table of n entries: n comes from the files (up to 999999999).
  std::map<unsigned int, std::size_t> owner;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const auto &p = parts[k];
    if (p.metadata != parts[0].metadata)
      throw Exception(nameOf(k) + ": a different sweep from " + nameOf(0) + " (line 1 differs)");
    if (p.shard.count != n)
      throw Exception(nameOf(k) + ": shard " + std::to_string(p.shard.index) + "/" + std::to_string(p.shard.count) +
                      ", but " + nameOf(0) + " is a part of " + std::to_string(n));
    if (const auto it = owner.find(p.shard.index); it != owner.end())
      throw Exception("merge: overlap: " + nameOf(it->second) + " and " + nameOf(k) + " are both shard " +
                      std::to_string(p.shard.index) + "/" + std::to_string(n));
    owner[p.shard.index] = k;
  }
  if (owner.size() < n) { // the first 10 missing parts, then how many more
    std::string missing;
    std::size_t listed = 0;
    for (unsigned int i = 1; i <= n && listed < 10; ++i)
      if (owner.count(i) == 0) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(n);
        ++listed;
      }
    const std::size_t more = n - owner.size() - listed;
    throw Exception("merge: missing shard " + missing + (more ? " and " + std::to_string(more) + " more" : ""));
  }
  std::string out = parts[0].metadata + "\n" + sweepCsvHeader() + "\n";
  const std::size_t runs = parts[0].runs;
  for (std::size_t i = 0; i < runs; ++i) {
    const auto &p = parts[owner.at(static_cast<unsigned int>(i % n + 1))];
    out += p.lines[i / n] + "\n";
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------
std::string sweepSummaryCsv(const std::vector<SweepRow> &rows)
{
  std::vector<std::string> laws;
  std::map<std::size_t, Shell> shells;
  std::map<std::pair<std::string, std::size_t>, std::vector<const SweepRow *>> groups;
  for (const auto &r : rows) {
    if (std::find(laws.begin(), laws.end(), r.law) == laws.end())
      laws.push_back(r.law);
    shells[r.shell] = {r.radius_mm, r.angle_deg};
    groups[{r.law, r.shell}].push_back(&r);
  }
  std::ostringstream os;
  os << "law,shell,radius_mm,angle_deg,runs,converged,local-minimum,wrong-pose,diverged,max-iterations,lost-tracking,"
        "dwell-limit,convergence_rate,rate_lo95,rate_hi95,image_rate,image_lo95,image_hi95,t_err_mm_median,t_err_mm_"
        "p90,"
        "r_err_deg_median,r_err_deg_p90\n";
  for (const auto &law : laws)
    for (const auto &[shell, sh] : shells) {
      const auto it = groups.find({law, shell});
      if (it == groups.end())
        continue;
      const auto &g = it->second;
      std::map<RunStatus, std::size_t> count;
      std::vector<double> t, r;
      for (const SweepRow *row : g) {
        ++count[row->status];
        t.push_back(row->t_err_mm);
        r.push_back(row->r_err_deg);
      }
      const std::size_t n = g.size(), k = count[RunStatus::Converged];
      const std::size_t k_image = k + count[RunStatus::WrongPose];
      const Interval ci = wilsonInterval(k, n), ci_image = wilsonInterval(k_image, n);
      os << law << ',' << shell << ',' << formatNumber(sh.radius_mm) << ',' << formatNumber(sh.angle_deg) << ',' << n;
      for (auto st : kRunStatuses)
        os << ',' << count[st];
      os << ',' << formatNumber(static_cast<double>(k) / static_cast<double>(n)) << ',' << formatNumber(ci.lo) << ','
         << formatNumber(ci.hi) << ',' << formatNumber(static_cast<double>(k_image) / static_cast<double>(n)) << ','
         << formatNumber(ci_image.lo) << ',' << formatNumber(ci_image.hi) << ',' << formatNumber(percentile(t, 0.5))
         << ',' << formatNumber(percentile(t, 0.9)) << ',' << formatNumber(percentile(r, 0.5)) << ','
         << formatNumber(percentile(r, 0.9)) << '\n';
    }
  return os.str();
}

} // namespace hvs
