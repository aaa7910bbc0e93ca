// hvs-sweep: the convergence domain of the laws, by Monte Carlo (see include/halleyvs/sweep.h).
//   hvs-sweep --radii-mm 1,2,5 --angles-deg 0.5,1 --poses 4 --output sweep.csv
//   hvs-sweep --shard 2/3 ... --output part2.csv;  hvs-sweep merge part1.csv part2.csv part3.csv --output sweep.csv
// Writes FILE.csv (one row per run), and for a whole sweep FILE-summary.csv, FILE-rate.png, FILE-errors.png.
// Progress on stderr (a line redrawn on a terminal, a plain line every 5 s otherwise; --quiet: none).
// Exit status: 0 done, 1 output or plotting error, 2 bad option, scenario value or merge input (before any work),
// 130 / 143 interrupted by SIGINT / SIGTERM (e.g. a scheduler's time limit): the output file is not written, an
// earlier file under its name is kept, and no temporary file is left.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/sweep.h>

#include "../common/interrupt.h"
#include "../common/plot_script.h"
#include "../common/progress.h"
#include "../common/scenario_options.h"

namespace {

struct PlotOptions {
  std::string python = "/usr/bin/python3", script;
  bool no_plot = false;
  void add(CLI::App &app)
  {
    app.add_option("--python", python, "Interpreter with matplotlib (Debian's own)")->capture_default_str();
    app.add_option("--plot-script", script, "plot_sweep.py (default: installed share/halleyvs, else the source tree)");
    app.add_flag("--no-plot", no_plot, "Write the CSVs only");
  }
  void check() const
  {
    if (!no_plot && access(python.c_str(), X_OK) != 0)
      throw hvs::Exception("--python: not an executable file, got " + python);
  }
};

std::string readFile(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw hvs::Exception(vpException::ioError, path + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string stemOf(const std::string &csv)
{
  return csv.size() > 4 && csv.compare(csv.size() - 4, 4, ".csv") == 0 ? csv.substr(0, csv.size() - 4) : csv;
}

// Writes STEM-summary.csv from the CSV text as written (so a merged sweep gives the same summary), then the plots.
void writeSummaryAndPlots(const std::string &csv_path, const std::string &csv_text, const PlotOptions &po)
{
  const std::string stem = stemOf(csv_path);
  const hvs::SweepFile f = hvs::parseSweepCsv(csv_text, csv_path);
  hvs::writeFileAtomically(stem + "-summary.csv", f.metadata + "\n" + hvs::sweepSummaryCsv(f.rows));
  std::cout << "wrote " << csv_path << " and " << stem << "-summary.csv" << std::endl;
  if (po.no_plot)
    return;
  const std::string script = hvs_apps::findPlotScript(po.script, "plot_sweep.py");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(po.python.c_str(), po.python.c_str(), script.c_str(), csv_path.c_str(), (stem + "-summary.csv").c_str(),
          stem.c_str(), static_cast<char *>(nullptr));
    std::perror(("hvs-sweep: cannot run " + po.python).c_str());
    _exit(127);
  }
  int status = 0;
  const bool ok = pid > 0 && waitpid(pid, &status, 0) >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok)
    throw hvs::Exception(vpException::ioError, "plotting failed: " + po.python + " " + script + " " + csv_path);
  std::cout << "wrote " << stem << "-rate.png and " << stem << "-errors.png" << std::endl;
}

} // namespace

