// The scenario file's reader and writer (scenario.h), driven by the table of keys (scenario_keys.h): every key known,
// every type checked, each message naming the key and the value; written back in the table's order.
#include <halleyvs/simulation/scenario.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/input_file.h>
#include <halleyvs/simulation/scenario_keys.h>

#include "scenario_format.h"

namespace hvs {
namespace {

using json = nlohmann::json;

// A value as a message quotes it: excerpt() of its JSON text. Its nesting is bounded (parseStrict()), so dump()'s
// recursion is too.
std::string shown(const json &v)
{
  return excerpt(v.dump());
}

// The deepest nesting of arrays and objects a scenario file may have: the deepest key is 4 levels down
// (target.points[i][k]); 32 leaves room and keeps every recursion over the tree (dump(), the destructor) shallow.
constexpr int kMaxJsonDepth = 32;

// nlohmann::json::parse() with its parser callback (the public API of nlohmann-json 3.11): it refuses, while it
// reads, a nesting deeper than kMaxJsonDepth and a key given twice in one object (which parse() alone resolves
// silently to the last), naming the key by its path ("servo.lambda", "target.circle.radius").
json parseStrict(const std::string &text, const std::string &source)
{
  struct Level {
    bool object = false;        // an object (its keys so far, the key being read) or an array (its element's index)
    std::string key;            // the object's current key
    std::size_t index = 0;      // the array's current element
    std::set<std::string> keys; // the object's keys so far
  };
  std::vector<Level> stack;
  const auto path = [&stack](std::size_t levels) {
    std::string p;
    for (std::size_t k = 0; k < levels && k < stack.size(); ++k) {
      if (stack[k].object)
        p += (p.empty() ? "" : ".") + stack[k].key;
      else
        p += "[" + std::to_string(stack[k].index) + "]";
    }
    return p;
  };
  const auto elementDone = [&stack]() {
    if (!stack.empty() && !stack.back().object)
      ++stack.back().index;
  };
  using event = json::parse_event_t;
  const json::parser_callback_t check = [&](int depth, event ev, json &parsed) {
    switch (ev) {
    case event::object_start:
    case event::array_start:
      if (depth >= kMaxJsonDepth)
        throw Exception(vpException::badValue, source + ": the JSON nests arrays and objects deeper than " +
                                                   std::to_string(kMaxJsonDepth) + " levels (at '" +
                                                   excerpt(path(stack.size())) + "')");
      stack.push_back({ev == event::object_start, {}, 0, {}});
      break;
    case event::key: {
      Level &o = stack.back();
      o.key = parsed.get<std::string>();
      if (!o.keys.insert(o.key).second)
        throw Exception(vpException::badValue,
                        source + ": key '" + excerpt(path(stack.size())) + "' given twice (each key once per object)");
      break;
    }
    case event::object_end:
    case event::array_end:
      stack.pop_back();
      elementDone();
      break;
    case event::value:
      elementDone();
      break;
    }
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const json::exception &e) {
    // nlohmann's message quotes the input once, between single quotes ("last read: '<token>'", "number overflow
    // parsing '<number>'"), and that can be the whole input (an unterminated string): quote an excerpt of it.
    std::string what = e.what();
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    if (open != std::string::npos && close > open)
      what = what.substr(0, open + 1) + excerpt(what.substr(open + 1, close - open - 1)) + what.substr(close);
    else
      what = excerpt(what, 4 * kMaxQuoted);
    throw Exception(vpException::badValue, source + ": invalid JSON: " + what);
  }
}

// The keys of the section `path` ("" the top), in the table's order.
const std::vector<std::string> &childrenOf(const std::string &path)
{
  static const std::map<std::string, std::vector<std::string>> children = [] {
    std::map<std::string, std::vector<std::string>> m;
    for (const ScenarioKey &k : scenarioKeys())
      m[parentPath(k.path)].push_back(leafName(k.path));
    return m;
  }();
  static const std::vector<std::string> none;
  const auto it = children.find(path);
  return it == children.end() ? none : it->second;
}

// Reads the keys of a JSON document into a Scenario, row by row in the table's order; a section is entered (its type
// and its keys checked, its ScenarioKey::enter done) when the first of its keys is read.
class Reader
{
public:
  Reader(std::string source, const json &root) : source_(std::move(source)) { sections_[""] = &root; }

  [[noreturn]] void error(const std::string &key, const std::string &what) const
  {
    throw Exception(vpException::badValue, source_ + ": " + key + ": " + what);
  }

