// The table of the scenario format (scenario_keys.h): one row per key. A new key is one row here (and its field, with
// its default, in scenario.h); the reader, the checks, the writer, the options, the schema and the page follow.
#include <halleyvs/simulation/scenario_keys.h>

#include <charconv>
#include <cmath>
#include <map>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>

#include "scenario_format.h"

namespace hvs {
namespace {

// ---- The ranges, as their refusals read ----

constexpr double kInf = std::numeric_limits<double>::infinity();

KeyRange finite()
{
  return {};
}

KeyRange above(double lo)
{
  KeyRange r;
  r.lo = lo;
  r.lo_open = true;
  return r;
}

KeyRange atLeast(double lo, std::string why = "")
{
  KeyRange r;
  r.lo = lo;
  r.why = std::move(why);
  return r;
}

KeyRange closed(double lo, double hi, std::string why = "")
{
  KeyRange r = atLeast(lo, std::move(why));
  r.hi = hi;
  return r;
}

KeyRange openClosed(double lo, double hi)
{
  KeyRange r = above(lo);
  r.hi = hi;
  return r;
}

KeyRange open(double lo, double hi)
{
  KeyRange r = above(lo);
  r.hi = hi;
  r.hi_open = true;
  return r;
}

// >= lo, then apart "must be at most hi (hi_why)".
KeyRange atLeastThenAtMost(double lo, double hi, std::string hi_why)
{
  KeyRange r = atLeast(lo);
  r.hi = hi;
  r.upper = KeyRange::Upper::AtMost;
  r.hi_why = std::move(hi_why);
  return r;
}

// >= lo (why), then apart "must be an integer in [lo, hi] (hi_why)".
KeyRange atLeastThenIn(double lo, std::string why, double hi, std::string hi_why)
{
  KeyRange r = atLeast(lo, std::move(why));
  r.hi = hi;
  r.upper = KeyRange::Upper::InRange;
  r.hi_why = std::move(hi_why);
  return r;
}

KeyRange readFrom(KeyRange r, double read_min)
{
  r.read_min = read_min;
  return r;
}

KeyRange nonzero()
{
  KeyRange r;
  r.nonzero = true;
  return r;
}

// ---- The rows ----

// A row being written: the key and its modifiers, chained.
struct Row {
  ScenarioKey k;
  Row &option(std::string o)
  {
    k.option = std::move(o);
    return *this;
  }
  Row &onlyWhenSet()
  {
    k.only_when_set = true;
    return *this;
  }
  Row &present(bool (*f)(const Scenario &))
  {
    k.present = f;
    return *this;
  }
  Row &written(bool (*f)(const Scenario &))
  {
    k.written = f;
    return *this;
  }
  Row &enter(void (*f)(Scenario &))
  {
    k.enter = f;
    return *this;
  }
  Row &exclusive()
  {
    k.exclusive = true;
    return *this;
  }
  Row &overrideCheck(void (*f)(const Scenario &, const std::string &))
  {
    k.override_check = f;
    return *this;
  }
  Row &defaultText(std::string t)
  {
    k.default_text = std::move(t);
    return *this;
  }
  operator ScenarioKey() const { return k; } // NOLINT(google-explicit-constructor): the table lists Rows
};

Row base(std::string path, KeyType type, std::string unit, std::string help)
{
  Row r;
  r.k.path = std::move(path);
  r.k.type = type;
  r.k.unit = std::move(unit);
  r.k.help = std::move(help);
  return r;
}

Row section(std::string path, std::string help)
{
  return base(std::move(path), KeyType::Object, "", std::move(help));
}

Row number(std::string path, double &(*field)(Scenario &), std::string unit, KeyRange range, std::string help)
{
  Row r = base(std::move(path), KeyType::Number, std::move(unit), std::move(help));
  r.k.number = field;
  r.k.range = std::move(range);
  return r;
}

Row pathKey(std::string path, std::string &(*field)(Scenario &), std::string help)
{
  Row r = base(std::move(path), KeyType::Path, "", std::move(help));
  r.k.path_value = field;
  return r;
}

Row integer(std::string path, unsigned int &(*field)(Scenario &), std::string unit, KeyRange range, std::string help)
{
  Row r = base(std::move(path), KeyType::Integer, std::move(unit), std::move(help));
  r.k.integer = field;
  if (std::isnan(range.read_min))
    range.read_min = range.lo;
  r.k.range = std::move(range);
  return r;
}

Row vector3(std::string path, std::array<double, 3> &(*field)(Scenario &), std::string unit, KeyRange range,
            std::string help)
{
  Row r = base(std::move(path), KeyType::Vector3, std::move(unit), std::move(help));
  r.k.vector3 = field;
  r.k.range = std::move(range);
  return r;
}

// A name: `what` and `style` say how an unknown one is refused (ScenarioKey::NameStyle).
Row name(std::string path, int (*get)(const Scenario &), void (*set)(Scenario &, int), std::vector<std::string> names,
         std::string what, ScenarioKey::NameStyle style, std::string help)
{
  Row r = base(std::move(path), KeyType::Name, "", std::move(help));
  r.k.get_name = get;
  r.k.set_name = set;
  r.k.names = std::move(names);
  r.k.what = std::move(what);
  r.k.name_style = style;
  return r;
}

// The accessor of a field of Scenario, and the index getter and setter of an enum field (a member path cannot be
// parenthesized, hence the NOLINTs).
// NOLINTNEXTLINE(bugprone-macro-parentheses)
#define HVS_FIELD(f) ([](Scenario & s) -> auto & { return s.f; })
// NOLINTNEXTLINE(bugprone-macro-parentheses)
#define HVS_ENUM(T, f)                                                                                                 \
  [](const Scenario &s) { return static_cast<int>(s.f); }, [](Scenario &s, int i) { s.f = static_cast<T>(i); }

using Style = ScenarioKey::NameStyle;

// ---- What relates keys: the conditions of the rows (the checks that relate keys are in scenario.cpp) ----

bool pointTarget(const Scenario &s)
{
  return s.target == TargetKind::Points;
}
bool circleTarget(const Scenario &s)
{
  return s.target == TargetKind::Circle;
}

bool imageCard(const Scenario &s)
{
  return s.image.hasCard();
}

bool roomImage(const Scenario &s)
{
  return !s.image.room_image.empty();
}

bool imageLight(const Scenario &s)
{
  return s.image.hasLight() || s.image.light.flicker_hz != LightSpec().flicker_hz ||
         s.image.light.direction_deg != LightSpec().direction_deg;
}

bool imageMeasurement(const Scenario &s)
{
  return s.measurement == MeasurementMode::Image;
}
// reach.goal, teach_frames and teach_iterations are written together when one of them is not the default.
bool reachGoalSet(const Scenario &s)
{
  const ReachSpec d;
  return s.reach.goal != d.goal || s.reach.teach_frames != d.teach_frames ||
         s.reach.teach_iterations != d.teach_iterations;
}
// robot.odometry's scale_error and hand_eye_deg are written together when one of them is not perfect.
bool odometryErrorSet(const Scenario &s)
{
  return s.robot.odometry.scale_error != 0.0 || s.robot.odometry.hand_eye_deg != 0.0;
}
bool taskCameraGiven(const Scenario &s)
{
  return s.reach.camera.has_value();
}

// The bounds of the keys that scale the work of one frame or of one run (issue 24): each refusal names its bound.
constexpr double kMaxIterations = 10000000; // minutes at 10-20 us each
constexpr double kMaxFrames = 100000;       // frames at rest
constexpr double kMaxImageSide = 4096;      // hvs-fig2 renders the camera images (4K UHD is 3840 x 2160)
constexpr double kMaxOcclusions = 1000;     // each frame looks at every occlusion
constexpr double kMaxPoints = 1000;         // target.points

std::vector<ScenarioKey> makeTable()
{
  const std::string run_work = "the work of one run", frame_work = "the work of one frame";
  Row points = base("target.points", KeyType::PointList, "m",
                    "the target's points in the target frame, measured in this order (default: the paper's right "
                    "isosceles triangle of legs 0.06 m)");
  points.k.points = HVS_FIELD(target_points);
  points.k.range = closed(3, kMaxPoints);
  points.k.range.hi_why = frame_work;
  points.present(pointTarget);
  Row description = base("description", KeyType::Text, "", "free text, ignored");
  Row seed = base("noise.seed", KeyType::Seed, "", "seed of the noise generator (simulation.h: the stream scheme)");
  seed.k.seed = HVS_FIELD(noise.seed);
  seed.option("--seed");
  Row occlusions =
      base("occlusions", KeyType::OcclusionList, "",
           "what hides dots for a while: [dot (1-based; 0: every dot), from iteration, for frames], several "
           "allowed; a hidden dot is not measured (image: a black disc over it, which the tracker reports "
           "hidden); Reach and PBVS only (ReachTask's partial frames): the other laws refuse it");
  occlusions.k.occlusions = HVS_FIELD(occlusions);
  occlusions.k.range = closed(0, kMaxOcclusions);
  occlusions.k.range.hi_why = frame_work;
  occlusions.onlyWhenSet().option("--hide");
  return {
      description,
      section("target", "what the camera looks at: points, or a circle instead").exclusive(),
      points,
      section("target.circle",
              "instead of points, a circle seen as the ellipse (xc, yc, n20, n11, n02) of vpFeatureEllipse")
          .present(circleTarget)
          .enter([](Scenario &s) {
            s.target = TargetKind::Circle;
            s.target_points.clear();
          }),
      vector3("target.circle.center", HVS_FIELD(circle.center), "m", finite(), "its centre, in the target frame"),
      vector3("target.circle.normal", HVS_FIELD(circle.normal), "", nonzero(),
              "the normal of its plane (normalized on use)"),
      number("target.circle.radius", HVS_FIELD(circle.radius), "m", above(0), "its radius"),
      integer("target.circle.contour_points", HVS_FIELD(circle.contour_points), "",
              readFrom(atLeastThenIn(5, "an ellipse fit needs 5 points", 10000, frame_work), 0),
              "points of its contour measured (each with the image noise) and fitted by an ellipse"),
      section("desired_pose", "cdMo, the goal: the target's pose in the camera frame"),
      vector3("desired_pose.t", HVS_FIELD(desired_pose.t), "m", finite(), "translation"),
      vector3("desired_pose.thetau_deg", HVS_FIELD(desired_pose.thetau_deg), "deg", finite(), "theta-u rotation"),
      section("initial_pose", "cMo at the start (the paper's p_i)"),
      vector3("initial_pose.t", HVS_FIELD(initial_pose.t), "m", finite(), "translation"),
      vector3("initial_pose.thetau_deg", HVS_FIELD(initial_pose.thetau_deg), "deg", finite(), "theta-u rotation"),
      section("camera", "the pinhole camera, no distortion: u = u0 + px x, v = v0 + py y"),
      integer("camera.width", HVS_FIELD(camera.width), "px", closed(1, kMaxImageSide), "image width"),
      integer("camera.height", HVS_FIELD(camera.height), "px", closed(1, kMaxImageSide), "image height"),
      number("camera.px", HVS_FIELD(camera.px), "px", above(0), "focal length over pixel width"),
      number("camera.py", HVS_FIELD(camera.py), "px", above(0), "focal length over pixel height"),
      number("camera.u0", HVS_FIELD(camera.u0), "px", finite(), "principal point, column"),
      number("camera.v0", HVS_FIELD(camera.v0), "px", finite(), "principal point, row"),
      section("servo", "the gains and the timing of the servo (the paper's Section V)"),
      number("servo.lambda", HVS_FIELD(servo.lambda), "1/s", above(0), "gain of every law").option("--lambda"),
      number("servo.lambda1", HVS_FIELD(servo.lambda1), "", above(0), "inner gain of K, Ks, Ki (their Newton step)")
          .option("--lambda1"),
      number("servo.svd_threshold", HVS_FIELD(servo.svd_threshold), "", open(0, 1),
             "relative SVD threshold of the pseudo-inverses")
          .option("--threshold"),
      number("servo.damping", HVS_FIELD(servo.damping), "", atLeast(0),
             "mu of DLS, KDLS, KiDLS (absolute, units of L) and LM (relative)")
          .option("--damping"),
      number("servo.sampling_time", HVS_FIELD(servo.sampling_time), "s", above(0), "simulator sampling time"),
      integer("servo.iterations", HVS_FIELD(servo.iterations), "", atLeastThenAtMost(1, kMaxIterations, run_work),
              "number of iterations")
          .option("--iterations"),
      integer("servo.rest_frames", HVS_FIELD(servo.rest_frames), "", closed(1, kMaxFrames),
              "frames at rest before the servo, the pose filter initialised from their mean (1: the first alone)")
          .onlyWhenSet()
          .option("--rest-frames"),
      section("saturation", "the velocity saturation of vpSimulatorCamera (its defaults)"),
      number("saturation.max_translation", HVS_FIELD(saturation.max_translation), "m/s", above(0),
             "max |v_i|, each translation axis"),
      number("saturation.max_rotation_deg", HVS_FIELD(saturation.max_rotation_deg), "deg/s", above(0),
             "max |w_i|, each rotation axis"),
      section("noise", "the Gaussian image noise on each pixel coordinate of each point"),
      number("noise.sigma_px", HVS_FIELD(noise.sigma_px), "px", atLeast(0),
             "its std on u and v (with measurement image: the sigma the filter assumes)")
          .option("--noise-px"),
      seed,
      name("depth", HVS_ENUM(DepthMode, depth), {"true", "desired", "pose"}, "depth mode", Style::Unknown,
           "the depths in L and H: the true ones, Z*, or the pose filter's (pose: point targets only)")
          .option("--depth")
          .overrideCheck(format::depthOptionNeedsPoints),
      name("measurement", HVS_ENUM(MeasurementMode, measurement), {"gaussian", "image"}, "measurement", Style::Unknown,
           "exact projection + noise.sigma_px, or rendered frames tracked by vpDot2 (image: point targets only)")
          .onlyWhenSet()
          .option("--measurement")
          .overrideCheck(format::measurementOptionNeedsPoints),
      section("image", "the image sensor (measurement image); written back with measurement image only")
          .written(imageMeasurement),
      number("image.dot_radius", HVS_FIELD(image.dot_radius), "m", above(0), "radius of each white disk on the target"),
      number("image.intensity_sigma", HVS_FIELD(image.intensity_sigma), "gray levels", atLeast(0),
             "std of the noise on each gray level (0..255)"),
      number("image.blur_sigma_px", HVS_FIELD(image.blur_sigma_px), "px", closed(0, 20, "px; " + frame_work),
             "std of the Gaussian blur of the frame (0: none)"),
      integer("image.desired_frames", HVS_FIELD(image.desired_frames), "", readFrom(closed(1, kMaxFrames), 0),
              "frames averaged at the desired pose to record s* (desired image)"),
      name("image.desired", HVS_ENUM(DesiredSource, image.desired), {"image", "exact"}, "", Style::Quoted,
           "where s* comes from: tracked frames at the desired pose, or the exact projection"),
      name(
          "image.centroid",
          [](const Scenario &s) { return !s.image.gray_level_centroid ? 0
                                         : s.image.edge_fit           ? 1
                                                                      : 2; },
          [](Scenario &s, int i) {
            s.image.gray_level_centroid = i != 0;
            s.image.edge_fit = i != 2;
          },
          {"binarised", "gray-level", "moment"}, "", Style::Quoted,
          "vpDot2's centroid of the dot's pixels; hvs::DotTracker's default (the fitted edge's centre, else the first "
          "moment of the gray levels); or that first moment alone")
          .option("--centroid")
          .onlyWhenSet(),
      number(
          "image.card_margin", HVS_FIELD(image.card_margin), "m", closed(0, 0.1, "m"),
          "the dots on a black card ending this far beyond their edges, in a bright room (0: no card, a black plane)")
          .onlyWhenSet()
          .option("--card-margin"),
      integer("image.room_gray", HVS_FIELD(image.room_gray), "gray level", closed(0, 255),
              "the room's gray level beyond the card (with image.card_margin only; written back with it)")
          .written(imageCard),
      pathKey("image.room_image", HVS_FIELD(image.room_image),
              "a picture (PGM or PNG) on the plane beyond the card instead of the uniform room (with image.card_margin "
              "only; empty: none)")
          .onlyWhenSet()
          .option("--room-image"),
      number("image.room_image_width", HVS_FIELD(image.room_image_width), "m", above(0),
             "the picture's width on the plane, centred on the points' centroid (written back with room_image)")
          .written(roomImage),
      section("image.light", "the light the camera records: each pixel times a gain across the image, a vignette and "
                             "a flicker (before the blur and the noise); written back only when set")
          .written(imageLight),
      number("image.light.gain_min", HVS_FIELD(image.light.gain_min), "", openClosed(0, 4),
             "the gain at the frame's end where the light is weakest, along direction_deg (1: none)")
          .option("--light-gain-min"),
      number("image.light.gain_max", HVS_FIELD(image.light.gain_max), "", openClosed(0, 4),
             "the gain at the other end, linear between (1: none)")
          .option("--light-gain-max"),
      number("image.light.direction_deg", HVS_FIELD(image.light.direction_deg), "deg", closed(-360, 360, "deg"),
             "the direction the gain rises in, from +u towards +v (0: left to right)")
          .option("--light-direction"),
      number("image.light.vignetting", HVS_FIELD(image.light.vignetting), "fraction", closed(0, 0.9),
             "the light lost at the farthest corner, as the squared distance from the principal point (0: none)")
          .option("--vignetting"),
      number("image.light.flicker", HVS_FIELD(image.light.flicker), "fraction", closed(0, 0.9),
             "the amplitude a of the global gain 1 + a sin(2 pi f t), t the frame's time (0: none)")
          .option("--flicker"),
      number("image.light.flicker_hz", HVS_FIELD(image.light.flicker_hz), "Hz", above(0),
             "the flicker's frequency f as the frames sample it (a multiple of the frame rate shows none)")
          .option("--flicker-hz"),
      occlusions,
      section("robot", "the robot (vpSimulatorCamera) beyond its saturation: its dynamics and its odometry"),
      section("reach", "how Reach (and PBVS) learn their goal, and what they are told of the robot and the camera"),
      name("reach.goal", HVS_ENUM(GoalSource, reach.goal), {"model", "image", "taught"}, "goal source", Style::Expected,
           "the goal: cdMo given, estimated from s* alone, or ReachTask::teachDesiredPose() at the desired pose; "
           "written back with teach_frames and teach_iterations when one of the three is set")
          .written(reachGoalSet)
          .option("--goal")
          .overrideCheck(format::goalNeedsPoints),
      integer("reach.teach_frames", HVS_FIELD(reach.teach_frames), "", closed(1, kMaxFrames),
              "frames at rest at the desired pose for s* (goal image, taught)")
          .written(reachGoalSet),
      integer("reach.teach_iterations", HVS_FIELD(reach.teach_iterations), "",
              atLeastThenAtMost(1, kMaxIterations, run_work), "the teaching's own limit of iterations (goal taught)")
          .written(reachGoalSet),
      name("reach.odometry", HVS_ENUM(OdometrySource, reach.odometry), {"commanded", "declared", "measured"},
           "odometry source", Style::Expected,
           "what the filter predicts the motion with: its twists, with the robot's latency and lag, or its encoders")
          .onlyWhenSet()
          .option("--odometry"),
      number("reach.focal_sigma", HVS_FIELD(reach.focal_sigma), "fraction", closed(0, 0.5),
             "what the task is told of its focal length: 1 sigma of its relative error (ReachParams::focal_sigma; "
             "estimated online with the measured pose, else added to the prediction); 0: known exactly, the "
             "simulated camera's own unless reach.camera is given")
          .onlyWhenSet()
          .option("--focal-sigma"),
      number("reach.time_offset_sigma", HVS_FIELD(reach.time_offset_sigma), "s", closed(0, 1, "s"),
             "what the task is told of its encoders' time offset: 1 sigma of the delay between a frame's exposure "
             "and the measured pose given with it (ReachParams::time_offset_sigma; estimated online with the "
             "measured pose); 0: stamped with the exposure")
          .onlyWhenSet()
          .option("--time-offset-sigma"),
      section("reach.camera", "the intrinsics the task is told (its calibration); none: the camera's own")
          .present(taskCameraGiven)
          .enter([](Scenario &s) {
            s.reach.camera = TaskCameraSpec{s.camera.px, s.camera.py, s.camera.u0, s.camera.v0};
          }),
      number("reach.camera.px", HVS_FIELD(reach.camera->px), "px", above(0), "focal length over pixel width")
          .defaultText("camera.px"),
      number("reach.camera.py", HVS_FIELD(reach.camera->py), "px", above(0), "focal length over pixel height")
          .defaultText("camera.py"),
      number("reach.camera.u0", HVS_FIELD(reach.camera->u0), "px", finite(), "principal point, column")
          .defaultText("camera.u0"),
      number("reach.camera.v0", HVS_FIELD(reach.camera->v0), "px", finite(), "principal point, row")
          .defaultText("camera.v0"),
      section("robot.odometry", "the robot's execution error (OdometrySpec), drawn once per run; 0: perfect"),
      number("robot.odometry.scale_error", HVS_FIELD(robot.odometry.scale_error), "fraction",
             atLeastThenAtMost(0, 0.5, "a relative error of 50 %"),
             "std of the relative error of each applied twist component (0.005 = 0.5 %); written back with "
             "hand_eye_deg when one of the two is set")
          .written(odometryErrorSet)
          .option("--odometry-error"),
      number("robot.odometry.hand_eye_deg", HVS_FIELD(robot.odometry.hand_eye_deg), "deg", closed(0, 180, "deg"),
             "angle of the hand-eye rotation error, about an axis drawn uniformly")
          .written(odometryErrorSet),
      number("robot.odometry.kinematic_error", HVS_FIELD(robot.odometry.kinematic_error), "fraction", closed(0, 0.5),
             "std of the relative error of each component of the increments the encoders measure")
          .onlyWhenSet()
          .option("--kinematic-error"),
      integer("robot.latency_frames", HVS_FIELD(robot.latency_frames), "frames", closed(0, 1000),
              "a command is executed this many frames after it was computed")
          .onlyWhenSet()
          .option("--latency-frames"),
      number("robot.time_constant_s", HVS_FIELD(robot.time_constant_s), "s", closed(0, 10, "s"),
             "first-order lag of the executed twist (0: none)")
          .onlyWhenSet()
          .option("--time-constant"),
      number("robot.odometry.delay_frames", HVS_FIELD(robot.odometry.delay_frames), "frames", closed(-25, 25, "frames"),
             "the encoders read this many periods after each frame's exposure (fractional: between two periods, "
             "along the true motion), as the frame reaches the controller, ceil(delay_frames) periods late; "
             "negative: the pose given is that many periods older than the frame, which reaches it at once")
          .onlyWhenSet()
          .option("--encoder-delay"),
      name("robot.lag_model", HVS_ENUM(LagModel, robot.lag_model), {"continuous", "per_frame"}, "lag model",
           Style::Expected, "the lag applied continuously, or once per frame and held over the period")
          .onlyWhenSet()
          .option("--lag-model"),
  };
}

#undef HVS_FIELD
#undef HVS_ENUM

const std::map<std::string, std::size_t> &rowIndex()
{
  static const std::map<std::string, std::size_t> index = [] {
    std::map<std::string, std::size_t> m;
    const auto &keys = scenarioKeys();
    for (std::size_t i = 0; i < keys.size(); ++i)
      m[keys[i].path] = i;
    return m;
  }();
  return index;
}

std::string integerText(double v)
{
  return std::to_string(static_cast<long long>(v));
}

// " > 0", " >= 1", " in (0, 1)", " in [1, 4096]", "" for a range; `integers` prints the bounds as integers.
std::string boundsText(const KeyRange &r, bool integers, bool with_hi)
{
  const auto t = [integers](double v) { return integers ? integerText(v) : format::num(v); };
  const bool has_lo = std::isfinite(r.lo), has_hi = with_hi && std::isfinite(r.hi);
  if (has_lo && has_hi)
    return std::string(" in ") + (r.lo_open ? "(" : "[") + t(r.lo) + ", " + t(r.hi) + (r.hi_open ? ")" : "]");
  if (has_lo)
    return std::string(r.lo_open ? " > " : " >= ") + t(r.lo);
  if (has_hi)
    return std::string(r.hi_open ? " < " : " <= ") + t(r.hi);
  return "";
}

std::string why(const std::string &w)
{
  return w.empty() ? "" : " (" + w + ")";
}

// The refusal of a value above hi, when it is checked apart (KeyRange::Upper).
std::string upperText(const KeyRange &r, bool integers)
{
  if (r.upper == KeyRange::Upper::AtMost)
    return "at most " + (integers ? integerText(r.hi) : format::num(r.hi)) + why(r.hi_why);
  return std::string(integers ? "an integer" : "a finite number") + boundsText(r, integers, true) + why(r.hi_why);
}

bool belowLo(const KeyRange &r, double v)
{
  return r.lo_open ? !(v > r.lo) : !(v >= r.lo);
}

bool aboveHi(const KeyRange &r, double v)
{
  return r.hi_open ? !(v < r.hi) : !(v <= r.hi);
}

} // namespace

// The range check of one value (a Number as a double, an Integer as a long long).
void format::checkNumber(const KeyRange &r, double v, const std::string &name)
{
  const bool joint = r.upper == KeyRange::Upper::Joint;
  if (!std::isfinite(v) || belowLo(r, v) || (joint && aboveHi(r, v)))
    format::fail(name,
                 "must be a finite number" + boundsText(r, false, joint) + why(r.why) + ", got " + format::num(v));
  if (!joint && aboveHi(r, v))
    format::fail(name, "must be " + upperText(r, false) + ", got " + format::num(v));
}

void format::checkInteger(const KeyRange &r, long long v, const std::string &name)
{
  const bool joint = r.upper == KeyRange::Upper::Joint;
  const auto d = static_cast<double>(v);
  if (belowLo(r, d) || (joint && aboveHi(r, d)))
    format::fail(name, "must be an integer" + boundsText(r, true, joint) + why(r.why) + ", got " + std::to_string(v));
  if (!joint && aboveHi(r, d))
    format::fail(name, "must be " + upperText(r, true) + ", got " + std::to_string(v));
}

void format::checkOcclusionCount(const ScenarioKey &key, std::size_t count, const std::string &name)
{
  if (static_cast<double>(count) > key.range.hi)
    format::fail(name, "at most " + integerText(key.range.hi) + " occlusions" + why(key.range.hi_why) + ", got " +
                           std::to_string(count));
}

void format::checkOcclusion(const std::array<long long, 3> &o, std::size_t points, const std::string &name,
                            const std::array<std::string, 3> *texts)
{
  const auto got = [&](std::size_t k) { return texts != nullptr ? (*texts)[k] : std::to_string(o[k]); };
  const long long dots = points == 0 ? static_cast<long long>(kMaxPoints) : static_cast<long long>(points);
  if (o[0] < 0 || o[0] > dots)
    format::fail(name, "the dot must be an integer in [0, " + std::to_string(dots) + "] (1-based; 0: every dot; " +
                           (points == 0 ? std::string("a target has at most ") + std::to_string(dots) + " points"
                                        : "the target has " + std::to_string(dots) + " points") +
                           "), got " + got(0));
  const auto max = static_cast<long long>(kMaxIterations);
  if (o[1] < 1 || o[1] > max)
    format::fail(name, "from must be an integer in [1, " + std::to_string(max) +
                           "] (iteration 0 sees every dot: the tracker and the filters start there), got " + got(1));
  if (o[2] < 1 || o[2] > max)
    format::fail(name, "frames must be an integer in [1, " + std::to_string(max) + "], got " + got(2));
}

namespace {

void checkVector(const ScenarioKey &key, const std::array<double, 3> &v, const std::string &name)
{
  for (std::size_t i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]))
      format::fail(name + "[" + std::to_string(i) + "]", "must be a finite number, got " + format::num(v[i]));
  if (key.range.nonzero && !(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > 1e-12))
    format::fail(name, "must be a non-zero vector, got " + format::text3(v));
}

} // namespace

