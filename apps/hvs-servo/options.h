// hvs-servo's command line: the options, their checks, and the run they describe. Header-only, shared by the app
// and its fuzz target (tests/fuzz/fuzz_servo_options.cpp), which calls parseServoArgs() without running the servo.
#pragma once

#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include <halleyvs/control_law.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/simulation.h>

#include "../common/scenario_options.h"

namespace hvs_apps {

/// What one hvs-servo run does: the checked scenario, the law, where to write.
struct ServoRun {
  hvs::Scenario sc;                     ///< the scenario with the options applied, validated
  std::string law_name = "Ki";          ///< --law
  std::unique_ptr<hvs::Controller> law; ///< hvs::makeController(law_name, sc)
  std::string output;                   ///< --output (empty: no CSV)
  bool stop_early = false;              ///< --stop-early
};

/// Parses argv into `run`. Returns the exit status when the app must stop now (0 after --help, 2 after a bad
/// option or scenario value, its one-line message "hvs-servo: ..." on `err`), nothing when `run` is ready.
inline std::optional<int> parseServoArgs(int argc, const char *const *argv, ServoRun &run, std::ostream &out,
                                         std::ostream &err)
{
  CLI::App app{"hvs-servo: one visual-servoing run of a control law of Marey & Chaumette on a simulated "
               "eye-in-hand camera (vpSimulatorCamera) looking at a three-point target."};
  ScenarioOptions so;
  so.add(app);
  app.add_option("--law", run.law_name,
                 "Control law: D, C, M, G, N, K, Ks, Ki, DLS, LM, KDLS, KiDLS, Reach or PBVS (hvs::controllerNames())")
      ->capture_default_str();
  app.add_option("--output", run.output, "Per-iteration CSV (written to a temporary file, renamed when complete)");
  app.add_flag("--stop-early", run.stop_early, "Stop as soon as the status is decided (divergence always stops)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError &e) {
    err << "hvs-servo: " << cliMessage(e.what(), argc, argv) << std::endl;
    return 2;
  }
  try {
    run.sc = so.load();
    if (const std::string bad = checkLawName(run.law_name, "--law"); !bad.empty())
      throw hvs::Exception(bad);
    run.law = hvs::makeController(run.law_name, run.sc);
  } catch (const vpException &e) {
    err << "hvs-servo: " << e.getStringMessage() << std::endl;
    return 2;
  }
  return std::nullopt;
}

} // namespace hvs_apps
