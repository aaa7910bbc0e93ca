#include <halleyvs/circle_image.h>

#include <algorithm>
#include <cmath>

#include <halleyvs/ellipse_fit.h>

namespace hvs {

double CameraCircle::smallestDepth() const
{
  return centre[2] - radius * std::sqrt(std::max(0.0, 1.0 - normal[2] * normal[2]));
}

CameraCircle circleInCamera(const vpHomogeneousMatrix &cMo, const std::array<double, 3> &centre,
                            const std::array<double, 3> &normal, double radius)
{
  const double nn = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  CameraCircle k;
  k.radius = radius;
  for (unsigned int i = 0; i < 3; ++i) {
    k.centre[i] = cMo[i][0] * centre[0] + cMo[i][1] * centre[1] + cMo[i][2] * centre[2] + cMo[i][3];
    k.normal[i] = (cMo[i][0] * normal[0] + cMo[i][1] * normal[1] + cMo[i][2] * normal[2]) / nn;
  }
  return k;
}

namespace {

// Q = d^2 I - d (c n^T + n c^T) + (|c|^2 - r^2) n n^T, d = n . c (circleImageFeatures()'s comment).
using Conic = std::array<std::array<double, 3>, 3>;
Conic circleConic(const std::array<double, 3> &ctr, const std::array<double, 3> &n, double r)
{
  const double d = n[0] * ctr[0] + n[1] * ctr[1] + n[2] * ctr[2];
  const double c2 = ctr[0] * ctr[0] + ctr[1] * ctr[1] + ctr[2] * ctr[2];
  Conic Q{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      Q[i][j] = (i == j ? d * d : 0.0) - d * (ctr[i] * n[j] + n[i] * ctr[j]) + (c2 - r * r) * n[i] * n[j];
  return Q;
}

} // namespace

std::optional<std::array<double, 2>> circleImageCentre(const std::array<double, 3> &ctr, const std::array<double, 3> &n,
                                                       double r)
{
  const Conic Q = circleConic(ctr, n, r);
  const double det = Q[0][0] * Q[1][1] - Q[0][1] * Q[0][1];
  if (!(det > 0.0))
    return std::nullopt;
  return std::array<double, 2>{(Q[0][1] * Q[1][2] - Q[1][1] * Q[0][2]) / det,
                               (Q[0][1] * Q[0][2] - Q[0][0] * Q[1][2]) / det};
}

vpColVector circleImageFeatures(const std::array<double, 3> &ctr, const std::array<double, 3> &n, double r)
{
  const Conic Q = circleConic(ctr, n, r);
  return ellipseFeaturesFromConic({Q[0][0], 2 * Q[0][1], Q[1][1], 2 * Q[0][2], 2 * Q[1][2], Q[2][2]},
                                  "hvs::circleImageFeatures");
}

} // namespace hvs
