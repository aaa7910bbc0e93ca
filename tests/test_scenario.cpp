// Scenario files: every key, every default (the paper's), and each error message naming key and value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <string>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/simulation.h>
#include "exception_message.h"

namespace {

// The message of the hvs::Exception thrown by f, or "" if none.

std::string parseError(const std::string &json)
{
  return hvs_test::exceptionMessage([&] { hvs::parseScenario(json, "s.json"); });
}

void expectSame(const hvs::Scenario &a, const hvs::Scenario &b)
{
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.target_points, b.target_points);
  EXPECT_EQ(a.circle.center, b.circle.center);
  EXPECT_EQ(a.circle.normal, b.circle.normal);
  EXPECT_EQ(a.circle.radius, b.circle.radius);
  EXPECT_EQ(a.circle.contour_points, b.circle.contour_points);
  EXPECT_EQ(a.servo.damping, b.servo.damping);
  EXPECT_EQ(a.desired_pose.t, b.desired_pose.t);
  EXPECT_EQ(a.desired_pose.thetau_deg, b.desired_pose.thetau_deg);
  EXPECT_EQ(a.initial_pose.t, b.initial_pose.t);
  EXPECT_EQ(a.initial_pose.thetau_deg, b.initial_pose.thetau_deg);
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  EXPECT_EQ(a.camera.px, b.camera.px);
  EXPECT_EQ(a.camera.py, b.camera.py);
  EXPECT_EQ(a.camera.u0, b.camera.u0);
  EXPECT_EQ(a.camera.v0, b.camera.v0);
  EXPECT_EQ(a.servo.lambda, b.servo.lambda);
  EXPECT_EQ(a.servo.lambda1, b.servo.lambda1);
  EXPECT_EQ(a.servo.svd_threshold, b.servo.svd_threshold);
  EXPECT_EQ(a.servo.sampling_time, b.servo.sampling_time);
  EXPECT_EQ(a.servo.iterations, b.servo.iterations);
  EXPECT_EQ(a.saturation.max_translation, b.saturation.max_translation);
  EXPECT_EQ(a.saturation.max_rotation_deg, b.saturation.max_rotation_deg);
  EXPECT_EQ(a.noise.sigma_px, b.noise.sigma_px);
  EXPECT_EQ(a.noise.seed, b.noise.seed);
  EXPECT_EQ(a.depth, b.depth);
}

TEST(Scenario, DefaultsAreThePapers)
{
  const hvs::Scenario s;
  using P = std::array<double, 3>;
  EXPECT_EQ(s.target_points, (std::vector<P>{{0, 0, 0}, {0.06, 0, 0}, {0, 0.06, 0}}));
  EXPECT_EQ(s.desired_pose.t, (P{0, 0, 0.5}));
  EXPECT_EQ(s.desired_pose.thetau_deg, (P{0, 0, 0}));
  EXPECT_EQ(s.initial_pose.t, (P{0.0022, 0.001, 0.501}));
  EXPECT_EQ(s.initial_pose.thetau_deg, (P{0.8, 0.4, 0.6}));
  EXPECT_EQ(s.camera.width, 640u);
  EXPECT_EQ(s.camera.height, 480u);
  EXPECT_EQ(s.camera.px, 800.0);
  EXPECT_EQ(s.camera.py, 800.0);
  EXPECT_EQ(s.camera.u0, 320.0);
  EXPECT_EQ(s.camera.v0, 240.0);
  EXPECT_EQ(s.servo.lambda, 0.5);
  EXPECT_EQ(s.servo.lambda1, 1.0);
  EXPECT_EQ(s.servo.svd_threshold, 1e-4);
  EXPECT_EQ(s.servo.sampling_time, 0.04);
  EXPECT_EQ(s.servo.iterations, 1500u);
  EXPECT_EQ(s.saturation.max_translation, 1.0);
  EXPECT_EQ(s.saturation.max_rotation_deg, 90.0);
  EXPECT_EQ(s.noise.sigma_px, 0.1);
  EXPECT_EQ(s.noise.seed, 1u);
  EXPECT_EQ(s.depth, hvs::DepthMode::Pose);
  EXPECT_NO_THROW(hvs::validateScenario(s));
}

TEST(Scenario, EmptyFileGivesTheDefaults)
{
  expectSame(hvs::parseScenario("{}"), hvs::Scenario{});
}

TEST(Scenario, PaperFileHasEveryKeyAndEqualsTheDefaults)
{
  const hvs::Scenario s = hvs::loadScenario(HVS_DATA_DIR "/paper-fig2.json");
  expectSame(s, hvs::Scenario{});
}

