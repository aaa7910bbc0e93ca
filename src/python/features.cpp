// halleyvs.point_interaction_matrix, point_hessian_x, point_hessian_y, stack_point_features (point_features.h).
#include <vector>

#include <halleyvs/point_features.h>

#include "bindings.h"
#include "convert.h"

namespace hvs_py {

void bindFeatures(py::module_ &m)
{
  m.def(
      "point_interaction_matrix",
      [](double x, double y, double Z) { return fromMatrix(hvs::pointInteractionMatrix(x, y, Z)); }, py::arg("x"),
      py::arg("y"), py::arg("Z"),
      R"doc(The (2, 6) interaction matrix of an image point, rows L_x and L_y (paper eq. 15-16):

    L_x = [ -1/Z    0   x/Z   xy      -(1+x^2)  y ]
    L_y = [   0   -1/Z  y/Z   1+y^2   -xy      -x ]

x = X/Z, y = Y/Z are normalized coordinates, Z the depth (m); the camera twist is
v = (vx, vy, vz, wx, wy, wz) in the camera frame (ViSP's conventions): s' = L v.
Precondition: x, y finite, Z finite and > 0, and the result finite (x = 1e308 overflows 1 + x^2);
raises ValueError naming the bad value otherwise.)doc");

  m.def(
      "point_hessian_x", [](double x, double y, double Z) { return fromMatrix(hvs::pointHessianX(x, y, Z)); },
      py::arg("x"), py::arg("y"), py::arg("Z"),
      R"doc(The (6, 6) symmetric Hessian H_x of the image coordinate x, defined by (paper eq. 17)

    d2x/dt2 = L_x dv/dt + v^T H_x v.

The entries come from dP/dt = -v - w x P and are proven against second differences of the exact
motion under the exponential map. Entry (3,5) differs from the paper's printed matrix: it is
-(1 + 4x^2)/(2Z), as the paper's own expansion of d2x/dt2 gives.
Precondition: x, y finite, Z finite and > 0, and the result finite (x = 1e308 overflows 1 + x^2);
raises ValueError naming the bad value otherwise.)doc");

  m.def(
      "point_hessian_y", [](double x, double y, double Z) { return fromMatrix(hvs::pointHessianY(x, y, Z)); },
      py::arg("x"), py::arg("y"), py::arg("Z"),
      R"doc(The (6, 6) symmetric Hessian H_y of the image coordinate y: d2y/dt2 = L_y dv/dt + v^T H_y v.

Precondition: x, y finite, Z finite and > 0, and the result finite (x = 1e308 overflows 1 + x^2);
raises ValueError naming the bad value otherwise.)doc");

  m.def(
      "stack_point_features",
      [](const Array &xyZ) {
        std::vector<hvs::ImagePoint> points;
        for (const auto &r : toRows3(xyZ, "xyZ"))
          points.push_back({r[0], r[1], r[2]});
        const hvs::PointFeatures f = hvs::stackPointFeatures(points);
        return py::make_tuple(fromColVector(f.s), fromMatrix(f.L), fromMatrixStack(f.H));
      },
      py::arg("xyZ"),
      R"doc(Stacks the features of N points, in the order given: xyZ is an (N, 3) array of rows (x, y, Z).

Returns (s, L, H): s = (x1, y1, x2, y2, ...) of shape (2N,), L of shape (2N, 6) (rows L_x1, L_y1, ...)
and the Hessians H of shape (2N, 6, 6) (H_x1, H_y1, ...), in the same order.
Precondition: at least one point, each as in point_interaction_matrix(); the ValueError names the
index of the bad point.)doc");
}

} // namespace hvs_py
