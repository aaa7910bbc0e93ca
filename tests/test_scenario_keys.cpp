// The table of scenario keys (scenario_keys.h): every key is known to the parser, its range check, the writer, its
// option, the JSON Schema and the reference page; a new row is tested by the same loop.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/scenario_keys.h>
#include "exception_message.h"

namespace {

using json = nlohmann::json;

std::string readText(const std::string &path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// {"a": {"b": value}} for the path "a.b", into `doc`.
void setPath(json &doc, const std::string &path, const json &value)
{
  json *node = &doc;
  std::size_t from = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', from)) {
    node = &(*node)[path.substr(from, dot - from)];
    from = dot + 1;
  }
  (*node)[path.substr(from)] = value;
}

// A picture of Debian's visp-images-data (ViSP's Klimt.pgm), for the Path keys.
const char *const kPicture = HVS_VISP_IMAGES_DIR "/Klimt/Klimt.pgm";

// A value of the key other than its default and inside its range (the midpoint of a bounded range, 1.5 times a
// positive default, one more for an integer, the next name, a vector moved by a millimetre).
json otherValue(const hvs::ScenarioKey &k)
{
  const json def = json::parse(k.default_text.empty() ? hvs::defaultText(k) : "800");
  const hvs::KeyRange &r = k.range;
  switch (k.type) {
  case hvs::KeyType::Number: {
    const double d = def.get<double>();
    if (std::isfinite(r.lo) && std::isfinite(r.hi))
      return (r.lo + r.hi) / 2 == d ? (r.lo + 3 * r.hi) / 4 : (r.lo + r.hi) / 2;
    if (d > 0)
      return 1.5 * d;
    return d + 1.0;
  }
  case hvs::KeyType::Integer: {
    const long long d = def.get<long long>();
    return d + 1 <= r.hi ? d + 1 : d - 1;
  }
  case hvs::KeyType::Seed:
    return def.get<std::uint64_t>() + 1;
  case hvs::KeyType::Name:
    for (const std::string &n : k.names)
      if (n != def.get<std::string>())
        return n;
    break;
  case hvs::KeyType::Vector3: {
    json v = def;
    v[0] = v[0].get<double>() + 0.001;
    return v;
  }
  case hvs::KeyType::PointList: {
    json v = def;
    v.push_back({0.06, 0.06, 0.0});
    return v;
  }
  case hvs::KeyType::OcclusionList: // dot 2 for 15 frames from iteration 60, every dot for 8 from 150
    return json::array({json::array({2, 60, 15}), json::array({0, 150, 8})});
  case hvs::KeyType::Path:
    return kPicture;
  case hvs::KeyType::Object:
  case hvs::KeyType::Text:
    break;
  }
  return nullptr;
}

// What a key needs around it to be read and written back: a circle target (with true depths) for its keys, the image
// measurement for the image's.
json contextOf(const hvs::ScenarioKey &k)
{
  json doc = json::object();
  if (k.path.rfind("target.circle.", 0) == 0) {
    doc["target"]["circle"] = json::object();
    doc["depth"] = "true";
  }
  if (k.path.rfind("image.", 0) == 0)
    doc["measurement"] = "image";
  if (k.path == "image.room_gray" || k.path.rfind("image.room_image", 0) == 0) // the room lies beyond a card
    doc["image"]["card_margin"] = 0.0015;
  if (k.path == "image.room_image_width") // written back with its picture
    doc["image"]["room_image"] = kPicture;
  return doc;
}

// A value outside the key's range, or of the wrong type when it has no range.
json badValue(const hvs::ScenarioKey &k)
{
  const hvs::KeyRange &r = k.range;
  switch (k.type) {
  case hvs::KeyType::Number:
    if (std::isfinite(r.lo))
      return r.lo - 1;
    return "1";
  case hvs::KeyType::Integer:
    return std::isfinite(r.hi) ? json(static_cast<long long>(r.hi) + 1) : json(0.5);
  case hvs::KeyType::Name:
    return "no-such-name";
  case hvs::KeyType::Vector3:
    return {1, 2};
  case hvs::KeyType::OcclusionList: // from iteration 0, which sees every dot
    return json::array({json::array({2, 0, 15})});
  default:
    return json::object();
  }
}

TEST(ScenarioKeys, EveryKeyIsKnownEverywhere)
{
  const json schema = json::parse(readText(HVS_DATA_DIR "/scenario.schema.json"));
  const std::string page = readText(HVS_DATA_DIR "/../docs/scenario.md");
  int keys = 0, options = 0;
  for (const hvs::ScenarioKey &k : hvs::scenarioKeys()) {
    SCOPED_TRACE(k.path);
    // The schema and the page know it.
    const json *node = &schema;
    for (std::size_t from = 0;;) {
      const std::size_t dot = k.path.find('.', from);
      const std::string part = k.path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
      ASSERT_TRUE(node->contains("properties") && node->at("properties").contains(part)) << "not in the schema";
      node = &node->at("properties").at(part);
      if (dot == std::string::npos)
        break;
      from = dot + 1;
    }
    EXPECT_NE(page.find("`" + k.path + "`"), std::string::npos) << "not on the page";
    if (k.type == hvs::KeyType::Object || k.type == hvs::KeyType::Text)
      continue;
    if (k.path.rfind("image.room_image", 0) == 0 && !std::ifstream(kPicture).good()) {
      std::cout << k.path << ": not read back, no " << kPicture << " (visp-images-data)\n";
      continue;
    }
    ++keys;
    // The parser reads it, the writer writes it back.
    const json other = otherValue(k);
    ASSERT_FALSE(other.is_null());
    json doc = contextOf(k);
    setPath(doc, k.path, other);
    hvs::Scenario sc;
    ASSERT_NO_THROW(sc = hvs::parseScenario(doc.dump())) << doc.dump();
    EXPECT_EQ(json::parse(hvs::valueText(k, sc)), other);
    const hvs::Scenario back = hvs::parseScenario(hvs::scenarioToJson(sc));
    EXPECT_EQ(json::parse(hvs::valueText(k, back)), other) << hvs::scenarioToJson(sc);
    // Its range check names it and the value.
    if (k.type != hvs::KeyType::Seed && k.type != hvs::KeyType::PointList) {
      json bad = contextOf(k);
      setPath(bad, k.path, badValue(k));
      const std::string msg = hvs_test::exceptionMessage([&] { hvs::parseScenario(bad.dump(), "s.json"); });
      // A list's refusal names the element ("occlusions[0]: ...").
      const std::string named = k.path + (k.type == hvs::KeyType::OcclusionList ? "[0]" : "") + ": ";
      EXPECT_EQ(msg.rfind("s.json: " + named, 0), 0u) << bad.dump() << " gave " << msg;
    }
    // Its option sets it, and its range check names the option.
    if (!k.option.empty()) {
      ++options;
      hvs::Scenario o = hvs::parseScenario(contextOf(k).dump());
      hvs::ScenarioOverrides ov;
      switch (k.type) {
      case hvs::KeyType::Number:
        ov.number(k.option, other.get<double>());
        break;
      case hvs::KeyType::Integer:
        ov.integer(k.option, other.get<long long>());
        break;
      case hvs::KeyType::Seed:
        ov.seed(k.option, other.get<std::uint64_t>());
        break;
      case hvs::KeyType::OcclusionList:
        ov.occlusions(k.option, other.get<std::vector<std::array<long long, 3>>>());
        break;
      case hvs::KeyType::Path:
        ov.path(k.option, other.get<std::string>());
        break;
      default:
        ov.name(k.option, other.get<std::string>());
      }
      hvs::applyOverrides(o, ov);
      EXPECT_EQ(json::parse(hvs::valueText(k, o)), other);
    }
  }
  EXPECT_GE(keys, 49); // every key but description
  EXPECT_GE(options, 18);
}

// The table's order is the writer's, and every section comes before its keys.
TEST(ScenarioKeys, SectionsComeBeforeTheirKeys)
{
  std::set<std::string> seen{""};
  for (const hvs::ScenarioKey &k : hvs::scenarioKeys()) {
    EXPECT_TRUE(seen.count(hvs::parentPath(k.path))) << k.path;
    if (k.type == hvs::KeyType::Object)
      seen.insert(k.path);
    if (!k.option.empty()) {
      EXPECT_EQ(k.option.rfind("--", 0), 0u) << k.path;
    }
  }
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::scenarioKey("servo.lamda"); }), "no scenario key 'servo.lamda'");
  hvs::ScenarioOverrides o;
  EXPECT_EQ(hvs_test::exceptionMessage([&] { o.number("--iterations", 3); }),
            "ScenarioOverrides: --iterations takes a integer, not a number");
  EXPECT_EQ(hvs_test::exceptionMessage([&] { o.number("--lamda", 3); }),
            "ScenarioOverrides: no scenario key has the option '--lamda'");
}