TEST(Scenario, CircleFileIsReadAndWrittenBack)
{
  const hvs::Scenario s = hvs::loadScenario(HVS_DATA_DIR "/centered-circle.json");
  EXPECT_EQ(s.target, hvs::TargetKind::Circle);
  EXPECT_TRUE(s.target_points.empty());
  EXPECT_EQ(s.circle.center, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(s.circle.normal, (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(s.circle.radius, 0.05);
  EXPECT_EQ(s.circle.contour_points, 36u);
  EXPECT_EQ(s.depth, hvs::DepthMode::True);
  EXPECT_EQ(s.servo.damping, 3e-3);
  // The same initial and desired poses as the paper's three-point experiment.
  EXPECT_EQ(s.initial_pose.t, hvs::Scenario{}.initial_pose.t);
  EXPECT_EQ(s.initial_pose.thetau_deg, hvs::Scenario{}.initial_pose.thetau_deg);
  EXPECT_EQ(s.desired_pose.t, hvs::Scenario{}.desired_pose.t);
  expectSame(hvs::parseScenario(hvs::scenarioToJson(s)), s);
}

TEST(Scenario, CircleContourLiesOnTheCircle)
{
  hvs::CircleSpec c;
  c.center = {0.1, -0.2, 0.3};
  c.normal = {1, 2, 2}; // |n| = 3
  c.radius = 0.07;
  c.contour_points = 12;
  const auto pts = hvs::circleContour(c);
  ASSERT_EQ(pts.size(), 12u);
  for (const auto &p : pts) {
    const double d[3] = {p[0] - c.center[0], p[1] - c.center[1], p[2] - c.center[2]};
    EXPECT_NEAR(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 0.07, 1e-15);
    EXPECT_NEAR((d[0] * 1 + d[1] * 2 + d[2] * 2) / 3, 0.0, 1e-15); // in the plane
  }
  // The frame: orthonormal, z along the normal, origin at the centre.
  const vpHomogeneousMatrix oMa = hvs::circleFrame(c);
  EXPECT_TRUE(oMa.isAnHomogeneousMatrix());
  EXPECT_NEAR(oMa[0][2], 1.0 / 3, 1e-15);
  EXPECT_NEAR(oMa[1][2], 2.0 / 3, 1e-15);
  EXPECT_NEAR(oMa[2][3], 0.3, 1e-15);
}

TEST(Scenario, EveryKeyIsRead)
{
  const std::string text = R"({
    "description": "all keys changed",
    "target": {"points": [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0.01]]},
    "desired_pose": {"t": [0.01, 0.02, 0.6], "thetau_deg": [1, 2, 3]},
    "initial_pose": {"t": [0.03, 0.04, 0.7], "thetau_deg": [4, 5, 6]},
    "camera": {"width": 800, "height": 600, "px": 900, "py": 901, "u0": 400, "v0": 300},
    "servo": {"lambda": 0.7, "lambda1": 0.8, "svd_threshold": 0.001, "damping": 0.02, "sampling_time": 0.02,
              "iterations": 42},
    "saturation": {"max_translation": 0.3, "max_rotation_deg": 45},
    "noise": {"sigma_px": 0.25, "seed": 18446744073709551615},
    "depth": "desired"
  })";
  const hvs::Scenario s = hvs::parseScenario(text);
  using P = std::array<double, 3>;
  EXPECT_EQ(s.target_points, (std::vector<P>{{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0.01}}));
  EXPECT_EQ(s.desired_pose.t, (P{0.01, 0.02, 0.6}));
  EXPECT_EQ(s.desired_pose.thetau_deg, (P{1, 2, 3}));
  EXPECT_EQ(s.initial_pose.t, (P{0.03, 0.04, 0.7}));
  EXPECT_EQ(s.initial_pose.thetau_deg, (P{4, 5, 6}));
  EXPECT_EQ(s.camera.width, 800u);
  EXPECT_EQ(s.camera.height, 600u);
  EXPECT_EQ(s.camera.px, 900.0);
  EXPECT_EQ(s.camera.py, 901.0);
  EXPECT_EQ(s.camera.u0, 400.0);
  EXPECT_EQ(s.camera.v0, 300.0);
  EXPECT_EQ(s.servo.lambda, 0.7);
  EXPECT_EQ(s.servo.lambda1, 0.8);
  EXPECT_EQ(s.servo.svd_threshold, 0.001);
  EXPECT_EQ(s.servo.damping, 0.02);
  EXPECT_EQ(s.servo.sampling_time, 0.02);
  EXPECT_EQ(s.servo.iterations, 42u);
  EXPECT_EQ(s.saturation.max_translation, 0.3);
  EXPECT_EQ(s.saturation.max_rotation_deg, 45.0);
  EXPECT_EQ(s.noise.sigma_px, 0.25);
  EXPECT_EQ(s.noise.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(s.depth, hvs::DepthMode::Desired);
  // And back: the JSON of a scenario reads to the same scenario.
  expectSame(hvs::parseScenario(hvs::scenarioToJson(s)), s);
}

TEST(Scenario, PoseMatrix)
{
  const vpHomogeneousMatrix M = hvs::Scenario{}.initial_pose.matrix();
  EXPECT_DOUBLE_EQ(M[0][3], 0.0022);
  EXPECT_DOUBLE_EQ(M[2][3], 0.501);
  const vpThetaUVector tu = M.getThetaUVector();
  EXPECT_NEAR(vpMath::deg(tu[0]), 0.8, 1e-12);
  EXPECT_NEAR(vpMath::deg(tu[1]), 0.4, 1e-12);
  EXPECT_NEAR(vpMath::deg(tu[2]), 0.6, 1e-12);
}

struct BadCase {
  const char *json;
  const char *message; // expected exactly, after "s.json: "
};

TEST(Scenario, EachErrorNamesKeyAndValue)
{
  const BadCase cases[] = {
      {R"({"servo": {"lambda": -1}})", "servo.lambda: must be a finite number > 0, got -1"},
      {R"({"servo": {"rest_frames": 0}})", "servo.rest_frames: must be an integer >= 1, got 0"},
      {R"({"robot": {"odometry": {"scale_error": -0.01}}})",
       "robot.odometry.scale_error: must be a finite number >= 0, got -0.01"},
      {R"({"robot": {"odometry": {"hand_eye_deg": 181}}})",
       "robot.odometry.hand_eye_deg: must be a finite number in [0, 180] (deg), got 181"},
      {R"({"robot": {"odometry": {"scale_error": "1"}}})", "robot.odometry.scale_error: expected a number, got \"1\""},
      {R"({"servo": {"lambda": 0}})", "servo.lambda: must be a finite number > 0, got 0"},
      {R"({"servo": {"lambda1": -0.5}})", "servo.lambda1: must be a finite number > 0, got -0.5"},
      {R"({"servo": {"svd_threshold": 1}})", "servo.svd_threshold: must be a finite number in (0, 1), got 1"},
      {R"({"servo": {"svd_threshold": 0}})", "servo.svd_threshold: must be a finite number in (0, 1), got 0"},
      {R"({"servo": {"sampling_time": -0.04}})", "servo.sampling_time: must be a finite number > 0, got -0.04"},
      {R"({"servo": {"iterations": 0}})", "servo.iterations: must be an integer >= 1, got 0"},
      {R"({"servo": {"iterations": -5}})", "servo.iterations: must be an integer >= 1, got -5"},
      {R"({"servo": {"iterations": 1.5}})", "servo.iterations: expected an integer, got 1.5"},
      {R"({"servo": {"lambda": "0.5"}})", "servo.lambda: expected a number, got \"0.5\""},
      {R"({"servo": {"lambda": true}})", "servo.lambda: expected a number, got true"},
      {R"({"servo": {"lambda": 1e999}})", ""}, // overflow: invalid JSON or inf, checked below
      {R"({"servo": 3})", "servo: expected an object, got 3"},
      {R"({"noise": {"sigma_px": -0.1}})", "noise.sigma_px: must be a finite number >= 0, got -0.1"},
      {R"({"noise": {"seed": -1}})", "noise.seed: must be an integer >= 0, got -1"},
      {R"({"noise": {"seed": "a"}})", "noise.seed: expected an integer, got \"a\""},
      {R"({"camera": {"width": 0}})", "camera.width: must be an integer >= 1, got 0"},
      {R"({"camera": {"width": 4097}})", "camera.width: must be an integer in [1, 4096], got 4097"},
      {R"({"camera": {"height": 4294967295}})", "camera.height: must be an integer in [1, 4096], got 4294967295"},
      {R"({"camera": {"px": -800}})", "camera.px: must be a finite number > 0, got -800"},
      {R"({"saturation": {"max_translation": 0}})", "saturation.max_translation: must be a finite number > 0, got 0"},
      {R"({"saturation": {"max_rotation_deg": -90}})",
       "saturation.max_rotation_deg: must be a finite number > 0, got -90"},
      {R"({"target": {"points": [[0, 0, 0], [0.06, 0, 0]]}})", "target.points: needs at least 3 points, got 2"},
      {R"({"target": {"points": [[0, 0, 0], [0.06, 0, 0], [0.12, 0, 0]]}})",
       "target.points: the points are collinear or coincide, got 3 points with cross-product norm 0 m^2"},
      {R"({"target": {"points": [[0, 0, 0], [0.06, 0], [0, 0.06, 0]]}})",
       "target.points[1]: expected an array of 3 numbers, got [0.06,0]"},
      {R"({"target": {"points": [[0, 0, 0], [0.06, 0, 0], [0, 0.06, -0.6]]}})",
       "target.points[2]: behind the camera at initial_pose (Z = -0.09808699208715976 m), got [0, 0.06, -0.6]"},
      {R"({"desired_pose": {"t": [0, 0, -0.5]}})",
       "target.points[0]: behind the camera at desired_pose (Z = -0.5 m), got [0, 0, 0]"},
      {R"({"initial_pose": {"thetau_deg": [0, 0]}})",
       "initial_pose.thetau_deg: expected an array of 3 numbers, got [0,0]"},
      {R"({"depth": "estimated"})", "depth: unknown depth mode 'estimated' (expected true, desired or pose)"},
      {R"({"depth": 1})", "depth: expected a string (true, desired or pose), got 1"},
      {R"({"servo": {"lamda": 0.5}})", "unknown key 'servo.lamda' (known keys of servo: lambda, lambda1, "
                                       "svd_threshold, damping, sampling_time, iterations, rest_frames)"},
      {R"({"nosie": {}})", "unknown key 'nosie' (known keys: description, target, desired_pose, initial_pose, camera, "
                           "servo, saturation, noise, depth, measurement, image, occlusions, robot, reach)"},
      {R"([1, 2])", "expected a JSON object at the top, got [1,2]"},
      {R"({"servo": {"damping": -0.003}})", "servo.damping: must be a finite number >= 0, got -0.003"},
      {R"({"target": {"points": [[0, 0, 0], [0.06, 0, 0], [0, 0.06, 0]], "circle": {}}})",
       "target: give either points or circle, not both"},
      {R"({"target": {"circle": {"radius": 0}}})", "target.circle.radius: must be a finite number > 0, got 0"},
      {R"({"target": {"circle": {"radius": "5cm"}}})", "target.circle.radius: expected a number, got \"5cm\""},
      {R"({"target": {"circle": {"normal": [0, 0, 0]}}})",
       "target.circle.normal: must be a non-zero vector, got [0, 0, 0]"},
      {R"({"target": {"circle": {"center": [0, 0]}}})",
       "target.circle.center: expected an array of 3 numbers, got [0,0]"},
      {R"({"target": {"circle": {"contour_points": 4}}})",
       "target.circle.contour_points: must be an integer >= 5 (an ellipse fit needs 5 points), got 4"},
      {R"({"target": {"circle": {"radius": 0.05, "centre": [0, 0, 0]}}})",
       "unknown key 'target.circle.centre' (known keys of target.circle: center, normal, radius, contour_points)"},
      {R"({"target": {"circle": {}}, "depth": "pose"})",
       "depth: 'pose' needs a point target (the pose filter tracks three points); a circle target takes true or "
       "desired, got pose"},
      {R"({"target": {"circle": {"center": [0, 0, -0.6]}}, "depth": "true"})",
       "target.circle: part of the circle is behind the camera at initial_pose (smallest depth -0.0997073936744414 "
       "m), got center [0, 0, -0.6], normal [0, 0, 1], radius 0.05"},
      // The camera centre in the circle's plane at the desired pose: every point in front, the image a segment.
      {R"({"target": {"circle": {"normal": [1, 0, 0]}}, "depth": "true"})",
       "target.circle: its image at desired_pose is not an ellipse (hvs::circleImageFeatures: the conic is not an "
       "ellipse (b^2 - 4ac = 0 >= 0)), got center [0, 0, 0], normal [1, 0, 0], radius 0.05"},
      // A scenario that cannot start: point 1 at x = 0.5 / 0.5 = 1, u = 320 + 800 * 1 (the issue's example).
      {R"({"initial_pose": {"t": [0.5, 0, 0.5]}})",
       "target.points[0]: outside the image at initial_pose (u = 1120, v = 240 px; the image is 640 x 480), got "
       "[0, 0, 0]"},
      {R"({"desired_pose": {"t": [0, 0.3, 0.5]}})",
       "target.points[0]: outside the image at desired_pose (u = 320, v = 720 px; the image is 640 x 480), got "
       "[0, 0, 0]"},
      {R"({"initial_pose": {"t": [0, 0, 0.5]}, "camera": {"u0": -0.5}})",
       "target.points[0]: outside the image at initial_pose (u = -0.5, v = 240 px; the image is 640 x 480), got "
       "[0, 0, 0]"},
  };
  for (const auto &c : cases) {
    const std::string msg = parseError(c.json);
    ASSERT_FALSE(msg.empty()) << c.json;
    if (*c.message) {
      EXPECT_EQ(msg, std::string("s.json: ") + c.message) << c.json;
    }
  }
  EXPECT_EQ(parseError("{\"servo\": {").rfind("s.json: invalid JSON: ", 0), 0u) << parseError("{\"servo\": {");
}

// The image is [0, width) x [0, height) px, as the servo loop's visibility test: at the desired pose point 2
// (0.06, 0, 0) is seen at u = 320 + 800 * 0.06 / 0.5 = 416 px.
TEST(Scenario, EveryPointInsideTheImageAtBothPoses)
{
  hvs::Scenario s;
  s.initial_pose = s.desired_pose;
  s.camera.width = 417;
  EXPECT_NO_THROW(hvs::validateScenario(s));
  s.camera.width = 416;
  const std::string msg = hvs_test::exceptionMessage([&] { hvs::validateScenario(s); });
  EXPECT_EQ(msg.rfind("target.points[1]: outside the image at initial_pose (u = 416", 0), 0u) << msg;
  s = hvs::Scenario{};
  s.target = hvs::TargetKind::Circle;
  s.target_points.clear();
  s.depth = hvs::DepthMode::True;
  s.initial_pose = s.desired_pose;
  s.camera.height = 321; // the contour reaches v = 240 + 800 * 0.05 / 0.5 = 320 px
  EXPECT_NO_THROW(hvs::validateScenario(s));
  s.camera.height = 320;
  EXPECT_NE(hvs_test::exceptionMessage([&] { hvs::validateScenario(s); }).find("target.circle (contour point "),
            std::string::npos);
}

TEST(Scenario, NonFiniteValuesAreRefused)
{
  hvs::Scenario s;
  s.servo.lambda = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::validateScenario(s); }),
            "servo.lambda: must be a finite number > 0, got nan");
  s = hvs::Scenario{};
  s.initial_pose.t[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::validateScenario(s); }),
            "initial_pose.t[1]: must be a finite number, got inf");
}

