// halleyvs.Scenario, paper_scenario, load_scenario, run_servo, run_sweep (scenario.h, simulation.h, sweep.h,
// controllers.h). The runs happen in C++ with the GIL released; run_servo's rows go straight into one column-major
// float64 buffer that numpy then owns (one copy, no Python call per iteration).
#include <cctype>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/information_bound.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/scenario_keys.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {

namespace {

std::vector<std::string> splitCommas(const std::string &text)
{
  std::vector<std::string> out(1);
  for (char c : text)
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  return out;
}

// Thrown out of a run when Python has a pending signal (Ctrl-C); the caller re-raises it with the GIL held.
struct Interrupted {
};

// Checks for Ctrl-C (on the main thread only, as Python handles signals there).
void checkSignals()
{
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0)
    throw Interrupted{};
}

hvs::TargetKind targetKindFromString(const std::string &text)
{
  if (text == "points")
    return hvs::TargetKind::Points;
  if (text == "circle")
    return hvs::TargetKind::Circle;
  throw hvs::Exception("target: unknown target kind '" + text + "' (expected points or circle)");
}

hvs::DesiredSource desiredSourceFromString(const std::string &text)
{
  if (text == "image")
    return hvs::DesiredSource::Image;
  if (text == "exact")
    return hvs::DesiredSource::Exact;
  throw hvs::Exception("image.desired: unknown source '" + text + "' (expected image or exact)");
}

bool centroidFromString(const std::string &text)
{
  if (text == "binarised")
    return false;
  if (text == "gray-level" || text == "moment")
    return true;
  throw hvs::Exception("image.centroid: unknown centroid '" + text + "' (expected binarised, gray-level or moment)");
}

// The docstring of a field, from its row of the table of keys (scenario_keys.h): its line of help, its unit and what
// it takes, and the key ("gain of every law (1/s; a finite number > 0; scenario key servo.lambda)").
std::string keyDoc(const std::string &path)
{
  const hvs::ScenarioKey &k = hvs::scenarioKey(path);
  std::string doc = k.help + " (" + (k.unit.empty() ? "" : k.unit + "; ") + hvs::describeRange(k);
  if (!k.option.empty())
    doc += "; option " + k.option;
  return doc + "; scenario key " + k.path + ")";
}

// The docstring of a section's class or attribute: the section's line of help (scenario key <path>).
std::string sectionDoc(const std::string &path)
{
  std::string help = hvs::scenarioKey(path).help;
  help[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(help[0])));
  return help + " (scenario key " + path + ").";
}

// The table of keys as Python sees it (scenario_keys()): one dict per key.
py::list scenarioKeysList()
{
  py::list out;
  for (const hvs::ScenarioKey &k : hvs::scenarioKeys()) {
    py::dict d;
    d["path"] = k.path;
    d["type"] = hvs::toString(k.type);
    d["unit"] = k.unit;
    d["takes"] = hvs::describeRange(k);
    d["names"] = k.names;
    d["default"] = hvs::defaultText(k);
    d["only_when_set"] = k.only_when_set;
    d["option"] = k.option;
    d["help"] = k.help;
    d["doc"] = k.type == hvs::KeyType::Object ? sectionDoc(k.path) : keyDoc(k.path);
    out.append(d);
  }
  return out;
}

// The options run_servo() and run_sweep() share with the apps' command line (ScenarioOverrides, applied and checked
// by the library as the apps do).
struct Overrides {
  std::optional<std::string> depth;
  std::optional<double> noise_px;
  std::optional<std::uint64_t> seed;
  std::optional<long long> iterations;
  std::optional<std::string> measurement;
};

// The library's messages name the apps' options ("--noise-px: must be ..."); a Python caller gave keyword arguments:
// in the message's prefix (before the first ": "), each "--a-b" becomes "a_b".
std::string pythonNames(const std::string &message)
{
  const std::size_t colon = message.find(": ");
  std::string prefix = message.substr(0, colon), out;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (prefix.compare(i, 2, "--") == 0 && (i == 0 || prefix[i - 1] == ' ')) {
      for (i += 2; i < prefix.size() && prefix[i] != ',' && prefix[i] != ' '; ++i)
        out += prefix[i] == '-' ? '_' : prefix[i];
      --i;
    } else {
      out += prefix[i];
    }
  }
  return colon == std::string::npos ? out : out + message.substr(colon);
}

// Runs f, renaming the options in the message of an hvs::Exception it throws (pythonNames()).
template <class F> auto withPythonNames(F &&f) -> decltype(f())
{
  try {
    return f();
  } catch (const hvs::Exception &e) {
    throw hvs::Exception(e.getCode(), pythonNames(e.getStringMessage()));
  }
}

// The seed= argument of run_servo() and run_sweep(): a negative or too large int raises ValueError naming it.
std::optional<std::uint64_t> seedArg(const std::optional<py::int_> &seed)
{
  if (!seed)
    return std::nullopt;
  return unsignedArg(*seed, "seed", 64);
}

