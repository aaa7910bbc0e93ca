// hvs-sweep's command line: the options of a sweep and of 'merge', their checks, and the run they describe.
// Header-only, shared by the app and its fuzz target (tests/fuzz/fuzz_sweep_options.cpp), which calls
// parseSweepArgs() without running the sweep.
#pragma once

#include <algorithm>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>

#include "../common/scenario_options.h"

namespace hvs_apps {

/// --python, --plot-script, --no-plot (of a sweep and of 'merge').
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
      throw hvs::Exception("--python: not an executable file, got " + hvs::excerpt(python));
  }
};

/// What one hvs-sweep run does: a sweep (or a shard of one), or 'merge'.
struct SweepRun {
  bool merge = false; ///< the 'merge' subcommand: the fields below up to merge_po
  std::vector<std::string> inputs;
  std::string merge_output;
  unsigned int shards = 0; ///< merge --shards: the number of parts the files must be parts of (0: any)
  PlotOptions merge_po;
  hvs::Scenario sc; ///< a sweep: the scenario with the options applied, validated
  hvs::SweepConfig cfg;
  hvs::Shard shard;
  long long threads = 1;
  std::string output;
  PlotOptions po;
  bool quiet = false;      ///< --quiet: no progress on stderr
  bool check_only = false; ///< --check: print the sweep's size and metadata, run nothing
};

/// Parses argv into `run`. Returns the exit status when the app must stop now (0 after --help, 2 after a bad
/// option or scenario value, its one-line message "hvs-sweep: ..." on `err`), nothing when `run` is ready.
inline std::optional<int> parseSweepArgs(int argc, const char *const *argv, SweepRun &run, std::ostream &out,
                                         std::ostream &err)
{
  CLI::App app{"hvs-sweep: Monte Carlo sweep of the convergence domain of the control laws: initial poses in shells "
               "(translation radius x rotation angle) around the desired pose, every law from each, one CSV row per "
               "run, a summary (convergence rate with 95 % Wilson intervals, final errors) and plots. --seed S seeds "
               "both the initial poses and the image noise."};
  ScenarioOptions so;
  so.add(app);
  hvs::SweepConfig &cfg = run.cfg;
  cfg.laws = hvs::lawNames();
  // Integers as text, parsed as decimal by parseDecimalIn() (CLI11 would read "010" as 8).
  std::string poses_text = std::to_string(cfg.poses), seeds_text = std::to_string(cfg.seeds), max_text,
              threads_text = std::to_string(std::max(1u, std::thread::hardware_concurrency()));
  std::string shard_text;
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
  app.add_option("--output", run.output, "Runs CSV (written to a temporary file, renamed when complete)");
  app.add_option("--shard", shard_text, "Run only part i of n (i/n, 1 <= i <= n); join the parts with 'merge'");
  app.add_flag("--quiet", run.quiet, "No progress on stderr");
  app.add_flag("--check", run.check_only,
               "Check the options, print the sweep's size and its metadata line (line 1 of its CSV), run nothing");
  run.po.add(app);

  CLI::App *merge = app.add_subcommand("merge", "Join the shard files of one sweep into the file of the whole sweep "
                                                "(byte for byte), with its summary and plots");
  merge->add_option("files", run.inputs, "Shard files (each part 1..n exactly once)")->required();
  merge->add_option("--output", run.merge_output, "Merged CSV")->required();
  std::string shards_text;
  merge->add_option("--shards", shards_text, "Number of parts the files must be parts of (the job array's size)")
      ->type_name("INT");
  run.merge_po.add(*merge);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError &e) {
    err << "hvs-sweep: " << cliMessage(e.what(), argc, argv) << std::endl;
    return 2;
  }

  if (*merge) {
    run.merge = true;
    try {
      run.merge_po.check();
      if (!shards_text.empty())
        run.shards = static_cast<unsigned int>(parseDecimalIn(shards_text, "--shards", 1, 1000000));
    } catch (const vpException &e) {
      err << "hvs-sweep: " << e.getStringMessage() << std::endl;
      return 2;
    }
    return std::nullopt;
  }

  try {
    run.sc = so.load();
    if (o_max->count()) {
      hvs::ScenarioOverrides o;
      o.integer("--iterations", parseDecimal<long long>(max_text, "--max-iterations", "an integer >= 1"));
      try {
        hvs::applyOverrides(run.sc, o);
      } catch (const vpException &e) {
        std::string m = e.getStringMessage();
        const std::string from = "--iterations";
        if (m.compare(0, from.size(), from) == 0)
          m = "--max-iterations" + m.substr(from.size());
        throw hvs::Exception(m);
      }
    }
    const long long poses = parseDecimalIn(poses_text, "--poses", 1, 1000000);
    const long long seeds = parseDecimalIn(seeds_text, "--seeds", 1, 1000000);
    run.threads = parseDecimalIn(threads_text, "--threads", 1, 1024);
    cfg.poses = static_cast<unsigned int>(poses);
    cfg.seeds = static_cast<unsigned int>(seeds);
    cfg.seed = run.sc.noise.seed;
    if (stop_early && full_length)
      throw hvs::Exception("--stop-early and --full-length exclude each other, got both");
    cfg.stop_early = stop_early;
    hvs::validateSweepConfig(cfg);
    if (!run.sc.occlusions.empty()) // before any run: the laws that need every point refuse them
      for (const std::string &law : cfg.laws)
        if (!hvs::takesPartialFrames(law))
          throw hvs::Exception("--laws: law '" + law + "': " + hvs::partialFramesRefusal(law, run.sc));
    if (run.output.empty() && !run.check_only)
      throw hvs::Exception("--output: required (the runs CSV)");
    if (!shard_text.empty())
      run.shard = hvs::parseShard(shard_text);
    if (run.shard.count == 1)
      run.po.check();
  } catch (const vpException &e) {
    err << "hvs-sweep: " << e.getStringMessage() << std::endl;
    return 2;
  }
  return std::nullopt;
}

} // namespace hvs_apps