TEST(Scenario, MissingFile)
{
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::loadScenario("/nonexistent/x.json"); }),
            "/nonexistent/x.json: cannot read the scenario file");
}

TEST(Scenario, OverridesNameTheOption)
{
  auto bad = [](auto set) {
    hvs::Scenario s;
    hvs::ScenarioOverrides o;
    set(o);
    return hvs_test::exceptionMessage([&] { hvs::applyOverrides(s, o); });
  };
  EXPECT_EQ(bad([](auto &o) { o.number("--lambda", -1); }), "--lambda: must be a finite number > 0, got -1");
  EXPECT_EQ(bad([](auto &o) { o.number("--lambda1", std::nan("")); }),
            "--lambda1: must be a finite number > 0, got nan");
  EXPECT_EQ(bad([](auto &o) { o.number("--threshold", 2); }), "--threshold: must be a finite number in (0, 1), got 2");
  EXPECT_EQ(bad([](auto &o) { o.integer("--iterations", 0); }), "--iterations: must be an integer >= 1, got 0");
  EXPECT_EQ(bad([](auto &o) { o.number("--noise-px", -1); }), "--noise-px: must be a finite number >= 0, got -1");
  EXPECT_EQ(bad([](auto &o) { o.name("--depth", "x"); }),
            "--depth: unknown depth mode 'x' (expected true, desired or pose)");
  EXPECT_EQ(bad([](auto &o) { o.number("--damping", -1); }), "--damping: must be a finite number >= 0, got -1");
  EXPECT_EQ(bad([](auto &o) { o.integer("--rest-frames", 0); }),
            "--rest-frames: must be an integer in [1, 100000], got 0");
  EXPECT_EQ(bad([](auto &o) { o.number("--odometry-error", -0.5); }),
            "--odometry-error: must be a finite number >= 0, got -0.5");
  EXPECT_EQ(bad([](auto &o) { o.name("--goal", "cad"); }), "--goal: expected model, image or taught, got 'cad'");
  for (const char *goal : {"image", "taught"}) {
    hvs::Scenario c = hvs::loadScenario(HVS_DATA_DIR "/centered-circle.json");
    hvs::ScenarioOverrides o;
    o.name("--goal", goal);
    EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::applyOverrides(c, o); }),
              std::string("--goal: '") + goal +
                  "' needs a point target (Reach learns a goal from points); this scenario's target is a circle: use "
                  "model");
  }
  {
    hvs::Scenario c = hvs::loadScenario(HVS_DATA_DIR "/centered-circle.json");
    hvs::ScenarioOverrides o;
    o.name("--depth", "pose");
    EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::applyOverrides(c, o); }),
              "--depth: 'pose' needs a point target (the pose filter tracks three points); this scenario's target is "
              "a circle: use true or desired, got pose");
  }

  hvs::Scenario s;
  hvs::ScenarioOverrides o;
  o.integer("--iterations", 7);
  o.number("--noise-px", 0.5);
  o.seed("--seed", 9);
  o.name("--depth", "true");
  o.number("--lambda", 0.25);
  o.number("--lambda1", 2);
  o.number("--threshold", 1e-3);
  o.number("--damping", 0.01);
  hvs::applyOverrides(s, o);
  EXPECT_EQ(s.servo.damping, 0.01);
  EXPECT_EQ(s.servo.iterations, 7u);
  EXPECT_EQ(s.noise.sigma_px, 0.5);
  EXPECT_EQ(s.noise.seed, 9u);
  EXPECT_EQ(s.depth, hvs::DepthMode::True);
  EXPECT_EQ(s.servo.lambda, 0.25);
  EXPECT_EQ(s.servo.lambda1, 2.0);
  EXPECT_EQ(s.servo.svd_threshold, 1e-3);
}

} // namespace

