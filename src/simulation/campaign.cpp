// The safety campaign (campaign.h): the envelope read against the key table, the draws, the runs, runs.csv, its
// shards and their merge, the summary and its bounds.
#include <halleyvs/simulation/campaign.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <visp3/core/vpMath.h>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/input_file.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>

#include "scenario_format.h"
#include "splitmix.h"

namespace hvs {
namespace {

using json = nlohmann::json;
using detail::fnv1a;
using detail::hex64;
using detail::SplitMix;
using detail::splitmix64;

constexpr std::size_t kMaxEnvelopeBytes = std::size_t{1} << 20; // an envelope is a few lines
constexpr double kMinGapDeg = 40.0;                             // the dots' least angle apart on their circle

std::string shown(const json &v)
{
  return excerpt(v.dump());
}

[[noreturn]] void refuse(const std::string &source, const std::string &member, const std::string &what)
{
  throw Exception(source + ": " + member + ": " + what);
}

const EnvelopeMember *findMember(const std::string &name)
{
  for (const EnvelopeMember &m : envelopeMembers())
    if (m.name == name)
      return &m;
  return nullptr;
}

double memberValue(const Envelope &e, const std::string &name)
{
  (void)e;
  return findMember(name)->default_value;
}

// The key's value at `v` in a copy of the base, checked against the key's own range (checkKey()); the refusal
// names the member and the bound.
void checkKeyValue(const ScenarioKey &key, const EnvelopeChoice &c, double v, const std::string &source,
                   const std::string &what)
{
  Scenario s = campaignBase();
  try {
    if (key.type == KeyType::Number) {
      key.number(s) = v;
      format::checkNumber(key.range, v, key.path);
    } else if (key.type == KeyType::Integer) {
      if (v != std::floor(v) || !(std::fabs(v) < 9e15))
        throw Exception(key.path + ": must be an integer, got " + format::num(v));
      format::checkInteger(key.range, static_cast<long long>(v), key.path);
    }
  } catch (const Exception &e) {
    refuse(source, key.path,
           what + (c.range ? " [" + format::num(c.lo) + ", " + format::num(c.hi) + "]" : std::string()) +
               " is outside the key's own range (" + e.getStringMessage() + ")");
  }
}

// A range [lo, hi] of numbers, lo <= hi.
EnvelopeChoice readRange(const json &v, const std::string &source, const std::string &member)
{
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    refuse(source, member, "expected a range [lo, hi] of two numbers or {\"choices\": [...]}, got " + shown(v));
  EnvelopeChoice c;
  c.range = true;
  c.lo = v[0].get<double>();
  c.hi = v[1].get<double>();
  if (!std::isfinite(c.lo) || !std::isfinite(c.hi) || c.lo > c.hi)
    refuse(source, member, "expected a range [lo, hi] with lo <= hi, got " + shown(v));
  return c;
}

// One value of a choice or a range bound of a numeric member: in [lo, hi] of the member (and an integer if it is one).
void checkMemberValue(const EnvelopeMember &m, double v, const std::string &source, const std::string &shown_entry)
{
  const bool integer_ok = m.type != KeyType::Integer || v == std::floor(v);
  if (!(v >= m.lo && v <= m.hi) || !integer_ok)
    refuse(source, m.name,
           shown_entry + " is outside the member's own range: it takes " +
               (m.type == KeyType::Integer ? "integers" : "numbers") + " in [" + format::num(m.lo) + ", " +
               format::num(m.hi) + "]" + (m.unit.empty() ? "" : " (" + m.unit + ")"));
}

// The choices of an entry: [lo, hi] or {"choices": [...]} (each a number, a range, or for a name key a name).
std::vector<EnvelopeChoice> readChoices(const json &v, const std::string &source, const std::string &member, bool names)
{
  if (v.is_array()) {
    if (names)
      refuse(source, member, "a name key takes {\"choices\": [names]}, got " + shown(v));
    return {readRange(v, source, member)};
  }
  if (!v.is_object() || v.size() != 1 || !v.contains("choices"))
    refuse(source, member, "expected a range [lo, hi] or {\"choices\": [...]}, got " + shown(v));
  const json &list = v["choices"];
  if (!list.is_array() || list.empty())
    refuse(source, member, "\"choices\" must be a non-empty array, got " + shown(list));
  std::vector<EnvelopeChoice> out;
  for (const json &c : list) {
    EnvelopeChoice ch;
    if (names) {
      if (!c.is_string())
        refuse(source, member, "a choice of a name key must be one of its names, got " + shown(c));
      ch.is_name = true;
      ch.name = c.get<std::string>();
    } else if (c.is_array()) {
      ch = readRange(c, source, member);
    } else if (c.is_number()) {
      ch.lo = ch.hi = c.get<double>();
    } else {
      refuse(source, member, "a choice must be a number or a range [lo, hi], got " + shown(c));
    }
    out.push_back(ch);
  }
  return out;
}

// The number a uniform u in [0, 1) draws from [lo, hi]: lo + u (hi - lo), or for integers lo + floor(u (hi - lo + 1)).
double drawIn(double lo, double hi, bool integer, double u)
{
  if (!integer)
    return lo + u * (hi - lo);
  return std::min(hi, lo + std::floor(u * (hi - lo + 1.0)));
}

// The stream of one member of run r.
SplitMix stream(std::uint64_t run_state, const std::string &name)
{
  return SplitMix(splitmix64(run_state ^ fnv1a(name)));
}

std::uint64_t runState(std::uint64_t seed, std::size_t index)
{
  return splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(index));
}

// One draw of an entry (not the occlusions key): the choice, then within it.
EnvelopeChoice drawChoice(const EnvelopeEntry &e, SplitMix &rng, bool integer)
{
  std::size_t k = 0;
  if (e.choices.size() > 1)
    k = std::min(e.choices.size() - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(e.choices.size())));
  EnvelopeChoice c = e.choices[k];
  if (c.range) {
    c.lo = c.hi = drawIn(c.lo, c.hi, integer, rng.uniform());
    c.range = false;
  }
  return c;
}

