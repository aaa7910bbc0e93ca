/**
 * @file scenario_keys.h
 * @brief The scenario format as one table (scenarioKeys()): every key of a scenario file is one row, with its path,
 *        the field it sets, its type and unit, its range or its names, its default, whether it is written back only
 *        when set, the option that overrides it and one line of help.
 *
 * The reader (parseScenario()), the range checks (validateScenario()), the writer (scenarioToJson()), the overrides
 * (applyOverrides()), the apps' options and their help, the JSON Schema (data/scenario.schema.json) and the reference
 * page (docs/scenario.md) are all made from these rows; what relates several keys (a point target for depth "pose",
 * every point in front of the camera, the image's dots apart) stays in named functions of scenario.cpp.
 *
 * Adding a key: add its field to the struct of scenario.h (with its default), add its row to the table in
 * src/simulation/scenario_keys.cpp, then regenerate the schema and the page (`hvs-scenario-reference --write`, or
 * build the target `scenario-reference`); test `Scenario.EveryKeyIsKnownEverywhere` proves that the parser, the
 * writer, the option, the schema and the page all know it.
 */
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <halleyvs/simulation/scenario.h>

namespace hvs {

/// What a key holds.
enum class KeyType {
  Object,        ///< an object of keys (a section: "servo"; its rows follow under its path)
  Text,          ///< free text (a JSON string), ignored
  Number,        ///< a double; a JSON number
  Integer,       ///< an unsigned int; a JSON integer (an integral float such as 640.0 is accepted)
  Seed,          ///< an unsigned 64-bit integer
  Name,          ///< one of ScenarioKey::names (a JSON string)
  Vector3,       ///< three numbers [a, b, c]
  PointList,     ///< an array of [X, Y, Z]
  OcclusionList, ///< an array of [dot, from, frames] integers (Occlusion)
  Path           ///< a file's path (a JSON string); empty: none
};

/// "object", "text", "number", "integer", "seed", "name", "vector3", "points", "occlusions", "path".
std::string toString(KeyType type);

/**
 * @brief The range of a Number or Integer key (and of each element of a Vector3 or PointList: finite), and how its
 *        refusal reads: "must be a finite number in [0, 180] (deg), got 181".
 *
 * Without an upper bound the refusal names the lower one ("> 0", ">= 1"); with `upper` AtMost or InRange the upper
 * bound is checked apart, after the lower, with its own reason ("must be at most 10000000 (the work of one run)").
 */
struct KeyRange {
  /// How a value above `hi` is refused.
  enum class Upper {
    Joint,  ///< one message for both bounds: "in [lo, hi]"
    AtMost, ///< apart: "must be at most hi (hi_why)"
    InRange ///< apart: "must be an integer in [lo, hi] (hi_why)"
  };
  double lo = -std::numeric_limits<double>::infinity(); ///< lower bound; -inf: none
  double hi = std::numeric_limits<double>::infinity();  ///< upper bound; inf: none
  bool lo_open = false;                                 ///< lo itself refused (> lo)
  bool hi_open = false;                                 ///< hi itself refused (< hi)
  std::string why;                                      ///< in parentheses after the range ("deg"); may be empty
  Upper upper = Upper::Joint;                           ///< how a value above hi is refused
  std::string hi_why;                                   ///< the reason of a refusal above hi (AtMost, InRange)
  bool nonzero = false;                                 ///< Vector3: not the zero vector (norm > 1e-12)
  /// Integer: the least value the reader takes before the range is checked ("must be an integer >= read_min");
  /// lo unless set lower (two keys keep their earlier messages so).
  double read_min = std::numeric_limits<double>::quiet_NaN();
};

/**
 * @brief One key of the scenario format: a row of scenarioKeys().
 *
 * Exactly one accessor is set, the one of its type (none for Object and Text). Name keys read and set their field
 * through the index of its value in `names`. A key under an Object inherits its `present` and `written`.
 */
struct ScenarioKey {
  std::string path;               ///< "robot.latency_frames"; an element of a list is not a key
  KeyType type = KeyType::Number; ///< what it holds
  std::string unit;               ///< "m", "px", "1/s", "deg", "s", "fraction"; empty if none
  KeyRange range;                 ///< Number, Integer, Vector3, PointList and OcclusionList (count: lo, hi)
  std::vector<std::string> names; ///< Name: the allowed values, in the order of the enum
  std::string what;               ///< Name: what a value is called in a refusal ("depth mode"); empty: none
  /// Name: how an unknown value is refused.
  enum class NameStyle {
    Unknown,  ///< "unknown <what> 'x' (expected a, b or c)"
    Expected, ///< "expected a, b or c, got 'x'"
    Quoted    ///< `expected "a" or "b", got "x"`, also for a value that is not a string
  };
  NameStyle name_style = NameStyle::Unknown; ///< Name: how an unknown value is refused
  bool only_when_set = false;                ///< written back only when it differs from its default (the sweep's hash)
  std::string option;                        ///< the apps' option that overrides it ("--latency-frames"); empty if none
  std::string help;                          ///< one line
  std::string default_text; ///< the default as the page states it, when not a value of Scenario{}; or empty
  bool exclusive = false;   ///< Object: at most one of its keys ("give either points or circle, not both")

