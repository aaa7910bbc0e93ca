// Calls the library from outside the repository; exits non-zero if a result is wrong.
#include <cmath>
#include <iostream>
#include <vector>

#include <halleyvs/halleyvs.h>
#include <visp3/visual_features/vpFeaturePoint.h>

int main()
{
  vpFeaturePoint p;
  p.buildFrom(0.1, -0.2, 0.5);
  const vpMatrix L = hvs::pointInteractionMatrix(p.get_x(), p.get_y(), p.get_Z());
  const vpMatrix Hx = hvs::pointHessianX(p.get_x(), p.get_y(), p.get_Z());
  const vpMatrix Hy = hvs::pointHessianY(p.get_x(), p.get_y(), p.get_Z());
  const double dL = (L - p.interaction()).frobeniusNorm();
  // H_x(1,3) = -1/Z^2 and H_y(2,3) = -1/Z^2 (paper Section IV).
  const bool ok = dL < 1e-12 && std::fabs(Hx[0][2] + 4.0) < 1e-12 && std::fabs(Hy[1][2] + 4.0) < 1e-12;
  std::cout << "halleyvs " << HALLEYVS_VERSION_STRING << ": |L - vpFeaturePoint::interaction()| = " << dL
            << ", H_x(1,3) = " << Hx[0][2] << ", H_y(2,3) = " << Hy[1][2] << (ok ? " ok" : " WRONG") << std::endl;
  try {
    hvs::pointInteractionMatrix(0.0, 0.0, -1.0);
    return 1;
  } catch (const vpException &e) {
    std::cout << "refused: " << e.getStringMessage() << std::endl;
  }
  return ok ? 0 : 1;
}