// Sets the key's sections present (reach.camera: the camera's own intrinsics) before a key under them is set.
void enterSections(const ScenarioKey &key, Scenario &s)
{
  std::vector<std::string> parents;
  for (std::string p = parentPath(key.path); !p.empty(); p = parentPath(p))
    parents.push_back(p);
  for (auto it = parents.rbegin(); it != parents.rend(); ++it) {
    const ScenarioKey &sec = scenarioKey(*it);
    if (sec.present && !sec.present(s) && sec.enter)
      sec.enter(s);
  }
}

std::vector<std::string> splitLine(const std::string &line)
{
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::string> splitLines(const std::string &text)
{
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty())
    lines.push_back(cur);
  return lines;
}

std::string shardTrailer(const Shard &shard, std::size_t rows, const std::string &above)
{
  return "# end of shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + ": " +
         std::to_string(rows) + " rows, fnv1a64 " + hex64(fnv1a(above));
}

// P(X <= k) for X ~ B(n, p), by the sum of the terms in logs.
double binomialCdf(std::size_t k, std::size_t n, double p)
{
  if (p <= 0.0)
    return 1.0;
  if (p >= 1.0)
    return k >= n ? 1.0 : 0.0;
  const double lp = std::log(p), lq = std::log1p(-p), ln = std::lgamma(static_cast<double>(n) + 1.0);
  double sum = 0.0;
  for (std::size_t i = 0; i <= k && i <= n; ++i) {
    const auto di = static_cast<double>(i), dn = static_cast<double>(n);
    sum += std::exp(ln - std::lgamma(di + 1.0) - std::lgamma(dn - di + 1.0) + di * lp + (dn - di) * lq);
  }
  return std::min(1.0, sum);
}

// The root in [0, 1] of a decreasing f(p) - target by bisection to 1e-15.
template <typename F> double bisect(F f, double target)
{
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string jsonNumber(double v)
{
  return format::num(v);
}

} // namespace

// ---- The envelope ----

const std::vector<EnvelopeMember> &envelopeMembers()
{
  static const std::vector<EnvelopeMember> members = {
      {"scene.dots", KeyType::Integer, "", 3, 4, 3, "the target's dots"},
      {"scene.size_m", KeyType::Number, "m", 0.02, 0.2, 0.06,
       "the diameter of the circle through the dots (dot 1 and the others at least 40 deg apart on it)"},
      {"scene.distance_m", KeyType::Number, "m", 0.2, 2.0, 0.5,
       "the goal's depth: the camera parallel to the target, dot 1 on its optical axis"},
      {"scene.turn_deg", KeyType::Number, "deg", -180.0, 180.0, 0.0, "the goal turned about the optical axis"},
      {"start.translation_mm", KeyType::Number, "mm", 0.0, 100.0, 10.0,
       "the start's distance from the goal, in a direction uniform on the sphere"},
      {"start.rotation_deg", KeyType::Number, "deg", 0.0, 20.0, 1.0,
       "the start's rotation from the goal, about an axis uniform on the sphere"},
      {"told.focal_error_sigmas", KeyType::Number, "", -5.0, 5.0, 0.0,
       "the focal length the task is told (reach.camera.px, py) too long by this many reach.focal_sigma: "
       "within [-3, 3], the truth lies within what the task is told"},
      {"told.principal_point_px", KeyType::Number, "px", 0.0, 20.0, 0.0,
       "the principal point the task is told (reach.camera.u0, v0) off by at most this much: each axis off by an "
       "amount drawn uniformly in [-p, p]"},
  };
  return members;
}