namespace format {

std::string num(double value)
{
  if (std::isnan(value))
    return "nan";
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::string text3(const std::array<double, 3> &v)
{
  return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]";
}

void fail(const std::string &key, const std::string &what)
{
  throw Exception(vpException::badValue, key + ": " + what);
}

std::string nameList(const ScenarioKey &key, bool quoted)
{
  std::string out;
  for (std::size_t i = 0; i < key.names.size(); ++i) {
    if (i > 0)
      out += i + 1 == key.names.size() ? " or " : ", ";
    out += quoted ? "\"" + key.names[i] + "\"" : key.names[i];
  }
  return out;
}

int parseName(const ScenarioKey &key, const std::string &text, const std::string &who)
{
  for (std::size_t i = 0; i < key.names.size(); ++i)
    if (key.names[i] == text)
      return static_cast<int>(i);
  switch (key.name_style) {
  case ScenarioKey::NameStyle::Unknown:
    fail(who, "unknown " + key.what + " '" + excerpt(text) + "' (expected " + nameList(key, false) + ")");
  case ScenarioKey::NameStyle::Expected:
    fail(who, "expected " + nameList(key, false) + ", got '" + excerpt(text) + "'");
  case ScenarioKey::NameStyle::Quoted:
    break;
  }
  fail(who, "expected " + nameList(key, true) + ", got " + excerpt(nlohmann::json(text).dump()));
}

nlohmann::ordered_json valueJson(const ScenarioKey &key, const Scenario &sc)
{
  using ojson = nlohmann::ordered_json;
  auto &s = const_cast<Scenario &>(sc); // the accessors only read here
  const auto arr = [](const std::array<double, 3> &a) { return ojson::array({a[0], a[1], a[2]}); };
  switch (key.type) {
  case KeyType::Number:
    return key.number(s);
  case KeyType::Integer:
    return key.integer(s);
  case KeyType::Seed:
    return key.seed(s);
  case KeyType::Name: {
    const int i = key.get_name(sc);
    return i >= 0 && static_cast<std::size_t>(i) < key.names.size() ? key.names[static_cast<std::size_t>(i)] : "?";
  }
  case KeyType::Vector3:
    return arr(key.vector3(s));
  case KeyType::PointList: {
    ojson pts = ojson::array();
    for (const auto &p : key.points(s))
      pts.push_back(arr(p));
    return pts;
  }
  case KeyType::OcclusionList: {
    ojson list = ojson::array();
    for (const Occlusion &o : key.occlusions(s))
      list.push_back(ojson::array({o.dot, o.from, o.frames}));
    return list;
  }
  case KeyType::Path:
    return key.path_value(s);
  case KeyType::Object:
  case KeyType::Text:
    break;
  }
  throw Exception(vpException::fatalError, key.path + ": has no value");
}

bool isPresent(const ScenarioKey &key, const Scenario &sc)
{
  for (std::string p = key.path; !p.empty(); p = parentPath(p)) {
    const ScenarioKey &k = p == key.path ? key : scenarioKey(p);
    if (k.present && !k.present(sc))
      return false;
  }
  return true;
}

bool isWritten(const ScenarioKey &key, const Scenario &sc)
{
  if (key.type == KeyType::Object || key.type == KeyType::Text || !isPresent(key, sc))
    return false;
  for (std::string p = key.path; !p.empty(); p = parentPath(p)) {
    const ScenarioKey &k = p == key.path ? key : scenarioKey(p);
    if (k.written && !k.written(sc))
      return false;
  }
  if (!key.only_when_set)
    return true;
  static const Scenario defaults{};
  return valueJson(key, sc) != valueJson(key, defaults);
}

} // namespace format