hvs::Scenario withOverrides(const hvs::Scenario &scenario, const Overrides &o)
{
  hvs::Scenario sc = scenario;
  hvs::ScenarioOverrides so;
  if (o.depth)
    so.name("--depth", *o.depth);
  if (o.noise_px)
    so.number("--noise-px", *o.noise_px);
  if (o.seed)
    so.seed("--seed", *o.seed);
  if (o.iterations)
    so.integer("--iterations", *o.iterations);
  if (o.measurement)
    so.name("--measurement", *o.measurement);
  withPythonNames([&] { hvs::applyOverrides(sc, so); }); // validates the scenario too
  return sc;
}

// What run_servo() returns.
struct ServoResult {
  py::dict rows;
  hvs::RunSummary summary;
};

ServoResult runServo(const hvs::Scenario &scenario, const std::string &law, const Overrides &o)
{
  const hvs::Scenario sc = withOverrides(scenario, o);
  std::unique_ptr<hvs::Controller> controller = hvs::makeController(law, sc);
  const std::vector<std::string> names = splitCommas(hvs::csvHeader(sc, controller->predicts()));
  const std::size_t cols = names.size(), cap = sc.servo.iterations;
  auto buffer = std::make_unique<std::vector<double>>(cols * cap); // column j at [j * cap, (j + 1) * cap)
  std::vector<double> &b = *buffer;
  std::size_t n = 0;
  ServoResult out;
  try {
    const py::gil_scoped_release nogil;
    out.summary = hvs::runServo(sc, *controller, {}, [&](const hvs::IterationRow &row) {
      const std::vector<double> values = hvs::csvValues(row);
      if (values.size() != cols || n >= cap)
        throw std::runtime_error("run_servo: row " + std::to_string(n) + " has " + std::to_string(values.size()) +
                                 " values for " + std::to_string(cols) + " columns (at most " + std::to_string(cap) +
                                 " rows)");
      for (std::size_t j = 0; j < cols; ++j)
        b[j * cap + n] = values[j];
      ++n;
      if (n % 100 == 0)
        checkSignals();
    });
  } catch (const Interrupted &) {
    throw py::error_already_set();
  }
  std::vector<double> *raw = buffer.release();
  const py::capsule owner(raw, [](void *p) { delete static_cast<std::vector<double> *>(p); });
  const py::array_t<double> all({static_cast<py::ssize_t>(cols), static_cast<py::ssize_t>(cap)},
                                {static_cast<py::ssize_t>(cap * sizeof(double)), py::ssize_t(sizeof(double))},
                                raw->data(), owner);
  for (std::size_t j = 0; j < cols; ++j)
    out.rows[py::str(names[j])] = all[py::make_tuple(j, py::slice(0, static_cast<py::ssize_t>(n), 1))];
  return out;
}

// What run_sweep() returns.
struct SweepResult {
  py::dict columns;
  std::string metadata;
  hvs::Shard shard;
  std::vector<hvs::SweepRow> rows;
};

// The value of each column of sweepCsvHeader() in a row: a number, or text for law and status.
using SweepNumber = std::function<double(const hvs::SweepRow &)>;
const std::map<std::string, SweepNumber> &sweepNumbers()
{
  static const std::map<std::string, SweepNumber> m{
      {"run", [](const hvs::SweepRow &r) { return static_cast<double>(r.run); }},
      {"shell", [](const hvs::SweepRow &r) { return static_cast<double>(r.shell); }},
      {"radius_mm", [](const hvs::SweepRow &r) { return r.radius_mm; }},
      {"angle_deg", [](const hvs::SweepRow &r) { return r.angle_deg; }},
      {"pose", [](const hvs::SweepRow &r) { return static_cast<double>(r.pose); }},
      {"seed", [](const hvs::SweepRow &r) { return static_cast<double>(r.seed); }},
      {"iterations", [](const hvs::SweepRow &r) { return static_cast<double>(r.iterations); }},
      {"t_err_mm", [](const hvs::SweepRow &r) { return r.t_err_mm; }},
      {"r_err_deg", [](const hvs::SweepRow &r) { return r.r_err_deg; }},
      {"e_px", [](const hvs::SweepRow &r) { return r.e_px; }},
      {"peak_v_mps", [](const hvs::SweepRow &r) { return r.peak_v_mps; }},
      {"peak_w_dps", [](const hvs::SweepRow &r) { return r.peak_w_dps; }},
      {"rank6_s", [](const hvs::SweepRow &r) { return r.rank6_s; }},
      {"saturated_iterations", [](const hvs::SweepRow &r) { return static_cast<double>(r.saturated); }}};
  return m;
}

