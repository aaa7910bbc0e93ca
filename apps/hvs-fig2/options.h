// hvs-fig2's command line: the options, their checks, and the run they describe. Header-only, shared by the app
// and its fuzz target (tests/fuzz/fuzz_fig2_options.cpp), which calls parseFig2Args() without running the laws.
#pragma once

#include <algorithm>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>

#include "../common/scenario_options.h"

namespace hvs_apps {

/// The laws of a default run: the paper's, then G, N, Ks, then the damped ones (DLS, LM, KDLS, KiDLS: the paper's
/// future work), which take --damping. plot_fig2.py draws fig2.png, fig2-extra.png and fig2-damped.png from them.
inline const std::vector<std::string> &defaultFig2Laws()
{
  static const std::vector<std::string> laws{"D", "C", "M", "K", "Ki", "G", "N", "Ks", "DLS", "LM", "KDLS", "KiDLS"};
  return laws;
}

/// What one hvs-fig2 run does.
struct Fig2Run {
  hvs::Scenario sc;                        ///< the scenario with the options applied, validated
  std::vector<std::string> laws;           ///< --laws: names of hvs::controllerNames(), each once, in order
  std::string out_dir;                     ///< --output-dir
  std::string python = "/usr/bin/python3"; ///< --python
  std::string script;                      ///< --plot-script (empty: found by findPlotScript())
  long long seeds = 0;                     ///< --seeds, in [0, 1000000]
  long long threads = 1;                   ///< --threads, in [1, 1024]
  bool no_plot = false;                    ///< --no-plot
  bool quiet = false;                      ///< --quiet: no progress on stderr
};

/// Parses argv into `run`. Returns the exit status when the app must stop now (0 after --help, 2 after a bad
/// option or scenario value, its one-line message "hvs-fig2: ..." on `err`), nothing when `run` is ready.
inline std::optional<int> parseFig2Args(int argc, const char *const *argv, Fig2Run &run, std::ostream &out,
                                        std::ostream &err)
{
  CLI::App app{"hvs-fig2: the paper's Fig. 2 (D, C, M, K, Ki; and G, N, Ks in fig2-extra.png) on a simulated "
               "eye-in-hand camera, with CSVs, a summary and, with --seeds, a many-seed comparison. With --laws, "
               "the laws given (any of hvs::controllerNames(), e.g. C,Ki,Reach) in one figure, fig2.png."};
  ScenarioOptions so;
  so.add(app);
  // Integers as text, parsed as decimal by parseDecimalIn() (CLI11 would read "010" as 8).
  std::string seeds_text = "0", threads_text = std::to_string(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--output-dir", run.out_dir, "Folder of the results (created if missing)")->required();
  run.laws = defaultFig2Laws();
  app.add_option("--laws", run.laws,
                 "Laws of the figure and of the seeds table, comma-separated: D, C, M, G, N, K, Ks, Ki, DLS, LM, "
                 "KDLS, KiDLS, Reach, PBVS (hvs::controllerNames()); default: D,C,M,K,Ki,G,N,Ks,DLS,LM,KDLS,KiDLS")
      ->delimiter(',');
  app.add_option("--seeds", seeds_text, "Also run this many seeds (seed, seed+1, ...) per law and depth mode (>= 0)")
      ->type_name("INT");
  app.add_option("--threads", threads_text, "Runs in parallel (>= 1)")->type_name("INT")->capture_default_str();
  app.add_option("--python", run.python, "Interpreter with matplotlib (Debian's own)")->capture_default_str();
  app.add_option("--plot-script", run.script, "plot_fig2.py (default: installed share/halleyvs, else the source tree)");
  app.add_flag("--no-plot", run.no_plot, "Write the CSVs and images only");
  app.add_flag("--quiet", run.quiet, "No progress on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError &e) {
    err << "hvs-fig2: " << cliMessage(e.what(), argc, argv) << std::endl;
    return 2;
  }
  try {
    run.sc = so.load();
    run.seeds = parseDecimalIn(seeds_text, "--seeds", 0, 1000000);
    run.threads = parseDecimalIn(threads_text, "--threads", 1, 1024);
    if (run.laws.empty())
      throw hvs::Exception("--laws: needs at least one law, got none");
    for (auto l = run.laws.begin(); l != run.laws.end(); ++l) {
      if (const std::string bad = checkLawName(*l, "--laws"); !bad.empty())
        throw hvs::Exception(bad);
      if (std::find(run.laws.begin(), l, *l) != l)
        throw hvs::Exception("--laws: law '" + *l + "' given twice");
      try {
        (void)hvs::makeController(*l, run.sc); // Reach and PBVS need a point target
      } catch (const vpException &e) {
        throw hvs::Exception("--laws: law '" + *l + "': " + e.getStringMessage());
      }
    }
    if (!run.no_plot && access(run.python.c_str(), X_OK) != 0)
      throw hvs::Exception("--python: not an executable file, got " + hvs::excerpt(run.python));
  } catch (const vpException &e) {
    err << "hvs-fig2: " << e.getStringMessage() << std::endl;
    return 2;
  }
  return std::nullopt;
}

} // namespace hvs_apps