  double &(*number)(Scenario &) = nullptr;                             ///< Number
  unsigned int &(*integer)(Scenario &) = nullptr;                      ///< Integer
  std::uint64_t &(*seed)(Scenario &) = nullptr;                        ///< Seed
  std::array<double, 3> &(*vector3)(Scenario &) = nullptr;             ///< Vector3
  std::vector<std::array<double, 3>> &(*points)(Scenario &) = nullptr; ///< PointList
  std::vector<Occlusion> &(*occlusions)(Scenario &) = nullptr;         ///< OcclusionList
  std::string &(*path_value)(Scenario &) = nullptr;                    ///< Path
  int (*get_name)(const Scenario &) = nullptr;                         ///< Name: the index of the value
  void (*set_name)(Scenario &, int) = nullptr;                         ///< Name: sets the value of that index
  bool (*present)(const Scenario &) = nullptr; ///< checked and written only if true (none: always)
  bool (*written)(const Scenario &) = nullptr; ///< written only if true (none: always); with only_when_set, both
  void (*enter)(Scenario &) = nullptr;         ///< Object: what reading it does first (target.circle: a circle)
  /// With an option: what an override must also satisfy beside the key's range, with the option naming it (a depth
  /// "pose" needs a point target).
  void (*override_check)(const Scenario &, const std::string &option) = nullptr;
};

/// The table: every key, sections before their keys, in the order scenarioToJson() writes them.
const std::vector<ScenarioKey> &scenarioKeys();

/// The row of `path`; throws hvs::Exception if there is none.
const ScenarioKey &scenarioKey(const std::string &path);

/// The path of the section holding `path` ("servo" for "servo.lambda", "" for "depth").
std::string parentPath(const std::string &path);

/// The last component of `path` ("lambda" for "servo.lambda").
std::string leafName(const std::string &path);

/// What the key takes: "a finite number > 0", "an integer >= 1, at most 10000000 (the work of one run)", "true,
/// desired or pose", "an array of 3 finite numbers", "0 to 1000 arrays [dot, from, frames] of integers ...".
std::string describeRange(const ScenarioKey &key);

/// What a refusal of a value below the range, or of a text that is not a number, says the key takes: describeRange()
/// without the upper bound of a range checked in two steps ("an integer >= 1"); the apps' integer options use it.
std::string firstRefusal(const ScenarioKey &key);

/// The default of the key (Scenario{}'s value, as JSON text: 0.5, "pose", [0, 0, 0.5]), or its default_text.
std::string defaultText(const ScenarioKey &key);

/// The key's value in `scenario` as JSON text (a number as it is written back, a name quoted).
std::string valueText(const ScenarioKey &key, const Scenario &scenario);

/**
 * @brief Checks the key's value in `scenario` against its range; a refusal throws hvs::Exception naming `name` (the
 *        key's path or the option) and the value: "servo.lambda: must be a finite number > 0, got -1".
 */
void checkKey(const ScenarioKey &key, const Scenario &scenario, const std::string &name);

/// The JSON Schema (draft 2020-12) of a scenario file, made from the table (data/scenario.schema.json).
std::string scenarioSchema();

/// The reference page of the scenario format, made from the table (docs/scenario.md).
std::string scenarioReference();

} // namespace hvs
