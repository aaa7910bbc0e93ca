// halleyvs.Scenario, paper_scenario, load_scenario, run_servo, run_sweep (scenario.h, simulation.h, sweep.h,
// controllers.h). The runs happen in C++ with the GIL released; run_servo's rows go straight into one column-major
// float64 buffer that numpy then owns (one copy, no Python call per iteration).
#include <functional>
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
  so.depth = o.depth;
  so.noise_px = o.noise_px;
  so.seed = o.seed;
  so.iterations = o.iterations;
  so.measurement = o.measurement;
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
      .def_readwrite("t", &hvs::PoseSpec::t, "translation (m), 3 numbers")
      .def_readwrite("thetau_deg", &hvs::PoseSpec::thetau_deg, "theta-u rotation vector (deg), 3 numbers")
      .def(
          "matrix", [](const hvs::PoseSpec &p) { return fromPose(p.matrix()); },
          "The (4, 4) homogeneous matrix (object frame to camera frame).");
  py::class_<hvs::CameraSpec>(m, "CameraSpec", "Pinhole camera without distortion: u = u0 + px x, v = v0 + py y.")
      .def(py::init<>())
      .def_property("width", fieldGetter(&hvs::CameraSpec::width),
                    unsignedSetter(&hvs::CameraSpec::width, "CameraSpec.width"), "image width (px), in [1, 4096]")
      .def_property("height", fieldGetter(&hvs::CameraSpec::height),
                    unsignedSetter(&hvs::CameraSpec::height, "CameraSpec.height"), "image height (px), in [1, 4096]")
      .def_readwrite("px", &hvs::CameraSpec::px, "focal length over pixel width (px), > 0")
      .def_readwrite("py", &hvs::CameraSpec::py, "focal length over pixel height (px), > 0")
      .def_readwrite("u0", &hvs::CameraSpec::u0, "principal point, column (px)")
      .def_readwrite("v0", &hvs::CameraSpec::v0, "principal point, row (px)");
  py::class_<hvs::CircleSpec>(m, "CircleSpec",
                              "A circle target: centre, normal of its plane and radius (target frame).")
      .def(py::init<>())
      .def_readwrite("center", &hvs::CircleSpec::center, "centre (m)")
      .def_readwrite("normal", &hvs::CircleSpec::normal, "normal of its plane, non-zero (normalized on use)")
      .def_readwrite("radius", &hvs::CircleSpec::radius, "radius (m), > 0")
      .def_property("contour_points", fieldGetter(&hvs::CircleSpec::contour_points),
                    unsignedSetter(&hvs::CircleSpec::contour_points, "CircleSpec.contour_points"),
                    "points of the contour measured and fitted, >= 5");
  py::class_<hvs::ServoSpec>(m, "ServoSpec", "Gains and timing of the servo (paper Section V).")
      .def(py::init<>())
      .def_readwrite("lambda_", &hvs::ServoSpec::lambda, "gain of every law (1/s), > 0 (JSON key servo.lambda)")
      .def_readwrite("lambda1", &hvs::ServoSpec::lambda1, "gain of the inner Newton step of K, Ks, Ki, > 0")
      .def_readwrite("svd_threshold", &hvs::ServoSpec::svd_threshold, "relative SVD threshold, in (0, 1)")
      .def_readwrite("damping", &hvs::ServoSpec::damping, "damping mu of DLS, LM, KDLS, KiDLS, >= 0")
      .def_readwrite("sampling_time", &hvs::ServoSpec::sampling_time, "simulator sampling time (s), > 0")
      .def_property("iterations", fieldGetter(&hvs::ServoSpec::iterations),
                    unsignedSetter(&hvs::ServoSpec::iterations, "ServoSpec.iterations"), "number of iterations, >= 1")
      .def_property("rest_frames", fieldGetter(&hvs::ServoSpec::rest_frames),
                    unsignedSetter(&hvs::ServoSpec::rest_frames, "ServoSpec.rest_frames"),
                    "frames at rest at the initial pose before the servo (pose filter initialisation), >= 1");
  py::class_<hvs::SaturationSpec>(m, "SaturationSpec", "Velocity saturation of vpSimulatorCamera.")
      .def(py::init<>())
      .def_readwrite("max_translation", &hvs::SaturationSpec::max_translation, "max |v_i| (m/s), > 0")
      .def_readwrite("max_rotation_deg", &hvs::SaturationSpec::max_rotation_deg, "max |w_i| (deg/s), > 0");
  py::class_<hvs::NoiseSpec>(m, "NoiseSpec", "Gaussian image noise added to each pixel coordinate of each point.")
      .def(py::init<>())
      .def_readwrite("sigma_px", &hvs::NoiseSpec::sigma_px, "standard deviation (px), >= 0")
      .def_property("seed", fieldGetter(&hvs::NoiseSpec::seed), unsignedSetter(&hvs::NoiseSpec::seed, "NoiseSpec.seed"),
                    "seed of the noise generator");
  py::class_<hvs::ImageSpec>(m, "ImageSpec", "The image sensor (measurement 'image'): rendered dots tracked by vpDot2.")
      .def(py::init<>())
      .def_readwrite("dot_radius", &hvs::ImageSpec::dot_radius, "radius of each white disk on the target (m), > 0")
      .def_readwrite("intensity_sigma", &hvs::ImageSpec::intensity_sigma, "std of the gray-level noise, >= 0")
      .def_readwrite("blur_sigma_px", &hvs::ImageSpec::blur_sigma_px, "std of the Gaussian blur (px), >= 0")
      .def_property("desired_frames", fieldGetter(&hvs::ImageSpec::desired_frames),
                    unsignedSetter(&hvs::ImageSpec::desired_frames, "ImageSpec.desired_frames"),
                    "frames averaged at the desired pose, >= 1")
      .def_property(
          "desired", [](const hvs::ImageSpec &s) { return hvs::toString(s.desired); },
          [](hvs::ImageSpec &s, const std::string &t) { s.desired = desiredSourceFromString(t); },
          "where s* comes from: 'image' or 'exact'");
  py::class_<hvs::OdometrySpec>(m, "OdometrySpec", "The robot's odometry error (0, 0: perfect).")
      .def(py::init<>())
      .def_readwrite("scale_error", &hvs::OdometrySpec::scale_error,
                     "std of the relative scale error of each twist component, >= 0")
      .def_readwrite("hand_eye_deg", &hvs::OdometrySpec::hand_eye_deg, "angle of the hand-eye rotation error (deg)");
  py::class_<hvs::RobotSpec>(m, "RobotSpec", "The robot (vpSimulatorCamera) beyond its saturation.")
      .def(py::init<>())
      .def_readwrite("odometry", &hvs::RobotSpec::odometry, "its odometry error");
  py::class_<hvs::ReachSpec>(m, "ReachSpec", "How Reach learns its goal (scenario key reach).")
      .def(py::init<>())
      .def_property(
          "goal", [](const hvs::ReachSpec &r) { return hvs::toString(r.goal); },
          [](hvs::ReachSpec &r, const std::string &g) { r.goal = hvs::goalSourceFromString(g, "reach.goal"); },
          "'model' (cdMo given), 'image' (from s* alone) or 'taught' (ReachTask.teach_desired_pose())")
      .def_property("teach_frames", fieldGetter(&hvs::ReachSpec::teach_frames),
                    unsignedSetter(&hvs::ReachSpec::teach_frames, "ReachSpec.teach_frames"),
                    "frames at rest at the desired pose for s*")
      .def_property("teach_iterations", fieldGetter(&hvs::ReachSpec::teach_iterations),
                    unsignedSetter(&hvs::ReachSpec::teach_iterations, "ReachSpec.teach_iterations"),
                    "the teaching's limit of iterations");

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
          "target points in the target frame (m), an (N, 3) array")
      .def_readwrite("circle", &hvs::Scenario::circle, "the target when target == 'circle'")
      .def_readwrite("desired_pose", &hvs::Scenario::desired_pose, "cdMo, the goal")
      .def_readwrite("initial_pose", &hvs::Scenario::initial_pose, "cMo at the start")
      .def_readwrite("camera", &hvs::Scenario::camera, "the camera's intrinsics and image size")
      .def_readwrite("servo", &hvs::Scenario::servo, "the gains and the iterations")
      .def_readwrite("saturation", &hvs::Scenario::saturation, "the simulator's velocity limits")
      .def_readwrite("noise", &hvs::Scenario::noise, "the image noise and its seed")
      .def_property(
          "depth", [](const hvs::Scenario &s) { return hvs::toString(s.depth); },
          [](hvs::Scenario &s, const std::string &t) { s.depth = hvs::depthModeFromString(t); },
          "where the depths in L and H come from: 'true', 'desired' or 'pose' (the pose filter)")
      .def_property(
          "measurement", [](const hvs::Scenario &s) { return hvs::toString(s.measurement); },
          [](hvs::Scenario &s, const std::string &t) { s.measurement = hvs::measurementModeFromString(t); },
          "'gaussian' (exact projection + noise) or 'image' (rendered frames tracked by vpDot2)")
      .def_readwrite("image", &hvs::Scenario::image, "the image sensor, when measurement is 'image'")
      .def_readwrite("robot", &hvs::Scenario::robot, "the robot's odometry error")
      .def_readwrite("reach", &hvs::Scenario::reach, "how Reach learns its goal")
      .def("validate", &hvs::validateScenario,
           "Checks every field; raises ValueError naming the key and the bad value.")
      .def("to_json", &hvs::scenarioToJson, "The scenario as JSON text with every key (what load_scenario() reads).")
      .def(
          "csv_header",
          [](const hvs::Scenario &s, bool predictions) { return splitCommas(hvs::csvHeader(s, predictions)); },
          py::arg("predictions") = false,
          "The names of the per-iteration columns (hvs-servo's CSV header, hvs::csvHeader()); with predictions\n"
          "(Reach and PBVS) the last two are pred_t_mm and pred_r_deg.");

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
          "converged, local-minimum, wrong-pose, diverged, max-iterations, lost-tracking or dwell-limit")
      .def_readonly("reason", &hvs::RunSummary::reason, "one line: why diverged / stopped (empty if max-iterations)")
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