std::string toString(KeyType type)
{
  switch (type) {
  case KeyType::Object:
    return "object";
  case KeyType::Text:
    return "text";
  case KeyType::Number:
    return "number";
  case KeyType::Integer:
    return "integer";
  case KeyType::Seed:
    return "seed";
  case KeyType::Name:
    return "name";
  case KeyType::Vector3:
    return "vector3";
  case KeyType::PointList:
    return "points";
  case KeyType::OcclusionList:
    return "occlusions";
  case KeyType::Path:
    return "path";
  }
  return "?";
}

const std::vector<ScenarioKey> &scenarioKeys()
{
  static const std::vector<ScenarioKey> table = makeTable();
  return table;
}

const ScenarioKey &scenarioKey(const std::string &path)
{
  const auto &index = rowIndex();
  const auto it = index.find(path);
  if (it == index.end())
    throw Exception(vpException::badValue, "no scenario key '" + excerpt(path) + "'");
  return scenarioKeys()[it->second];
}

std::string parentPath(const std::string &path)
{
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string leafName(const std::string &path)
{
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string describeRange(const ScenarioKey &key)
{
  const KeyRange &r = key.range;
  if ((key.type == KeyType::Number || key.type == KeyType::Integer) && r.upper != KeyRange::Upper::Joint)
    return firstRefusal(key) + ", at most " + (key.type == KeyType::Integer ? integerText(r.hi) : format::num(r.hi)) +
           why(r.hi_why);
  return firstRefusal(key);
}

std::string firstRefusal(const ScenarioKey &key)
{
  const KeyRange &r = key.range;
  const bool joint = r.upper == KeyRange::Upper::Joint;
  switch (key.type) {
  case KeyType::Number:
    return "a finite number" + boundsText(r, false, joint) + why(r.why);
  case KeyType::Integer:
    return "an integer" + boundsText(r, true, joint) + why(r.why);
  case KeyType::Seed:
    return "an integer in [0, 2^64)";
  case KeyType::Name:
    return format::nameList(key, false);
  case KeyType::Vector3:
    return std::string("an array of 3 finite numbers") + (r.nonzero ? ", not all 0" : "");
  case KeyType::PointList:
    return integerText(r.lo) + " to " + integerText(r.hi) + " arrays [X, Y, Z] of finite numbers, not collinear";
  case KeyType::OcclusionList:
    return integerText(r.lo) + " to " + integerText(r.hi) +
           " arrays [dot, from, frames] of integers: dot in [0, the target's points] (0: every dot), from and frames "
           "in [1, " +
           integerText(kMaxIterations) + "]";
  case KeyType::Text:
    return "a string";
  case KeyType::Path:
    return "a file's path (a string; empty: none)";
  case KeyType::Object:
    return "an object";
  }
  return "?";
}

std::string defaultText(const ScenarioKey &key)
{
  if (!key.default_text.empty() || key.type == KeyType::Object || key.type == KeyType::Text)
    return key.default_text;
  static const Scenario defaults{};
  return format::valueJson(key, defaults).dump();
}

std::string valueText(const ScenarioKey &key, const Scenario &sc)
{
  return format::valueJson(key, sc).dump();
}

void checkKey(const ScenarioKey &key, const Scenario &sc, const std::string &name)
{
  auto &s = const_cast<Scenario &>(sc); // the accessors only read here
  switch (key.type) {
  case KeyType::Number:
    format::checkNumber(key.range, key.number(s), name);
    return;
  case KeyType::Integer:
    format::checkInteger(key.range, key.integer(s), name);
    return;
  case KeyType::Vector3:
    checkVector(key, key.vector3(s), name);
    return;
  case KeyType::PointList: {
    const auto &pts = key.points(s);
    if (static_cast<double>(pts.size()) < key.range.lo)
      format::fail(name, "needs at least " + integerText(key.range.lo) + " points, got " + std::to_string(pts.size()));
    if (static_cast<double>(pts.size()) > key.range.hi)
      format::fail(name, "at most " + integerText(key.range.hi) + " points" + why(key.range.hi_why) + ", got " +
                             std::to_string(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i)
      checkVector(key, pts[i], name + "[" + std::to_string(i) + "]");
    return;
  }
  case KeyType::OcclusionList: {
    const std::vector<Occlusion> &list = key.occlusions(s);
    if (list.empty())
      return;
    if (sc.target != TargetKind::Points)
      format::fail(name, "needs a point target (a hidden dot is one of target.points); this target is a circle, got " +
                             excerpt(valueText(key, sc)));
    format::checkOcclusionCount(key, list.size(), name);
    for (std::size_t i = 0; i < list.size(); ++i)
      format::checkOcclusion({list[i].dot, list[i].from, list[i].frames}, sc.target_points.size(),
                             name + "[" + std::to_string(i) + "]");
    return;
  }
  case KeyType::Name: {
    const int i = key.get_name(sc);
    if (!key.what.empty() && (i < 0 || static_cast<std::size_t>(i) >= key.names.size()))
      format::fail(name, "unknown " + key.what + " " + std::to_string(i));
    return;
  }
  case KeyType::Seed:
  case KeyType::Text:
  case KeyType::Path:
  case KeyType::Object:
    return;
  }
}

// ---- The names of the enums, from their rows ----

namespace {
std::string nameOf(const char *path, int index)
{
  const ScenarioKey &k = scenarioKey(path);
  return index >= 0 && static_cast<std::size_t>(index) < k.names.size() ? k.names[static_cast<std::size_t>(index)]
                                                                        : "?";
}
} // namespace

std::string toString(DepthMode mode)
{
  return nameOf("depth", static_cast<int>(mode));
}

DepthMode depthModeFromString(const std::string &text, const std::string &who)
{
  return static_cast<DepthMode>(format::parseName(scenarioKey("depth"), text, who));
}

std::string toString(MeasurementMode mode)
{
  return nameOf("measurement", static_cast<int>(mode));
}

MeasurementMode measurementModeFromString(const std::string &text, const std::string &who)
{
  return static_cast<MeasurementMode>(format::parseName(scenarioKey("measurement"), text, who));
}

std::string toString(GoalSource source)
{
  return nameOf("reach.goal", static_cast<int>(source));
}

GoalSource goalSourceFromString(const std::string &name, const std::string &key)
{
  return static_cast<GoalSource>(format::parseName(scenarioKey("reach.goal"), name, key));
}

std::string toString(OdometrySource source)
{
  return nameOf("reach.odometry", static_cast<int>(source));
}

OdometrySource odometrySourceFromString(const std::string &name, const std::string &key)
{
  return static_cast<OdometrySource>(format::parseName(scenarioKey("reach.odometry"), name, key));
}

std::string toString(DesiredSource source)
{
  return nameOf("image.desired", static_cast<int>(source));
}

LagModel lagModelFromString(const std::string &name, const std::string &key)
{
  return static_cast<LagModel>(format::parseName(scenarioKey("robot.lag_model"), name, key));
}

} // namespace hvs