int main(int argc, char **argv)
{
  CLI::App app{"hvs-sweep: Monte Carlo sweep of the convergence domain of the control laws: initial poses in shells "
               "(translation radius x rotation angle) around the desired pose, every law from each, one CSV row per "
               "run, a summary (convergence rate with 95 % Wilson intervals, final errors) and plots. --seed S seeds "
               "both the initial poses and the image noise."};
  hvs_apps::ScenarioOptions so;
  so.add(app);
  hvs::SweepConfig cfg;
  cfg.laws = hvs::lawNames();
  // Integers as text, parsed as decimal by hvs_apps::parseDecimalIn() (CLI11 would read "010" as 8).
  std::string poses_text = std::to_string(cfg.poses), seeds_text = std::to_string(cfg.seeds), max_text,
              threads_text = std::to_string(std::max(1u, std::thread::hardware_concurrency()));
  long long poses = 0, seeds = 0, threads = 1;
  std::string output, shard_text;
  PlotOptions po;
  app.add_option("--laws", cfg.laws, "Laws, comma-separated (default: all of hvs::lawNames())")->delimiter(',');
  app.add_option("--radii-mm", cfg.radii_mm, "Translation radii of the shells (mm), comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--angles-deg", cfg.angles_deg, "Rotation angles of the shells (deg), comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--poses", poses_text, "Initial poses per shell (>= 1)")->type_name("INT")->capture_default_str();
  app.add_option("--seeds", seeds_text, "Noise seeds per pose (>= 1)")->type_name("INT")->capture_default_str();
  auto *o_max =
      app.add_option("--max-iterations", max_text, "Same as --iterations: iterations per run (>= 1)")->type_name("INT");
  app.add_option("--t-tol-mm", cfg.criteria.t_tol_mm, "Translation tolerance of 'converged' (mm)")
      ->capture_default_str();
  app.add_option("--r-tol-deg", cfg.criteria.r_tol_deg, "Rotation tolerance of 'converged' (deg)")
      ->capture_default_str();
  bool full_length = false, stop_early = false;
  app.add_flag("--stop-early", stop_early,
               "Stop each run once its status is decided: faster, but biased where noise moves the camera in and "
               "out of the tolerance (see docs/sweep/README.md)");
  app.add_flag("--full-length", full_length, "Run every run to the last iteration (the default)");
  app.add_option("--threads", threads_text, "Worker threads (>= 1; default: all cores)")
      ->type_name("INT")
      ->capture_default_str();
  app.add_option("--output", output, "Runs CSV (written to a temporary file, renamed when complete)");
  app.add_option("--shard", shard_text, "Run only part i of n (i/n, 1 <= i <= n); join the parts with 'merge'");
  bool quiet = false, check_only = false;
  app.add_flag("--quiet", quiet, "No progress on stderr");
  app.add_flag("--check", check_only,
               "Check the options, print the sweep's size and its metadata line (line 1 of its CSV), run nothing");
  po.add(app);

  std::vector<std::string> inputs;
  std::string merge_output;
  PlotOptions merge_po;
  CLI::App *merge = app.add_subcommand("merge", "Join the shard files of one sweep into the file of the whole sweep "
                                                "(byte for byte), with its summary and plots");
  merge->add_option("files", inputs, "Shard files (each part 1..n exactly once)")->required();
  merge->add_option("--output", merge_output, "Merged CSV")->required();
  std::string shards_text;
  merge->add_option("--shards", shards_text, "Number of parts the files must be parts of (the job array's size)")
      ->type_name("INT");
  merge_po.add(*merge);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e);
  } catch (const CLI::ParseError &e) {
    std::cerr << "hvs-sweep: " << e.what() << std::endl;
    return 2;
  }

  if (*merge) {
    unsigned int shards = 0;
    try {
      merge_po.check();
      if (!shards_text.empty())
        shards = static_cast<unsigned int>(hvs_apps::parseDecimalIn(shards_text, "--shards", 1, 1000000));
    } catch (const vpException &e) {
      std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
      return 2;
    }
    std::string text;
    try { // reading and checking the inputs: nothing is written if they are wrong (exit 2)
      std::vector<std::pair<std::string, std::string>> files;
      files.reserve(inputs.size());
      for (const auto &p : inputs)
        files.emplace_back(p, readFile(p));
      text = hvs::mergeSweepCsvs(files, shards);
    } catch (const vpException &e) {
      std::cerr << "hvs-sweep: merge: " << e.getStringMessage() << std::endl;
      return 2;
    }
    try {
      hvs::writeFileAtomically(merge_output, text);
      writeSummaryAndPlots(merge_output, text, merge_po);
    } catch (const vpException &e) {
      std::cerr << "hvs-sweep: merge: " << e.getStringMessage() << std::endl;
      return 1;
    }
    return 0;
  }

  hvs::Scenario sc;
  hvs::Shard shard;
  try {
    sc = so.load();
    if (o_max->count()) {
      hvs::ScenarioOverrides o;
      o.iterations = hvs_apps::parseDecimal<long long>(max_text, "--max-iterations", "an integer >= 1");
      try {
        hvs::applyOverrides(sc, o);
      } catch (const vpException &e) {
        std::string m = e.getStringMessage();
        const std::string from = "--iterations";
        if (m.compare(0, from.size(), from) == 0)
          m = "--max-iterations" + m.substr(from.size());
        throw hvs::Exception(m);
      }
    }
    poses = hvs_apps::parseDecimalIn(poses_text, "--poses", 1, 1000000);
    seeds = hvs_apps::parseDecimalIn(seeds_text, "--seeds", 1, 1000000);
    threads = hvs_apps::parseDecimalIn(threads_text, "--threads", 1, 1024);
    cfg.poses = static_cast<unsigned int>(poses);
    cfg.seeds = static_cast<unsigned int>(seeds);
    cfg.seed = sc.noise.seed;
    if (stop_early && full_length)
      throw hvs::Exception("--stop-early and --full-length exclude each other, got both");
    cfg.stop_early = stop_early;
    hvs::validateSweepConfig(cfg);
    if (output.empty() && !check_only)
      throw hvs::Exception("--output: required (the runs CSV)");
    if (!shard_text.empty())
      shard = hvs::parseShard(shard_text);
    if (shard.count == 1)
      po.check();
  } catch (const vpException &e) {
    std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
    return 2;
  }

  hvs_apps::installInterruptHandler();
  try {
    const std::size_t total = hvs::sweepRunCount(cfg);
    std::cout << "sweep: " << total << " runs (" << hvs::sweepShells(cfg).size() << " shells x " << cfg.poses
              << " poses x " << cfg.seeds << " seeds x " << cfg.laws.size() << " laws), depth "
              << hvs::toString(sc.depth) << ", noise " << sc.noise.sigma_px << " px, at most " << sc.servo.iterations
              << " iterations" << (cfg.stop_early ? " (each stops once decided)" : " (full length)")
              << "; converged: within " << cfg.criteria.t_tol_mm << " mm and " << cfg.criteria.r_tol_deg << " deg for "
              << cfg.criteria.hold << " iterations";
    if (shard.count > 1)
      std::cout << "; shard " << shard.index << "/" << shard.count;
    std::cout << "; " << threads << " threads" << std::endl;
    if (check_only) {
      std::cout << "metadata: " << hvs::sweepMetadata(sc, cfg) << std::endl;
      return 0;
    }
    hvs::AtomicFile file(output); // fails now, before the work, if the folder is not writable
    hvs_apps::Progress progress("hvs-sweep", quiet);
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const std::vector<hvs::SweepRow> rows = hvs::runSweep(
        sc, cfg, shard, static_cast<unsigned int>(threads), [&](std::size_t done, std::size_t n) { progress(done, n); },
        hvs_apps::throwIfInterrupted);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; // all threads
    std::size_t iterations = 0;
    for (const auto &r : rows)
      iterations += r.iterations;
    const std::string text = hvs::sweepCsv(hvs::sweepMetadata(sc, cfg), shard, rows);
    {
      std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
      out << text;
      out.close();
      if (!out)
        throw hvs::Exception(vpException::ioError, output + ": write failed");
    }
    file.commit();
    char timing[256];
    const auto runs = static_cast<double>(rows.size());
    std::snprintf(timing, sizeof(timing),
                  "%zu runs, %zu iterations in %.1f s on %d threads: %.2f runs/s (%.2f per thread); CPU %.1f s: "
                  "%.2f runs per CPU second, %.0f us per iteration",
                  rows.size(), iterations, seconds, static_cast<int>(threads), runs / seconds,
                  runs / seconds / static_cast<double>(threads), cpu, runs / cpu,
                  iterations ? 1e6 * cpu / static_cast<double>(iterations) : 0.0);
    std::cout << timing << std::endl;
    if (shard.count > 1)
      std::cout << "wrote " << output << " (shard " << shard.index << "/" << shard.count
                << "; join the parts with hvs-sweep merge)" << std::endl;
    else
      writeSummaryAndPlots(output, text, po);
  } catch (const hvs_apps::Interrupted &e) {
    std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
    return 128 + e.signal();
  } catch (const vpException &e) {
    std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