  // Refuses a key that is not one of the section's (`path`: "" the top).
  void onlyKeys(const json &o, const std::string &path) const
  {
    const std::vector<std::string> &keys = childrenOf(path);
    const std::string prefix = path.empty() ? "" : path + ".";
    for (auto it = o.begin(); it != o.end(); ++it) {
      bool known = false;
      for (const std::string &k : keys)
        known = known || it.key() == k;
      if (!known) {
        std::string list;
        for (const std::string &k : keys)
          list += (list.empty() ? "" : ", ") + k;
        throw Exception(vpException::badValue, source_ + ": unknown key '" + excerpt(prefix + it.key()) +
                                                   "' (known keys" + (path.empty() ? "" : " of " + path) + ": " + list +
                                                   ")");
      }
    }
  }

  void read(Scenario &sc)
  {
    onlyKeys(*sections_[""], "");
    for (const ScenarioKey &k : scenarioKeys()) {
      if (k.type == KeyType::Object)
        continue;
      const json *o = section(parentPath(k.path), sc);
      const std::string leaf = leafName(k.path);
      if (o != nullptr && o->contains(leaf))
        readKey(k, o->at(leaf), sc);
    }
  }

private:
  // The section's object, or nullptr if the file does not give it; entered once.
  const json *section(const std::string &path, Scenario &sc)
  {
    if (const auto it = sections_.find(path); it != sections_.end())
      return it->second;
    const json *parent = section(parentPath(path), sc);
    const std::string leaf = leafName(path);
    const json *o = nullptr;
    if (parent != nullptr && parent->contains(leaf)) {
      o = &parent->at(leaf);
      if (!o->is_object())
        error(path, "expected an object, got " + shown(*o));
      onlyKeys(*o, path);
      const ScenarioKey &k = scenarioKey(path);
      if (k.exclusive && o->size() > 1) {
        std::string list;
        for (const std::string &c : childrenOf(path))
          list += (list.empty() ? "" : " or ") + c;
        error(path, "give either " + list + ", not both");
      }
      if (k.enter)
        k.enter(sc);
    }
    sections_[path] = o;
    return o;
  }

  double number(const json &v, const std::string &key) const
  {
    if (!v.is_number())
      error(key, "expected a number, got " + shown(v));
    return v.get<double>();
  }

  // A non-negative integer that fits 32 bits and is at least `min`; integral floats (640.0) are accepted.
  unsigned int unsignedValue(const json &v, const std::string &key, long long min) const
  {
    long long value = 0;
    if (v.is_number_integer()) {
      if (v.is_number_unsigned() && v.get<unsigned long long>() > std::numeric_limits<unsigned int>::max())
        error(key, "must be an integer >= " + std::to_string(min) + " that fits 32 bits, got " + shown(v));
      value = v.get<long long>();
    } else if (v.is_number_float() && std::isfinite(v.get<double>()) &&
               std::floor(v.get<double>()) == v.get<double>() && std::fabs(v.get<double>()) < 4.3e9) {
      value = static_cast<long long>(v.get<double>());
    } else {
      error(key, "expected an integer, got " + shown(v));
    }
    if (value < min || value > static_cast<long long>(std::numeric_limits<unsigned int>::max()))
      error(key, "must be an integer >= " + std::to_string(min) + ", got " + shown(v));
    return static_cast<unsigned int>(value);
  }

  // An integer (an integral float such as 60.0 too) as a long long, clamped to +-2^62 (which every range refuses);
  // none if it is not one.
  static std::optional<long long> wholeNumber(const json &v)
  {
    constexpr long long kBig = 1LL << 62;
    if (v.is_number_unsigned())
      return v.get<unsigned long long>() > static_cast<unsigned long long>(kBig) ? kBig : v.get<long long>();
    if (v.is_number_integer())
      return std::max(v.get<long long>(), -kBig);
    if (v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>())
      return static_cast<long long>(std::clamp(v.get<double>(), -static_cast<double>(kBig), static_cast<double>(kBig)));
    return std::nullopt;
  }

  std::array<double, 3> triple(const json &v, const std::string &key) const
  {
    if (!v.is_array() || v.size() != 3)
      error(key, "expected an array of 3 numbers, got " + shown(v));
    std::array<double, 3> out{};
    for (std::size_t i = 0; i < 3; ++i)
      out[i] = number(v[i], key + "[" + std::to_string(i) + "]");
    return out;
  }

