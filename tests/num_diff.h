// Independent reference for the point features: the exact motion of a 3-D point seen by a camera
// that moves with a constant twist, through ViSP's exponential map, differentiated numerically.
#pragma once

#include <array>
#include <cmath>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace hvs_test {

/// Normalized coordinates (x, y) at time t of the point whose camera coordinates at t = 0 are P0,
/// while the camera moves with the constant twist v (camera frame): c0Mc(t) = exp(v t).
inline std::array<double, 2> projectAfterMotion(const vpColVector &P0, const vpColVector &v, double t)
{
  const vpHomogeneousMatrix c0Mct = vpExponentialMap::direct(v, t);
  const vpHomogeneousMatrix ctMc0 = c0Mct.inverse();
  vpColVector P0h(4);
  P0h[0] = P0[0];
  P0h[1] = P0[1];
  P0h[2] = P0[2];
  P0h[3] = 1.0;
  const vpColVector P = ctMc0 * P0h;
  return {P[0] / P[2], P[1] / P[2]};
}

/// Second time derivative at t = 0 of coordinate `which` (0: x, 1: y), by the fourth-order central
/// stencil (-f(2h) + 16 f(h) - 30 f(0) + 16 f(-h) - f(-2h)) / (12 h^2).
inline double secondDerivative(const vpColVector &P0, const vpColVector &v, int which, double h)
{
  auto f = [&](double t) { return projectAfterMotion(P0, v, t)[which]; };
  return (-f(2 * h) + 16 * f(h) - 30 * f(0) + 16 * f(-h) - f(-2 * h)) / (12 * h * h);
}

/// First time derivative at t = 0 of coordinate `which`, by the fourth-order central stencil.
inline double firstDerivative(const vpColVector &P0, const vpColVector &v, int which, double h)
{
  auto f = [&](double t) { return projectAfterMotion(P0, v, t)[which]; };
  return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h);
}

/// Numerical Hessian: entry (i, j) is half the mixed second derivative along e_i and e_j, obtained
/// by polarization of the quadratic form q(v) = d2s/dt2: H_ij = (q(e_i + e_j) - q(e_i - e_j)) / 4.
/// `scale[k]` scales the unit twist e_k (so that translations and rotations move the image alike).
inline vpMatrix numericalHessian(const vpColVector &P0, int which, double h, const std::array<double, 6> &scale)
{
  vpMatrix H(6, 6);
  for (unsigned int i = 0; i < 6; ++i) {
    for (unsigned int j = i; j < 6; ++j) {
      vpColVector a(6, 0.0), b(6, 0.0);
      a[i] += scale[i];
      a[j] += scale[j];
      b[i] += scale[i];
      b[j] -= scale[j];
      double q;
      if (i == j)
        q = secondDerivative(P0, a, which, h) / 4.0; // a = 2 e_i: q(2 e_i) / 4 = q(e_i)
      else
        q = (secondDerivative(P0, a, which, h) - secondDerivative(P0, b, which, h)) / 4.0;
      H[i][j] = H[j][i] = q / (scale[i] * scale[j]);
    }
  }
  return H;
}

} // namespace hvs_test