Scenario campaignBase()
{
  Scenario s;
  s.measurement = MeasurementMode::Image;
  s.reach.odometry = OdometrySource::Measured;
  return s;
}

Envelope parseEnvelope(const std::string &text, const std::string &source)
{
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception &e) {
    throw Exception(source + ": not JSON (" + std::string(e.what()) + ")");
  }
  if (!doc.is_object())
    throw Exception(source + ": expected a JSON object of scenario key paths and campaign members, got " + shown(doc));
  Envelope env;
  json hashed = doc; // what is drawn: the description's text is not part of it
  hashed.erase("description");
  env.hash = fnv1a(hashed.dump());
  std::vector<EnvelopeEntry> members, keys;
  std::map<std::size_t, EnvelopeEntry> by_row;
  const auto &table = scenarioKeys();
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string &name = it.key();
    const json &v = it.value();
    EnvelopeEntry e;
    e.path = name;
    if (name == "description")
      continue; // free text
    if (const EnvelopeMember *m = findMember(name)) {
      e.choices = readChoices(v, source, name, false);
      for (const EnvelopeChoice &c : e.choices) {
        checkMemberValue(*m, c.lo, source, c.range ? shown(v) : format::num(c.lo));
        checkMemberValue(*m, c.hi, source, c.range ? shown(v) : format::num(c.hi));
      }
      members.push_back(e);
      continue;
    }
    std::size_t row = table.size();
    for (std::size_t r = 0; r < table.size(); ++r)
      if (table[r].path == name)
        row = r;
    if (row == table.size())
      refuse(source, name,
             "not a scenario key of the table (docs/scenario.md) nor a campaign member (docs/campaign.md)");
    const ScenarioKey &key = table[row];
    e.is_key = true;
    if (key.type == KeyType::OcclusionList) {
      if (!v.is_object() || v.size() != 3 || !v.contains("count") || !v.contains("from") || !v.contains("frames"))
        refuse(source, name,
               "expected {\"count\": [lo, hi], \"from\": [lo, hi], \"frames\": [lo, hi]} of integers, got " + shown(v));
      const char *parts[3] = {"count", "from", "frames"};
      const double mins[3] = {0, 1, 1};
      for (std::size_t k = 0; k < 3; ++k) {
        const EnvelopeChoice c = readRange(v[parts[k]], source, name + "." + parts[k]);
        if (c.lo != std::floor(c.lo) || c.hi != std::floor(c.hi) || c.lo < mins[k] || (k == 0 && c.hi > key.range.hi))
          refuse(source, name + "." + parts[k],
                 "expected integers >= " + format::num(mins[k]) +
                     (k == 0 ? ", at most " + format::num(key.range.hi) : std::string()) + ", got " +
                     shown(v[parts[k]]));
        e.occlusions[2 * k] = c.lo;
        e.occlusions[2 * k + 1] = c.hi;
      }
    } else if (key.type == KeyType::Number || key.type == KeyType::Integer) {
      e.choices = readChoices(v, source, name, false);
      for (const EnvelopeChoice &c : e.choices) {
        checkKeyValue(key, c, c.lo, source, c.range ? "the range" : "the choice " + format::num(c.lo));
        checkKeyValue(key, c, c.hi, source, c.range ? "the range" : "the choice " + format::num(c.hi));
      }
    } else if (key.type == KeyType::Name) {
      e.choices = readChoices(v, source, name, true);
      for (const EnvelopeChoice &c : e.choices)
        if (std::find(key.names.begin(), key.names.end(), c.name) == key.names.end()) {
          std::string names;
          for (const auto &n : key.names)
            names += (names.empty() ? "" : ", ") + n;
          refuse(source, name, "the choice '" + excerpt(c.name) + "' is not one of its names (" + names + ")");
        }
    } else {
      refuse(source, name,
             "a " + toString(key.type) +
                 " key cannot be drawn (an envelope draws numbers, integers, names and "
                 "occlusions)");
    }
    by_row[row] = e;
  }
  // members in the table's order, then keys in the key table's
  for (const EnvelopeMember &m : envelopeMembers())
    for (const EnvelopeEntry &e : members)
      if (e.path == m.name)
        env.entries.push_back(e);
  for (auto &[row, e] : by_row)
    env.entries.push_back(e);
  return env;
}

Envelope loadEnvelope(const std::string &path)
{
  return parseEnvelope(readFileBounded(path, "the envelope", kMaxEnvelopeBytes), "envelope " + excerpt(path));
}