  void readKey(const ScenarioKey &k, const json &v, Scenario &sc) const
  {
    const std::string &key = k.path;
    switch (k.type) {
    case KeyType::Text:
      if (!v.is_string())
        error(key, "expected a string, got " + shown(v));
      return;
    case KeyType::Path:
      if (!v.is_string())
        error(key, "expected a string (a file's path), got " + shown(v));
      k.path_value(sc) = v.get<std::string>();
      return;
    case KeyType::Number:
      k.number(sc) = number(v, key);
      return;
    case KeyType::Integer:
      k.integer(sc) = unsignedValue(v, key, static_cast<long long>(k.range.read_min));
      return;
    case KeyType::Seed:
      if (v.is_number_unsigned())
        k.seed(sc) = v.get<std::uint64_t>();
      else if (v.is_number_integer())
        error(key, "must be an integer >= 0, got " + shown(v));
      else
        error(key, "expected an integer, got " + shown(v));
      return;
    case KeyType::Name:
      if (!v.is_string()) {
        if (k.name_style == ScenarioKey::NameStyle::Quoted)
          error(key, "expected " + format::nameList(k, true) + ", got " + shown(v));
        error(key, "expected a string (" + format::nameList(k, false) + "), got " + shown(v));
      }
      try {
        k.set_name(sc, format::parseName(k, v.get<std::string>(), key));
      } catch (const Exception &e) {
        throw Exception(vpException::badValue, source_ + ": " + e.getStringMessage());
      }
      return;
    case KeyType::Vector3:
      k.vector3(sc) = triple(v, key);
      return;
    case KeyType::PointList: {
      if (!v.is_array())
        error(key, "expected an array of [X, Y, Z], got " + shown(v));
      std::vector<std::array<double, 3>> pts;
      for (std::size_t i = 0; i < v.size(); ++i)
        pts.push_back(triple(v[i], key + "[" + std::to_string(i) + "]"));
      k.points(sc) = pts;
      return;
    }
    case KeyType::OcclusionList: {
      if (!v.is_array())
        error(key, "expected an array of [dot, from, frames], got " + shown(v));
      try {
        format::checkOcclusionCount(k, v.size(), key);
      } catch (const Exception &e) {
        throw Exception(vpException::badValue, source_ + ": " + e.getStringMessage());
      }
      std::vector<Occlusion> list;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string at = key + "[" + std::to_string(i) + "]";
        std::array<long long, 3> o{};
        bool integers = v[i].is_array() && v[i].size() == 3;
        for (std::size_t j = 0; j < 3 && integers; ++j) {
          const std::optional<long long> n = wholeNumber(v[i][j]);
          integers = n.has_value();
          o[j] = n.value_or(0);
        }
        if (!integers)
          error(at, "expected an array [dot, from, frames] of 3 integers, got " + shown(v[i]));
        const std::array<std::string, 3> texts{shown(v[i][0]), shown(v[i][1]), shown(v[i][2])};
        try {
          format::checkOcclusion(o, 0, at, &texts); // the dot against the target's points: validateScenario()
        } catch (const Exception &e) {
          throw Exception(vpException::badValue, source_ + ": " + e.getStringMessage());
        }
        list.push_back(
            {static_cast<unsigned int>(o[0]), static_cast<unsigned int>(o[1]), static_cast<unsigned int>(o[2])});
      }
      k.occlusions(sc) = list;
      return;
    }
    case KeyType::Object:
      return;
    }
  }

  std::string source_;
  std::map<std::string, const json *> sections_; // entered: its object, or nullptr if absent
};

} // namespace

Scenario parseScenario(const std::string &json_text, const std::string &source)
{
  const json root = parseStrict(json_text, source);
  if (!root.is_object())
    throw Exception(vpException::badValue, source + ": expected a JSON object at the top, got " + shown(root));
  Scenario sc;
  Reader(source, root).read(sc);
  try {
    validateScenario(sc);
  } catch (const Exception &e) {
    throw Exception(vpException::badValue, source + ": " + e.getStringMessage());
  }
  return sc;
}

Scenario loadScenario(const std::string &file)
{
  return parseScenario(readFileBounded(file, "the scenario file", kMaxScenarioBytes), excerpt(file, kMaxQuotedPath));
}

std::string scenarioToJson(const Scenario &sc)
{
  nlohmann::ordered_json root;
  for (const ScenarioKey &k : scenarioKeys()) {
    if (!format::isWritten(k, sc))
      continue;
    nlohmann::ordered_json *node = &root;
    std::size_t from = 0;
    for (std::size_t dot = k.path.find('.'); dot != std::string::npos; dot = k.path.find('.', from)) {
      node = &(*node)[k.path.substr(from, dot - from)];
      from = dot + 1;
    }
    (*node)[k.path.substr(from)] = format::valueJson(k, sc);
  }
  return root.dump(2) + "\n";
}

} // namespace hvs
