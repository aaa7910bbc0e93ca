// halleyvs.ReachTask, ReachParams (reach_task.h): Reach in a user's own loop, measurements as arrays.
#include <optional>
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/reach_task.h>
#include <halleyvs/taught_goal.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {

namespace {

/// The optional arguments of a frame: the visibility and the measured pose.
struct FrameArgs {
  std::optional<std::vector<bool>> visible;
  std::optional<vpHomogeneousMatrix> fMc;
};

/// An (N,) bool array (a list of bools too) as the visibility flags; their number is the task's to check.
std::vector<bool> toVisible(const py::object &obj)
{
  const py::array a = py::array::ensure(obj);
  std::string got;
  if (!a) {
    got = "a " + std::string(py::str(obj.get_type().attr("__name__")));
  } else if (a.ndim() != 1 || a.dtype().kind() != 'b') {
    got = "shape (";
    for (py::ssize_t k = 0; k < a.ndim(); ++k)
      got += (k ? ", " : "") + std::to_string(a.shape(k));
    got += a.ndim() == 1 ? ",)" : ")";
    got += " of dtype " + std::string(py::str(a.dtype()));
  }
  if (!got.empty())
    throw hvs::Exception("visible: expected an (N,) bool array, got " + got);
  const auto b = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<bool> v(static_cast<std::size_t>(b.shape(0)));
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = b.at(static_cast<py::ssize_t>(i));
  return v;
}

/// (cogs, second, fMc, visible=): the second positional argument is fMc when (4, 4) (the call before partial frames),
/// else the visibility (the C++ order: cogs, visible, fMc).
FrameArgs frameArgs(const py::object &second, const py::object &fMc, const py::object &visible)
{
  FrameArgs a;
  py::object vis = visible, pose = fMc;
  if (!second.is_none()) {
    const py::array s = py::array::ensure(second);
    const bool is_pose = s && s.ndim() == 2;
    if (is_pose && pose.is_none())
      pose = second;
    else if (!is_pose && vis.is_none())
      vis = second;
    else
      throw hvs::Exception("compute_control_law: visible and fMc each given twice (positionally and by keyword)");
  }
  if (!vis.is_none())
    a.visible = toVisible(vis);
  if (!pose.is_none())
    a.fMc = toPose(pose.cast<Array>(), "fMc");
  return a;
}

} // namespace