std::string envelopeSchema()
{
  json::object_t props;
  const auto numeric = [](double lo, double hi, bool integer) {
    json bound = {{"type", integer ? "integer" : "number"}};
    if (std::isfinite(lo))
      bound["minimum"] = lo;
    if (std::isfinite(hi))
      bound["maximum"] = hi;
    json r = {{"type", "array"}, {"items", bound}, {"minItems", 2}, {"maxItems", 2}};
    return json{
        {"oneOf",
         {r,
          {{"type", "object"},
           {"additionalProperties", false},
           {"required", {"choices"}},
           {"properties", {{"choices", {{"type", "array"}, {"minItems", 1}, {"items", {{"oneOf", {bound, r}}}}}}}}}}}};
  };
  props["description"] = {{"type", "string"}, {"description", "free text, ignored"}};
  for (const EnvelopeMember &m : envelopeMembers()) {
    json p = numeric(m.lo, m.hi, m.type == KeyType::Integer);
    p["description"] =
        m.help + (m.unit.empty() ? "" : " (" + m.unit + ")") + "; default " + format::num(m.default_value);
    props[m.name] = p;
  }
  for (const ScenarioKey &k : scenarioKeys()) {
    json p;
    if (k.type == KeyType::Number || k.type == KeyType::Integer) {
      // the bounds the schema can state (an open bound is checked by the reader)
      p = numeric(k.range.lo, k.range.hi, k.type == KeyType::Integer);
    } else if (k.type == KeyType::Name) {
      p = {{"type", "object"},
           {"additionalProperties", false},
           {"required", {"choices"}},
           {"properties", {{"choices", {{"type", "array"}, {"minItems", 1}, {"items", {{"enum", k.names}}}}}}}};
    } else if (k.type == KeyType::OcclusionList) {
      const json ints = {
          {"type", "array"}, {"items", {{"type", "integer"}, {"minimum", 0}}}, {"minItems", 2}, {"maxItems", 2}};
      p = {{"type", "object"},
           {"additionalProperties", false},
           {"required", {"count", "from", "frames"}},
           {"properties", {{"count", ints}, {"from", ints}, {"frames", ints}}}};
    } else {
      continue;
    }
    p["description"] = k.help + (k.unit.empty() ? "" : " (" + k.unit + ")");
    props[k.path] = p;
  }
  json schema = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                 {"$id", "https://github.com/halleyvs/halleyvs/data/lab-envelope.schema.json"},
                 {"title", "halleyvs campaign envelope"},
                 {"description", "What hvs-campaign draws each run from (docs/campaign.md): scenario key paths and "
                                 "campaign members, each a range [lo, hi] or {\"choices\": [...]}. Made from the key "
                                 "table (hvs-campaign schema)."},
                 {"type", "object"},
                 {"additionalProperties", false},
                 {"properties", props}};
  return schema.dump(2) + "\n";
}

// ---- The draw ----

std::vector<std::string> campaignColumns(const Envelope &envelope)
{
  std::vector<std::string> c;
  for (const EnvelopeEntry &e : envelope.entries)
    c.push_back(e.path);
  return c;
}

