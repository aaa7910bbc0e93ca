// The scenario options shared by the apps (hvs-servo, hvs-fig2): --scenario and the overrides of its
// keys. Header-only, for the apps; the checks themselves live in the library (hvs::applyOverrides).
#pragma once

#include <charconv>
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include <halleyvs/control_law.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/simulation/scenario.h>

namespace hvs_apps {

// A decimal integer (optional leading '-', nothing else: CLI11 alone would read "010" as octal 8, "0x10" as 16
// and "-1" as 2^64 - 1 for an unsigned option). Throws hvs::Exception "<option>: must be <what>, got <text>".
template <typename T> T parseDecimal(const std::string &text, const std::string &option, const std::string &what)
{
  T value{};
  const char *end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, value);
  if (text.empty() || res.ec != std::errc() || res.ptr != end)
    throw hvs::Exception(option + ": must be " + what + ", got " + hvs::excerpt(text));
  return value;
}

// A decimal integer in [lo, hi]. Throws hvs::Exception "<option>: must be an integer in [lo, hi], got <text>".
inline long long parseDecimalIn(const std::string &text, const std::string &option, long long lo, long long hi)
{
  const std::string what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const long long value = parseDecimal<long long>(text, option, what);
  if (value < lo || value > hi)
    throw hvs::Exception(option + ": must be " + what + ", got " + hvs::excerpt(text));
  return value;
}

struct ScenarioOptions {
  std::string scenario_file;                          // empty: the built-in defaults, which equal data/paper-fig2.json
  std::string iterations, seed, rest_frames, latency; // integers, parsed by parseDecimal()
  double noise_px = 0.0, odometry_error = 0.0, lambda = 0.0, lambda1 = 0.0, threshold = 0.0, damping = 0.0;
  double time_constant = 0.0, kinematic_error = 0.0, card_margin = 0.0;
  std::string depth, measurement, goal, odometry;
  CLI::Option *o_measurement = nullptr, *o_odometry = nullptr, *o_rest = nullptr, *o_goal = nullptr;
  CLI::Option *o_latency = nullptr, *o_time_constant = nullptr, *o_odometry_source = nullptr, *o_kinematic = nullptr,
              *o_card = nullptr;
  CLI::Option *o_iterations = nullptr, *o_noise = nullptr, *o_seed = nullptr, *o_depth = nullptr, *o_lambda = nullptr,
              *o_lambda1 = nullptr, *o_threshold = nullptr, *o_damping = nullptr;

  void add(CLI::App &app)
  {
    app.add_option("--scenario", scenario_file,
                   "Scenario JSON file (default: the paper's Section V, built in; identical to data/paper-fig2.json)");
    o_iterations =
        app.add_option("--iterations", iterations, "servo.iterations: number of iterations (>= 1)")->type_name("INT");
    o_noise = app.add_option("--noise-px", noise_px, "noise.sigma_px: image noise std on u and v (px, >= 0)");
    o_seed = app.add_option("--seed", seed, "noise.seed: seed of the image noise (0 .. 2^64 - 1)")->type_name("UINT");
    o_depth = app.add_option("--depth", depth, "depth: depth used in L and H: true | desired | pose");
    o_measurement =
        app.add_option("--measurement", measurement,
                       "measurement: gaussian (exact projection + noise) | image (rendered frames, vpDot2)");
    o_odometry = app.add_option("--odometry-error", odometry_error,
                                "robot.odometry.scale_error: std of the relative error of each applied twist "
                                "component (fraction, >= 0; 0.005 = 0.5 %)");
    o_rest = app.add_option("--rest-frames", rest_frames,
                            "servo.rest_frames: frames at rest before the servo, the pose filter initialised from "
                            "their mean (>= 1; 1: the first frame alone)")
                 ->type_name("INT");
    o_goal = app.add_option("--goal", goal,
                            "reach.goal: Reach's goal: model (cdMo given) | image (from s* alone, frames at rest at "
                            "the goal) | taught (ReachTask::teachDesiredPose() at the goal)");
    o_latency = app.add_option("--latency-frames", latency,
                               "robot.latency_frames: a command is executed this many frames after it was computed "
                               "(0 .. 1000)")
                    ->type_name("INT");
    o_time_constant =
        app.add_option("--time-constant", time_constant,
                       "robot.time_constant_s: first-order lag of the executed twist (s, 0 .. 10; 0: none)");
    o_kinematic = app.add_option("--kinematic-error", kinematic_error,
                                 "robot.odometry.kinematic_error: std of the relative error of each component of the "
                                 "increments the encoders measure (fraction, 0 .. 0.5)");
    o_odometry_source =
        app.add_option("--odometry", odometry,
                       "reach.odometry: what Reach and PBVS predict the motion with: commanded (their "
                       "twists) | declared (with the robot's latency and lag) | measured (its encoders)");
    o_card = app.add_option("--card-margin", card_margin,
                            "image.card_margin: the dots on a black card ending this far beyond their edges, in "
                            "front of a bright room (m, 0 .. 0.1; measurement image)");
    o_lambda = app.add_option("--lambda", lambda, "servo.lambda: gain of every law (> 0)");
    o_lambda1 = app.add_option("--lambda1", lambda1, "servo.lambda1: inner gain of K, Ks, Ki (> 0)");
    o_threshold = app.add_option("--threshold", threshold, "servo.svd_threshold: relative SVD threshold, in (0, 1)");
    o_damping = app.add_option("--damping", damping,
                               "servo.damping: mu of DLS, KDLS, KiDLS (absolute, units of L) and LM (relative), >= 0");
  }

