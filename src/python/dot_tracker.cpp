// halleyvs.DotTracker, DotTrackerParams (dot_tracker.h): the dots of a planar target tracked on uint8 frames.
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include <halleyvs/dot_tracker.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {
namespace {

using Frame = py::array_t<unsigned char, py::array::c_style | py::array::forcecast>;

// An (H, W) uint8 array as a vpImage (a copy); ValueError naming `name` otherwise.
vpImage<unsigned char> toImage(const py::array &a, const std::string &name)
{
  if (!py::isinstance<py::array_t<unsigned char>>(a) || a.ndim() != 2 || a.shape(0) < 1 || a.shape(1) < 1) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d)
      shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw py::value_error(name + ": expected an (H, W) uint8 array, got " + std::string(py::str(a.dtype())) +
                          " of shape " + shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  const Frame f = Frame::ensure(a);
  vpImage<unsigned char> I(static_cast<unsigned int>(f.shape(0)), static_cast<unsigned int>(f.shape(1)));
  std::copy(f.data(), f.data() + f.size(), I.bitmap);
  return I;
}

py::array_t<double> fromPoints(const std::vector<vpImagePoint> &p)
{
  py::array_t<double> out({static_cast<py::ssize_t>(p.size()), static_cast<py::ssize_t>(2)});
  auto r = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < p.size(); ++i) {
    r(static_cast<py::ssize_t>(i), 0) = p[i].get_u();
    r(static_cast<py::ssize_t>(i), 1) = p[i].get_v();
  }
  return out;
}

} // namespace