SweepResult runSweep(const hvs::Scenario &scenario, const std::optional<std::vector<std::string>> &laws,
                     const std::vector<double> &radii_mm, const std::vector<double> &angles_deg, long long poses,
                     long long seeds, double t_tol_mm, double r_tol_deg, bool stop_early, long long threads,
                     const std::string &shard, const Overrides &o)
{
  const hvs::Scenario sc = withOverrides(scenario, o);
  hvs::SweepConfig cfg;
  cfg.laws = laws ? *laws : hvs::lawNames();
  cfg.radii_mm = radii_mm;
  cfg.angles_deg = angles_deg;
  if (poses < 1 || poses > 1000000)
    throw hvs::Exception("poses: must be an integer in [1, 1000000], got " + std::to_string(poses));
  if (seeds < 1 || seeds > 1000000)
    throw hvs::Exception("seeds: must be an integer in [1, 1000000], got " + std::to_string(seeds));
  if (threads < 1 || threads > 1024)
    throw hvs::Exception("threads: must be an integer in [1, 1024], got " + std::to_string(threads));
  cfg.poses = static_cast<unsigned int>(poses);
  cfg.seeds = static_cast<unsigned int>(seeds);
  cfg.seed = sc.noise.seed; // as hvs-sweep: --seed seeds both the poses and the noise
  cfg.criteria.t_tol_mm = t_tol_mm;
  cfg.criteria.r_tol_deg = r_tol_deg;
  cfg.stop_early = stop_early;
  withPythonNames([&] { hvs::validateSweepConfig(cfg); });
  SweepResult out;
  out.shard = withPythonNames([&] { return hvs::parseShard(shard); });
  out.metadata = hvs::sweepMetadata(sc, cfg);
  try {
    const py::gil_scoped_release nogil;
    out.rows = hvs::runSweep(sc, cfg, out.shard, static_cast<unsigned int>(threads),
                             [](std::size_t, std::size_t) { checkSignals(); });
  } catch (const Interrupted &) {
    throw py::error_already_set();
  }
  const auto &numbers = sweepNumbers();
  const auto n = static_cast<py::ssize_t>(out.rows.size());
  for (const std::string &name : splitCommas(hvs::sweepCsvHeader())) {
    if (name == "law" || name == "status") {
      py::list text;
      for (const auto &r : out.rows)
        text.append(name == "law" ? r.law : hvs::toString(r.status));
      out.columns[py::str(name)] = py::module_::import("numpy").attr("array")(text, "str");
      continue;
    }
    const auto it = numbers.find(name);
    if (it == numbers.end())
      throw std::runtime_error("run_sweep: no value for the column '" + name + "' of hvs::sweepCsvHeader()");
    py::array_t<double> a(n);
    for (py::ssize_t i = 0; i < n; ++i)
      a.mutable_data()[i] = it->second(out.rows[static_cast<std::size_t>(i)]);
    out.columns[py::str(name)] = a;
  }
  return out;
}

py::array_t<double> pointsArray(const hvs::Scenario &sc)
{
  py::array_t<double> a({static_cast<py::ssize_t>(sc.target_points.size()), py::ssize_t(3)});
  for (std::size_t i = 0; i < sc.target_points.size(); ++i)
    for (std::size_t j = 0; j < 3; ++j)
      a.mutable_data()[3 * i + j] = sc.target_points[i][j];
  return a;
}

} // namespace