  // Loads the file (or the defaults) and applies the options given. Throws hvs::Exception naming the
  // key or option and the bad value.
  hvs::Scenario load() const
  {
    hvs::Scenario sc = scenario_file.empty() ? hvs::Scenario{} : hvs::loadScenario(scenario_file);
    hvs::ScenarioOverrides o;
    if (o_iterations->count()) // any integer: applyOverrides() checks the range
      o.iterations = parseDecimal<long long>(iterations, "--iterations", "an integer >= 1");
    if (o_noise->count())
      o.noise_px = noise_px;
    if (o_seed->count())
      o.seed = parseDecimal<std::uint64_t>(seed, "--seed", "an integer in [0, 2^64)");
    if (o_depth->count())
      o.depth = depth;
    if (o_measurement->count())
      o.measurement = measurement;
    if (o_rest->count())
      o.rest_frames = parseDecimal<long long>(rest_frames, "--rest-frames", "an integer in [1, 100000]");
    if (o_odometry->count())
      o.odometry_error = odometry_error;
    if (o_goal->count())
      o.goal = goal;
    if (o_latency->count()) // any integer: applyOverrides() checks the range
      o.latency_frames = parseDecimal<long long>(latency, "--latency-frames", "an integer in [0, 1000]");
    if (o_time_constant->count())
      o.time_constant = time_constant;
    if (o_kinematic->count())
      o.kinematic_error = kinematic_error;
    if (o_odometry_source->count())
      o.odometry = odometry;
    if (o_card->count())
      o.card_margin = card_margin;
    if (o_lambda->count())
      o.lambda = lambda;
    if (o_lambda1->count())
      o.lambda1 = lambda1;
    if (o_threshold->count())
      o.threshold = threshold;
    if (o_damping->count())
      o.damping = damping;
    hvs::applyOverrides(sc, o);
    return sc;
  }
};

// "--law: unknown law 'X' (expected D, C, M, G, N, K, Ks, Ki, DLS, LM, KDLS, KiDLS, Reach, PBVS)" unless name is
// one of hvs::controllerNames().
inline std::string checkLawName(const std::string &name, const std::string &option)
{
  std::string list;
  for (const auto &n : hvs::controllerNames()) {
    if (n == name)
      return "";
    list += (list.empty() ? "" : ", ") + n;
  }
  return option + ": unknown law '" + hvs::excerpt(name) + "' (expected " + list + ")";
}

// CLI11's message for a bad command line, which quotes arguments whole ("Could not convert: --lambda = <value>", "The
// following arguments were not expected: <argument>"), each argument longer than hvs::kMaxQuoted characters (or its
// value after "=") replaced by its hvs::excerpt(): one short line, whatever the arguments.
inline std::string cliMessage(const std::string &what, int argc, const char *const *argv)
{
  std::string m = what;
  const auto shorten = [&m](const std::string &text) {
    if (text.size() <= hvs::kMaxQuoted)
      return;
    const std::string short_text = hvs::excerpt(text);
    for (std::size_t at = m.find(text); at != std::string::npos; at = m.find(text, at + short_text.size()))
      m.replace(at, text.size(), short_text);
  };
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    shorten(a);
    if (const std::size_t eq = a.find('='); eq != std::string::npos)
      shorten(a.substr(eq + 1));
  }
  return hvs::excerpt(m, 8 * hvs::kMaxQuoted); // and on one line
}

} // namespace hvs_apps