void bindDotTracker(py::module_ &m)
{
  using P = hvs::DotTrackerParams;
  py::class_<P>(m, "DotTrackerParams", "The options of DotTracker (the C++ DotTrackerParams; units in each doc).")
      .def(py::init<>())
      .def_readwrite("learn_gray_levels", &P::learn_gray_levels,
                     "True: each dot's gray levels learnt at init_tracking as vpDot2 learns them, then held")
      .def_readwrite("gray_level_min", &P::gray_level_min, "with learn_gray_levels False: least gray level (0..255)")
      .def_readwrite("gray_level_max", &P::gray_level_max, "with learn_gray_levels False: largest gray level")
      .def_readwrite("gray_level_precision", &P::gray_level_precision, "vpDot2's, to learn the levels, (0, 1]")
      .def_readwrite("size_precision", &P::size_precision, "vpDot2's size test, [0, 1]; 0: none")
      .def_readwrite("ellipsoid_shape_precision", &P::ellipsoid_shape_precision, "vpDot2's ellipse test; 0: none")
      .def_readwrite("search_grid_precision", &P::search_grid_precision, "the re-detection's grid, [0.05, 1]")
      .def_readwrite("search_widths", &P::search_widths, "a re-detection's window: at least this many dot sizes")
      .def_readwrite("gate_sigmas", &P::gate_sigmas, "the gate: half the dot's size + gate_sigmas RMS errors...")
      .def_readwrite("gate_floor_px", &P::gate_floor_px, "...+ gate_floor_px (px)")
      .def_readwrite("sigma_start_px", &P::sigma_start_px, "RMS prediction error assumed at first (px), > 0")
      .def_readwrite("sigma_forget", &P::sigma_forget, "weight of the newest squared error in its mean, (0, 1]")
      .def_readwrite("rigid", &P::rigid, "the dots are points of one rigid planar target")
      .def_readwrite("rigidity_tolerance_px", &P::rigidity_tolerance_px,
                     "farthest a dot may be from where the others' motion puts it (px), > 0...")
      .def_readwrite("rigidity_motion_fraction", &P::rigidity_motion_fraction,
                     "...+ this fraction of the dots' mean displacement since the last frame")
      .def_readwrite("gray_level_centroid", &P::gray_level_centroid,
                     "True: each centroid the fitted edge's centre, else the first moment of the gray levels above the "
                     "background (centroid_edge_fit); False: vpDot2's")
      .def_readwrite("centroid_margin_px", &P::centroid_margin_px,
                     "the gray-level centroid's window: the dot's binarised blob grown by this (px), >= 2")
      .def_readwrite("centroid_max_shift_px", &P::centroid_max_shift_px,
                     "the guard: farthest the gray-level centroid may be from vpDot2's (px), > 0")
      .def_readwrite("centroid_edge_fit", &P::centroid_edge_fit,
                     "with gray_level_centroid: first the centre of the ellipse fitted to the dot's edge (one the "
                     "light and a room beyond its surround cannot move); False: the first moment alone")
      .def_readwrite("lost_frames", &P::lost_frames,
                     "a dot hidden for more than this many frames in a row is lost (track raises); 0: at once");

  py::class_<hvs::DotTracker>(m, "DotTracker",
                              "The N dots of one rigid planar target tracked by vpDot2 (dot_tracker.h): "
                              "init_tracking(image, seeds), then track(image) per frame. A dot it cannot measure "
                              "is hidden (visible False, its centroid the prediction); one hidden for more than "
                              "lost_frames frames raises ValueError naming the dot, how long and why; the tracker "
                              "keeps its last state.")
      .def(py::init<const P &>(), py::arg("params") = P())
      .def(
          "init_tracking",
          [](hvs::DotTracker &t, const py::array &image, const Array &seeds) {
            const vpImage<unsigned char> I = toImage(image, "image");
            std::vector<vpImagePoint> s;
            for (const auto &uv : toXY(seeds, "seeds"))
              s.emplace_back(uv[1], uv[0]);
            t.initTracking(I, s);
          },
          py::arg("image"), py::arg("seeds"),
          "Starts one dot per seed: image an (H, W) uint8 array, seeds an (N, 2) array of (u, v) pixels, a pixel\n"
          "inside each dot in the order of the target's points.")
      .def(
          "track",
          [](hvs::DotTracker &t, const py::array &image) { return fromPoints(t.track(toImage(image, "image"))); },
          py::arg("image"), "The centroids in the next frame (an (H, W) uint8 array): an (N, 2) array of (u, v) px.")
      .def_property_readonly(
          "cogs", [](const hvs::DotTracker &t) { return fromPoints(t.getCogs()); }, "the last centroids, (N, 2) (u, v)")
      .def_property_readonly("recoveries", &hvs::DotTracker::getRecoveries, "dots re-detected since init_tracking")
      .def_property_readonly(
          "visible",
          [](const hvs::DotTracker &t) {
            const std::vector<bool> &v = t.getVisible();
            py::array_t<bool> out(static_cast<py::ssize_t>(v.size()));
            for (std::size_t i = 0; i < v.size(); ++i)
              out.mutable_at(static_cast<py::ssize_t>(i)) = v[i];
            return out;
          },
          "which dots the last frame measured, an (N,) bool array (a hidden one's centroid is its prediction)")
      .def_property_readonly(
          "status",
          [](const hvs::DotTracker &t) {
            py::list out;
            for (const hvs::DotStatus &s : t.getStatus()) {
              py::dict d;
              d["visible"] = s.visible;
              d["hidden_frames"] = s.hidden_frames;
              d["redetected"] = s.redetected;
              d["centroid_fallback"] = s.centroid_fallback;
              d["fallback_reason"] = s.fallback_reason;
              d["edge_fitted"] = s.edge_fitted;
              out.append(d);
            }
            return out;
          },
          "what the tracker did with each dot in the last frame: a list of dicts (visible, hidden_frames, redetected, "
          "centroid_fallback, fallback_reason, edge_fitted)")
      .def_property_readonly("fallbacks", &hvs::DotTracker::getFallbacks,
                             "centroids for which the guard kept vpDot2's, since init_tracking");
}

} // namespace hvs_py
