// Internal to halleyvs::simulation: what the scenario's reader, writer, checks and reference share beside the table
// of keys (scenario_keys.h): the text of a number in a message, the refusal, a key's value as JSON, whether the writer
// writes a key.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <halleyvs/simulation/scenario_keys.h>

namespace hvs {
namespace format {

/// Shortest text that reads back to the same double ("-1", "0.0022", "nan", "inf").
std::string num(double value);

/// "[a, b, c]" with num().
std::string text3(const std::array<double, 3> &v);

/// Throws hvs::Exception "<key>: <what>".
[[noreturn]] void fail(const std::string &key, const std::string &what);

/// The key's value in `sc` as scenarioToJson() writes it. Precondition: key.type is neither Object nor Text.
nlohmann::ordered_json valueJson(const ScenarioKey &key, const Scenario &sc);

/// Whether the key and every section above it are present in `sc` (ScenarioKey::present).
bool isPresent(const ScenarioKey &key, const Scenario &sc);

/// Whether scenarioToJson() writes the key: present, written (it and its sections), and set if only_when_set.
bool isWritten(const ScenarioKey &key, const Scenario &sc);

/// The index of `text` in key.names; throws hvs::Exception naming `who` as the key's name_style says otherwise.
int parseName(const ScenarioKey &key, const std::string &text, const std::string &who);

/// Checks a Number's value against its range; the refusal names `name`.
void checkNumber(const KeyRange &range, double value, const std::string &name);
/// Checks an Integer's value (an option's long long, before it is narrowed) against its range.
void checkInteger(const KeyRange &range, long long value, const std::string &name);

/// The count of an OcclusionList key's entries within its range (at most key.range.hi); the refusal names `name`.
void checkOcclusionCount(const ScenarioKey &key, std::size_t count, const std::string &name);
/// One occlusion [dot, from, frames]: the dot in [0, points] (points 0: not known yet, then up to the most points a
/// target has), from and frames in [1, 10000000]. The refusal names `name` ("occlusions[0]", "--hide 4:60:15") and the
/// field, and quotes the value as `texts` gives it (the file's text), or as the integer.
void checkOcclusion(const std::array<long long, 3> &occlusion, std::size_t points, const std::string &name,
                    const std::array<std::string, 3> *texts = nullptr);

/// The checks of the options that relate their value to other keys (ScenarioKey::override_check; scenario.cpp): a depth
/// "pose", a measurement "image", a goal from the image each need a point target.
void depthOptionNeedsPoints(const Scenario &sc, const std::string &option);
void measurementOptionNeedsPoints(const Scenario &sc, const std::string &option);
void goalNeedsPoints(const Scenario &sc, const std::string &key);

/// "a, b or c" (quoted: "\"a\", \"b\" or \"c\"").
std::string nameList(const ScenarioKey &key, bool quoted);

} // namespace format
} // namespace hvs
