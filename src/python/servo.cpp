// halleyvs.Servo: hvs::Servo (servo.h) for image points given as arrays.
#include <cmath>
#include <deque>
#include <string>

#include <pybind11/stl.h>

#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/servo.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {

namespace {

// The task and the points it reads by reference (a deque keeps their addresses as points are added).
class PointServo
{
public:
  PointServo() { task_.setServo(vpServo::EYEINHAND_CAMERA); }

  void addPoints(const Array &xyZ, const Array &xyZ_star)
  {
    const auto cur = toRows3(xyZ, "xyZ");
    const auto des = toRows3(xyZ_star, "xyZ_star", static_cast<long>(cur.size()));
    check(cur, "xyZ");
    check(des, "xyZ_star");
    for (std::size_t i = 0; i < cur.size(); ++i) {
      s_.emplace_back();
      s_star_.emplace_back();
      s_.back().buildFrom(cur[i][0], cur[i][1], cur[i][2]);
      s_star_.back().buildFrom(des[i][0], des[i][1], des[i][2]);
      task_.addFeature(s_.back(), s_star_.back());
    }
  }

  void setPoints(const Array &xyZ)
  {
    const auto cur = toRows3(xyZ, "xyZ", static_cast<long>(s_.size()));
    check(cur, "xyZ");
    for (std::size_t i = 0; i < cur.size(); ++i)
      s_[i].buildFrom(cur[i][0], cur[i][1], cur[i][2]);
  }

  hvs::Servo &task() { return task_; }
  const hvs::Servo &task() const { return task_; }
  std::size_t points() const { return s_.size(); }
  void kill()
  {
    task_.kill();
    s_.clear();
    s_star_.clear();
  }

private:
  // vpFeaturePoint::interaction() only warns on Z <= 0; the task must not see such a point.
  static void check(const std::vector<std::array<double, 3>> &rows, const std::string &name)
  {
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (int j = 0; j < 3; ++j)
        if (!std::isfinite(rows[i][j]) || (j == 2 && rows[i][j] <= 0.0))
          throw py::value_error(name + "[" + std::to_string(i) + "]: " +
                                (j == 2   ? "Z"
                                 : j == 0 ? "x"
                                          : "y") +
                                " = " + std::to_string(rows[i][j]) +
                                (j == 2 ? ", expected a finite depth > 0" : ", expected a finite number"));
  }

  hvs::Servo task_;
  std::deque<vpFeaturePoint> s_, s_star_;
};

} // namespace

