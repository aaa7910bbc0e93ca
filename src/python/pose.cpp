// halleyvs.ThreePointPoseEstimator (pose_estimator.h) and information_bound (information_bound.h).
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include <visp3/core/vpPoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/information_bound.h>
#include <halleyvs/pose_estimator.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {

namespace {

std::vector<vpPoint> toPoints(const Array &target)
{
  std::vector<vpPoint> pts;
  for (const auto &r : toRows3(target, "target"))
    pts.emplace_back(r[0], r[1], r[2]);
  return pts;
}

// (N, 2) or (F, N, 2): one frame, or F frames at rest.
std::vector<std::vector<std::array<double, 2>>> toFrames(const Array &xy, long n)
{
  if (xy.ndim() == 2)
    return {toXY(xy, "xy", n)};
  requireShape(xy.ndim() == 3 && xy.shape(0) >= 1 && xy.shape(1) == n && xy.shape(2) == 2, xy, "xy",
               "(N, 2) or (F, N, 2) with N = " + std::to_string(n));
  std::vector<std::vector<std::array<double, 2>>> frames(static_cast<std::size_t>(xy.shape(0)));
  const double *p = xy.data();
  for (auto &f : frames) {
    f.resize(static_cast<std::size_t>(n));
    for (auto &q : f) {
      q = {p[0], p[1]};
      p += 2;
    }
  }
  return frames;
}

} // namespace

unsigned int framesArg(long long frames)
{
  if (frames < 1 || frames > 0xffffffffLL)
    throw py::value_error("frames: must be an integer in [1, 2^32), got " + std::to_string(frames));
  return static_cast<unsigned int>(frames);
}