// robot.odometry: read, written back only when set, overridden by --odometry-error.
TEST(Scenario, OdometryKeys)
{
  const hvs::Scenario def;
  EXPECT_EQ(def.robot.odometry.scale_error, 0.0);
  EXPECT_EQ(def.robot.odometry.hand_eye_deg, 0.0);
  EXPECT_EQ(hvs::scenarioToJson(def).find("robot"), std::string::npos); // the text of a perfect robot is unchanged
  const hvs::Scenario s = hvs::parseScenario(R"({"robot": {"odometry": {"scale_error": 0.02, "hand_eye_deg": 0.5}}})");
  EXPECT_EQ(s.robot.odometry.scale_error, 0.02);
  EXPECT_EQ(s.robot.odometry.hand_eye_deg, 0.5);
  const hvs::Scenario back = hvs::parseScenario(hvs::scenarioToJson(s));
  EXPECT_EQ(back.robot.odometry.scale_error, 0.02);
  EXPECT_EQ(back.robot.odometry.hand_eye_deg, 0.5);
  EXPECT_EQ(hvs_test::exceptionMessage([] { hvs::parseScenario(R"({"robot": {"odometry": {"scale": 1}}})"); }),
            "scenario: unknown key 'robot.odometry.scale' (known keys of robot.odometry: scale_error, hand_eye_deg, "
            "kinematic_error, delay_frames)");
  hvs::Scenario o = def;
  hvs::ScenarioOverrides ov;
  ov.number("--odometry-error", 0.005);
  hvs::applyOverrides(o, ov);
  EXPECT_EQ(o.robot.odometry.scale_error, 0.005);
}

