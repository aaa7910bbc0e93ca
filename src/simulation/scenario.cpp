#include <halleyvs/simulation/scenario.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/input_file.h>

namespace hvs {
namespace {

using json = nlohmann::json;

constexpr unsigned int kMaxImageSide = 4096; // camera.width, camera.height (px)
// The bounds of the keys that scale the work of one frame or of one run (issue 24): each refusal names its bound.
constexpr long long kMaxIterations = 10000000; // servo.iterations, reach.teach_iterations: minutes at 10-20 us each
constexpr unsigned int kMaxFrames = 100000;    // servo.rest_frames, image.desired_frames, reach.teach_frames: at rest
constexpr std::size_t kMaxPoints = 1000;       // target.points: measured every frame, their pairs checked once
constexpr unsigned int kMaxContourPoints = 10000; // target.circle.contour_points: fitted every frame
constexpr double kMaxBlurPx = 20.0; // image.blur_sigma_px: a 121-px kernel over windows grown by 3 sigmas a frame

// Shortest text that reads back to the same double ("-1", "0.0022", "nan", "inf").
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

[[noreturn]] void fail(const std::string &key, const std::string &what)
{
  throw Exception(vpException::badValue, key + ": " + what);
}

void checkPositive(const std::string &key, double value)
{
  // Precondition: finite and > 0.
  if (!std::isfinite(value) || value <= 0.0)
    fail(key, "must be a finite number > 0, got " + num(value));
}

void checkNonNegative(const std::string &key, double value)
{
  if (!std::isfinite(value) || value < 0.0)
    fail(key, "must be a finite number >= 0, got " + num(value));
}

// A card's margin beyond the dots (m): 0 to 0.1 m (a larger one is a unit slip, mm for m).
void checkCardMargin(const std::string &key, double value)
{
  if (!std::isfinite(value) || value < 0.0 || value > 0.1)
    fail(key, "must be a finite number in [0, 0.1] (m), got " + num(value));
}

// A relative error: at most 0.5 (50 %). Beyond, Reach's prediction of the goal (goal_prediction.h) inverts a matrix
// whose condition exceeds double precision (the fuzzer's --odometry-error 29100 made ViSP's LU abort).
void checkAtMostHalf(const std::string &key, double value)
{
  if (value > 0.5)
    fail(key, "must be at most 0.5 (a relative error of 50 %), got " + num(value));
}

void checkThreshold(const std::string &key, double value)
{
  if (!std::isfinite(value) || value <= 0.0 || value >= 1.0)
    fail(key, "must be a finite number in (0, 1), got " + num(value));
}

void checkHandEye(const std::string &key, double value)
{
  if (!std::isfinite(value) || value < 0.0 || value > 180.0)
    fail(key, "must be a finite number in [0, 180] (deg), got " + num(value));
}

// The robot's dynamics and encoders (RobotSpec), each checked once for its scenario key and its option.
void checkLatency(const std::string &key, long long value)
{
  if (value < 0 || value > 1000)
    fail(key, "must be an integer in [0, 1000], got " + std::to_string(value));
}

void checkTimeConstant(const std::string &key, double value)
{
  if (!std::isfinite(value) || value < 0.0 || value > 10.0)
    fail(key, "must be a finite number in [0, 10] (s), got " + num(value));
}

void checkKinematicError(const std::string &key, double value)
{
  if (!std::isfinite(value) || value < 0.0 || value > 0.5)
    fail(key, "must be a finite number in [0, 0.5], got " + num(value));
}

void checkFinite(const std::string &key, double value)
{
  if (!std::isfinite(value))
    fail(key, "must be a finite number, got " + num(value));
}

void checkIterations(const std::string &key, long long value)
{
  if (value < 1)
    fail(key, "must be an integer >= 1, got " + std::to_string(value));
  if (value > kMaxIterations)
    fail(key,
         "must be at most " + std::to_string(kMaxIterations) + " (the work of one run), got " + std::to_string(value));
}

// A count of frames before the servo or the teaching: an integer in [1, kMaxFrames].
void checkFrames(const std::string &key, unsigned int value)
{
  if (value < 1 || value > kMaxFrames)
    fail(key, "must be an integer in [1, " + std::to_string(kMaxFrames) + "], got " + std::to_string(value));
}

void checkVector(const std::string &key, const std::array<double, 3> &v)
{
  for (std::size_t i = 0; i < 3; ++i)
    checkFinite(key + "[" + std::to_string(i) + "]", v[i]);
}

std::string text3(const std::array<double, 3> &v)
{
  return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]";
}

// The whole circle in front of the camera (CameraCircle::smallestDepth() > 0) and its image an ellipse (not the
// segment seen from within its plane).
void checkCircleSeen(const CircleSpec &circle, const vpHomogeneousMatrix &cMo, const char *which)
{
  const CameraCircle k = circleInCamera(cMo, circle.center, circle.normal, circle.radius);
  const std::string got =
      ", got center " + text3(circle.center) + ", normal " + text3(circle.normal) + ", radius " + num(circle.radius);
  const double z_min = k.smallestDepth();
  if (!(z_min > 0.0))
    fail("target.circle", std::string("part of the circle is behind the camera at ") + which + " (smallest depth " +
                              num(z_min) + " m)" + got);
  try {
    circleImageFeatures(k.centre, k.normal, k.radius);
  } catch (const Exception &e) {
    fail("target.circle",
         std::string("its image at ") + which + " is not an ellipse (" + e.getStringMessage() + ")" + got);
  }
}

// The pixel (u, v) and the depth Z (m) at which the camera at cMo sees the point p (target frame), as the servo loop
// projects it (vpPoint::track).
std::array<double, 3> pixelOf(const Scenario &sc, const vpHomogeneousMatrix &cMo, const std::array<double, 3> &p)
{
  vpPoint P(p[0], p[1], p[2]);
  P.track(cMo);
  return {sc.camera.u0 + sc.camera.px * P.get_x(), sc.camera.v0 + sc.camera.py * P.get_y(), P.get_Z()};
}

// The point (target frame) seen at pixel (u, v) inside the image, [0, width) x [0, height), as the servo loop
// requires at every iteration (simulation.cpp). `key` names the point, `p` its coordinates.
void checkInImage(const Scenario &sc, const vpHomogeneousMatrix &cMo, const std::array<double, 3> &p,
                  const std::string &key, const char *which)
{
  const std::array<double, 3> px = pixelOf(sc, cMo, p);
  const double u = px[0], v = px[1];
  if (!(u >= 0.0 && u < sc.camera.width && v >= 0.0 && v < sc.camera.height))
    fail(key, std::string("outside the image at ") + which + " (u = " + num(u) + ", v = " + num(v) +
                  " px; the image is " + std::to_string(sc.camera.width) + " x " + std::to_string(sc.camera.height) +
                  "), got " + text3(p));
}

void checkInFront(const Scenario &sc, const PoseSpec &pose, const char *which)
{
  const vpHomogeneousMatrix cMo = pose.matrix();
  if (sc.target == TargetKind::Circle) {
    checkCircleSeen(sc.circle, cMo, which);
    const auto contour = circleContour(sc.circle);
    for (std::size_t k = 0; k < contour.size(); ++k)
      checkInImage(sc, cMo, contour[k], "target.circle (contour point " + std::to_string(k) + ")", which);
    return;
  }
  for (std::size_t i = 0; i < sc.target_points.size(); ++i) {
    const auto &p = sc.target_points[i];
    const double Z = cMo[2][0] * p[0] + cMo[2][1] * p[1] + cMo[2][2] * p[2] + cMo[2][3];
    if (!(Z > 0.0))
      fail("target.points[" + std::to_string(i) + "]",
           std::string("behind the camera at ") + which + " (Z = " + num(Z) + " m), got " + text3(p));
    checkInImage(sc, cMo, p, "target.points[" + std::to_string(i) + "]", which);
  }
}

void validatePoints(const Scenario &sc)
{
  if (sc.target_points.size() < 3)
    fail("target.points", "needs at least 3 points, got " + std::to_string(sc.target_points.size()));
  if (sc.target_points.size() > kMaxPoints)
    fail("target.points", "at most " + std::to_string(kMaxPoints) + " points (the work of one frame), got " +
                              std::to_string(sc.target_points.size()));
  for (std::size_t i = 0; i < sc.target_points.size(); ++i)
    checkVector("target.points[" + std::to_string(i) + "]", sc.target_points[i]);
  // Not all collinear: some pair of edges from point 0 spans a triangle of non-negligible area.
  double best = 0.0, scale = 0.0;
  const auto &p0 = sc.target_points[0];
  for (std::size_t i = 1; i < sc.target_points.size(); ++i)
    for (std::size_t j = i + 1; j < sc.target_points.size(); ++j) {
      const auto &a = sc.target_points[i], &b = sc.target_points[j];
      const double u[3] = {a[0] - p0[0], a[1] - p0[1], a[2] - p0[2]};
      const double w[3] = {b[0] - p0[0], b[1] - p0[1], b[2] - p0[2]};
      const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      best = std::max(best, std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
      scale = std::max({scale, u[0] * u[0] + u[1] * u[1] + u[2] * u[2], w[0] * w[0] + w[1] * w[1] + w[2] * w[2]});
    }
  if (!(best > 1e-9 * scale) || scale == 0.0)
    fail("target.points", "the points are collinear or coincide, got " + std::to_string(sc.target_points.size()) +
                              " points with cross-product norm " + num(best) + " m^2");
}

void validateCircle(const CircleSpec &c)
{
  checkVector("target.circle.center", c.center);
  checkVector("target.circle.normal", c.normal);
  const double n = std::sqrt(c.normal[0] * c.normal[0] + c.normal[1] * c.normal[1] + c.normal[2] * c.normal[2]);
  if (!(n > 1e-12))
    fail("target.circle.normal", "must be a non-zero vector, got [" + num(c.normal[0]) + ", " + num(c.normal[1]) +
                                     ", " + num(c.normal[2]) + "]");
  checkPositive("target.circle.radius", c.radius);
  if (c.contour_points < 5)
    fail("target.circle.contour_points",
         "must be an integer >= 5 (an ellipse fit needs 5 points), got " + std::to_string(c.contour_points));
  if (c.contour_points > kMaxContourPoints)
    fail("target.circle.contour_points", "must be an integer in [5, " + std::to_string(kMaxContourPoints) +
                                             "] (the work of one frame), got " + std::to_string(c.contour_points));
}

// Reach's goal source (`key` names it: reach.goal or --goal) and the teaching's counts.
void validateReach(const Scenario &sc, const std::string &key)
{
  if (sc.reach.goal != GoalSource::Model && sc.reach.goal != GoalSource::Image && sc.reach.goal != GoalSource::Taught)
    fail(key, "unknown goal source " + std::to_string(static_cast<int>(sc.reach.goal)));
  if (sc.reach.goal != GoalSource::Model && sc.target == TargetKind::Circle)
    fail(key, "'" + toString(sc.reach.goal) +
                  "' needs a point target (Reach learns a goal from points); this "
                  "scenario's target is a circle: use model");
  checkFrames("reach.teach_frames", sc.reach.teach_frames);
  checkIterations("reach.teach_iterations", sc.reach.teach_iterations);
  if (sc.reach.odometry != OdometrySource::Commanded && sc.reach.odometry != OdometrySource::Declared &&
      sc.reach.odometry != OdometrySource::Measured)
    fail("reach.odometry", "unknown odometry source " + std::to_string(static_cast<int>(sc.reach.odometry)));
  if (const std::optional<TaskCameraSpec> &c = sc.reach.camera) {
    checkPositive("reach.camera.px", c->px);
    checkPositive("reach.camera.py", c->py);
    checkFinite("reach.camera.u0", c->u0);
    checkFinite("reach.camera.v0", c->v0);
  }
}

// The robot's dynamics and odometry.
void validateRobot(const RobotSpec &r)
{
  checkNonNegative("robot.odometry.scale_error", r.odometry.scale_error);
  checkAtMostHalf("robot.odometry.scale_error", r.odometry.scale_error);
  checkHandEye("robot.odometry.hand_eye_deg", r.odometry.hand_eye_deg);
  checkKinematicError("robot.odometry.kinematic_error", r.odometry.kinematic_error);
  checkLatency("robot.latency_frames", r.latency_frames);
  checkTimeConstant("robot.time_constant_s", r.time_constant_s);
}

// The image sensor: its values, a point target, and at the desired pose dots that do not overlap (their discs,
// imaged with radius px * dot_radius / Z, at least 2 px apart) so that vpDot2 can tell them apart.
void validateImage(const Scenario &sc)
{
  const ImageSpec &im = sc.image;
  checkPositive("image.dot_radius", im.dot_radius);
  checkNonNegative("image.intensity_sigma", im.intensity_sigma);
  if (!std::isfinite(im.blur_sigma_px) || im.blur_sigma_px < 0.0 || im.blur_sigma_px > kMaxBlurPx)
    fail("image.blur_sigma_px", "must be a finite number in [0, " + num(kMaxBlurPx) +
                                    "] (px; the work of one frame), got " + num(im.blur_sigma_px));
  checkFrames("image.desired_frames", im.desired_frames);
  if (im.card_margin)
    checkCardMargin("image.card_margin", *im.card_margin);
  if (im.room_gray > 255)
    fail("image.room_gray", "must be a gray level in [0, 255], got " + std::to_string(im.room_gray));
  if (sc.measurement != MeasurementMode::Image)
    return;
  if (sc.target != TargetKind::Points)
    fail("measurement",
         "'image' needs a point target (the frames show white dots); this target is a circle, got image");
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const std::size_t n = sc.target_points.size();
  std::vector<std::array<double, 3>> uvr(n); // u, v, imaged radius (px)
  for (std::size_t i = 0; i < n; ++i) {
    uvr[i] = pixelOf(sc, cdMo, sc.target_points[i]);
    uvr[i][2] = std::max(sc.camera.px, sc.camera.py) * im.dot_radius / uvr[i][2];
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = std::hypot(uvr[i][0] - uvr[j][0], uvr[i][1] - uvr[j][1]);
      if (d < uvr[i][2] + uvr[j][2] + 2.0)
        fail("image.dot_radius", "the dots of points " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                                     " overlap in the desired frame (centres " + num(d) + " px apart, radii " +
                                     num(uvr[i][2]) + " and " + num(uvr[j][2]) + " px), got " + num(im.dot_radius));
    }
}

// ---- JSON reading: every key known, every type checked, the message names the key and the value ----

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

class Reader
{
public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void error(const std::string &key, const std::string &what) const
  {
    throw Exception(vpException::badValue, source_ + ": " + key + ": " + what);
  }

  const json *object(const json &parent, const char *name, const std::string &key) const
  {
    if (!parent.contains(name))
      return nullptr;
    const json &o = parent.at(name);
    if (!o.is_object())
      error(key, "expected an object, got " + shown(o));
    return &o;
  }

  void onlyKeys(const json &o, const std::string &prefix, std::initializer_list<const char *> keys) const
  {
    for (auto it = o.begin(); it != o.end(); ++it) {
      bool known = false;
      for (const char *k : keys)
        known = known || it.key() == k;
      if (!known) {
        std::string list;
        for (const char *k : keys)
          list += (list.empty() ? "" : ", ") + std::string(k);
        throw Exception(vpException::badValue,
                        source_ + ": unknown key '" + excerpt(prefix + it.key()) + "' (known keys" +
                            (prefix.empty() ? "" : " of " + prefix.substr(0, prefix.size() - 1)) + ": " + list + ")");
      }
    }
  }

  double number(const json &v, const std::string &key) const
  {
    if (!v.is_number())
      error(key, "expected a number, got " + shown(v));
    return v.get<double>();
  }

  void read(const json &o, const char *name, const std::string &key, double &out) const
  {
    if (o.contains(name))
      out = number(o.at(name), key);
  }

  // A non-negative integer that fits `max`; integral floats (640.0) are accepted.
  void readUnsigned(const json &o, const char *name, const std::string &key, unsigned int &out, long long min) const
  {
    if (!o.contains(name))
      return;
    const json &v = o.at(name);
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
    out = static_cast<unsigned int>(value);
  }

  void readSeed(const json &o, const char *name, const std::string &key, std::uint64_t &out) const
  {
    if (!o.contains(name))
      return;
    const json &v = o.at(name);
    if (v.is_number_unsigned())
      out = v.get<std::uint64_t>();
    else if (v.is_number_integer())
      error(key, "must be an integer >= 0, got " + shown(v));
    else
      error(key, "expected an integer, got " + shown(v));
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

  void readPose(const json &root, const char *name, PoseSpec &pose) const
  {
    const std::string key = name;
    if (const json *o = object(root, name, key)) {
      onlyKeys(*o, key + ".", {"t", "thetau_deg"});
      if (o->contains("t"))
        pose.t = triple(o->at("t"), key + ".t");
      if (o->contains("thetau_deg"))
        pose.thetau_deg = triple(o->at("thetau_deg"), key + ".thetau_deg");
    }
  }

private:
  std::string source_;
};

} // namespace

std::string toString(DepthMode mode)
{
  switch (mode) {
  case DepthMode::True:
    return "true";
  case DepthMode::Desired:
    return "desired";
  case DepthMode::Pose:
    return "pose";
  }
  return "?";
}

DepthMode depthModeFromString(const std::string &text, const std::string &who)
{
  if (text == "true")
    return DepthMode::True;
  if (text == "desired")
    return DepthMode::Desired;
  if (text == "pose")
    return DepthMode::Pose;
  throw Exception(vpException::badValue,
                  who + ": unknown depth mode '" + excerpt(text) + "' (expected true, desired or pose)");
}

std::string toString(MeasurementMode mode)
{
  return mode == MeasurementMode::Image ? "image" : "gaussian";
}

MeasurementMode measurementModeFromString(const std::string &text, const std::string &who)
{
  if (text == "gaussian")
    return MeasurementMode::Gaussian;
  if (text == "image")
    return MeasurementMode::Image;
  throw Exception(vpException::badValue,
                  who + ": unknown measurement '" + excerpt(text) + "' (expected gaussian or image)");
}

std::string toString(GoalSource source)
{
  switch (source) {
  case GoalSource::Model:
    return "model";
  case GoalSource::Image:
    return "image";
  case GoalSource::Taught:
    return "taught";
  }
  return "?";
}

GoalSource goalSourceFromString(const std::string &name, const std::string &key)
{
  for (auto g : {GoalSource::Model, GoalSource::Image, GoalSource::Taught})
    if (toString(g) == name)
      return g;
  throw Exception(vpException::badValue, key + ": expected model, image or taught, got '" + excerpt(name) + "'");
}

std::string toString(OdometrySource source)
{
  switch (source) {
  case OdometrySource::Commanded:
    return "commanded";
  case OdometrySource::Declared:
    return "declared";
  case OdometrySource::Measured:
    return "measured";
  }
  return "?";
}

OdometrySource odometrySourceFromString(const std::string &name, const std::string &key)
{
  for (auto o : {OdometrySource::Commanded, OdometrySource::Declared, OdometrySource::Measured})
    if (toString(o) == name)
      return o;
  throw Exception(vpException::badValue,
                  key + ": expected commanded, declared or measured, got '" + excerpt(name) + "'");
}

std::string toString(DesiredSource source)
{
  return source == DesiredSource::Exact ? "exact" : "image";
}

std::string toString(TargetKind kind)
{
  return kind == TargetKind::Circle ? "circle" : "points";
}

vpHomogeneousMatrix PoseSpec::matrix() const
{
  const vpTranslationVector tv(t[0], t[1], t[2]);
  const vpThetaUVector tu(vpMath::rad(thetau_deg[0]), vpMath::rad(thetau_deg[1]), vpMath::rad(thetau_deg[2]));
  return vpHomogeneousMatrix(tv, tu);
}

void validateScenario(const Scenario &sc)
{
  if (sc.target == TargetKind::Points)
    validatePoints(sc);
  else if (sc.target == TargetKind::Circle)
    validateCircle(sc.circle);
  else
    fail("target", "unknown target kind " + std::to_string(static_cast<int>(sc.target)));

  checkVector("desired_pose.t", sc.desired_pose.t);
  checkVector("desired_pose.thetau_deg", sc.desired_pose.thetau_deg);
  checkVector("initial_pose.t", sc.initial_pose.t);
  checkVector("initial_pose.thetau_deg", sc.initial_pose.thetau_deg);

  // At most 4096 px a side (4K UHD is 3840 x 2160): hvs-fig2 renders the camera images.
  if (sc.camera.width < 1 || sc.camera.width > kMaxImageSide)
    fail("camera.width", "must be an integer in [1, 4096], got " + std::to_string(sc.camera.width));
  if (sc.camera.height < 1 || sc.camera.height > kMaxImageSide)
    fail("camera.height", "must be an integer in [1, 4096], got " + std::to_string(sc.camera.height));
  checkPositive("camera.px", sc.camera.px);
  checkPositive("camera.py", sc.camera.py);
  checkFinite("camera.u0", sc.camera.u0);
  checkFinite("camera.v0", sc.camera.v0);

  checkPositive("servo.lambda", sc.servo.lambda);
  checkPositive("servo.lambda1", sc.servo.lambda1);
  checkThreshold("servo.svd_threshold", sc.servo.svd_threshold);
  checkNonNegative("servo.damping", sc.servo.damping);
  checkPositive("servo.sampling_time", sc.servo.sampling_time);
  checkIterations("servo.iterations", sc.servo.iterations);
  checkFrames("servo.rest_frames", sc.servo.rest_frames);

  checkPositive("saturation.max_translation", sc.saturation.max_translation);
  checkPositive("saturation.max_rotation_deg", sc.saturation.max_rotation_deg);

  checkNonNegative("noise.sigma_px", sc.noise.sigma_px);

  if (sc.depth != DepthMode::True && sc.depth != DepthMode::Desired && sc.depth != DepthMode::Pose)
    fail("depth", "unknown depth mode " + std::to_string(static_cast<int>(sc.depth)));
  if (sc.target == TargetKind::Circle && sc.depth == DepthMode::Pose)
    fail("depth", "'pose' needs a point target (the pose filter tracks three points); a circle target takes "
                  "true or desired, got pose");

  if (sc.measurement != MeasurementMode::Gaussian && sc.measurement != MeasurementMode::Image)
    fail("measurement", "unknown measurement " + std::to_string(static_cast<int>(sc.measurement)));
  validateRobot(sc.robot);
  checkInFront(sc, sc.initial_pose, "initial_pose");
  checkInFront(sc, sc.desired_pose, "desired_pose");
  validateImage(sc);
  validateReach(sc, "reach.goal");
}

Scenario parseScenario(const std::string &json_text, const std::string &source)
{
  const json root = parseStrict(json_text, source);
  const Reader r(source);
  if (!root.is_object())
    throw Exception(vpException::badValue, source + ": expected a JSON object at the top, got " + shown(root));
  r.onlyKeys(root, "",
             {"description", "target", "desired_pose", "initial_pose", "camera", "servo", "saturation", "noise",
              "depth", "measurement", "image", "robot", "reach"});

  Scenario sc;
  if (root.contains("description") && !root.at("description").is_string())
    r.error("description", "expected a string, got " + shown(root.at("description")));

  if (const json *o = r.object(root, "target", "target")) {
    r.onlyKeys(*o, "target.", {"points", "circle"});
    if (o->contains("points") && o->contains("circle"))
      r.error("target", "give either points or circle, not both");
    if (const json *c = r.object(*o, "circle", "target.circle")) {
      r.onlyKeys(*c, "target.circle.", {"center", "normal", "radius", "contour_points"});
      sc.target = TargetKind::Circle;
      sc.target_points.clear();
      if (c->contains("center"))
        sc.circle.center = r.triple(c->at("center"), "target.circle.center");
      if (c->contains("normal"))
        sc.circle.normal = r.triple(c->at("normal"), "target.circle.normal");
      r.read(*c, "radius", "target.circle.radius", sc.circle.radius);
      r.readUnsigned(*c, "contour_points", "target.circle.contour_points", sc.circle.contour_points, 0);
    }
    if (o->contains("points")) {
      const json &pts = o->at("points");
      if (!pts.is_array())
        r.error("target.points", "expected an array of [X, Y, Z], got " + shown(pts));
      sc.target_points.clear();
      for (std::size_t i = 0; i < pts.size(); ++i)
        sc.target_points.push_back(r.triple(pts[i], "target.points[" + std::to_string(i) + "]"));
    }
  }
  r.readPose(root, "desired_pose", sc.desired_pose);
  r.readPose(root, "initial_pose", sc.initial_pose);

  if (const json *o = r.object(root, "camera", "camera")) {
    r.onlyKeys(*o, "camera.", {"width", "height", "px", "py", "u0", "v0"});
    r.readUnsigned(*o, "width", "camera.width", sc.camera.width, 1);
    r.readUnsigned(*o, "height", "camera.height", sc.camera.height, 1);
    r.read(*o, "px", "camera.px", sc.camera.px);
    r.read(*o, "py", "camera.py", sc.camera.py);
    r.read(*o, "u0", "camera.u0", sc.camera.u0);
    r.read(*o, "v0", "camera.v0", sc.camera.v0);
  }
  if (const json *o = r.object(root, "servo", "servo")) {
    r.onlyKeys(*o, "servo.",
               {"lambda", "lambda1", "svd_threshold", "damping", "sampling_time", "iterations", "rest_frames"});
    r.read(*o, "lambda", "servo.lambda", sc.servo.lambda);
    r.read(*o, "lambda1", "servo.lambda1", sc.servo.lambda1);
    r.read(*o, "svd_threshold", "servo.svd_threshold", sc.servo.svd_threshold);
    r.read(*o, "damping", "servo.damping", sc.servo.damping);
    r.read(*o, "sampling_time", "servo.sampling_time", sc.servo.sampling_time);
    r.readUnsigned(*o, "iterations", "servo.iterations", sc.servo.iterations, 1);
    r.readUnsigned(*o, "rest_frames", "servo.rest_frames", sc.servo.rest_frames, 1);
  }
  if (const json *o = r.object(root, "saturation", "saturation")) {
    r.onlyKeys(*o, "saturation.", {"max_translation", "max_rotation_deg"});
    r.read(*o, "max_translation", "saturation.max_translation", sc.saturation.max_translation);
    r.read(*o, "max_rotation_deg", "saturation.max_rotation_deg", sc.saturation.max_rotation_deg);
  }
  if (const json *o = r.object(root, "noise", "noise")) {
    r.onlyKeys(*o, "noise.", {"sigma_px", "seed"});
    r.read(*o, "sigma_px", "noise.sigma_px", sc.noise.sigma_px);
    r.readSeed(*o, "seed", "noise.seed", sc.noise.seed);
  }
  if (root.contains("depth")) {
    const json &d = root.at("depth");
    if (!d.is_string())
      r.error("depth", "expected a string (true, desired or pose), got " + shown(d));
    try {
      sc.depth = depthModeFromString(d.get<std::string>(), "depth");
    } catch (const Exception &e) {
      throw Exception(vpException::badValue, source + ": " + e.getStringMessage());
    }
  }
  if (root.contains("measurement")) {
    const json &m = root.at("measurement");
    if (!m.is_string())
      r.error("measurement", "expected a string (gaussian or image), got " + shown(m));
    try {
      sc.measurement = measurementModeFromString(m.get<std::string>(), "measurement");
    } catch (const Exception &e) {
      throw Exception(vpException::badValue, source + ": " + e.getStringMessage());
    }
  }
  if (const json *o = r.object(root, "image", "image")) {
    r.onlyKeys(*o, "image.",
               {"dot_radius", "intensity_sigma", "blur_sigma_px", "desired_frames", "desired", "centroid",
                "card_margin", "room_gray"});
    r.read(*o, "dot_radius", "image.dot_radius", sc.image.dot_radius);
    r.read(*o, "intensity_sigma", "image.intensity_sigma", sc.image.intensity_sigma);
    r.read(*o, "blur_sigma_px", "image.blur_sigma_px", sc.image.blur_sigma_px);
    r.readUnsigned(*o, "desired_frames", "image.desired_frames", sc.image.desired_frames, 0);
    if (o->contains("desired")) {
      const json &d = o->at("desired");
      if (!d.is_string() || (d.get<std::string>() != "image" && d.get<std::string>() != "exact"))
        r.error("image.desired", "expected \"image\" or \"exact\", got " + shown(d));
      sc.image.desired = d.get<std::string>() == "exact" ? DesiredSource::Exact : DesiredSource::Image;
    }
    if (o->contains("centroid")) {
      const json &d = o->at("centroid");
      if (!d.is_string() || (d.get<std::string>() != "binarised" && d.get<std::string>() != "gray-level"))
        r.error("image.centroid", "expected \"binarised\" or \"gray-level\", got " + shown(d));
      sc.image.gray_level_centroid = d.get<std::string>() == "gray-level";
    }
    if (o->contains("card_margin")) {
      double margin = 0.0;
      r.read(*o, "card_margin", "image.card_margin", margin);
      sc.image.card_margin = margin;
    }
    if (o->contains("room_gray") && !o->contains("card_margin"))
      r.error("image.room_gray", "needs image.card_margin (the room is what lies beyond the card)");
    r.readUnsigned(*o, "room_gray", "image.room_gray", sc.image.room_gray, 0);
  }
  if (const json *o = r.object(root, "reach", "reach")) {
    r.onlyKeys(*o, "reach.", {"goal", "teach_frames", "teach_iterations", "odometry", "camera"});
    if (o->contains("odometry")) {
      const json &g = o->at("odometry");
      if (!g.is_string())
        r.error("reach.odometry", "expected a string (commanded, declared or measured), got " + shown(g));
      try {
        sc.reach.odometry = odometrySourceFromString(g.get<std::string>(), "reach.odometry");
      } catch (const Exception &e) {
        throw Exception(vpException::badValue, source + ": " + e.getStringMessage());
      }
    }
    if (const json *c = r.object(*o, "camera", "reach.camera")) {
      r.onlyKeys(*c, "reach.camera.", {"px", "py", "u0", "v0"});
      TaskCameraSpec tc{sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0}; // a missing key: the camera's
      r.read(*c, "px", "reach.camera.px", tc.px);
      r.read(*c, "py", "reach.camera.py", tc.py);
      r.read(*c, "u0", "reach.camera.u0", tc.u0);
      r.read(*c, "v0", "reach.camera.v0", tc.v0);
      sc.reach.camera = tc;
    }
    if (o->contains("goal")) {
      const json &g = o->at("goal");
      if (!g.is_string())
        r.error("reach.goal", "expected a string (model, image or taught), got " + shown(g));
      try {
        sc.reach.goal = goalSourceFromString(g.get<std::string>(), "reach.goal");
      } catch (const Exception &e) {
        throw Exception(vpException::badValue, source + ": " + e.getStringMessage());
      }
    }
    r.readUnsigned(*o, "teach_frames", "reach.teach_frames", sc.reach.teach_frames, 1);
    r.readUnsigned(*o, "teach_iterations", "reach.teach_iterations", sc.reach.teach_iterations, 1);
  }
  if (const json *o = r.object(root, "robot", "robot")) {
    r.onlyKeys(*o, "robot.", {"odometry", "latency_frames", "time_constant_s"});
    if (const json *od = r.object(*o, "odometry", "robot.odometry")) {
      r.onlyKeys(*od, "robot.odometry.", {"scale_error", "hand_eye_deg", "kinematic_error"});
      r.read(*od, "scale_error", "robot.odometry.scale_error", sc.robot.odometry.scale_error);
      r.read(*od, "hand_eye_deg", "robot.odometry.hand_eye_deg", sc.robot.odometry.hand_eye_deg);
      r.read(*od, "kinematic_error", "robot.odometry.kinematic_error", sc.robot.odometry.kinematic_error);
    }
    r.readUnsigned(*o, "latency_frames", "robot.latency_frames", sc.robot.latency_frames, 0);
    r.read(*o, "time_constant_s", "robot.time_constant_s", sc.robot.time_constant_s);
  }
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
  using ojson = nlohmann::ordered_json;
  auto arr = [](const std::array<double, 3> &a) { return ojson::array({a[0], a[1], a[2]}); };
  ojson root;
  if (sc.target == TargetKind::Circle) {
    root["target"]["circle"] = {{"center", arr(sc.circle.center)},
                                {"normal", arr(sc.circle.normal)},
                                {"radius", sc.circle.radius},
                                {"contour_points", sc.circle.contour_points}};
  } else {
    ojson pts = ojson::array();
    for (const auto &p : sc.target_points)
      pts.push_back(arr(p));
    root["target"]["points"] = pts;
  }
  root["desired_pose"]["t"] = arr(sc.desired_pose.t);
  root["desired_pose"]["thetau_deg"] = arr(sc.desired_pose.thetau_deg);
  root["initial_pose"]["t"] = arr(sc.initial_pose.t);
  root["initial_pose"]["thetau_deg"] = arr(sc.initial_pose.thetau_deg);
  root["camera"] = {{"width", sc.camera.width}, {"height", sc.camera.height}, {"px", sc.camera.px},
                    {"py", sc.camera.py},       {"u0", sc.camera.u0},         {"v0", sc.camera.v0}};
  root["servo"] = {{"lambda", sc.servo.lambda},
                   {"lambda1", sc.servo.lambda1},
                   {"svd_threshold", sc.servo.svd_threshold},
                   {"damping", sc.servo.damping},
                   {"sampling_time", sc.servo.sampling_time},
                   {"iterations", sc.servo.iterations}};
  if (sc.servo.rest_frames != 1) // written only when set, so that the text (and the sweep's hash) is unchanged
    root["servo"]["rest_frames"] = sc.servo.rest_frames;
  root["saturation"] = {{"max_translation", sc.saturation.max_translation},
                        {"max_rotation_deg", sc.saturation.max_rotation_deg}};
  root["noise"] = {{"sigma_px", sc.noise.sigma_px}, {"seed", sc.noise.seed}};
  root["depth"] = toString(sc.depth);
  // Written only when used, so that the text (and the sweep's scenario hash) of a Gaussian scenario is unchanged.
  if (sc.measurement == MeasurementMode::Image) {
    root["measurement"] = toString(sc.measurement);
    root["image"] = {{"dot_radius", sc.image.dot_radius},
                     {"intensity_sigma", sc.image.intensity_sigma},
                     {"blur_sigma_px", sc.image.blur_sigma_px},
                     {"desired_frames", sc.image.desired_frames},
                     {"desired", toString(sc.image.desired)}};
    if (sc.image.gray_level_centroid) // written only when set, so that the text (and the sweep's hash) is unchanged
      root["image"]["centroid"] = "gray-level";
    if (sc.image.card_margin) { // written only when set, for the same reason
      root["image"]["card_margin"] = *sc.image.card_margin;
      root["image"]["room_gray"] = sc.image.room_gray;
    }
  }
  // Written only when not the default, for the same reason.
  const ReachSpec reach_default;
  if (sc.reach.goal != reach_default.goal || sc.reach.teach_frames != reach_default.teach_frames ||
      sc.reach.teach_iterations != reach_default.teach_iterations)
    root["reach"] = {{"goal", toString(sc.reach.goal)},
                     {"teach_frames", sc.reach.teach_frames},
                     {"teach_iterations", sc.reach.teach_iterations}};
  if (sc.reach.odometry != reach_default.odometry)
    root["reach"]["odometry"] = toString(sc.reach.odometry);
  if (const std::optional<TaskCameraSpec> &c = sc.reach.camera)
    root["reach"]["camera"] = {{"px", c->px}, {"py", c->py}, {"u0", c->u0}, {"v0", c->v0}};
  // Written only when not perfect, for the same reason.
  if (sc.robot.odometry.scale_error != 0.0 || sc.robot.odometry.hand_eye_deg != 0.0)
    root["robot"]["odometry"] = {{"scale_error", sc.robot.odometry.scale_error},
                                 {"hand_eye_deg", sc.robot.odometry.hand_eye_deg}};
  if (sc.robot.odometry.kinematic_error != 0.0)
    root["robot"]["odometry"]["kinematic_error"] = sc.robot.odometry.kinematic_error;
  if (sc.robot.latency_frames != 0)
    root["robot"]["latency_frames"] = sc.robot.latency_frames;
  if (sc.robot.time_constant_s != 0.0)
    root["robot"]["time_constant_s"] = sc.robot.time_constant_s;
  return root.dump(2) + "\n";
}

void applyOverrides(Scenario &sc, const ScenarioOverrides &o)
{
  if (o.iterations) {
    checkIterations("--iterations", *o.iterations);
    sc.servo.iterations = static_cast<unsigned int>(*o.iterations);
  }
  if (o.noise_px) {
    checkNonNegative("--noise-px", *o.noise_px);
    sc.noise.sigma_px = *o.noise_px;
  }
  if (o.seed)
    sc.noise.seed = *o.seed;
  if (o.depth) {
    sc.depth = depthModeFromString(*o.depth, "--depth");
    if (sc.target == TargetKind::Circle && sc.depth == DepthMode::Pose)
      fail("--depth", "'pose' needs a point target (the pose filter tracks three points); this scenario's "
                      "target is a circle: use true or desired, got pose");
  }
  if (o.measurement) {
    sc.measurement = measurementModeFromString(*o.measurement, "--measurement");
    if (sc.target == TargetKind::Circle && sc.measurement == MeasurementMode::Image)
      fail("--measurement", "'image' needs a point target (the frames show white dots); this scenario's target is "
                            "a circle: use gaussian, got image");
  }
  if (o.rest_frames) {
    if (*o.rest_frames < 1 || *o.rest_frames > 100000)
      fail("--rest-frames", "must be an integer in [1, 100000], got " + std::to_string(*o.rest_frames));
    sc.servo.rest_frames = static_cast<unsigned int>(*o.rest_frames);
  }
  if (o.odometry_error) {
    checkNonNegative("--odometry-error", *o.odometry_error);
    checkAtMostHalf("--odometry-error", *o.odometry_error);
    sc.robot.odometry.scale_error = *o.odometry_error;
  }
  if (o.goal) {
    sc.reach.goal = goalSourceFromString(*o.goal, "--goal");
    validateReach(sc, "--goal");
  }
  if (o.latency_frames) {
    checkLatency("--latency-frames", *o.latency_frames);
    sc.robot.latency_frames = static_cast<unsigned int>(*o.latency_frames);
  }
  if (o.time_constant) {
    checkTimeConstant("--time-constant", *o.time_constant);
    sc.robot.time_constant_s = *o.time_constant;
  }
  if (o.odometry)
    sc.reach.odometry = odometrySourceFromString(*o.odometry, "--odometry");
  if (o.kinematic_error) {
    checkKinematicError("--kinematic-error", *o.kinematic_error);
    sc.robot.odometry.kinematic_error = *o.kinematic_error;
  }
  if (o.card_margin) {
    checkCardMargin("--card-margin", *o.card_margin);
    sc.image.card_margin = *o.card_margin;
  }
  if (o.lambda) {
    checkPositive("--lambda", *o.lambda);
    sc.servo.lambda = *o.lambda;
  }
  if (o.lambda1) {
    checkPositive("--lambda1", *o.lambda1);
    sc.servo.lambda1 = *o.lambda1;
  }
  if (o.threshold) {
    checkThreshold("--threshold", *o.threshold);
    sc.servo.svd_threshold = *o.threshold;
  }
  if (o.damping) {
    checkNonNegative("--damping", *o.damping);
    sc.servo.damping = *o.damping;
  }
  validateScenario(sc);
}

std::vector<vpPoint> targetPoints(const Scenario &sc)
{
  std::vector<vpPoint> points;
  for (const auto &p : sc.target_points)
    points.emplace_back(p[0], p[1], p[2]);
  return points;
}

vpCameraParameters cameraParameters(const Scenario &sc)
{
  return vpCameraParameters(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0);
}

vpCameraParameters taskCameraParameters(const Scenario &sc)
{
  if (!sc.reach.camera)
    return cameraParameters(sc);
  return vpCameraParameters(sc.reach.camera->px, sc.reach.camera->py, sc.reach.camera->u0, sc.reach.camera->v0);
}

} // namespace hvs