void bindPose(py::module_ &m)
{
  py::class_<hvs::PoseEstimatorParams>(m, "PoseEstimatorParams",
                                       "Parameters of ThreePointPoseEstimator (the defaults are those measured in "
                                       "tests/pose_study.cpp).")
      .def(py::init<>())
      .def_readwrite("sigma_image", &hvs::PoseEstimatorParams::sigma_image,
                     "std of each measured normalized coordinate (dimensionless; px / focal in px)")
      .def_readwrite("process_noise_t", &hvs::PoseEstimatorParams::process_noise_t,
                     "std of the translation execution error per step, each axis (m)")
      .def_readwrite("process_noise_r", &hvs::PoseEstimatorParams::process_noise_r,
                     "std of the rotation execution error per step, each axis (rad)")
      .def_readwrite("process_noise_rel", &hvs::PoseEstimatorParams::process_noise_rel,
                     "execution error proportional to the commanded displacement (fraction)")
      .def_property("iterations", fieldGetter(&hvs::PoseEstimatorParams::iterations),
                    unsignedSetter(&hvs::PoseEstimatorParams::iterations, "PoseEstimatorParams.iterations"),
                    "Gauss-Newton iterations per update (1 = plain EKF), >= 1")
      .def_property("init_iterations", fieldGetter(&hvs::PoseEstimatorParams::init_iterations),
                    unsignedSetter(&hvs::PoseEstimatorParams::init_iterations, "PoseEstimatorParams.init_iterations"),
                    "Gauss-Newton iterations of the first-frame refinement, >= 1")
      .def_property("init_samples", fieldGetter(&hvs::PoseEstimatorParams::init_samples),
                    unsignedSetter(&hvs::PoseEstimatorParams::init_samples, "PoseEstimatorParams.init_samples"),
                    "Monte-Carlo re-solutions of the first frame for the initial covariance (0: information)")
      .def_readwrite("prior_sigma_t", &hvs::PoseEstimatorParams::prior_sigma_t,
                     "std of the prior pose given to initialize(), each axis (m)")
      .def_readwrite("prior_sigma_r", &hvs::PoseEstimatorParams::prior_sigma_r,
                     "std of the prior pose given to initialize(), each axis (rad)")
      .def_readwrite("consistency_gate", &hvs::PoseEstimatorParams::consistency_gate,
                     "a first-frame candidate is consistent when its RMS reprojection error <= gate * sigma_image")
      .def_property("seed", fieldGetter(&hvs::PoseEstimatorParams::seed),
                    unsignedSetter(&hvs::PoseEstimatorParams::seed, "PoseEstimatorParams.seed"),
                    "seed of the Monte-Carlo initial covariance");

  py::class_<hvs::ThreePointPoseEstimator>(
      m, "ThreePointPoseEstimator",
      R"doc(Iterated error-state Kalman filter of the pose cMo of a rigid target of N >= 3 points seen by an
eye-in-hand camera (one object per servo run); robust at the P3P danger cylinder, where the pose
re-solved from each frame alone random-walks along the unobservable direction.

predict with the applied twist: cMo- = exp(v dt)^-1 cMo; correct with the image (iterated
Gauss-Newton on the MAP cost). covariance() is that of the error twist e, cMo_true = exp(e)^-1 cMo_est.
Poses are (4, 4) homogeneous matrices; points (x, y) normalized coordinates.)doc")
      .def(py::init([](const Array &target, const hvs::PoseEstimatorParams &p) {
             // The library's refusal, before a million vpPoints are made (seconds).
             if (target.ndim() == 2 && static_cast<std::size_t>(target.shape(0)) > hvs::kMaxPoseTargetPoints)
               throw hvs::Exception(vpException::dimensionError,
                                    "hvs::ThreePointPoseEstimator::ThreePointPoseEstimator: at most " +
                                        std::to_string(hvs::kMaxPoseTargetPoints) +
                                        " target points (the work of one frame), got " +
                                        std::to_string(target.shape(0)));
             return hvs::ThreePointPoseEstimator(toPoints(target), p);
           }),
           py::arg("target"), py::arg("params") = hvs::PoseEstimatorParams{},
           "target: (N, 3) object-frame points (m), in measurement order; at least 3 and at most 1000 finite points, "
           "not all collinear.\nRaises ValueError naming the bad value otherwise.")
      .def(
          "initialize",
          [](hvs::ThreePointPoseEstimator &self, const Array &xy, const Array &cMo_prior) {
            const auto prior = toPose(cMo_prior, "cMo_prior");
            const long n = static_cast<long>(self.depths().size());
            auto frames = toFrames(xy, n);
            return fromPose(frames.size() == 1 && xy.ndim() == 2 ? self.initialize(frames.front(), prior)
                                                                 : self.initialize(frames, prior));
          },
          py::arg("xy"), py::arg("cMo_prior"),
          R"doc(First frame (xy of shape (N, 2)) or frames at rest (shape (F, N, 2), averaged and processed as one
frame of noise sigma_image / sqrt(F); 25 recommended). Candidates are the AP3P solutions of the first
three points and the refinement of cMo_prior, each refined on all points; among those consistent
with the image the one closest to cMo_prior wins. Returns the pose cMo, (4, 4).)doc")
      .def(
          "update",
          [](hvs::ThreePointPoseEstimator &self, const Array &v_applied, double dt, const Array &xy) {
            const long n = static_cast<long>(self.depths().size());
            return fromPose(self.update(toColVector(v_applied, "v_applied", 6), dt, toXY(xy, "xy", n)));
          },
          py::arg("v_applied"), py::arg("dt"), py::arg("xy"),
          "One servo step: v_applied the twist applied during dt (camera frame, m/s, rad/s, shape (6,)), dt > 0 (s),\n"
          "xy the new measurement (N, 2). Precondition: initialized. Returns the pose cMo, (4, 4).")
      .def_property_readonly(
          "cMo", [](const hvs::ThreePointPoseEstimator &self) { return fromPose(self.cMo()); },
          "Current estimate (object to camera), (4, 4).")
      .def_property_readonly(
          "covariance", [](const hvs::ThreePointPoseEstimator &self) { return fromMatrix(self.covariance()); },
          "(6, 6) covariance of the error twist (m, rad).")
      .def_property_readonly(
          "depths", [](const hvs::ThreePointPoseEstimator &self) { return fromVector(self.depths()); },
          "Estimated Z of each target point (m).")
      .def_property_readonly("initialized", &hvs::ThreePointPoseEstimator::initialized,
                             "True once initialize() succeeded.")
      .def_property_readonly(
          "last_update",
          [](const hvs::ThreePointPoseEstimator &self) {
            const auto &u = self.lastUpdate();
            py::dict d;
            d["nis"] = u.nis;
            d["residual_rms"] = u.residual_rms;
            d["iterations"] = u.iterations;
            d["rows"] = u.rows;
            return d;
          },
          "Diagnostics of the last update(): nis (normalized innovation squared, chi-square with `rows` dof),\n"
          "residual_rms (after the correction, normalized units), iterations (Gauss-Newton iterations done), rows\n"
          "(the measurement rows used: 2N).")
      .def_property_readonly(
          "init_info",
          [](const hvs::ThreePointPoseEstimator &self) {
            const auto &i = self.initInfo();
            py::dict d;
            d["p3p_solutions"] = i.p3p_solutions;
            d["candidates"] = i.candidates;
            d["consistent"] = i.consistent;
            d["from_prior"] = i.from_prior;
            d["residual_rms"] = i.residual_rms;
            d["prior_distance"] = i.prior_distance;
            return d;
          },
          "How initialize() chose the first pose: p3p_solutions, candidates, consistent, from_prior, residual_rms,\n"
          "prior_distance (m).");

  py::class_<hvs::InformationBound>(m, "InformationBound", "The Cramer-Rao bound of information_bound().")
      .def_property_readonly(
          "covariance", [](const hvs::InformationBound &b) { return fromMatrix(b.covariance); },
          "C (6, 6), error twist (v, w): m^2, m rad, rad^2.")
      .def_readonly("t_mm", &hvs::InformationBound::t_mm, "sqrt(trace C_tt) (mm): RMS translation error.")
      .def_readonly("r_deg", &hvs::InformationBound::r_deg, "sqrt(trace C_ww) (deg): RMS rotation error.")
      .def_readonly("rank", &hvs::InformationBound::rank,
                    "Directions counted (singular values of L above the threshold).")
      .def_readonly("smallest_kept", &hvs::InformationBound::smallest_kept,
                    "The smallest singular value of L counted.");

  m.def(
      "information_bound",
      [](const Array &L, double sigma, long long frames, double threshold) {
        const vpMatrix Lm = toMatrix(L, "L", -1, 6);
        // hvs::informationBound() does not check the entries (a NaN gives rank 0); the caller is told here.
        for (unsigned int i = 0; i < Lm.getRows(); ++i)
          for (unsigned int j = 0; j < 6; ++j)
            if (!std::isfinite(Lm[i][j]))
              throw py::value_error("L: entry (" + std::to_string(i) + ", " + std::to_string(j) + ") is " +
                                    std::to_string(Lm[i][j]) + ", expected a finite number");
        return hvs::informationBound(Lm, sigma, framesArg(frames), threshold);
      },
      py::arg("L"), py::arg("sigma"), py::arg("frames"), py::arg("threshold") = 1e-4,
      R"doc(The Cramer-Rao bound of the camera pose from `frames` frames of a point target at rest:
C = sigma^2 / N (L^T L)^+ over the singular values of L (shape (k, 6)) above threshold * the largest,
sigma the std of each image coordinate (normalized units, sigma_px / focal). Returns an
InformationBound (covariance, t_mm, r_deg, rank, smallest_kept). Precondition: sigma > 0 and finite,
frames >= 1, threshold in (0, 1); raises ValueError naming the bad value otherwise.)doc");
}

} // namespace hvs_py