// The refusals as the range says them: each kind of range once (the keys' own messages are tested in
// test_scenario.cpp and the apps' bad-input tests).
TEST(ScenarioKeys, RangesReadAsTheirRefusals)
{
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("servo.lambda")), "a finite number > 0");
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("servo.svd_threshold")), "a finite number in (0, 1)");
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("robot.odometry.hand_eye_deg")), "a finite number in [0, 180] (deg)");
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("servo.iterations")),
            "an integer >= 1, at most 10000000 (the work of one run)");
  EXPECT_EQ(hvs::firstRefusal(hvs::scenarioKey("servo.iterations")), "an integer >= 1");
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("camera.width")), "an integer in [1, 4096]");
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("depth")), "true, desired or pose");
  EXPECT_EQ(hvs::describeRange(hvs::scenarioKey("noise.seed")), "an integer in [0, 2^64)");
  const auto msg = [](const char *text) { return hvs_test::exceptionMessage([&] { hvs::parseScenario(text); }); };
  EXPECT_EQ(msg(R"({"servo": {"iterations": 10000001}})"),
            "scenario: servo.iterations: must be at most 10000000 (the work of one run), got 10000001");
  EXPECT_EQ(msg(R"({"target": {"circle": {"contour_points": 10001}}, "depth": "true"})"),
            "scenario: target.circle.contour_points: must be an integer in [5, 10000] (the work of one frame), got "
            "10001");
  EXPECT_EQ(msg(R"({"robot": {"odometry": {"scale_error": 0.6}}})"),
            "scenario: robot.odometry.scale_error: must be at most 0.5 (a relative error of 50 %), got 0.6");
  EXPECT_EQ(msg(R"({"image": {"blur_sigma_px": 21}})"),
            "scenario: image.blur_sigma_px: must be a finite number in [0, 20] (px; the work of one frame), got 21");
  EXPECT_EQ(msg(R"({"robot": {"odometry": {"delay_frames": 26}}})"),
            "scenario: robot.odometry.delay_frames: must be a finite number in [-25, 25] (frames), got 26");
  EXPECT_EQ(msg(R"({"robot": {"lag_model": "smooth"}})"),
            "scenario: robot.lag_model: expected continuous or per_frame, got 'smooth'");
  EXPECT_EQ(msg(R"({"robot": {"odometry": {"delay_frames": 1}}, "reach": {"goal": "taught"}})"),
            "scenario: robot.odometry.delay_frames: a goal taught (reach.goal taught) reads the encoders at each "
            "exposure; late encoders need reach.goal model or image, got 1");
  // The lag model's names are velocity_loop.h's.
  for (hvs::LagModel m : {hvs::LagModel::Continuous, hvs::LagModel::PerFrame})
    EXPECT_EQ(hvs::lagModelFromString(hvs::toString(m), "k"), m);
  EXPECT_EQ(msg(R"({"image": {"centroid": "mean"}})"),
            "scenario: image.centroid: expected \"binarised\", \"gray-level\" or \"moment\", got \"mean\"");
}

} // namespace
