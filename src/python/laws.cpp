// halleyvs.law_names, make_law, Law.compute, LawResult (control_law.h, laws.h).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include <halleyvs/control_law.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {

namespace {

// A law built by make_law(): immutable, shared by the Python objects that hold it.
struct Law {
  std::shared_ptr<const hvs::ControlLaw> law;
  hvs::LawParams params;
};

// Only K* ("Ks") reads the desired Hessians, as hvs::Servo's readsDesiredHessians() (servo.cpp) says.
bool readsDesiredHessians(const hvs::ControlLaw &law)
{
  return law.name() == "Ks";
}

hvs::LawResult compute(const Law &self, const Array &s, const Array &s_star, const Array &L, const Array &L_star,
                       const std::optional<Array> &H, const std::optional<Array> &H_star)
{
  hvs::ServoState st;
  st.s = toColVector(s, "s");
  const long k = static_cast<long>(st.s.size());
  st.s_star = toColVector(s_star, "s_star", k);
  st.L = toMatrix(L, "L", k, 6);
  st.L_star = toMatrix(L_star, "L_star", k, 6);
  const vpMatrix zero(6, 6, 0.0);
  // Hessians a law does not read may be omitted (zeros, as the loops pass); one it reads must be given, or the
  // law's own check raises its message ("hvs::LawK: H has 0 Hessians, expected 6 ...").
  if (H)
    st.H = toMatrixStack(*H, "H", k);
  else if (!self.law->usesHessians())
    st.H.assign(static_cast<std::size_t>(k), zero);
  if (H_star)
    st.H_star = toMatrixStack(*H_star, "H_star", k);
  else if (!readsDesiredHessians(*self.law))
    st.H_star.assign(static_cast<std::size_t>(k), zero);
  return self.law->compute(st);
}

} // namespace

void bindLaws(py::module_ &m)
{
  py::class_<hvs::LawResult>(m, "LawResult", "One iteration's output of a law (hvs::LawResult).")
      .def_property_readonly(
          "v", [](const hvs::LawResult &r) { return fromColVector(r.v); },
          "Camera twist (vx, vy, vz, wx, wy, wz) in the camera frame, m/s and rad/s, shape (6,).")
      .def_readonly("rank", &hvs::LawResult::rank, "Rank of control_matrix under svd_threshold.")
      .def_property_readonly(
          "singular_values", [](const hvs::LawResult &r) { return fromColVector(r.singular_values); },
          "Singular values of control_matrix, largest first.")
      .def_property_readonly(
          "control_matrix", [](const hvs::LawResult &r) { return fromMatrix(r.control_matrix); },
          "The matrix that is (pseudo- or damped-) inverted: L*, L, (L+L*)/2, K1, K_s, K_s*, K_i; L for G and DLS;\n"
          "L^T L + mu diag(L^T L) for LM; the damped K_s, K_i for KDLS, KiDLS.")
      .def("__repr__", [](const hvs::LawResult &r) {
        std::string v;
        for (unsigned int i = 0; i < r.v.size(); ++i)
          v += (i ? ", " : "") + std::to_string(r.v[i]);
        return "LawResult(v=[" + v + "], rank=" + std::to_string(r.rank) + ")";
      });

  py::class_<Law>(m, "Law",
                  "A control law built by make_law(): a small immutable object; compute() maps one iteration's\n"
                  "state to a camera twist and keeps nothing between calls. Everywhere e = s - s*.")
      .def_property_readonly(
          "name", [](const Law &l) { return l.law->name(); }, "The name make_law() was given.")
      .def_property_readonly(
          "uses_hessians", [](const Law &l) { return l.law->usesHessians(); },
          "Whether compute() reads the current Hessians H (N, K, Ki, KDLS, KiDLS; K* reads only H_star).")
      .def_property_readonly(
          "lambda_", [](const Law &l) { return l.params.lambda; }, "Gain of the law (1/s).")
      .def_property_readonly(
          "lambda1", [](const Law &l) { return l.params.lambda1; },
          "Gain of the inner Newton step of K, K*, Ki (dimensionless).")
      .def_property_readonly(
          "svd_threshold", [](const Law &l) { return l.params.svd_threshold; },
          "Relative threshold: singular values <= threshold * largest count as zero.")
      .def_property_readonly(
          "damping", [](const Law &l) { return l.params.damping; }, "Damping mu of DLS, LM, KDLS, KiDLS.")
      .def("compute", &compute, py::arg("s"), py::arg("s_star"), py::arg("L"), py::arg("L_star"),
           py::arg("H") = py::none(), py::arg("H_star") = py::none(),
           R"doc(Computes the twist for one iteration, for k features.

s, s_star: current and desired features, shape (k,); L, L_star: interaction matrices at s (current
depths) and at s* (desired depths), shape (k, 6); H, H_star: the Hessians at s and at s*, shape
(k, 6, 6), in the order of s. A law that does not read H (or H_star) may be given None (zeros are
passed); one that reads them raises ValueError with the C++ message when they are missing.
Returns a LawResult (v, rank, singular_values, control_matrix). Raises ValueError on mismatched
shapes or non-finite input (the message names the value); a singular matrix is not an error: the
rank and singular values say so.)doc")
      .def("__repr__", [](const Law &l) { return "Law('" + l.law->name() + "')"; });

  m.def("law_names", &hvs::lawNames,
        "The names make_law() accepts: the paper's D, C, M, G, N, K, Ks, Ki in its order, then the damped laws\n"
        "DLS, LM, KDLS, KiDLS (the paper's future work).");

  m.def(
      "make_law",
      [](const std::string &name, double lambda, double lambda1, double svd_threshold, double damping) {
        const hvs::LawParams p{lambda, lambda1, svd_threshold, damping};
        return Law{std::shared_ptr<const hvs::ControlLaw>(hvs::makeLaw(name, p)), p};
      },
      py::arg("name"), py::arg("lambda_") = 0.5, py::arg("lambda1") = 1.0, py::arg("svd_threshold") = 1e-4,
      py::arg("damping") = 3e-3,
      R"doc(Builds the law called `name` (one of law_names()) with its gains (the paper's values are the defaults).

lambda_: gain of every law (1/s), finite and > 0; lambda1: gain of the inner Newton step of K, K*,
Ki (dimensionless), finite and > 0; svd_threshold: relative, singular values <= threshold * largest
count as zero (as vpMatrix::pseudoInverse), in (0, 1); damping: mu >= 0 of DLS, KDLS, KiDLS (in
the units of L's entries) and of LM (dimensionless factor of diag(L^T L)); the other laws ignore it.
Raises ValueError listing the valid names for an unknown name, or naming an invalid gain.)doc");
}

} // namespace hvs_py
