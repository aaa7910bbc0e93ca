// The scenario options shared by the apps (hvs-servo, hvs-fig2, hvs-sweep): --scenario and the overrides of its
// keys, declared from the table of keys (scenario_keys.h). Header-only, for the apps; the checks themselves live in
// the library (hvs::applyOverrides).
#pragma once

#include <array>
#include <charconv>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <halleyvs/control_law.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/format_number.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/scenario_keys.h>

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

// "DOT:FROM:FRAMES" (an occlusion, scenario key occlusions) as three decimal integers, any sign: applyOverrides()
// checks their ranges. Throws hvs::Exception "<option>: expected DOT:FROM:FRAMES (...), got '<text>'".
inline std::array<long long, 3> parseOcclusion(const std::string &text, const std::string &option)
{
  const std::string what = "DOT:FROM:FRAMES, three integers (DOT 1-based, 0: every dot; FROM the first iteration "
                           "hidden, >= 1; FRAMES >= 1)";
  std::array<long long, 3> out{};
  std::size_t from = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t colon = k < 2 ? text.find(':', from) : text.size();
    if (colon == std::string::npos || (k == 2 && text.find(':', from) != std::string::npos))
      throw hvs::Exception(option + ": expected " + what + ", got '" + hvs::excerpt(text) + "'");
    const std::string part = text.substr(from, colon - from);
    try {
      out[k] = parseDecimal<long long>(part, option, "");
    } catch (const hvs::Exception &) {
      throw hvs::Exception(option + ": expected " + what + ", got '" + hvs::excerpt(text) + "'");
    }
    from = colon + 1;
  }
  return out;
}

// The option of a key: its help is the key's path, its line of help, its unit and what it takes (one line).
inline std::string optionHelp(const hvs::ScenarioKey &k)
{
  std::string takes = hvs::describeRange(k);
  if (k.type == hvs::KeyType::Name) {
    takes.clear();
    for (const std::string &n : k.names)
      takes += (takes.empty() ? "" : " | ") + n;
  }
  return k.path + ": " + k.help + " (" + (k.unit.empty() ? "" : k.unit + "; ") + takes + ")";
}

// --scenario and one option per key of the table that has one (hvs::scenarioKeys(), ScenarioKey::option), in the
// table's order.
struct ScenarioOptions {
  std::string scenario_file; // empty: the built-in defaults, which equal data/paper-fig2.json
  struct Given {
    const hvs::ScenarioKey *key = nullptr;
    CLI::Option *option = nullptr;
    double number = 0.0;            // a Number key's value, read by CLI11
    std::string text;               // the others': an integer parsed by parseDecimal(), or a name
    std::vector<std::string> texts; // an OcclusionList key's: one DOT:FROM:FRAMES per occurrence (parseOcclusion())
  };
  std::map<std::string, Given> given; // by option
  // --focal-error PCT: reach.camera's px and py (1 + PCT / 100) times camera.px and camera.py (after the file and the
  // key options), its u0 and v0 reach.camera's when given, else the camera's. Not a key: it sets one from another.
  double focal_error_pct = 0.0;
  CLI::Option *focal_error = nullptr;

  void add(CLI::App &app)
  {
    app.add_option("--scenario", scenario_file,
                   "Scenario JSON file (default: the paper's Section V, built in; identical to data/paper-fig2.json)");
    focal_error =
        app.add_option("--focal-error", focal_error_pct,
                       "reach.camera: the task told px and py (1 + PCT / 100) times camera.px and camera.py, "
                       "its principal point reach.camera's or the camera's (%; a finite number in (-50, 50))");
    for (const hvs::ScenarioKey &k : hvs::scenarioKeys()) {
      if (k.option.empty())
        continue;
      Given &g = given[k.option];
      g.key = &k;
      if (k.type == hvs::KeyType::Number)
        g.option = app.add_option(k.option, g.number, optionHelp(k));
      else if (k.type == hvs::KeyType::OcclusionList) // repeatable, one value per occurrence
        g.option = app.add_option(k.option, g.texts, optionHelp(k) + "; repeatable")
                       ->type_name("DOT:FROM:FRAMES")
                       ->allow_extra_args(false);
      else
        g.option = app.add_option(k.option, g.text, optionHelp(k));
      if (k.type == hvs::KeyType::Integer)
        g.option->type_name("INT");
      else if (k.type == hvs::KeyType::Seed)
        g.option->type_name("UINT");
      else if (k.type == hvs::KeyType::Path)
        g.option->type_name("FILE");
    }
  }

  // The overrides of the options given. Throws hvs::Exception naming the option and the bad value.
  hvs::ScenarioOverrides overrides() const
  {
    hvs::ScenarioOverrides o;
    for (const hvs::ScenarioKey &k : hvs::scenarioKeys()) { // in the table's order, as applyOverrides()
      const auto it = k.option.empty() ? given.end() : given.find(k.option);
      if (it == given.end() || !it->second.option->count())
        continue;
      const std::string &name = it->first;
      const Given &g = it->second;
      switch (g.key->type) {
      case hvs::KeyType::Number:
        o.number(name, g.number);
        break;
      case hvs::KeyType::Integer: // any integer: applyOverrides() checks the range
        o.integer(name, parseDecimal<long long>(g.text, name, hvs::firstRefusal(*g.key)));
        break;
      case hvs::KeyType::Seed:
        o.seed(name, parseDecimal<std::uint64_t>(g.text, name, hvs::firstRefusal(*g.key)));
        break;
      case hvs::KeyType::OcclusionList: { // applyOverrides() checks the ranges, naming each text
        std::vector<std::array<long long, 3>> list;
        for (const std::string &t : g.texts)
          list.push_back(parseOcclusion(t, name));
        o.occlusions(name, list, g.texts);
        break;
      }
      case hvs::KeyType::Path:
        o.path(name, g.text);
        break;
      default:
        o.name(name, g.text);
      }
    }
    return o;
  }

  // Loads the file (or the defaults) and applies the options given. Throws hvs::Exception naming the
  // key or option and the bad value.
  hvs::Scenario load() const
  {
    hvs::Scenario sc = scenario_file.empty() ? hvs::Scenario{} : hvs::loadScenario(scenario_file);
    hvs::applyOverrides(sc, overrides());
    if (focal_error && focal_error->count()) {
      if (!(focal_error_pct > -50.0 && focal_error_pct < 50.0)) // NaN too
        throw hvs::Exception("--focal-error: must be a finite number in (-50, 50) (%), got " +
                             hvs::formatNumber(focal_error_pct));
      const double scale = 1.0 + focal_error_pct / 100.0;
      hvs::TaskCameraSpec told =
          sc.reach.camera.value_or(hvs::TaskCameraSpec{sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0});
      told.px = scale * sc.camera.px;
      told.py = scale * sc.camera.py;
      sc.reach.camera = told;
      hvs::validateScenario(sc);
    }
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