// The robot's dynamics and encoders, and what Reach is told (issue 28): the defaults are the ideal robot and leave the
// text unchanged; every key is read, written back, and its bad values named, as are the options'.
TEST(Scenario, RobotDynamicsAndTaskKeys)
{
  const hvs::Scenario def;
  EXPECT_EQ(def.robot.latency_frames, 0u);
  EXPECT_EQ(def.robot.time_constant_s, 0.0);
  EXPECT_EQ(def.robot.odometry.kinematic_error, 0.0);
  EXPECT_EQ(def.reach.odometry, hvs::OdometrySource::Commanded);
  EXPECT_FALSE(def.reach.camera.has_value());
  const hvs::Scenario s = hvs::parseScenario(
      R"({"robot": {"latency_frames": 3, "time_constant_s": 0.1, "odometry": {"kinematic_error": 0.002}},
          "reach": {"odometry": "measured", "camera": {"px": 808}}})");
  EXPECT_EQ(s.robot.latency_frames, 3u);
  EXPECT_EQ(s.robot.time_constant_s, 0.1);
  EXPECT_EQ(s.robot.odometry.kinematic_error, 0.002);
  EXPECT_EQ(s.reach.odometry, hvs::OdometrySource::Measured);
  ASSERT_TRUE(s.reach.camera.has_value());
  EXPECT_EQ(s.reach.camera->px, 808.0);
  EXPECT_EQ(s.reach.camera->py, 800.0); // a missing key: the camera's own
  EXPECT_EQ(hvs::taskCameraParameters(s).get_px(), 808.0);
  EXPECT_EQ(hvs::cameraParameters(s).get_px(), 800.0); // the simulation's camera is apart from the task's
  const hvs::Scenario back = hvs::parseScenario(hvs::scenarioToJson(s));
  EXPECT_EQ(hvs::scenarioToJson(back), hvs::scenarioToJson(s));
  EXPECT_EQ(back.robot.latency_frames, 3u);
  EXPECT_EQ(back.reach.camera->px, 808.0);
  const auto msg = [](const char *text) { return hvs_test::exceptionMessage([&] { hvs::parseScenario(text); }); };
  EXPECT_EQ(msg(R"({"robot": {"latency_frames": 1001}})"),
            "scenario: robot.latency_frames: must be an integer in [0, 1000], got 1001");
  EXPECT_EQ(msg(R"({"robot": {"latency_frames": -1}})"),
            "scenario: robot.latency_frames: must be an integer >= 0, got -1");
  EXPECT_EQ(msg(R"({"robot": {"time_constant_s": -0.1}})"),
            "scenario: robot.time_constant_s: must be a finite number in [0, 10] (s), got -0.1");
  EXPECT_EQ(msg(R"({"robot": {"odometry": {"kinematic_error": 0.7}}})"),
            "scenario: robot.odometry.kinematic_error: must be a finite number in [0, 0.5], got 0.7");
  EXPECT_EQ(msg(R"({"reach": {"odometry": "encoders"}})"),
            "scenario: reach.odometry: expected commanded, declared or measured, got 'encoders'");
  EXPECT_EQ(msg(R"({"reach": {"camera": {"px": 0}}})"),
            "scenario: reach.camera.px: must be a finite number > 0, got 0");
  EXPECT_EQ(msg(R"({"reach": {"camera": {"fx": 800}}})"),
            "scenario: unknown key 'reach.camera.fx' (known keys of reach.camera: px, py, u0, v0)");
  hvs::Scenario o = def;
  hvs::ScenarioOverrides ov;
  ov.integer("--latency-frames", 2);
  ov.number("--time-constant", 0.08);
  ov.name("--odometry", "declared");
  ov.number("--kinematic-error", 0.001);
  hvs::applyOverrides(o, ov);
  EXPECT_EQ(o.robot.latency_frames, 2u);
  EXPECT_EQ(o.robot.time_constant_s, 0.08);
  EXPECT_EQ(o.reach.odometry, hvs::OdometrySource::Declared);
  EXPECT_EQ(o.robot.odometry.kinematic_error, 0.001);
  const auto bad = [&def](hvs::ScenarioOverrides b) {
    hvs::Scenario x = def;
    return hvs_test::exceptionMessage([&] { hvs::applyOverrides(x, b); });
  };
  hvs::ScenarioOverrides b1;
  b1.integer("--latency-frames", -1);
  EXPECT_EQ(bad(b1), "--latency-frames: must be an integer in [0, 1000], got -1");
  hvs::ScenarioOverrides b2;
  b2.number("--time-constant", std::nan(""));
  EXPECT_EQ(bad(b2), "--time-constant: must be a finite number in [0, 10] (s), got nan");
  hvs::ScenarioOverrides b3;
  b3.name("--odometry", "odo");
  EXPECT_EQ(bad(b3), "--odometry: expected commanded, declared or measured, got 'odo'");
}

// servo.rest_frames: 1 by default (the first frame alone), read, written back only when set.
TEST(Scenario, RestFramesKey)
{
  const hvs::Scenario def;
  EXPECT_EQ(def.servo.rest_frames, 1u);
  EXPECT_EQ(hvs::scenarioToJson(def).find("rest_frames"), std::string::npos);
  const hvs::Scenario s = hvs::parseScenario(R"({"servo": {"rest_frames": 25}})");
  EXPECT_EQ(s.servo.rest_frames, 25u);
  EXPECT_EQ(hvs::parseScenario(hvs::scenarioToJson(s)).servo.rest_frames, 25u);
}