void bindSimulation(py::module_ &m)
{
  py::class_<hvs::PoseSpec>(m, "PoseSpec", "A pose cMo given as translation and theta-u rotation.")
      .def(py::init<>())
      .def_readwrite("t", &hvs::PoseSpec::t, keyDoc("initial_pose.t").c_str())
      .def_readwrite("thetau_deg", &hvs::PoseSpec::thetau_deg, keyDoc("initial_pose.thetau_deg").c_str())
      .def(
          "matrix", [](const hvs::PoseSpec &p) { return fromPose(p.matrix()); },
          "The (4, 4) homogeneous matrix (object frame to camera frame).");
  py::class_<hvs::CameraSpec>(m, "CameraSpec", sectionDoc("camera").c_str())
      .def(py::init<>())
      .def_property("width", fieldGetter(&hvs::CameraSpec::width),
                    unsignedSetter(&hvs::CameraSpec::width, "CameraSpec.width"), keyDoc("camera.width").c_str())
      .def_property("height", fieldGetter(&hvs::CameraSpec::height),
                    unsignedSetter(&hvs::CameraSpec::height, "CameraSpec.height"), keyDoc("camera.height").c_str())
      .def_readwrite("px", &hvs::CameraSpec::px, keyDoc("camera.px").c_str())
      .def_readwrite("py", &hvs::CameraSpec::py, keyDoc("camera.py").c_str())
      .def_readwrite("u0", &hvs::CameraSpec::u0, keyDoc("camera.u0").c_str())
      .def_readwrite("v0", &hvs::CameraSpec::v0, keyDoc("camera.v0").c_str());
  py::class_<hvs::CircleSpec>(m, "CircleSpec", sectionDoc("target.circle").c_str())
      .def(py::init<>())
      .def_readwrite("center", &hvs::CircleSpec::center, keyDoc("target.circle.center").c_str())
      .def_readwrite("normal", &hvs::CircleSpec::normal, keyDoc("target.circle.normal").c_str())
      .def_readwrite("radius", &hvs::CircleSpec::radius, keyDoc("target.circle.radius").c_str())
      .def_property("contour_points", fieldGetter(&hvs::CircleSpec::contour_points),
                    unsignedSetter(&hvs::CircleSpec::contour_points, "CircleSpec.contour_points"),
                    keyDoc("target.circle.contour_points").c_str());
  py::class_<hvs::ServoSpec>(m, "ServoSpec", sectionDoc("servo").c_str())
      .def(py::init<>())
      .def_readwrite("lambda_", &hvs::ServoSpec::lambda, keyDoc("servo.lambda").c_str())
      .def_readwrite("lambda1", &hvs::ServoSpec::lambda1, keyDoc("servo.lambda1").c_str())
      .def_readwrite("svd_threshold", &hvs::ServoSpec::svd_threshold, keyDoc("servo.svd_threshold").c_str())
      .def_readwrite("damping", &hvs::ServoSpec::damping, keyDoc("servo.damping").c_str())
      .def_readwrite("sampling_time", &hvs::ServoSpec::sampling_time, keyDoc("servo.sampling_time").c_str())
      .def_property("iterations", fieldGetter(&hvs::ServoSpec::iterations),
                    unsignedSetter(&hvs::ServoSpec::iterations, "ServoSpec.iterations"),
                    keyDoc("servo.iterations").c_str())
      .def_property("rest_frames", fieldGetter(&hvs::ServoSpec::rest_frames),
                    unsignedSetter(&hvs::ServoSpec::rest_frames, "ServoSpec.rest_frames"),
                    keyDoc("servo.rest_frames").c_str());
  py::class_<hvs::SaturationSpec>(m, "SaturationSpec", sectionDoc("saturation").c_str())
      .def(py::init<>())
      .def_readwrite("max_translation", &hvs::SaturationSpec::max_translation,
                     keyDoc("saturation.max_translation").c_str())
      .def_readwrite("max_rotation_deg", &hvs::SaturationSpec::max_rotation_deg,
                     keyDoc("saturation.max_rotation_deg").c_str());
  py::class_<hvs::NoiseSpec>(m, "NoiseSpec", sectionDoc("noise").c_str())
      .def(py::init<>())
      .def_readwrite("sigma_px", &hvs::NoiseSpec::sigma_px, keyDoc("noise.sigma_px").c_str())
      .def_property("seed", fieldGetter(&hvs::NoiseSpec::seed), unsignedSetter(&hvs::NoiseSpec::seed, "NoiseSpec.seed"),
                    keyDoc("noise.seed").c_str());
  py::class_<hvs::LightSpec>(m, "LightSpec", sectionDoc("image.light").c_str())
      .def(py::init<>())
      .def_readwrite("gain_min", &hvs::LightSpec::gain_min, keyDoc("image.light.gain_min").c_str())
      .def_readwrite("gain_max", &hvs::LightSpec::gain_max, keyDoc("image.light.gain_max").c_str())
      .def_readwrite("direction_deg", &hvs::LightSpec::direction_deg, keyDoc("image.light.direction_deg").c_str())
      .def_readwrite("vignetting", &hvs::LightSpec::vignetting, keyDoc("image.light.vignetting").c_str())
      .def_readwrite("flicker", &hvs::LightSpec::flicker, keyDoc("image.light.flicker").c_str())
      .def_readwrite("flicker_hz", &hvs::LightSpec::flicker_hz, keyDoc("image.light.flicker_hz").c_str());
  py::class_<hvs::ImageSpec>(m, "ImageSpec", sectionDoc("image").c_str())
      .def(py::init<>())
      .def_readwrite("dot_radius", &hvs::ImageSpec::dot_radius, keyDoc("image.dot_radius").c_str())
      .def_readwrite("intensity_sigma", &hvs::ImageSpec::intensity_sigma, keyDoc("image.intensity_sigma").c_str())
      .def_readwrite("blur_sigma_px", &hvs::ImageSpec::blur_sigma_px, keyDoc("image.blur_sigma_px").c_str())
      .def_property("desired_frames", fieldGetter(&hvs::ImageSpec::desired_frames),
                    unsignedSetter(&hvs::ImageSpec::desired_frames, "ImageSpec.desired_frames"),
                    keyDoc("image.desired_frames").c_str())
      .def_property(
          "desired", [](const hvs::ImageSpec &s) { return hvs::toString(s.desired); },
          [](hvs::ImageSpec &s, const std::string &t) { s.desired = desiredSourceFromString(t); },
          keyDoc("image.desired").c_str())
      .def_property(
          "centroid",
          [](const hvs::ImageSpec &s) {
            return !s.gray_level_centroid ? "binarised" : s.edge_fit ? "gray-level" : "moment";
          },
          [](hvs::ImageSpec &s, const std::string &t) {
            s.gray_level_centroid = centroidFromString(t);
            s.edge_fit = t != "moment";
          },
          keyDoc("image.centroid").c_str())
      .def_readwrite("card_margin", &hvs::ImageSpec::card_margin, keyDoc("image.card_margin").c_str())
      .def_readwrite("room_image", &hvs::ImageSpec::room_image, keyDoc("image.room_image").c_str())
      .def_readwrite("room_image_width", &hvs::ImageSpec::room_image_width, keyDoc("image.room_image_width").c_str())
      .def_readwrite("light", &hvs::ImageSpec::light, sectionDoc("image.light").c_str())
      .def_property("room_gray", fieldGetter(&hvs::ImageSpec::room_gray),
                    unsignedSetter(&hvs::ImageSpec::room_gray, "ImageSpec.room_gray"),
                    keyDoc("image.room_gray").c_str());
  py::class_<hvs::OdometrySpec>(m, "OdometrySpec", sectionDoc("robot.odometry").c_str())
      .def(py::init<>())
      .def_readwrite("scale_error", &hvs::OdometrySpec::scale_error, keyDoc("robot.odometry.scale_error").c_str())
      .def_readwrite("hand_eye_deg", &hvs::OdometrySpec::hand_eye_deg, keyDoc("robot.odometry.hand_eye_deg").c_str())
      .def_readwrite("kinematic_error", &hvs::OdometrySpec::kinematic_error,
                     keyDoc("robot.odometry.kinematic_error").c_str())
      .def_readwrite("delay_frames", &hvs::OdometrySpec::delay_frames, keyDoc("robot.odometry.delay_frames").c_str());
  py::class_<hvs::RobotSpec>(m, "RobotSpec", sectionDoc("robot").c_str())
      .def(py::init<>())
      .def_readwrite("odometry", &hvs::RobotSpec::odometry, sectionDoc("robot.odometry").c_str())
      .def_property("latency_frames", fieldGetter(&hvs::RobotSpec::latency_frames),
                    unsignedSetter(&hvs::RobotSpec::latency_frames, "RobotSpec.latency_frames"),
                    keyDoc("robot.latency_frames").c_str())
      .def_readwrite("time_constant_s", &hvs::RobotSpec::time_constant_s, keyDoc("robot.time_constant_s").c_str())
      .def_property(
          "lag_model", [](const hvs::RobotSpec &r) { return std::string(hvs::toString(r.lag_model)); },
          [](hvs::RobotSpec &r, const std::string &m) { r.lag_model = hvs::lagModelFromString(m, "robot.lag_model"); },
          keyDoc("robot.lag_model").c_str());
  py::class_<hvs::TaskCameraSpec>(m, "TaskCameraSpec", sectionDoc("reach.camera").c_str())
      .def(py::init<>())
      .def_readwrite("px", &hvs::TaskCameraSpec::px, keyDoc("reach.camera.px").c_str())
      .def_readwrite("py", &hvs::TaskCameraSpec::py, keyDoc("reach.camera.py").c_str())
      .def_readwrite("u0", &hvs::TaskCameraSpec::u0, keyDoc("reach.camera.u0").c_str())
      .def_readwrite("v0", &hvs::TaskCameraSpec::v0, keyDoc("reach.camera.v0").c_str());
  py::class_<hvs::ReachSpec>(m, "ReachSpec", sectionDoc("reach").c_str())
      .def(py::init<>())
      .def_property(
          "goal", [](const hvs::ReachSpec &r) { return hvs::toString(r.goal); },
          [](hvs::ReachSpec &r, const std::string &g) { r.goal = hvs::goalSourceFromString(g, "reach.goal"); },
          keyDoc("reach.goal").c_str())
      .def_property("teach_frames", fieldGetter(&hvs::ReachSpec::teach_frames),
                    unsignedSetter(&hvs::ReachSpec::teach_frames, "ReachSpec.teach_frames"),
                    keyDoc("reach.teach_frames").c_str())
      .def_property("teach_iterations", fieldGetter(&hvs::ReachSpec::teach_iterations),
                    unsignedSetter(&hvs::ReachSpec::teach_iterations, "ReachSpec.teach_iterations"),
                    keyDoc("reach.teach_iterations").c_str())
      .def_property(
          "odometry", [](const hvs::ReachSpec &r) { return hvs::toString(r.odometry); },
          [](hvs::ReachSpec &r, const std::string &o) {
            r.odometry = hvs::odometrySourceFromString(o, "reach.odometry");
          },
          keyDoc("reach.odometry").c_str())
      .def_readwrite("focal_sigma", &hvs::ReachSpec::focal_sigma, keyDoc("reach.focal_sigma").c_str())
      .def_readwrite("time_offset_sigma", &hvs::ReachSpec::time_offset_sigma, keyDoc("reach.time_offset_sigma").c_str())
      .def_readwrite("camera", &hvs::ReachSpec::camera, sectionDoc("reach.camera").c_str());

  py::class_<hvs::Scenario>(
      m, "Scenario",
      R"doc(One experiment: target, poses, camera, gains, saturation, noise, depth source and measurement.

Scenario() is the paper's experiment (Section V; data/paper-fig2.json); every field is an attribute,
readable and settable (nested ones too: sc.servo.iterations = 200). Values are checked by validate()
and by every run (ValueError naming the key and the value).)doc")
      .def(py::init<>())
      .def_property(
          "target", [](const hvs::Scenario &s) { return hvs::toString(s.target); },
          [](hvs::Scenario &s, const std::string &t) { s.target = targetKindFromString(t); },
          "which target: 'points' (target_points) or 'circle' (circle)")
      .def_property(
          "target_points", &pointsArray,
          [](hvs::Scenario &s, const Array &a) { s.target_points = toRows3(a, "target_points"); },
          (keyDoc("target.points") + ", an (N, 3) array").c_str())
      .def_readwrite("circle", &hvs::Scenario::circle, sectionDoc("target.circle").c_str())
      .def_readwrite("desired_pose", &hvs::Scenario::desired_pose, sectionDoc("desired_pose").c_str())
      .def_readwrite("initial_pose", &hvs::Scenario::initial_pose, sectionDoc("initial_pose").c_str())
      .def_readwrite("camera", &hvs::Scenario::camera, sectionDoc("camera").c_str())
      .def_readwrite("servo", &hvs::Scenario::servo, sectionDoc("servo").c_str())
      .def_readwrite("saturation", &hvs::Scenario::saturation, sectionDoc("saturation").c_str())
      .def_readwrite("noise", &hvs::Scenario::noise, sectionDoc("noise").c_str())
      .def_property(
          "depth", [](const hvs::Scenario &s) { return hvs::toString(s.depth); },
          [](hvs::Scenario &s, const std::string &t) { s.depth = hvs::depthModeFromString(t); },
          keyDoc("depth").c_str())
      .def_property(
          "measurement", [](const hvs::Scenario &s) { return hvs::toString(s.measurement); },
          [](hvs::Scenario &s, const std::string &t) { s.measurement = hvs::measurementModeFromString(t); },
          keyDoc("measurement").c_str())
      .def_readwrite("image", &hvs::Scenario::image, sectionDoc("image").c_str())
      .def_readwrite("robot", &hvs::Scenario::robot, sectionDoc("robot").c_str())
      .def_readwrite("reach", &hvs::Scenario::reach, sectionDoc("reach").c_str())
      .def_property(
          "occlusions",
          [](const hvs::Scenario &s) {
            std::vector<std::array<unsigned int, 3>> out;
            for (const hvs::Occlusion &o : s.occlusions)
              out.push_back({o.dot, o.from, o.frames});
            return out;
          },
          [](hvs::Scenario &s, const std::vector<std::array<long long, 3>> &list) {
            std::vector<hvs::Occlusion> out;
            for (std::size_t i = 0; i < list.size(); ++i) {
              for (long long v : list[i])
                if (v < 0 || v > static_cast<long long>(std::numeric_limits<unsigned int>::max()))
                  throw hvs::Exception("occlusions[" + std::to_string(i) +
                                       "]: must be [dot, from, frames] of integers in [0, 2^32), got " +
                                       std::to_string(v));
              out.push_back({static_cast<unsigned int>(list[i][0]), static_cast<unsigned int>(list[i][1]),
                             static_cast<unsigned int>(list[i][2])});
            }
            s.occlusions = out;
          },
          (keyDoc("occlusions") + ", a list of [dot, from, frames]").c_str())
      .def("validate", &hvs::validateScenario,
           "Checks every field; raises ValueError naming the key and the bad value.")
      .def("to_json", &hvs::scenarioToJson, "The scenario as JSON text with every key (what load_scenario() reads).")
      .def(
          "csv_header",
          [](const hvs::Scenario &s, bool predictions) { return splitCommas(hvs::csvHeader(s, predictions)); },
          py::arg("predictions") = false,
          "The names of the per-iteration columns (hvs-servo's CSV header, hvs::csvHeader()); with predictions\n"
          "(Reach and PBVS) the last two are pred_t_mm and pred_r_deg.");

  m.def("scenario_keys", &scenarioKeysList,
        "The table of the scenario format (scenario_keys.h): one dict per key with its path, type, unit, what it\n"
        "takes, its names, its default (JSON text), only_when_set, its option, its help and the docstring of its\n"
        "attribute.");
  m.def(
      "paper_scenario", [] { return hvs::Scenario{}; },
      "The paper's experiment (Section V and Fig. 2), equal to data/paper-fig2.json: three points, singular goal,\n"
      "initial pose p_i, 0.1 px noise, depths from the pose filter, 1500 iterations.");
  m.def("load_scenario", &hvs::loadScenario, py::arg("path"),
        py::call_guard<py::gil_scoped_release>(), // a FIFO's writer may be a Python thread
        "Reads and parses a scenario JSON file; missing keys keep their defaults. Raises ValueError if the file\n"
        "cannot be read, on invalid JSON, an unknown key, a wrong type or an invalid value (naming the key).");
  m.def("parse_scenario", &hvs::parseScenario, py::arg("json_text"), py::arg("source") = "scenario",
        "Parses a scenario from JSON text (as load_scenario()); `source` prefixes the messages.");

  py::class_<hvs::RunSummary>(m, "RunSummary", "How a run went (hvs::RunSummary).")
      .def_property_readonly(
          "status", [](const hvs::RunSummary &s) { return hvs::toString(s.status); },
          "converged, local-minimum, wrong-pose, diverged, max-iterations, lost-tracking or dwell-limit (a Reach\n"
          "whose task arrived at its goal without confirming it has the truth's status and stage 'arrived')")
      .def_readonly("reason", &hvs::RunSummary::reason, "one line: why diverged / stopped (empty if max-iterations)")
      .def_readonly(
          "stage", &hvs::RunSummary::stage,
          "Reach's stage at the end ('reached', 'arrived': at its estimate of the goal, not confirmed, ...);\n"
          "empty for a law")
      .def_readonly("iterations", &hvs::RunSummary::iterations, "rows delivered")
      .def_readonly("time_to_goal_s", &hvs::RunSummary::time_to_goal_s,
                    "time of the first row from which the pose tolerances held to the end (s); < 0 if not within")
      .def_readonly("t_err_mm", &hvs::RunSummary::t_err_mm, "final translation error (mm)")
      .def_readonly("r_err_deg", &hvs::RunSummary::r_err_deg, "final rotation error (deg)")
      .def_readonly("e_norm", &hvs::RunSummary::e_norm, "final |e| (normalized units)")
      .def_readonly("e_px", &hvs::RunSummary::e_px, "final RMS image error (px)")
      .def_readonly("rank6_iterations", &hvs::RunSummary::rank6_iterations, "rows whose control matrix had rank 6")
      .def_readonly("saturated_iterations", &hvs::RunSummary::saturated_iterations, "rows whose twist was saturated")
      .def_readonly("peak_v_mps", &hvs::RunSummary::peak_v_mps, "max |(vx, vy, vz)| before saturation (m/s)")
      .def_readonly("peak_w_dps", &hvs::RunSummary::peak_w_dps, "max |(wx, wy, wz)| before saturation (deg/s)")
      .def_readonly("max_depth_err_mm", &hvs::RunSummary::max_depth_err_mm, "max |Z used - Z true| (mm)")
      .def_readonly("hidden_frames", &hvs::RunSummary::hidden_frames,
                    "with occlusions: the rows in which the sensor did not measure each point (empty otherwise)")
      .def_readonly("partial_frames", &hvs::RunSummary::partial_frames,
                    "with occlusions: the rows in which some point was not measured")
      .def(
          "csv", [](const hvs::RunSummary &s) { return hvs::summaryCsvFields(s); },
          "The summary's values as hvs-fig2's summary.csv writes them (summary_csv_header()).");

  py::class_<ServoResult>(m, "ServoResult", "What run_servo() returns.")
      .def_readonly("rows", &ServoResult::rows,
                    "dict of (iterations,) float64 arrays, one per column of hvs-servo's CSV, named as its header")
      .def_property_readonly(
          "status", [](const ServoResult &r) { return hvs::toString(r.summary.status); },
          "how the run ended (RunSummary.status)")
      .def_readonly("summary", &ServoResult::summary, "the RunSummary");

  m.def(
      "run_servo",
      [](const hvs::Scenario &scenario, const std::string &law, const std::optional<std::string> &depth,
         std::optional<double> noise_px, const std::optional<py::int_> &seed, std::optional<long long> iterations,
         const std::optional<std::string> &measurement) {
        return runServo(scenario, law, {depth, noise_px, seedArg(seed), iterations, measurement});
      },
      py::arg("scenario"), py::arg("law") = "Ki", py::arg("depth") = py::none(), py::arg("noise_px") = py::none(),
      py::arg("seed") = py::none(), py::arg("iterations") = py::none(), py::arg("measurement") = py::none(),
      R"doc(One closed-loop run of a controller on the simulated eye-in-hand camera of `scenario`, in C++
(hvs::runServo): the run of hvs-servo --law LAW [--depth ...] [--noise-px ...] [--seed ...]
[--iterations ...] [--measurement ...].

law: one of controller_names() (the laws of law_names(), then Reach and PBVS); the other arguments,
when given, override the scenario's depth ('true', 'desired', 'pose'), noise.sigma_px, noise.seed,
servo.iterations and measurement ('gaussian', 'image'), checked as the app checks its options.
Returns a ServoResult: rows, a dict of float64 columns named exactly as hvs-servo's CSV header
(iter, vx..wz, e1..ek, rank, t_err_mm, r_err_deg, sv1..sv6, Z1..Zn, Zerr1..Zerrn, saturated,
e_norm, e_px; iter, rank and saturated are whole numbers), one entry per iteration; status and
summary. Raises ValueError on an invalid scenario or option, KeyboardInterrupt on Ctrl-C.)doc");

  m.def("controller_names", &hvs::controllerNames,
        "The controllers run_servo() accepts: law_names(), then 'Reach' and 'PBVS' (stateful, point targets only).");
  m.def(
      "summary_csv_header", [] { return splitCommas(hvs::summaryCsvHeader()); },
      "The names of RunSummary.csv()'s values.");

  py::class_<SweepResult>(m, "SweepResult", "What run_sweep() returns.")
      .def_readonly("columns", &SweepResult::columns,
                    "dict of (runs,) arrays named as hvs-sweep's CSV header: float64, law and status as str")
      .def_readonly("metadata", &SweepResult::metadata, "line 1 of hvs-sweep's CSV (every parameter, a scenario hash)")
      .def(
          "csv", [](const SweepResult &r) { return hvs::sweepCsv(r.metadata, r.shard, r.rows); },
          "The CSV hvs-sweep writes for the same sweep, byte for byte.")
      .def(
          "summary_csv",
          [](const SweepResult &r) {
            // As hvs-sweep: from the rows as written in the CSV (10 significant digits), so that it is its file's.
            const std::string text = hvs::sweepCsv(r.metadata, r.shard, r.rows);
            return hvs::sweepSummaryCsv(hvs::parseSweepCsv(text, "run_sweep").rows);
          },
          "The summary per law and shell (rates with 95 % Wilson intervals, median and p90 errors), computed as\n"
          "hvs-sweep computes its FILE-summary.csv: from the rows as the CSV writes them (10 significant digits).");

  m.def(
      "run_sweep",
      [](const hvs::Scenario &scenario, const std::optional<std::vector<std::string>> &laws,
         const std::vector<double> &radii_mm, const std::vector<double> &angles_deg, long long poses, long long seeds,
         const std::optional<py::int_> &seed, std::optional<long long> iterations,
         const std::optional<std::string> &depth, std::optional<double> noise_px, double t_tol_mm, double r_tol_deg,
         bool stop_early, long long threads, const std::string &shard) {
        return runSweep(scenario, laws, radii_mm, angles_deg, poses, seeds, t_tol_mm, r_tol_deg, stop_early, threads,
                        shard, {depth, noise_px, seedArg(seed), iterations, std::nullopt});
      },
      py::arg("scenario"), py::arg("laws") = py::none(), py::arg("radii_mm") = std::vector<double>{1.0},
      py::arg("angles_deg") = std::vector<double>{0.5}, py::arg("poses") = 4, py::arg("seeds") = 1,
      py::arg("seed") = py::none(), py::arg("iterations") = py::none(), py::arg("depth") = py::none(),
      py::arg("noise_px") = py::none(), py::arg("t_tol_mm") = 1.0, py::arg("r_tol_deg") = 0.1,
      py::arg("stop_early") = false, py::arg("threads") = 1, py::arg("shard") = "1/1",
      R"doc(Monte Carlo sweep of the convergence domain, in C++ (hvs::runSweep), with hvs-sweep's grid options:
laws (default: all of law_names()), radii_mm and angles_deg (the shells), poses per shell, seeds per
pose, seed (as hvs-sweep --seed: seeds the initial poses and the image noise; default the
scenario's noise.seed), iterations (--max-iterations), depth, noise_px, t_tol_mm and r_tol_deg
(the tolerances of 'converged'), stop_early, threads (the rows do not depend on it), shard 'i/n'.
Returns a SweepResult: columns, a dict of arrays named as hvs-sweep's CSV header, one entry per
run; metadata; csv() and summary_csv() as hvs-sweep writes them. Raises ValueError naming a bad
option, KeyboardInterrupt on Ctrl-C.)doc");
  m.def(
      "sweep_csv_header", [] { return splitCommas(hvs::sweepCsvHeader()); },
      "The names of run_sweep()'s columns (hvs-sweep's CSV header).");

  m.def(
      "information_bound",
      [](const hvs::Scenario &scenario, const Array &cMo, double sigma_px, long long frames, double threshold) {
        return hvs::informationBound(hvs::targetPoints(scenario), toPose(cMo, "cMo"), hvs::cameraParameters(scenario),
                                     sigma_px, framesArg(frames), threshold);
      },
      py::arg("scenario"), py::arg("cMo"), py::arg("sigma_px"), py::arg("frames"), py::arg("threshold") = 1e-4,
      "The bound of the scenario's point target seen at cMo (4, 4): L is the stacked point interaction matrix at\n"
      "the exact projection and depths, sigma = sigma_px / sqrt(px py). Precondition: a valid scenario with a\n"
      "point target, every point in front at cMo; sigma_px > 0; frames >= 1.");
}

} // namespace hvs_py
