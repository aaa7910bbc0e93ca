// What relates the scenario's keys to each other (scenario.h): the target's points not collinear, every point in front
// of the camera and inside the image at both poses, the image's dots apart, a point target for depth "pose", for the
// image sensor and for a goal learnt from the image; the checks of the whole scenario and of its overrides. The keys
// themselves (their reading, ranges, writing and options) are the table of scenario_keys.cpp.
#include <halleyvs/simulation/scenario.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/simulation/scenario_keys.h>

#include "scenario_format.h"

namespace hvs {

vpImage<unsigned char> readRoomImage(const std::string &file)
{
  vpImage<unsigned char> I;
  try {
    vpImageIo::read(I, file);
  } catch (const vpException &e) {
    format::fail("image.room_image",
                 "cannot read '" + excerpt(file) + "' as a PGM or PNG picture (" + e.getStringMessage() + ")");
  }
  if (I.getSize() == 0)
    format::fail("image.room_image", "the picture '" + excerpt(file) + "' is empty");
  return I;
}

namespace {

using format::fail;
using format::num;
using format::text3;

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

// Not all collinear: some pair of edges from point 0 spans a triangle of non-negligible area.
void checkNotCollinear(const Scenario &sc)
{
  if (sc.target_points.empty())
    return;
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

// The image sensor needs a point target, and at the desired pose dots that do not overlap (their discs, imaged with
// radius px * dot_radius / Z, at least 2 px apart) so that vpDot2 can tell them apart.
void checkImageDots(const Scenario &sc)
{
  const ImageSpec &im = sc.image;
  // The room is what lies beyond the card: its gray level needs a card.
  if (!im.hasCard() && im.room_gray != ImageSpec().room_gray)
    fail("image.room_gray",
         "needs image.card_margin (the room is what lies beyond the card), got " + std::to_string(im.room_gray));
  if (!im.room_image.empty()) {
    if (!im.hasCard())
      fail("image.room_image",
           "needs image.card_margin (the picture is what lies beyond the card), got '" + excerpt(im.room_image) + "'");
    readRoomImage(im.room_image); // throws naming the file
  }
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

} // namespace

void format::depthOptionNeedsPoints(const Scenario &sc, const std::string &option)
{
  if (sc.target == TargetKind::Circle && sc.depth == DepthMode::Pose)
    fail(option, "'pose' needs a point target (the pose filter tracks three points); this scenario's "
                 "target is a circle: use true or desired, got pose");
}

void format::measurementOptionNeedsPoints(const Scenario &sc, const std::string &option)
{
  if (sc.target == TargetKind::Circle && sc.measurement == MeasurementMode::Image)
    fail(option, "'image' needs a point target (the frames show white dots); this scenario's target is a "
                 "circle: use gaussian, got image");
}

void format::goalNeedsPoints(const Scenario &sc, const std::string &key)
{
  if (sc.reach.goal != GoalSource::Model && sc.target == TargetKind::Circle)
    fail(key, "'" + toString(sc.reach.goal) +
                  "' needs a point target (Reach learns a goal from points); this "
                  "scenario's target is a circle: use model");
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
  if (sc.target != TargetKind::Points && sc.target != TargetKind::Circle)
    fail("target", "unknown target kind " + std::to_string(static_cast<int>(sc.target)));
  for (const ScenarioKey &k : scenarioKeys())
    if (format::isPresent(k, sc))
      checkKey(k, sc, k.path);
  if (sc.target == TargetKind::Points)
    checkNotCollinear(sc);
  if (sc.target == TargetKind::Circle && sc.depth == DepthMode::Pose)
    fail("depth", "'pose' needs a point target (the pose filter tracks three points); a circle target takes "
                  "true or desired, got pose");
  checkInFront(sc, sc.initial_pose, "initial_pose");
  checkInFront(sc, sc.desired_pose, "desired_pose");
  checkImageDots(sc);
  format::goalNeedsPoints(sc, "reach.goal");
  if (sc.robot.odometry.delay_frames != 0.0 && sc.reach.goal == GoalSource::Taught)
    fail("robot.odometry.delay_frames", "a goal taught (reach.goal taught) reads the encoders at each exposure; "
                                        "late encoders need reach.goal model or image, got " +
                                            format::num(sc.robot.odometry.delay_frames));
}

namespace {
const ScenarioKey &optionKey(const std::string &option, KeyType type)
{
  for (const ScenarioKey &k : scenarioKeys())
    if (k.option == option) {
      if (k.type != type)
        throw Exception(vpException::badValue,
                        "ScenarioOverrides: " + option + " takes a " + toString(k.type) + ", not a " + toString(type));
      return k;
    }
  throw Exception(vpException::badValue, "ScenarioOverrides: no scenario key has the option '" + excerpt(option) + "'");
}
} // namespace

void ScenarioOverrides::number(const std::string &option, double value)
{
  optionKey(option, KeyType::Number);
  values_[option].number = value;
}

void ScenarioOverrides::integer(const std::string &option, long long value)
{
  optionKey(option, KeyType::Integer);
  values_[option].integer = value;
}

void ScenarioOverrides::seed(const std::string &option, std::uint64_t value)
{
  optionKey(option, KeyType::Seed);
  values_[option].seed = value;
}

void ScenarioOverrides::path(const std::string &option, const std::string &value)
{
  optionKey(option, KeyType::Path);
  values_[option].path = value;
}

void ScenarioOverrides::name(const std::string &option, const std::string &value)
{
  optionKey(option, KeyType::Name);
  values_[option].name = value;
}

void ScenarioOverrides::occlusions(const std::string &option, const std::vector<std::array<long long, 3>> &value,
                                   const std::vector<std::string> &texts)
{
  optionKey(option, KeyType::OcclusionList);
  if (!texts.empty() && texts.size() != value.size())
    throw Exception(vpException::dimensionError, "ScenarioOverrides: " + option + ": " + std::to_string(value.size()) +
                                                     " occlusions but " + std::to_string(texts.size()) + " texts");
  values_[option].occlusions = value;
  values_[option].occlusion_texts = texts;
}

const ScenarioOverrides::Value *ScenarioOverrides::find(const std::string &option) const
{
  const auto it = values_.find(option);
  return it == values_.end() ? nullptr : &it->second;
}

void applyOverrides(Scenario &sc, const ScenarioOverrides &o)
{
  for (const ScenarioKey &k : scenarioKeys()) {
    const ScenarioOverrides::Value *v = k.option.empty() ? nullptr : o.find(k.option);
    if (v == nullptr)
      continue;
    switch (k.type) {
    case KeyType::Number:
      format::checkNumber(k.range, v->number, k.option);
      k.number(sc) = v->number;
      break;
    case KeyType::Integer:
      format::checkInteger(k.range, v->integer, k.option);
      k.integer(sc) = static_cast<unsigned int>(v->integer);
      break;
    case KeyType::Seed:
      k.seed(sc) = v->seed;
      break;
    case KeyType::Name:
      k.set_name(sc, format::parseName(k, v->name, k.option));
      break;
    case KeyType::Path:
      k.path_value(sc) = v->path;
      break;
    case KeyType::OcclusionList: {
      if (!v->occlusions.empty() && sc.target != TargetKind::Points)
        fail(k.option, "needs a point target (a hidden dot is one of target.points); this scenario's target is a "
                       "circle");
      format::checkOcclusionCount(k, v->occlusions.size(), k.option);
      std::vector<Occlusion> list;
      for (std::size_t i = 0; i < v->occlusions.size(); ++i) {
        const std::array<long long, 3> &o = v->occlusions[i];
        format::checkOcclusion(o, sc.target_points.size(),
                               k.option + (v->occlusion_texts.empty() ? "[" + std::to_string(i) + "]"
                                                                      : " " + excerpt(v->occlusion_texts[i])));
        list.push_back(
            {static_cast<unsigned int>(o[0]), static_cast<unsigned int>(o[1]), static_cast<unsigned int>(o[2])});
      }
      k.occlusions(sc) = list;
      break;
    }
    default:
      throw Exception(vpException::fatalError, k.path + ": an option of a " + toString(k.type) + " key");
    }
    if (k.override_check)
      k.override_check(sc, k.option);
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