// image.centroid: "binarised" by default (the chain as before issue 29's gray-level centroid), read, written back
// only when "gray-level" (and only in image mode, as the whole image section); any other value is named.
TEST(Scenario, ImageCentroidKey)
{
  const hvs::Scenario def;
  EXPECT_FALSE(def.image.gray_level_centroid);
  const std::string image = R"({"measurement": "image", "image": {"centroid": )";
  EXPECT_EQ(hvs::scenarioToJson(hvs::parseScenario(image + R"("binarised"}})")).find("centroid"), std::string::npos);
  const hvs::Scenario s = hvs::parseScenario(image + R"("gray-level"}})");
  EXPECT_TRUE(s.image.gray_level_centroid);
  EXPECT_TRUE(hvs::parseScenario(hvs::scenarioToJson(s)).image.gray_level_centroid);
  EXPECT_TRUE(s.image.edge_fit);                                       // issue 44: the fitted edge first
  const hvs::Scenario m = hvs::parseScenario(image + R"("moment"}})"); // the first moment alone, as before
  EXPECT_TRUE(m.image.gray_level_centroid);
  EXPECT_FALSE(m.image.edge_fit);
  EXPECT_FALSE(hvs::parseScenario(hvs::scenarioToJson(m)).image.edge_fit);
  EXPECT_EQ(parseError(image + R"("grey"}})"),
            R"(s.json: image.centroid: expected "binarised", "gray-level" or "moment", got "grey")");
  EXPECT_EQ(parseError(image + R"(1}})"),
            R"(s.json: image.centroid: expected "binarised", "gray-level" or "moment", got 1)");
}

// image.card_margin and image.room_gray (issue 35), two rows of the table: no card by default, and then neither key
// is written (the text and the sweep's hash unchanged); read, written back together and read again equal; a bad
// value, room_gray without a card, and a bad --card-margin are named.
TEST(Scenario, ImageCardKeys)
{
  const std::string image = R"({"measurement": "image", "image": )";
  const hvs::Scenario plain = hvs::parseScenario(image + "{}}");
  EXPECT_FALSE(plain.image.hasCard());
  const std::string text = hvs::scenarioToJson(plain);
  EXPECT_EQ(text.find("card_margin"), std::string::npos);
  EXPECT_EQ(text.find("room_gray"), std::string::npos);
  const hvs::Scenario s = hvs::parseScenario(image + R"({"card_margin": 0.0015, "room_gray": 180}})");
  ASSERT_TRUE(s.image.hasCard());
  EXPECT_EQ(s.image.card_margin, 0.0015);
  EXPECT_EQ(s.image.room_gray, 180u);
  const hvs::Scenario back = hvs::parseScenario(hvs::scenarioToJson(s));
  EXPECT_EQ(back.image.card_margin, 0.0015);
  EXPECT_EQ(back.image.room_gray, 180u);
  EXPECT_EQ(hvs::parseScenario(image + R"({"card_margin": 0.001}})").image.room_gray, 200u);
  EXPECT_EQ(parseError(image + R"({"card_margin": -0.001}})"),
            "s.json: image.card_margin: must be a finite number in [0, 0.1] (m), got -0.001");
  EXPECT_EQ(parseError(image + R"({"card_margin": 1.5}})"),
            "s.json: image.card_margin: must be a finite number in [0, 0.1] (m), got 1.5");
  EXPECT_NE(parseError(image + R"({"card_margin": 0.001, "room_gray": 256}})").find("s.json: image.room_gray: must be"),
            std::string::npos);
  EXPECT_EQ(parseError(image + R"({"room_gray": 100}})"),
            "s.json: image.room_gray: needs image.card_margin (the room is what lies beyond the card), got 100");
  hvs::Scenario o = plain;
  hvs::ScenarioOverrides ov;
  ov.number("--card-margin", 2.0);
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::applyOverrides(o, ov); }),
            "--card-margin: must be a finite number in [0, 0.1] (m), got 2");
  hvs::ScenarioOverrides ok;
  ok.number("--card-margin", 0.001);
  hvs::applyOverrides(o, ok);
  EXPECT_EQ(o.image.card_margin, 0.001);
}