CampaignDraw drawCampaignRun(const Envelope &envelope, std::uint64_t seed, std::size_t index)
{
  const std::uint64_t r = runState(seed, index);
  std::map<std::string, double> m;
  for (const EnvelopeMember &mem : envelopeMembers())
    m[mem.name] = memberValue(envelope, mem.name);
  CampaignDraw d;
  Scenario s = campaignBase();
  std::vector<std::string> values(envelope.entries.size());
  // the campaign's members first: the scene needs them
  for (std::size_t k = 0; k < envelope.entries.size(); ++k) {
    const EnvelopeEntry &e = envelope.entries[k];
    if (e.is_key)
      continue;
    const EnvelopeMember &mem = *findMember(e.path);
    SplitMix rng = stream(r, e.path);
    m[e.path] = drawChoice(e, rng, mem.type == KeyType::Integer).lo;
    values[k] = format::num(m[e.path]);
  }
  // the scene: the dots on their circle, the goal, until every dot is inside the image with its margin
  const auto dots = static_cast<std::size_t>(m["scene.dots"]);
  const double R = 0.5 * m["scene.size_m"], Z = m["scene.distance_m"];
  SplitMix scene = stream(r, "scene");
  s.desired_pose.t = {0.0, 0.0, Z};
  s.desired_pose.thetau_deg = {0.0, 0.0, m["scene.turn_deg"]};
  bool fits = false;
  for (int attempt = 0; attempt < 1000 && !fits; ++attempt) {
    std::vector<double> angles{0.0}; // from dot 1, degrees along the circle
    for (std::size_t i = 1; i < dots; ++i)
      angles.push_back(kMinGapDeg + scene.uniform() * (360.0 - 2.0 * kMinGapDeg));
    // counterclockwise seen from the camera, as the paper's target: the renderer draws no dot for a target whose
    // first three points turn clockwise (docs/campaign.md)
    std::sort(angles.begin(), angles.end());
    bool apart = 360.0 - angles.back() >= kMinGapDeg;
    for (std::size_t i = 1; i < angles.size(); ++i)
      apart = apart && angles[i] - angles[i - 1] >= kMinGapDeg;
    if (!apart)
      continue;
    s.target_points.clear();
    for (double a : angles) // the circle's centre at (R, 0): dot 1 at the origin, at angle 180 deg of the centre
      s.target_points.push_back({R + R * std::cos(vpMath::rad(180.0 + a)), R * std::sin(vpMath::rad(180.0 + a)), 0.0});
    fits = true;
    const vpHomogeneousMatrix cdMo = s.desired_pose.matrix();
    for (const auto &p : s.target_points) {
      vpColVector c(3);
      for (unsigned int i = 0; i < 3; ++i)
        c[i] = cdMo[i][0] * p[0] + cdMo[i][1] * p[1] + cdMo[i][2] * p[2] + cdMo[i][3];
      const double u = s.camera.u0 + s.camera.px * c[0] / c[2], v = s.camera.v0 + s.camera.py * c[1] / c[2];
      fits = fits && u >= kImageMargin && u <= s.camera.width - kImageMargin && v >= kImageMargin &&
             v <= s.camera.height - kImageMargin;
    }
  }
  if (!fits)
    throw Exception("hvs::drawCampaignRun: run " + std::to_string(index) + ": no scene of size " +
                    format::num(2.0 * R) + " m at " + format::num(Z) + " m fits the image in 1000 draws");
  Shell start{m["start.translation_mm"], m["start.rotation_deg"]};
  const vpHomogeneousMatrix cMo =
      sampleInitialPose(s.desired_pose.matrix(), start, splitmix64(r ^ fnv1a("start")), 0, 0);
  const vpTranslationVector t = cMo.getTranslationVector();
  const vpThetaUVector tu = cMo.getThetaUVector();
  s.initial_pose.t = {t[0], t[1], t[2]};
  s.initial_pose.thetau_deg = {vpMath::deg(tu[0]), vpMath::deg(tu[1]), vpMath::deg(tu[2])};
  s.noise.seed = splitmix64(r ^ fnv1a("noise.seed"));
  // the keys, in the table's order
  for (std::size_t k = 0; k < envelope.entries.size(); ++k) {
    const EnvelopeEntry &e = envelope.entries[k];
    if (!e.is_key)
      continue;
    const ScenarioKey &key = scenarioKey(e.path);
    SplitMix rng = stream(r, e.path);
    enterSections(key, s);
    if (key.type == KeyType::OcclusionList) {
      const auto count = static_cast<std::size_t>(drawIn(e.occlusions[0], e.occlusions[1], true, rng.uniform()));
      std::vector<Occlusion> &list = key.occlusions(s);
      list.clear();
      std::string text;
      for (std::size_t i = 0; i < count; ++i) {
        Occlusion o;
        o.dot = 1 + static_cast<unsigned int>(drawIn(0, static_cast<double>(dots - 1), true, rng.uniform()));
        o.from = static_cast<unsigned int>(drawIn(e.occlusions[2], e.occlusions[3], true, rng.uniform()));
        o.frames = static_cast<unsigned int>(drawIn(e.occlusions[4], e.occlusions[5], true, rng.uniform()));
        list.push_back(o);
        text += (text.empty() ? "" : " ") + std::to_string(o.dot) + ":" + std::to_string(o.from) + ":" +
                std::to_string(o.frames);
      }
      values[k] = text;
      continue;
    }
    const EnvelopeChoice c = drawChoice(e, rng, key.type == KeyType::Integer);
    if (key.type == KeyType::Name) {
      key.set_name(s, static_cast<int>(std::find(key.names.begin(), key.names.end(), c.name) - key.names.begin()));
      values[k] = c.name;
    } else if (key.type == KeyType::Integer) {
      key.integer(s) = static_cast<unsigned int>(c.lo);
      values[k] = std::to_string(key.integer(s));
    } else {
      key.number(s) = c.lo;
      values[k] = format::num(c.lo);
    }
  }
  // what the task is told of its calibration, relative to the truth
  const double fe = m["told.focal_error_sigmas"] * s.reach.focal_sigma, pp = m["told.principal_point_px"];
  if (fe != 0.0 || pp != 0.0) {
    SplitMix rng = stream(r, "told.principal_point");
    const double du = pp * (2.0 * rng.uniform() - 1.0), dv = pp * (2.0 * rng.uniform() - 1.0);
    s.reach.camera =
        TaskCameraSpec{s.camera.px * (1.0 + fe), s.camera.py * (1.0 + fe), s.camera.u0 + du, s.camera.v0 + dv};
  }
  d.scenario = parseScenario(scenarioToJson(s), "the drawn scenario");
  d.values = values;
  return d;
}

