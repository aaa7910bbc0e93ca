// The JSON Schema and the reference page of the scenario format, made from the table of keys (scenario_keys.h):
// data/scenario.schema.json and docs/scenario.md are their output, checked in and compared by ctest.
#include <halleyvs/simulation/scenario_keys.h>

#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "scenario_format.h"

namespace hvs {
namespace {

using ojson = nlohmann::ordered_json;

// The unit and the range as a schema's description ends: "(m/s, > 0)".
std::string unitAndRange(const ScenarioKey &k)
{
  std::string r = k.type == KeyType::Name ? "" : describeRange(k);
  if (!k.unit.empty())
    r = k.unit + (r.empty() ? "" : ", " + r);
  return r.empty() ? "" : " (" + r + ")";
}

void bounds(ojson &s, const KeyRange &r, bool integers)
{
  const auto value = [integers](double v) { return integers ? ojson(static_cast<long long>(v)) : ojson(v); };
  if (std::isfinite(r.lo))
    s[r.lo_open ? "exclusiveMinimum" : "minimum"] = value(r.lo);
  if (std::isfinite(r.hi))
    s[r.hi_open ? "exclusiveMaximum" : "maximum"] = value(r.hi);
}

ojson vector3Schema(const KeyRange &r)
{
  ojson s = {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}};
  if (r.nonzero)
    s["not"] = {{"items", {{"const", 0}}}};
  return s;
}

ojson leafSchema(const ScenarioKey &k)
{
  ojson s;
  s["description"] = k.help + unitAndRange(k);
  switch (k.type) {
  case KeyType::Text:
  case KeyType::Path:
    s["type"] = "string";
    break;
  case KeyType::Number:
    s["type"] = "number";
    bounds(s, k.range, false);
    break;
  case KeyType::Integer:
    s["type"] = "integer";
    bounds(s, k.range, true);
    break;
  case KeyType::Seed:
    s["type"] = "integer";
    s["minimum"] = 0;
    s["maximum"] = std::numeric_limits<std::uint64_t>::max();
    break;
  case KeyType::Name:
    s["type"] = "string";
    s["enum"] = k.names;
    break;
  case KeyType::Vector3:
    s.update(vector3Schema(k.range));
    break;
  case KeyType::PointList:
    s["type"] = "array";
    s["items"] = vector3Schema(KeyRange{});
    s["minItems"] = static_cast<long long>(k.range.lo);
    s["maxItems"] = static_cast<long long>(k.range.hi);
    break;
  case KeyType::OcclusionList: {
    // [dot, from, frames]: the dot up to the most points a target has (the reader checks it against the target's).
    const auto field = [](const char *what, long long lo, long long hi) {
      return ojson{{"description", what}, {"type", "integer"}, {"minimum", lo}, {"maximum", hi}};
    };
    const long long points = static_cast<long long>(scenarioKey("target.points").range.hi);
    const long long iterations = static_cast<long long>(scenarioKey("servo.iterations").range.hi);
    s["type"] = "array";
    s["items"] = {{"type", "array"},
                  {"prefixItems",
                   {field("dot (1-based; 0: every dot)", 0, points),
                    field("from: the first iteration hidden", 1, iterations), field("frames", 1, iterations)}},
                  {"items", false},
                  {"minItems", 3}};
    s["maxItems"] = static_cast<long long>(k.range.hi);
    break;
  }
  case KeyType::Object:
    break;
  }
  if (k.type != KeyType::Text && k.default_text.empty())
    s["default"] = ojson::parse(defaultText(k));
  return s;
}

ojson objectSchema(const std::string &path, const std::string &description)
{
  ojson s;
  if (!description.empty())
    s["description"] = description;
  s["type"] = "object";
  ojson props = ojson::object();
  for (const ScenarioKey &k : scenarioKeys()) {
    if (parentPath(k.path) != path)
      continue;
    props[leafName(k.path)] = k.type == KeyType::Object ? objectSchema(k.path, k.help) : leafSchema(k);
    if (k.type == KeyType::Object && k.exclusive)
      props[leafName(k.path)]["maxProperties"] = 1;
  }
  s["properties"] = props;
  s["additionalProperties"] = false;
  return s;
}

std::string cell(const std::string &text)
{
  std::string out;
  for (char c : text)
    out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

} // namespace

std::string scenarioSchema()
{
  ojson s;
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["$id"] = "https://github.com/halleyvs/halleyvs/data/scenario.schema.json";
  s["title"] = "halleyvs scenario";
  s.update(objectSchema("", "One experiment of halleyvs (include/halleyvs/simulation/scenario.h): every key optional, "
                            "its default the paper's (Section V). Generated from the table of keys "
                            "(src/simulation/scenario_keys.cpp) by hvs-scenario-reference; do not edit."));
  return s.dump(2) + "\n";
}

std::string scenarioReference()
{
  std::ostringstream o;
  o << "# The scenario format\n\n"
       "<!-- Generated from the table of keys (src/simulation/scenario_keys.cpp) by `hvs-scenario-reference page`; "
       "do not edit: test scenario.reference_page compares it. -->\n\n"
       "A scenario is a JSON object (`data/paper-fig2.json` is the paper's Section V, `data/centered-circle.json` "
       "the centered circle). Every key is optional: a missing key keeps its default, the paper's value, so `{}` is "
       "the paper's experiment. An unknown key, a key given twice, a wrong type or a value out of its range is "
       "refused before any work, with a message that names the key and the value "
       "(`servo.lambda: must be a finite number > 0, got -1`); so are scenarios that cannot start (a point behind "
       "the camera or outside the image at either pose, collinear points, overlapping dots, depth `pose` or "
       "measurement `image` with a circle). The JSON Schema of the same keys, for an editor: "
       "[data/scenario.schema.json](../data/scenario.schema.json).\n\n"
       "Columns: the key; its type and unit; what it takes (its range, or its names); its default; the option of "
       "hvs-servo, hvs-fig2 and hvs-sweep that overrides it. A key marked *when set* is written back by "
       "`scenarioToJson()` (hvs-fig2's `scenario.json`, the sweep's scenario hash) only when it differs from its "
       "default, so that earlier "
       "scenarios keep their text and the sweep's hash.\n\n"
       "Occlusions (`occlusions`, option `--hide DOT:FROM:FRAMES`, repeatable): dot DOT (1-based, in the order of "
       "`target.points`; 0: every dot) is hidden from iteration FROM (the CSV's `iter`, >= 1: iteration 0 and the "
       "frames at rest see every dot) for FRAMES iterations. A hidden dot is not measured: the point sensors report "
       "its last measured point instead (its noise is drawn all the same, so that the other dots see the noise of "
       "the run without occlusions); the image sensor paints a black disc over its image, and its tracker, then a "
       "lab's (`DotTrackerParams::lost_frames` 25 instead of 0), reports it hidden and ends the run `lost-tracking` "
       "only after 25 frames in a row. Only Reach and PBVS take such partial frames "
       "(`ReachTask::computeControlLaw(points, visible)`); every other law needs every point in every frame and "
       "refuses a scenario with occlusions (`occlusions: law C needs every point in every frame; ...`) rather than "
       "run on held or predicted points. With occlusions the per-iteration CSV ends with the columns "
       "`visible1`..`visibleN` (1: measured).\n";
  for (const ScenarioKey &s : scenarioKeys()) {
    if (s.type != KeyType::Object && !parentPath(s.path).empty())
      continue;
    const bool top = s.type != KeyType::Object;
    if (top && s.path != scenarioKeys().front().path)
      continue; // the top-level keys are in one table, at the first
    const std::string section = top ? "" : s.path;
    o << "\n## " << (top ? "Top level" : "`" + section + "`") << "\n\n";
    if (!top)
      o << s.help << ".\n\n";
    o << "| key | type | takes | default | option | description |\n|---|---|---|---|---|---|\n";
    for (const ScenarioKey &k : scenarioKeys()) {
      if (k.type == KeyType::Object || parentPath(k.path) != section)
        continue;
      std::string type = toString(k.type);
      if (!k.unit.empty())
        type += " (" + k.unit + ")";
      std::string def = k.type == KeyType::Text ? "" : "`" + defaultText(k) + "`";
      if (k.type == KeyType::PointList)
        def = "the paper's triangle";
      if (k.type == KeyType::OcclusionList)
        def = "`[]` (none)";
      if (!k.default_text.empty())
        def = "`" + k.default_text + "`'s";
      std::string help = k.help;
      if (k.only_when_set)
        help += "; *when set*";
      o << "| `" << k.path << "` | " << type << " | " << cell(describeRange(k)) << " | " << cell(def) << " | "
        << (k.option.empty() ? "" : "`" + k.option + "`") << " | " << cell(help) << " |\n";
    }
  }
  return o.str();
}

} // namespace hvs