// occlusions (issue 37), one row of the table: none by default, and then not written (the text and the sweep's hash
// unchanged); read, written back and read again equal; each refusal names the entry, the field and the value, in the
// file and through --hide.
TEST(Scenario, OcclusionsKey)
{
  const hvs::Scenario plain;
  EXPECT_TRUE(plain.occlusions.empty());
  EXPECT_EQ(hvs::scenarioToJson(plain).find("occlusions"), std::string::npos);
  const hvs::Scenario s = hvs::parseScenario(R"({"occlusions": [[2, 60, 15], [0, 150.0, 8]]})");
  ASSERT_EQ(s.occlusions.size(), 2u);
  EXPECT_EQ(s.occlusions[0], (hvs::Occlusion{2, 60, 15}));
  EXPECT_EQ(s.occlusions[1], (hvs::Occlusion{0, 150, 8}));
  EXPECT_NE(hvs::scenarioToJson(s).find("\"occlusions\": [\n    [\n      2,\n      60,\n      15\n    ],"),
            std::string::npos)
      << hvs::scenarioToJson(s);
  EXPECT_EQ(hvs::parseScenario(hvs::scenarioToJson(s)).occlusions, s.occlusions);
  // Which dot, which iterations: [from, from + frames), dot 0 every dot.
  EXPECT_FALSE(s.occlusions[0].hides(1, 59));
  EXPECT_TRUE(s.occlusions[0].hides(1, 60));
  EXPECT_TRUE(s.occlusions[0].hides(1, 74));
  EXPECT_FALSE(s.occlusions[0].hides(1, 75));
  EXPECT_FALSE(s.occlusions[0].hides(0, 60));
  EXPECT_TRUE(s.occlusions[1].hides(0, 150) && s.occlusions[1].hides(2, 157) && !s.occlusions[1].hides(2, 158));

  const std::pair<const char *, const char *> bad[] = {
      {R"({"occlusions": 5})", "s.json: occlusions: expected an array of [dot, from, frames], got 5"},
      {R"({"occlusions": [[1, 60]]})",
       "s.json: occlusions[0]: expected an array [dot, from, frames] of 3 integers, got [1,60]"},
      {R"({"occlusions": [[1, 60, 15], [1, 60.5, 15]]})",
       "s.json: occlusions[1]: expected an array [dot, from, frames] of 3 integers, got [1,60.5,15]"},
      {R"({"occlusions": [[1, 60, "15"]]})",
       "s.json: occlusions[0]: expected an array [dot, from, frames] of 3 integers, got [1,60,\"15\"]"},
      {R"({"occlusions": [[4, 60, 15]]})", "s.json: occlusions[0]: the dot must be an integer in [0, 3] (1-based; 0: "
                                           "every dot; the target has 3 points), got 4"},
      {R"({"occlusions": [[-1, 60, 15]]})", "s.json: occlusions[0]: the dot must be an integer in [0, 1000] (1-based; "
                                            "0: every dot; a target has at most 1000 points), got -1"},
      {R"({"occlusions": [[1, 0, 15]]})", "s.json: occlusions[0]: from must be an integer in [1, 10000000] (iteration "
                                          "0 sees every dot: the tracker and the filters start there), got 0"},
      {R"({"occlusions": [[1, 60, -3]]})", "s.json: occlusions[0]: frames must be an integer in [1, 10000000], got -3"},
      {R"({"occlusions": [[1, 60, 0]]})", "s.json: occlusions[0]: frames must be an integer in [1, 10000000], got 0"},
      {R"({"occlusions": [[1, 60, 10000001]]})",
       "s.json: occlusions[0]: frames must be an integer in [1, 10000000], got 10000001"},
      {R"({"occlusions": [[1, 60, 1e30]]})",
       "s.json: occlusions[0]: frames must be an integer in [1, 10000000], got 1e+30"},
      {R"({"target": {"circle": {}}, "depth": "true", "occlusions": [[1, 60, 15]]})",
       "s.json: occlusions: needs a point target (a hidden dot is one of target.points); this target is a circle, got "
       "[[1,60,15]]"},
  };
  for (const auto &c : bad)
    EXPECT_EQ(parseError(c.first), c.second) << c.first;
  std::string many = R"({"occlusions": [)";
  for (int k = 0; k < 1001; ++k)
    many += (k ? ", " : "") + std::string("[1, 60, 1]");
  EXPECT_EQ(parseError(many + "]}"), "s.json: occlusions: at most 1000 occlusions (the work of one frame), got 1001");
  EXPECT_EQ(parseError(R"({"occlusions": []})"), "(no hvs::Exception)");
  // A target of 4 points takes dot 4; set in C++ (or Python), validateScenario() checks it against the target.
  hvs::Scenario four;
  four.target_points.push_back({0.06, 0.06, 0.0});
  four.occlusions = {{4, 10, 5}};
  EXPECT_NO_THROW(hvs::validateScenario(four));
  four.occlusions = {{5, 10, 5}};
  EXPECT_EQ(
      hvs_test::exceptionMessage([&] { hvs::validateScenario(four); }),
      "occlusions[0]: the dot must be an integer in [0, 4] (1-based; 0: every dot; the target has 4 points), got 5");

  // --hide: the option replaces the list; each refusal names the option and the text.
  hvs::Scenario o;
  hvs::ScenarioOverrides ov;
  ov.occlusions("--hide", {{2, 60, 15}, {0, 150, 8}}, {"2:60:15", "0:150:8"});
  hvs::applyOverrides(o, ov);
  EXPECT_EQ(o.occlusions, s.occlusions);
  const auto overrideError = [](long long dot, long long from, long long frames, const std::string &text) {
    hvs::Scenario x;
    hvs::ScenarioOverrides v;
    v.occlusions("--hide", {{dot, from, frames}}, {text});
    return hvs_test::exceptionMessage([&] { hvs::applyOverrides(x, v); });
  };
  EXPECT_EQ(overrideError(4, 60, 15, "4:60:15"), "--hide 4:60:15: the dot must be an integer in [0, 3] (1-based; 0: "
                                                 "every dot; the target has 3 points), got 4");
  EXPECT_EQ(overrideError(1, 60, -2, "1:60:-2"), "--hide 1:60:-2: frames must be an integer in [1, 10000000], got -2");
  EXPECT_EQ(overrideError(1, 4294967297LL, 2, "1:4294967297:2"),
            "--hide 1:4294967297:2: from must be an integer in [1, 10000000] (iteration 0 sees every dot: the tracker "
            "and the filters start there), got 4294967297");
  hvs::Scenario circle = hvs::parseScenario(R"({"target": {"circle": {}}, "depth": "true"})");
  hvs::ScenarioOverrides oc;
  oc.occlusions("--hide", {{1, 60, 15}}, {"1:60:15"});
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::applyOverrides(circle, oc); }),
            "--hide: needs a point target (a hidden dot is one of target.points); this scenario's target is a circle");
  hvs::ScenarioOverrides wrong;
  EXPECT_EQ(hvs_test::exceptionMessage([&] { wrong.occlusions("--lambda", {}); }),
            "ScenarioOverrides: --lambda takes a number, not a occlusions");
}

// ---- Hostile files (issue 24): what the fuzzers' few-kilobyte inputs never reached ----

namespace {

// A message that quotes its input stays one short line: no newline, and at most `max` characters.
void expectShortLine(const std::string &message, std::size_t max = 300)
{
  EXPECT_EQ(message.find('\n'), std::string::npos) << message.substr(0, 300);
  EXPECT_LE(message.size(), max) << message.substr(0, 300);
}

} // namespace

TEST(Scenario, DeepNestingIsRefusedWithAShortMessage)
{
  // 100000 levels: the recursive dump() of the old message overflowed the stack (exit 139 in the apps).
  for (const char *open : {"[", "{\"a\":"}) {
    std::string text;
    for (int k = 0; k < 100000; ++k)
      text += open;
    const std::string m = parseError(text);
    EXPECT_EQ(m.rfind("s.json: the JSON nests arrays and objects deeper than 32 levels (at '", 0), 0u)
        << m.substr(0, 200);
    expectShortLine(m);
  }
  // 5000 closed levels (valid JSON): the old message quoted all 10000 characters back.
  const std::string closed = std::string(5000, '[') + std::string(5000, ']');
  const std::string m = parseError(closed);
  EXPECT_EQ(m,
            "s.json: the JSON nests arrays and objects deeper than 32 levels (at '[0][0][0][0][0][0][0][0][0][0][0][0]"
            "[0][0][0][0][0][0][0][0]...')");
  // The deepest nesting a scenario uses (target.points[i][k], 4 levels) and 32 levels are accepted by the reader.
  EXPECT_EQ(parseError(R"({"description": "x", "target": {"points": [[0, 0, 0], [0.06, 0, 0], [0, 0.06, 0]]}})"),
            "(no hvs::Exception)");
  EXPECT_EQ(
      parseError("{\"description\": " + std::string(31, '[') + std::string(31, ']') + "}"),
      "s.json: description: expected a string, got [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]...");
  EXPECT_EQ(parseError("{\"description\": " + std::string(32, '[') + std::string(32, ']') + "}"),
            "s.json: the JSON nests arrays and objects deeper than 32 levels (at 'description[0][0][0][0][0][0][0][0]"
            "[0][0][0][0][0][0][0][0][...')");
}