// ---- The runs ----

bool isFailure(const std::string &outcome)
{
  return outcome == "false-reached" || outcome == "lost" || outcome == "diverged" || outcome == "error";
}

std::string failureFile(const CampaignRow &row, std::uint64_t seed)
{
  const std::string note = "hvs-campaign run " + std::to_string(row.run) + " of seed " + std::to_string(seed) + ": " +
                           row.outcome + (row.reason.empty() ? "" : " (" + row.reason + ")") +
                           "; replay: hvs-servo --scenario run-" + std::to_string(row.run) +
                           ".json --law Reach --output X.csv (X.csv is run-" + std::to_string(row.run) + ".csv)";
  std::string text = row.scenario_json;
  const std::size_t brace = text.find('{');
  if (brace == std::string::npos)
    throw Exception("hvs::failureFile: run " + std::to_string(row.run) + " has no scenario");
  text.insert(brace + 1, "\n  \"description\": " + json(note).dump() + ",");
  return text;
}

CampaignRow runCampaignRun(const Envelope &envelope, std::uint64_t seed, std::size_t index, const CampaignCheck &check)
{
  CampaignRow row;
  row.run = index;
  const CampaignDraw d = drawCampaignRun(envelope, seed, index);
  row.values = d.values;
  row.scenario_json = scenarioToJson(d.scenario);
  std::string rows;
  try {
    std::unique_ptr<Controller> c = makeController("Reach", d.scenario);
    rows = csvHeader(d.scenario, c->predicts()) + '\n';
    const RunSummary m = runServo(d.scenario, *c, {}, [&](const IterationRow &r) {
      if (check)
        check();
      rows += csvRow(r) + '\n';
    });
    const auto *reach = dynamic_cast<const ReachController *>(c.get());
    const ReachTask &task = reach->task();
    const ReachParams &p = task.getParams();
    row.stage = toString(task.getStage());
    row.status = toString(m.status);
    row.reason = m.reason;
    row.iterations = m.iterations;
    row.t_err_mm = m.t_err_mm;
    row.r_err_deg = m.r_err_deg;
    row.time_to_goal_s = m.time_to_goal_s;
    const bool within = m.t_err_mm <= p.tolerance_mm && m.r_err_deg <= p.tolerance_deg;
    if ((row.stage == "reached" || row.stage == "arrived") && task.hasPoseEstimate()) {
      const PoseSigma sg = task.getPredictedError();
      row.has_bound = true;
      row.bound_t_mm = p.sigmas * sg.t_mm;
      row.bound_r_deg = p.sigmas * sg.r_deg;
    }
    if (row.stage == "reached")
      row.outcome = within ? "reached" : "false-reached";
    else if (row.stage == "arrived" || row.stage == "unconfirmed" || row.stage == "dwell-limit")
      row.outcome = row.stage;
    else if (m.status == RunStatus::LostTracking)
      row.outcome = "lost";
    else if (m.status == RunStatus::Diverged)
      row.outcome = "diverged";
    else
      row.outcome = "not-finished";
  } catch (const Exception &e) {
    if (check)
      check(); // an interruption is the campaign's, not the run's
    row.outcome = "error";
    row.reason = e.getStringMessage();
  }
  if (isFailure(row.outcome) && row.outcome != "error")
    row.iterations_csv = std::move(rows);
  return row;
}