void bindServo(py::module_ &m)
{
  py::class_<PointServo>(
      m, "Servo", R"doc(hvs::Servo, vpServo 3.5's interface (eye-in-hand camera) running any law of law_names(), for
image points given as (N, 3) arrays of rows (x, y, Z).

With vpServo's defaults: interaction matrix DESIRED (law D), pseudo-inverse threshold 1e-6, the
default adaptive gain, mu = 4. Call set_law() for any law; the point Hessians are the analytic ones.
Not thread-safe (one loop owns it). e = s - s*; v = -lambda(e1) e1 with e1 the law's twist at unit gain.)doc")
      .def(py::init<>())
      .def("add_points", &PointServo::addPoints, py::arg("xyZ"), py::arg("xyZ_star"),
           "Adds N point pairs: the current points xyZ and the desired xyZ_star, both (N, 3) arrays of rows (x, y, Z)\n"
           "(normalized coordinates, depth in m > 0). Raises ValueError on a bad shape, a non-finite value or Z <= 0.")
      .def("set_points", &PointServo::setPoints, py::arg("xyZ"),
           "Updates the current points in place (as a vpServo loop updates its features): an (N, 3) array, N the\n"
           "number of points added.")
      .def(
          "set_law",
          [](PointServo &self, const std::string &name, double lambda, double lambda1, double svd_threshold,
             double damping) {
            self.task().setLaw(name, {lambda, lambda1, svd_threshold, damping});
          },
          py::arg("name"), py::arg("lambda_") = 0.5, py::arg("lambda1") = 1.0, py::arg("svd_threshold") = 1e-4,
          py::arg("damping") = 3e-3,
          "Any law of law_names(); lambda_ becomes a constant gain, svd_threshold the pseudo-inverse threshold,\n"
          "lambda1 and damping are the law's (make_law()). Raises ValueError on an unknown name or invalid gains.")
      .def(
          "set_lambda", [](PointServo &self, double lambda) { self.task().setLambda(lambda); }, py::arg("lambda_"),
          "Constant gain lambda (1/s). Precondition: finite and > 0; raises ValueError otherwise.")
      .def(
          "set_lambda",
          [](PointServo &self, double gain_at_zero, double gain_at_infinity, double slope_at_zero) {
            self.task().setLambda(gain_at_zero, gain_at_infinity, slope_at_zero);
          },
          py::arg("gain_at_zero"), py::arg("gain_at_infinity"), py::arg("slope_at_zero"),
          "Adaptive gain, vpAdaptiveGain(gain_at_zero, gain_at_infinity, slope_at_zero). Precondition: all finite,\n"
          "0 < gain_at_infinity < gain_at_zero, slope_at_zero > 0; raises ValueError otherwise.")
      .def(
          "set_mu", [](PointServo &self, double mu) { self.task().setMu(mu); }, py::arg("mu"),
          "mu of compute_control_law(t) (1/s). Precondition: finite and >= 0; raises ValueError otherwise.")
      .def(
          "set_pseudo_inverse_threshold",
          [](PointServo &self, double threshold) { self.task().setPseudoInverseThreshold(threshold); },
          py::arg("threshold"),
          "Relative threshold: singular values <= threshold * largest count as zero (vpMatrix::pseudoInverse()).\n"
          "Precondition: finite and in (0, 1); raises ValueError otherwise.")
      .def(
          "compute_control_law", [](PointServo &self) { return fromColVector(self.task().computeControlLaw()); },
          "The twist (vx, vy, vz, wx, wy, wz) in the camera frame (m/s, rad/s), shape (6,): v = -lambda(e1) e1.\n"
          "Raises ValueError without points, or for a law that reads Hessians the features cannot give.")
      .def(
          "compute_control_law",
          [](PointServo &self, double t) { return fromColVector(self.task().computeControlLaw(t)); }, py::arg("t"),
          "Continuous sequencing: v = -lambda(e1) e1 + lambda(e1) e1(0) exp(-mu t). Precondition: t finite.")
      .def_property_readonly(
          "error", [](const PointServo &self) { return fromColVector(self.task().getError()); },
          "e = s - s* of the last compute_control_law() (empty before).")
      .def_property_readonly(
          "task_rank", [](const PointServo &self) { return self.task().getTaskRank(); },
          "Rank of the law's control matrix under the threshold at the last compute_control_law().")
      .def_property_readonly(
          "task_singular_values",
          [](const PointServo &self) { return fromColVector(self.task().getTaskSingularValues()); },
          "Singular values of the law's control matrix at the last compute_control_law(), largest first.")
      .def_property_readonly(
          "last_result", [](const PointServo &self) { return self.task().getLastResult(); },
          "The full LawResult of the last compute_control_law(): twist, control matrix, rank, singular values.")
      .def_property_readonly(
          "law", [](const PointServo &self) { return self.task().getLaw(); },
          "The name of the law in use (one of law_names()).")
      .def_property_readonly(
          "pseudo_inverse_threshold", [](const PointServo &self) { return self.task().getPseudoInverseThreshold(); },
          "The relative pseudo-inverse threshold in use.")
      .def_property_readonly(
          "dimension", [](const PointServo &self) { return self.task().getDimension(); },
          "Number of feature rows k (2 per point).")
      .def("kill", &PointServo::kill, "Forgets the points (as vpServo::kill()); the settings stay.");
}

} // namespace hvs_py