void bindReachTask(py::module_ &m)
{
  py::class_<hvs::ReachParams>(m, "ReachParams",
                               "The gains, caps and filter noises of ReachTask (and of the simulation's Reach).")
      .def(py::init<>())
      .def_readwrite("lambda_", &hvs::ReachParams::lambda, "gain of each pose-based stage (1/s), > 0")
      .def_readwrite("plan_waypoint", &hvs::ReachParams::plan_waypoint,
                     "True (the default): the waypoint that minimises the predicted time to the goal under the\n"
                     "image's and the workspace's constraints (ReachTask.waypoint_plan); False: the user's\n"
                     "waypoint_fraction and waypoint_depth (also used when no candidate is feasible)")
      .def_readwrite("waypoint_fraction", &hvs::ReachParams::waypoint_fraction,
                     "with plan_waypoint False: 1, the optical centre over the circumcentre; 0 with depth 0: none")
      .def_readwrite("waypoint_depth", &hvs::ReachParams::waypoint_depth,
                     "with plan_waypoint False: distance of the waypoint's optical centre to the target plane (m);\n"
                     "0: the goal's")
      .def_readwrite("image_margin_px", &hvs::ReachParams::image_margin_px,
                     "planning: every dot's image this far inside the image (px), >= 0")
      .def_readwrite("max_dot_px", &hvs::ReachParams::max_dot_px,
                     "planning: the largest image of a dot across (px), > 0, for a target of discs")
      .def_readwrite("workspace_min", &hvs::ReachParams::workspace_min,
                     "planning: lower corner (3, m) of the box of the waypoint's optical centre, object frame")
      .def_readwrite("workspace_max", &hvs::ReachParams::workspace_max,
                     "planning: upper corner (3, m) of the box of the waypoint's optical centre, object frame")
      .def_property("rest_frames", fieldGetter(&hvs::ReachParams::rest_frames),
                    unsignedSetter(&hvs::ReachParams::rest_frames, "ReachParams.rest_frames"),
                    "frames at rest at the start (>= 1): the filter starts from their mean")
      .def_readwrite("arrive_mm", &hvs::ReachParams::arrive_mm,
                     "the waypoint is reached when the estimate is within this (mm, and deg / 10), > 0")
      .def_readwrite("tolerance_mm", &hvs::ReachParams::tolerance_mm, "the goal's translation tolerance (mm), > 0")
      .def_readwrite("tolerance_deg", &hvs::ReachParams::tolerance_deg, "the goal's rotation tolerance (deg), > 0")
      .def_readwrite("sigmas", &hvs::ReachParams::sigmas,
                     "the margin: sigmas times the predicted sigma within the tolerance, > 0")
      .def_property("dwell_min", fieldGetter(&hvs::ReachParams::dwell_min),
                    unsignedSetter(&hvs::ReachParams::dwell_min, "ReachParams.dwell_min"),
                    "frames at the waypoint at least, once reached")
      .def_property("dwell_max", fieldGetter(&hvs::ReachParams::dwell_max),
                    unsignedSetter(&hvs::ReachParams::dwell_max, "ReachParams.dwell_max"),
                    "frames at the waypoint at most, >= dwell_min")
      .def_property("goal_frames", fieldGetter(&hvs::ReachParams::goal_frames),
                    unsignedSetter(&hvs::ReachParams::goal_frames, "ReachParams.goal_frames"),
                    "frames at the goal the prediction counts on (>= 1), for the directions the goal's image sees")
      .def_property("hold", fieldGetter(&hvs::ReachParams::hold),
                    unsignedSetter(&hvs::ReachParams::hold, "ReachParams.hold"),
                    "frames in a row the final stage's rule must hold (>= 1)")
      .def_readwrite("odometry_error", &hvs::ReachParams::odometry_error,
                     "the robot's odometry error the prediction assumes: 1 sigma of a constant relative error of\n"
                     "each component of the commanded motion, >= 0")
      .def_readwrite("encoder_error", &hvs::ReachParams::encoder_error,
                     "the error of the robot's measured motion (with fMc): 1 sigma of a constant relative error of\n"
                     "each component of the measured increments, in [0, 0.5] (default 0.0005)")
      .def_readwrite("focal_sigma", &hvs::ReachParams::focal_sigma,
                     "1 sigma of the relative error of the focal length the task is told, in [0, 0.5] (default 0.01):\n"
                     "estimated online with fMc, else added to every prediction at the goal; 0: known exactly")
      .def_readwrite("time_offset_sigma", &hvs::ReachParams::time_offset_sigma,
                     "1 sigma of the encoders' delay after a frame's exposure (s), in [0, 1] (default 0.04):\n"
                     "estimated online with fMc; 0: the pose is stamped with the exposure")
      .def_readwrite("time_jitter", &hvs::ReachParams::time_jitter,
                     "the std of the measured pose's reading time against the frame's exposure, new every frame (s),\n"
                     "in [0, 1] (default 0.002): each frame's image weighed by how fast it moves")
      .def_readwrite("dynamics_error", &hvs::ReachParams::dynamics_error,
                     "the declared time constant's relative error, in [0, 1) (default 0.2): the filter's process\n"
                     "noise covers it and a lag applied once per frame")
      .def_property("teach_frames", fieldGetter(&hvs::ReachParams::teach_frames),
                    unsignedSetter(&hvs::ReachParams::teach_frames, "ReachParams.teach_frames"),
                    "teaching: frames at rest at the goal for s* (>= rest_frames)")
      .def_readwrite("teach_margin", &hvs::ReachParams::teach_margin,
                     "teaching: sigmas times the learnt goal's sigma within this part of the tolerance, in (0, 1]")
      .def_property("latency_frames", fieldGetter(&hvs::ReachParams::latency_frames),
                    unsignedSetter(&hvs::ReachParams::latency_frames, "ReachParams.latency_frames"),
                    "the robot's declared latency: a command is executed this many frames after it was computed\n"
                    "(used without fMc; <= 1000)")
      .def_readwrite("time_constant", &hvs::ReachParams::time_constant,
                     "the robot's declared first-order lag of the executed twist (s), finite and >= 0")
      .def_property("consistency_window", fieldGetter(&hvs::ReachParams::consistency_window),
                    unsignedSetter(&hvs::ReachParams::consistency_window, "ReachParams.consistency_window"),
                    "frames of the innovation monitor's window (>= 1)")
      .def_readwrite("consistency_z", &hvs::ReachParams::consistency_z,
                     "the innovation monitor's bound in standard normal deviates (> 0)")
      .def_readwrite("estimate_scale", &hvs::ReachParams::estimate_scale,
                     "the filter estimates the odometry's scale errors in its state (default False: their variance\n"
                     "is added per trip)")
      .def_readwrite("max_speed", &hvs::ReachParams::max_speed, "largest translation speed commanded (m/s), > 0")
      .def_readwrite("max_rot_deg", &hvs::ReachParams::max_rot_deg, "largest rotation speed commanded (deg/s), > 0")
      .def_readwrite("process_noise_t", &hvs::ReachParams::process_noise_t,
                     "the filter's translation random walk per step (m), >= 0")
      .def_readwrite("process_noise_r", &hvs::ReachParams::process_noise_r,
                     "the filter's rotation random walk per step (rad), >= 0")
      .def_readwrite("process_noise_rel", &hvs::ReachParams::process_noise_rel,
                     "the filter's execution error per step, relative to the commanded motion, >= 0");

  py::class_<hvs::ReachTask>(
      m, "ReachTask",
      R"doc(Reach in a user's own loop (hvs::ReachTask): it reaches a goal where the image cannot see one
twist at first order (the paper's singular goal) by making the pose observable first. Configure it
once (set_target, set_camera_parameters, set_image_noise, set_sampling_time, set_desired_pose), then
call compute_control_law(cogs) once per frame and send the twist to the robot.

Stages: rest (frames at rest, the filter starts from their mean), to-waypoint (a pose where the
image sees every direction), dwell (until the covariance predicts the goal within the tolerance),
to-goal, reached (held within the tolerance, confirmed at 3 sigma). When what the task is told cannot
confirm the tolerance (can_confirm False, confirm_note why) it still goes to its best estimate of the
goal and ends 'arrived', promising achieved_bound, never 'reached'. Each stage is pose-based, v = lambda log(cMo_est cgMo^-1),
scaled within the task's speed caps. It reads the target model, the camera, the image noise, the
sampling time, the goal, the measured points and its own commanded twists; never the true pose.
The setters raise once the run is under way, until reset(). Bad input raises ValueError naming it.)doc")
      .def(py::init<>(), "With the default ReachParams, noise 0.1 px and sampling time 0.04 s.")
      .def(py::init<const hvs::ReachParams &>(), py::arg("params"), "With `params` (validated as set_params()).")
      .def("set_params", &hvs::ReachTask::setParams, py::arg("params"),
           "Precondition: lambda_, max_speed, max_rot_deg, arrive_mm, tolerance_mm, tolerance_deg, sigmas finite and\n"
           "> 0; rest_frames, goal_frames, hold >= 1; dwell_max >= dwell_min; waypoint_fraction finite; "
           "waypoint_depth,\n"
           "odometry_error and the process noises finite and >= 0.")
      .def_property_readonly("params", &hvs::ReachTask::getParams, "The parameters in use.")
      .def(
          "set_target",
          [](hvs::ReachTask &self, const Array &points, const std::optional<std::vector<double>> &radii) {
            // The library's refusal, before a million vpPoints are made (seconds): the filter's bound.
            if (points.ndim() == 2 && static_cast<std::size_t>(points.shape(0)) > hvs::kMaxPoseTargetPoints)
              throw hvs::Exception(vpException::dimensionError,
                                   "hvs::ReachTask::setTarget: at most " + std::to_string(hvs::kMaxPoseTargetPoints) +
                                       " points (the work of one frame), got " + std::to_string(points.shape(0)));
            std::vector<vpPoint> pts;
            for (const auto &r : toRows3(points, "points"))
              pts.emplace_back(r[0], r[1], r[2]);
            if (radii)
              self.setTarget(pts, *radii);
            else
              self.setTarget(pts);
          },
          py::arg("points"), py::arg("radii") = py::none(),
          "The target model: an (N, 3) array of its points in the object frame (m), in the order of the measurements.\n"
          "radii: the radius (m) of each point's disc (a dot, in the plane of the first three points); the filter\n"
          "then measures the centroid of each disc's image, not the projection of its centre. Precondition: at least\n"
          "3 and at most 1000 finite points (the work of one frame), no two coincident, the first three not "
          "collinear;\n"
          "one radius per point, finite, >= 0.")
      .def("set_image_size", &hvs::ReachTask::setImageSize, py::arg("width"), py::arg("height"),
           "The image size (px, each >= 1), for the planner's constraints. Default: 2 u0 x 2 v0.")
      .def_property_readonly(
          "waypoint_plan",
          [](const hvs::ReachTask &self) {
            const hvs::WaypointPlan w = self.getWaypointPlan();
            py::dict d;
            d["feasible"] = w.feasible;
            d["cwMo"] = fromPose(w.cwMo);
            d["fraction"] = w.fraction;
            d["depth"] = w.depth;
            d["time_s"] = w.time_s;
            d["trip_s"] = w.trip_s;
            d["dwell_frames"] = w.dwell_frames;
            d["peak_image_error_px"] = w.peak_image_error_px;
            d["largest_dot_px"] = w.largest_dot_px;
            d["candidates"] = w.candidates;
            d["feasible_count"] = w.feasible_count;
            return d;
          },
          "The planner's answer for the goal (a dict: feasible, cwMo (4, 4), fraction, depth (m), time_s, trip_s,\n"
          "dwell_frames, peak_image_error_px, largest_dot_px, candidates, feasible_count). Precondition: target,\n"
          "camera and goal set.")
      .def(
          "set_camera_parameters",
          [](hvs::ReachTask &self, double px, double py, double u0, double v0) {
            // ViSP's constructor throws its own vpException ("Camera parameter px = 0", a RuntimeError) when |px| or
            // |py| < 1e-6: the same broken contract as a negative px, which ReachTask names (a ValueError).
            if (!(std::fabs(px) >= 1e-6 && std::fabs(py) >= 1e-6))
              throw hvs::Exception("hvs::ReachTask::setCameraParameters: px and py must be finite and > 0 (at least "
                                   "1e-6, vpCameraParameters), u0 and v0 finite, got px " +
                                   hvs::formatNumber(px) + ", py " + hvs::formatNumber(py) + ", u0 " +
                                   hvs::formatNumber(u0) + ", v0 " + hvs::formatNumber(v0));
            self.setCameraParameters(vpCameraParameters(px, py, u0, v0));
          },
          py::arg("px"), py::arg("py"), py::arg("u0"), py::arg("v0"),
          "The camera's intrinsics without distortion (px, py, u0, v0 in pixels): u = u0 + px x, v = v0 + py y.")
      .def("set_image_noise", &hvs::ReachTask::setImageNoise, py::arg("sigma_px"),
           "The standard deviation of a measured centroid, each coordinate (px), finite and > 0. Default 0.1 px.")
      .def("set_sampling_time", &hvs::ReachTask::setSamplingTime, py::arg("dt"),
           "The time between two calls of compute_control_law() (s), finite and > 0. Default 0.04 s.")
      .def(
          "set_desired_pose",
          [](hvs::ReachTask &self, const Array &cdMo) { self.setDesiredPose(toPose(cdMo, "cdMo")); }, py::arg("cdMo"),
          "The goal cMo (cdMo, (4, 4)); every target point in front of the camera there.")
      .def(
          "set_velocity_limits",
          [](hvs::ReachTask &self, const Array &v_max) { self.setVelocityLimits(toColVector(v_max, "v_max", 6)); },
          py::arg("v_max"),
          "Optional: the robot's velocity limits ((6,), m/s and rad/s, each > 0), if it scales a faster twist down as\n"
          "vpRobot::saturateVelocities does; the filter then predicts with the twist the robot will execute. The\n"
          "returned twist is not saturated by them.")
      .def("reset", &hvs::ReachTask::reset,
           "Forgets the run (stage, frames, filter) and keeps the settings: the next frame starts at rest.")
      .def(
          "compute_control_law",
          [](hvs::ReachTask &self, const Array &cogs, const py::object &second, const py::object &fMc,
             const py::object &visible) {
            const FrameArgs a = frameArgs(second, fMc, visible);
            std::vector<vpImagePoint> pts;
            // A hidden dot's centroid is never read (it may be NaN): toXY checks only the shape.
            for (const auto &uv : toXY(cogs, "cogs")) {
              vpImagePoint p;
              p.set_uv(uv[0], uv[1]);
              pts.push_back(p);
            }
            if (a.visible && a.fMc)
              return fromColVector(self.computeControlLaw(pts, *a.visible, *a.fMc));
            if (a.visible)
              return fromColVector(self.computeControlLaw(pts, *a.visible));
            if (a.fMc)
              return fromColVector(self.computeControlLaw(pts, *a.fMc));
            return fromColVector(self.computeControlLaw(pts));
          },
          py::arg("cogs"), py::arg("visible_or_fMc") = py::none(), py::arg("fMc") = py::none(), py::kw_only(),
          py::arg("visible") = py::none(),
          "compute_control_law(cogs, visible=None, fMc=None): the twist of this frame ((6,), camera frame, m/s and\n"
          "rad/s) from the measured centroids, an (N, 2) array of (u, v) pixels in the order of the target's points\n"
          "(vpDot2::getCog()'s get_u(), get_v()).\n"
          "visible: an (N,) bool array, which dots this frame measured (DotTracker.visible); the filter corrects\n"
          "with those only and predicts the rest, a hidden dot's centroid is never read (NaN is fine); with none\n"
          "the task holds still (visibility['holding']). None: every dot.\n"
          "fMc: the robot's measured camera pose at this frame's exposure, (4, 4), in any fixed frame (the robot's\n"
          "base: get_position() times the hand-eye eMc); the filter then predicts with the measured increments.\n"
          "Once a run has given fMc, every later frame must give it.\n"
          "As in C++: compute_control_law(cogs, visible, fMc), or (cogs, visible), or (cogs, fMc): a (4, 4) second\n"
          "argument is fMc, an (N,) one the visibility; or by keyword.\n"
          "Precondition: the target, the camera and the goal are set; one finite centroid per visible target point.")
      .def(
          "compute_control_law_normalized",
          [](hvs::ReachTask &self, const Array &xy, const py::object &second, const py::object &fMc,
             const py::object &visible) {
            const FrameArgs a = frameArgs(second, fMc, visible);
            std::vector<vpFeaturePoint> pts;
            for (const auto &p : toXY(xy, "xy")) {
              pts.emplace_back();
              pts.back().set_x(p[0]);
              pts.back().set_y(p[1]);
            }
            if (a.visible && a.fMc)
              return fromColVector(self.computeControlLaw(pts, *a.visible, *a.fMc));
            if (a.visible)
              return fromColVector(self.computeControlLaw(pts, *a.visible));
            if (a.fMc)
              return fromColVector(self.computeControlLaw(pts, *a.fMc));
            return fromColVector(self.computeControlLaw(pts));
          },
          py::arg("xy"), py::arg("visible_or_fMc") = py::none(), py::arg("fMc") = py::none(), py::kw_only(),
          py::arg("visible") = py::none(),
          "compute_control_law() from the points in normalized coordinates, an (N, 2) array of (x, y) (x = X/Z),\n"
          "with the visibility and the robot's measured pose fMc as there.")
      .def_property_readonly(
          "visibility",
          [](const hvs::ReachTask &self) {
            const hvs::ReachVisibility &v = self.getVisibility();
            py::dict d;
            d["visible"] = v.visible;
            d["holding"] = v.holding;
            d["blind_frames"] = v.blind_frames;
            d["partial_frames"] = v.partial_frames;
            d["blind_total"] = v.blind_total;
            return d;
          },
          "What the task saw of the target after the last frame: a dict of visible (dots measured), holding (no dot\n"
          "seen: the filter only predicted and the twist is zero), blind_frames (in a row), partial_frames and\n"
          "blind_total (over the run).")
      .def_property_readonly(
          "calibration",
          [](const hvs::ReachTask &self) {
            const hvs::ReachCalibration c = self.getCalibration();
            py::dict d;
            d["focal_estimated"] = c.focal_estimated;
            d["focal_scale"] = c.focal_scale;
            d["focal_scale_sigma"] = c.focal_scale_sigma;
            d["offset_estimated"] = c.offset_estimated;
            d["time_offset"] = c.time_offset;
            d["time_offset_sigma"] = c.time_offset_sigma;
            return d;
          },
          "The camera's focal scale and the encoders' time offset as the filter knows them after the last frame: a\n"
          "dict of focal_estimated, focal_scale (the camera's focal length over the told one), focal_scale_sigma,\n"
          "offset_estimated, time_offset (s, how long after its exposure a frame's pose was read) and\n"
          "time_offset_sigma.")
      .def_property_readonly("uses_measured_pose", &hvs::ReachTask::usesMeasuredPose,
                             "Whether this run has been given the robot's measured pose fMc.")
      .def_property_readonly(
          "consistency",
          [](const hvs::ReachTask &self) {
            const hvs::MotionConsistency &c = self.getConsistency();
            py::dict d;
            d["consistent"] = c.consistent;
            d["window_nis"] = c.window_nis;
            d["bound"] = c.bound;
            d["frames"] = c.frames;
            d["worst_ratio"] = c.worst_ratio;
            d["dof"] = c.dof;
            d["flagged_at"] = c.flagged_at;
            return d;
          },
          "The innovation monitor after the last frame: a dict of consistent (False once a window's NIS exceeded\n"
          "its bound, for the rest of the run), window_nis, bound, dof (the window's degrees of freedom: the rows\n"
          "its frames used), frames, worst_ratio and flagged_at (the frame that first exceeded it, 0 if none). Where "
          "it is False the task does not report 'reached': 'unconfirmed'.")
      .def_property_readonly(
          "stage", [](const hvs::ReachTask &self) { return hvs::toString(self.getStage()); },
          "The stage after the last frame: 'rest', 'to-waypoint', 'dwell', 'to-goal', 'reached', 'dwell-limit'\n"
          "(a teaching's), 'taught', 'unconfirmed' or 'arrived' (the goal as estimated, not confirmed).")
      .def_property_readonly("stage_text", &hvs::ReachTask::getStageText,
                             "The stage and, once the tolerance cannot be confirmed, why and the bound it promises.")
      .def_property_readonly("can_confirm", &hvs::ReachTask::canConfirm,
                             "Whether the task can still confirm the tolerance at `sigmas` sigma with what it is\n"
                             "told; False from the frame that showed it cannot (the run then ends 'arrived').")
      .def_property_readonly("confirm_note", &hvs::ReachTask::getConfirmNote,
                             "Why the tolerance cannot be confirmed (empty while can_confirm).")
      .def_property_readonly(
          "achieved_bound",
          [](const hvs::ReachTask &self) {
            const hvs::PoseSigma s = self.getAchievedBound();
            return py::make_tuple(s.t_mm, s.r_deg);
          },
          "What the task can promise of its error at the goal, (t_mm, r_deg) at `sigmas` sigma: sigmas times\n"
          "predicted_error. Raises as pose_estimate.")
      .def(
          "teach_desired_pose",
          [](hvs::ReachTask &self, const Array &rough) { self.teachDesiredPose(toPose(rough, "rough")); },
          py::arg("rough"),
          "Teach the goal by showing: the camera stands at the goal now, and the frames that follow learn it (rest,\n"
          "waypoint, dwell, back; stage 'taught' when done). `rough` ((4, 4)): where the goal roughly is, the prior\n"
          "that picks among the image's P3P roots. Then taught_goal, and reset() to go to it.")
      .def(
          "set_taught_goal",
          [](hvs::ReachTask &self, const Array &cdMo, const Array &covariance) {
            hvs::TaughtGoal g;
            g.cdMo = toPose(cdMo, "cdMo");
            g.covariance = toMatrix(covariance, "covariance", 6, 6);
            self.setDesiredPose(g);
          },
          py::arg("cdMo"), py::arg("covariance"),
          "A goal known to its covariance (cdMo (4, 4), covariance (6, 6)), as load_taught_goal() returns it: the\n"
          "covariance counts in the dwell's prediction and in the final rule.")
      .def_property_readonly("is_teaching", &hvs::ReachTask::isTeaching,
                             "Whether the run is a teaching (teach_desired_pose(), until reset() after 'taught').")
      .def_property_readonly(
          "taught_goal",
          [](const hvs::ReachTask &self) {
            const hvs::TaughtGoal g = self.getTaughtGoal();
            return py::make_tuple(fromPose(g.cdMo), fromMatrix(g.covariance), g.frames);
          },
          "The learnt goal (cdMo (4, 4), covariance (6, 6), frames of s*). Raises before the stage 'taught'.")
      .def_property_readonly(
          "desired_pose_covariance",
          [](const hvs::ReachTask &self) { return fromMatrix(self.getDesiredPoseCovariance()); },
          "The (6, 6) covariance of the goal's error twist: zero for a goal given exactly.")
      .def_property_readonly(
          "predicted_error",
          [](const hvs::ReachTask &self) {
            const hvs::PoseSigma s = self.getPredictedError();
            return py::make_tuple(s.t_mm, s.r_deg);
          },
          "The predicted 1 sigma of the error at the goal, (t_mm, r_deg): until to-goal, of the covariance carried\n"
          "to the goal (the dwell's rule); from to-goal on, of the filter's own. Raises as pose_estimate.")
      .def_property_readonly("dwell_frames", &hvs::ReachTask::getDwellFrames,
                             "Frames dwelt at the waypoint so far, each counted by the share of the dots it saw\n"
                             "(a full frame 1, a frame without any dot 0), rounded down.")
      .def_property_readonly("frames", &hvs::ReachTask::getFrames, "Frames processed since the start (or reset()).")
      .def_property_readonly("has_pose_estimate", &hvs::ReachTask::hasPoseEstimate,
                             "Whether the filter has started (after the rest frames).")
      .def_property_readonly(
          "pose_estimate", [](const hvs::ReachTask &self) { return fromPose(self.getPoseEstimate()); },
          "The filter's estimate of cMo after the last frame, (4, 4). Raises ValueError before has_pose_estimate.")
      .def_property_readonly(
          "pose_covariance", [](const hvs::ReachTask &self) { return fromMatrix(self.getPoseCovariance()); },
          "The (6, 6) covariance of the filter's error twist (m^2, m rad, rad^2). Raises as pose_estimate.")
      .def_property_readonly(
          "depths", [](const hvs::ReachTask &self) { return fromVector(self.getDepths()); },
          "The estimated depth Z of each target point (m). Raises as pose_estimate.")
      .def_property_readonly(
          "waypoint", [](const hvs::ReachTask &self) { return fromPose(self.getWaypoint()); },
          "The waypoint cMo, (4, 4) (the goal when waypoint_fraction and waypoint_depth are 0).")
      .def_property_readonly(
          "desired_pose", [](const hvs::ReachTask &self) { return fromPose(self.getDesiredPose()); },
          "The goal cdMo given to set_desired_pose(), or learnt by the teaching, (4, 4).");

  m.def(
      "save_taught_goal",
      [](const std::string &path, const Array &cdMo, const Array &covariance, const py::int_ &frames_arg) {
        // The file holds it as an int (cv::FileStorage): at most 2^31 - 1, so that load_taught_goal() reads it back.
        const auto frames = static_cast<unsigned int>(unsignedArg(frames_arg, "frames", 31));
        hvs::TaughtGoal g;
        g.cdMo = toPose(cdMo, "cdMo");
        g.covariance = toMatrix(covariance, "covariance", 6, 6);
        g.frames = frames;
        const py::gil_scoped_release unlocked; // a FIFO's reader may be a Python thread
        hvs::saveTaughtGoal(path, g);
      },
      py::arg("path"), py::arg("cdMo"), py::arg("covariance"), py::arg("frames"),
      "Writes a taught goal to `path` (hvs::saveTaughtGoal(): a small JSON file; a file or a link's target is "
      "replaced\n"
      "only once complete, a device or a FIFO is written directly). frames: an integer in [0, 2^31).");
  m.def(
      "load_taught_goal",
      [](const std::string &path) {
        hvs::TaughtGoal g;
        {
          const py::gil_scoped_release unlocked; // a FIFO's writer may be a Python thread
          g = hvs::loadTaughtGoal(path);
        }
        return py::make_tuple(fromPose(g.cdMo), fromMatrix(g.covariance), g.frames);
      },
      py::arg("path"),
      "Reads a taught goal: (cdMo (4, 4), covariance (6, 6), frames). Raises ValueError naming the path and the key.");
}

} // namespace hvs_py