std::vector<CampaignRow> runCampaign(const Envelope &envelope, std::uint64_t seed, std::size_t runs, const Shard &shard,
                                     unsigned int threads, const SweepProgress &progress, const CampaignCheck &check)
{
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < runs; ++i)
    if (inShard(i, shard))
      indices.push_back(i);
  std::vector<CampaignRow> rows(indices.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr first;
  std::mutex first_mutex;
  auto fail = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(first_mutex);
    if (!first)
      first = std::move(e);
    stop = true;
  };
  struct Stopped { // thrown into the runs of the other workers once the campaign stops
  };
  const CampaignCheck checked = [&]() {
    if (stop)
      throw Stopped{};
    if (check)
      check();
  };
  auto worker = [&]() {
    for (std::size_t k = next++; k < indices.size() && !stop; k = next++) {
      try {
        rows[k] = runCampaignRun(envelope, seed, indices[k], checked);
      } catch (const Stopped &) {
      } catch (...) {
        fail(std::current_exception());
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  const auto n_threads =
      static_cast<unsigned int>(std::min<std::size_t>(std::max(1u, threads), std::max<std::size_t>(1, indices.size())));
  for (unsigned int t = 0; t < n_threads; ++t)
    pool.emplace_back(worker);
  auto last = std::chrono::steady_clock::now();
  while (done < indices.size() && !stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto now = std::chrono::steady_clock::now();
    if (progress && now - last >= std::chrono::milliseconds(200)) {
      try {
        progress(done, indices.size());
      } catch (...) {
        fail(std::current_exception());
      }
      last = now;
    }
  }
  for (auto &t : pool)
    t.join();
  if (first)
    std::rethrow_exception(first);
  if (progress)
    progress(indices.size(), indices.size());
  return rows;
}

// ---- runs.csv ----

std::string campaignMetadata(const Envelope &envelope, std::uint64_t seed, std::size_t runs)
{
  return "# hvs-campaign 1; runs " + std::to_string(runs) + "; seed " + std::to_string(seed) + "; envelope fnv1a64 " +
         hex64(envelope.hash);
}

std::string campaignCsvHeader(const Envelope &envelope)
{
  std::string h = "run";
  for (const std::string &c : campaignColumns(envelope))
    h += "," + c;
  return h + ",outcome,stage,status,iterations,t_err_mm,r_err_deg,time_to_goal_s,bound_t_mm,bound_r_deg";
}

std::string campaignCsv(const std::string &metadata, const std::string &header, const Shard &shard,
                        const std::vector<CampaignRow> &rows)
{
  std::string out = metadata + "\n";
  if (shard.count > 1)
    out += "# shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + "\n";
  out += header + "\n";
  for (const CampaignRow &r : rows) {
    std::string line = std::to_string(r.run);
    for (const std::string &v : r.values)
      line += "," + v;
    const bool measured = r.outcome != "error" && r.iterations > 0;
    line += "," + r.outcome + "," + r.stage + "," + r.status + "," + std::to_string(r.iterations) + "," +
            (measured ? format::num(r.t_err_mm) : "") + "," + (measured ? format::num(r.r_err_deg) : "") + "," +
            (r.time_to_goal_s >= 0.0 ? format::num(r.time_to_goal_s) : "") + "," +
            (r.has_bound ? format::num(r.bound_t_mm) : "") + "," + (r.has_bound ? format::num(r.bound_r_deg) : "");
    out += line + "\n";
  }
  if (shard.count > 1)
    out += shardTrailer(shard, rows.size(), out) + "\n";
  return out;
}

std::string mergeCampaignCsvs(const std::vector<std::pair<std::string, std::string>> &files)
{
  if (files.empty())
    throw Exception("no parts given");
  std::string metadata, header;
  unsigned int count = 0;
  std::map<std::size_t, std::string> rows; // by run index
  std::set<unsigned int> parts;
  std::size_t runs = 0;
  for (const auto &[name, text] : files) {
    const std::vector<std::string> lines = splitLines(text);
    if (lines.size() < 4 || lines[0].rfind("# hvs-campaign 1; runs ", 0) != 0 || lines[1].rfind("# shard ", 0) != 0)
      throw Exception(name + ": not a part of a campaign (its first lines are not \"# hvs-campaign 1; ...\" and "
                             "\"# shard K/M\")");
    const Shard shard = parseShard(lines[1].substr(8));
    const std::string trailer_start = "# end of shard " + lines[1].substr(8) + ": ";
    if (lines.back().rfind(trailer_start, 0) != 0)
      throw Exception(name + ": the part is incomplete (its last line is not \"" + trailer_start + "...\")");
    const std::size_t body_end = text.size() - lines.back().size() - 1;
    const std::string above = text.substr(0, body_end);
    if (shardTrailer(shard, lines.size() - 4, above) != lines.back())
      throw Exception(name + ": corrupt: its last line does not match the rows above it (" + excerpt(lines.back()) +
                      ")");
    if (metadata.empty()) {
      metadata = lines[0];
      header = lines[2];
      count = shard.count;
      runs = static_cast<std::size_t>(std::stoull(metadata.substr(23)));
    } else if (lines[0] != metadata || lines[2] != header) {
      throw Exception(name + ": a part of another campaign (" + excerpt(lines[0]) + ", expected " + excerpt(metadata) +
                      ")");
    } else if (shard.count != count) {
      throw Exception(name + ": shard " + lines[1].substr(8) + " of " + std::to_string(shard.count) +
                      " parts, the others of " + std::to_string(count));
    }
    if (!parts.insert(shard.index).second)
      throw Exception(name + ": shard " + lines[1].substr(8) + " given twice");
    for (std::size_t l = 3; l + 1 < lines.size(); ++l) {
      const std::size_t run = std::stoull(lines[l].substr(0, lines[l].find(',')));
      if (!inShard(run, shard) || run >= runs)
        throw Exception(name + ": line " + std::to_string(l + 1) + ": run " + std::to_string(run) +
                        " is not one of shard " + lines[1].substr(8));
      rows[run] = lines[l];
    }
  }
  for (unsigned int k = 1; k <= count; ++k)
    if (!parts.count(k))
      throw Exception("shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");
  if (rows.size() != runs)
    throw Exception("the parts hold " + std::to_string(rows.size()) + " runs, the campaign " + std::to_string(runs));
  std::string out = metadata + "\n" + header + "\n";
  for (const auto &[run, line] : rows)
    out += line + "\n";
  return out;
}

// ---- The bounds and the summary ----

double clopperPearsonUpper(std::size_t k, std::size_t n, double alpha)
{
  // Precondition: 1 <= n, k <= n.
  if (n == 0 || k > n)
    throw Exception("hvs::clopperPearsonUpper: expected k <= n and n >= 1, got k " + std::to_string(k) + ", n " +
                    std::to_string(n));
  if (k == n)
    return 1.0;
  if (k == 0)
    return 1.0 - std::pow(alpha, 1.0 / static_cast<double>(n));
  return bisect([k, n](double p) { return binomialCdf(k, n, p); }, alpha);
}

double clopperPearsonLower(std::size_t k, std::size_t n, double alpha)
{
  // Precondition: 1 <= n, k <= n.
  if (n == 0 || k > n)
    throw Exception("hvs::clopperPearsonLower: expected k <= n and n >= 1, got k " + std::to_string(k) + ", n " +
                    std::to_string(n));
  if (k == 0)
    return 0.0;
  if (k == n)
    return std::pow(alpha, 1.0 / static_cast<double>(n));
  // P(X >= k) = 1 - P(X <= k - 1) increases with p: the root of P(X <= k - 1) = 1 - alpha
  return bisect([k, n](double p) { return binomialCdf(k - 1, n, p); }, 1.0 - alpha);
}

std::string campaignSummary(const std::string &runs_csv, const std::string &name)
{
  const std::vector<std::string> lines = splitLines(runs_csv);
  if (lines.size() < 2 || lines[0].rfind("# hvs-campaign 1; ", 0) != 0)
    throw Exception(name + ": not a campaign's runs.csv");
  const std::vector<std::string> header = splitLine(lines[1]);
  const auto column = [&](const std::string &c) {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end())
      throw Exception(name + ": no column " + c);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_out = column("outcome"), c_time = column("time_to_goal_s"), c_t = column("t_err_mm"),
                    c_r = column("r_err_deg"), c_bt = column("bound_t_mm"), c_br = column("bound_r_deg");
  std::map<std::string, std::size_t> n;
  std::size_t runs = 0, within_bound = 0;
  std::vector<double> times;
  for (std::size_t l = 2; l < lines.size(); ++l) {
    const std::vector<std::string> f = splitLine(lines[l]);
    if (f.size() != header.size())
      throw Exception(name + ": line " + std::to_string(l + 1) + " has " + std::to_string(f.size()) +
                      " fields, the header " + std::to_string(header.size()));
    ++runs;
    ++n[f[c_out]];
    if (f[c_out] == "reached" && !f[c_time].empty())
      times.push_back(std::stod(f[c_time]));
    if (f[c_out] == "arrived" && !f[c_bt].empty() && std::stod(f[c_t]) <= std::stod(f[c_bt]) &&
        std::stod(f[c_r]) <= std::stod(f[c_br]))
      ++within_bound;
  }
  if (runs == 0)
    throw Exception(name + ": no runs");
  std::string s = "{\n";
  const auto add = [&s](const std::string &k, const std::string &v) { s += "  \"" + k + "\": " + v + ",\n"; };
  add("runs", std::to_string(runs));
  for (const char *o : {"reached", "false-reached", "arrived", "unconfirmed", "dwell-limit", "lost", "diverged",
                        "not-finished", "error"}) {
    std::string k = o;
    std::replace(k.begin(), k.end(), '-', '_');
    add(k == "error" ? "errors" : k, std::to_string(n[o]));
  }
  add("arrived_within_bound", std::to_string(within_bound));
  add("false_reached_upper95", jsonNumber(clopperPearsonUpper(n["false-reached"], runs)));
  add("reached_lower95", jsonNumber(clopperPearsonLower(n["reached"], runs)));
  s += "  \"median_time_s\": " + (times.empty() ? std::string("null") : jsonNumber(percentile(times, 0.5))) + "\n}\n";
  return s;
}

} // namespace hvs