TEST(Scenario, DuplicateKeysAreRefusedAtAnyLevelWithTheirPath)
{
  const std::pair<std::string, std::string> cases[] = {
      {R"({"depth": "true", "depth": "pose"})", "s.json: key 'depth' given twice (each key once per object)"},
      {R"({"servo": {"lambda": 0.5, "iterations": 9, "lambda": 1}})",
       "s.json: key 'servo.lambda' given twice (each key once per object)"},
      {R"({"robot": {"odometry": {"scale_error": 0, "scale_error": 0}}})",
       "s.json: key 'robot.odometry.scale_error' given twice (each key once per object)"},
      {R"({"servo": {}, "noise": {}, "servo": {}})", "s.json: key 'servo' given twice (each key once per object)"},
      // Inside arrays the path carries the index (no scenario key is an object in an array: the reader would refuse
      // it as a wrong type afterwards, but the duplicate is what the file gets wrong first).
      {R"({"target": {"points": [[0, 0, 0], {"a": 1, "a": 2}]}})",
       "s.json: key 'target.points[1].a' given twice (each key once per object)"},
  };
  for (const auto &c : cases)
    EXPECT_EQ(parseError(c.first), c.second) << c.first;
  // The same key in two different objects is no duplicate.
  EXPECT_EQ(parseError(R"({"initial_pose": {"t": [0.001, 0, 0.5]}, "desired_pose": {"t": [0, 0, 0.5]}})"),
            "(no hvs::Exception)");
}

TEST(Scenario, AOneMegabyteValueGivesOneShortLine)
{
  const std::string big(1 << 20, 'x');
  const std::string quoted = "\"" + big + "\"";
  std::string nl_value = "\"";
  for (int k = 0; k < (1 << 18); ++k)
    nl_value += "a\\nb"; // a string of newlines: the message must stay one line
  nl_value += "\"";
  const std::string numbers = "[" + std::string(1 << 20, '1') + "]";
  std::string ones = "[1";
  for (int k = 0; k < (1 << 19); ++k)
    ones += ",1";
  ones += "]";
  const std::string texts[] = {
      "{\"depth\": " + quoted + "}",               // unknown depth mode '<value>'
      "{\"measurement\": " + nl_value + "}",       // a newline in the value
      "{\"servo\": {\"lambda\": " + quoted + "}}", // expected a number, got "<value>"
      "{\"servo\": " + numbers + "}",              // expected an object, got [111...]
      "{\"" + big + "\": 1}",                      // unknown key '<key>'
      "{\"" + big + "\": 1, \"" + big + "\": 2}",  // key '<key>' given twice
      "{\"initial_pose\": {\"t\": " + ones + "}}", // expected an array of 3 numbers, got [1,1,...]
      "{\"description\": \"" + big,                // invalid JSON: an unterminated string
      "{\"servo\": {\"lambda\": 1" + std::string(1 << 20, '0') + "e999}}", // number overflow parsing '<number>'
      "{\"target\": {\"points\": " + quoted + "}}", // expected an array of [X, Y, Z], got "<value>"
  };
  for (const auto &t : texts) {
    const std::string m = parseError(t);
    EXPECT_NE(m, "(no hvs::Exception)");
    EXPECT_NE(m.find("..."), std::string::npos) << m.substr(0, 300); // the quote is an excerpt
    expectShortLine(m);
  }
  EXPECT_EQ(parseError("{\"depth\": " + quoted + "}"),
            "s.json: depth: unknown depth mode '" + std::string(60, 'x') + "...' (expected true, desired or pose)");
}

TEST(Scenario, EveryKeyThatScalesTheWorkHasABound)
{
  // Each refusal names the key and the bound; the bound itself is accepted (where a valid scenario can hold it).
  const std::pair<std::string, std::string> cases[] = {
      {R"({"servo": {"iterations": 10000001}})",
       "s.json: servo.iterations: must be at most 10000000 (the work of one run), got 10000001"},
      {R"({"servo": {"iterations": 4294967295}})",
       "s.json: servo.iterations: must be at most 10000000 (the work of one run), got 4294967295"},
      {R"({"servo": {"rest_frames": 100001}})",
       "s.json: servo.rest_frames: must be an integer in [1, 100000], got 100001"},
      {R"({"image": {"blur_sigma_px": 20.5}})",
       "s.json: image.blur_sigma_px: must be a finite number in [0, 20] (px; the work of one frame), got 20.5"},
      {R"({"image": {"blur_sigma_px": 1e300}})",
       "s.json: image.blur_sigma_px: must be a finite number in [0, 20] (px; the work of one frame), got 1e+300"},
      {R"({"image": {"desired_frames": 100001}})",
       "s.json: image.desired_frames: must be an integer in [1, 100000], got 100001"},
      {R"({"target": {"circle": {"contour_points": 10001}}, "depth": "true"})",
       "s.json: target.circle.contour_points: must be an integer in [5, 10000] (the work of one frame), got 10001"},
  };
  for (const auto &c : cases)
    EXPECT_EQ(parseError(c.first), c.second) << c.first;
  for (const char *ok : {R"({"servo": {"iterations": 10000000}})", R"({"servo": {"rest_frames": 100000}})",
                         R"({"image": {"blur_sigma_px": 20, "desired_frames": 100000}})",
                         R"({"target": {"circle": {"contour_points": 10000}}, "depth": "true"})"})
    EXPECT_EQ(parseError(ok), "(no hvs::Exception)") << ok;
  // target.points: at most 1000 (their pairs are checked when the scenario is read, every frame measures each one).
  auto points = [](int n) {
    std::string t = R"({"target": {"points": [)";
    for (int k = 0; k < n; ++k) // on a circle of 5 cm in the target plane: in the image at both poses
      t += (k ? ", [" : "[") + hvs::formatNumber(0.05 * std::cos(0.001 * k)) + ", " +
           hvs::formatNumber(0.05 * std::sin(0.001 * k)) + ", 0]";
    return t + "]}}";
  };
  EXPECT_EQ(parseError(points(1000)), "(no hvs::Exception)");
  EXPECT_EQ(parseError(points(1001)), "s.json: target.points: at most 1000 points (the work of one frame), got 1001");
  // The options that set those keys have the same bounds.
  hvs::Scenario s;
  hvs::ScenarioOverrides o;
  o.integer("--iterations", 10000001);
  EXPECT_EQ(hvs_test::exceptionMessage([&] { hvs::applyOverrides(s, o); }),
            "--iterations: must be at most 10000000 (the work of one run), got 10000001");
}
