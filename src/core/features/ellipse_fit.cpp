#include <halleyvs/ellipse_fit.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Dense>

#include <halleyvs/exception.h>

namespace hvs {
namespace {

std::string num(double value)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

} // namespace

vpColVector ellipseFeaturesFromConic(const std::array<double, 6> &q, const char *who)
{
  const double a = q[0], b = q[1], c = q[2], d = q[3], e = q[4], f = q[5];
  const double det = a * c - 0.25 * b * b; // det M = -(b^2 - 4ac) / 4
  if (!(det > 0.0))
    throw Exception(vpException::badValue, std::string(who) + ": the conic is not an ellipse (b^2 - 4ac = " +
                                               num(det == 0.0 ? 0.0 : -4.0 * det) + " >= 0)");
  // Centre: M c0 = -(d, e) / 2.
  const double x0 = (-0.5 * d * c + 0.25 * b * e) / det, y0 = (-0.5 * e * a + 0.25 * b * d) / det;
  const double F0 = f + 0.5 * (d * x0 + e * y0); // F(c0)
  // Q = -F(c0) M^-1, M^-1 = [c, -b/2; -b/2, a] / det; positive definite iff -F(c0) a > 0 (det > 0 already).
  const double k = -F0 / det;
  if (!(k * c > 0.0 && k * a > 0.0))
    throw Exception(vpException::badValue, std::string(who) + ": the conic is an empty (imaginary) ellipse (a = " +
                                               num(a) + ", F(centre) = " + num(F0) + ": same sign)");
  vpColVector s(5);
  s[0] = x0;
  s[1] = y0;
  s[2] = 0.25 * k * c;          // n20 = Q(0,0) / 4
  s[3] = 0.25 * k * (-0.5 * b); // n11 = Q(0,1) / 4
  s[4] = 0.25 * k * a;          // n02 = Q(1,1) / 4
  return s;
}

vpColVector fitEllipseFeatures(const std::vector<std::array<double, 2>> &points)
{
  const std::size_t n = points.size();
  if (n < 5)
    throw Exception(vpException::dimensionError,
                    "hvs::fitEllipseFeatures: needs at least 5 contour points, got " + std::to_string(n));
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(points[i][0]) || !std::isfinite(points[i][1]))
      throw Exception(vpException::badValue, "hvs::fitEllipseFeatures: point " + std::to_string(i) + " = (" +
                                                 num(points[i][0]) + ", " + num(points[i][1]) + ") is not finite");
    mx += points[i][0];
    my += points[i][1];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double r2 = 0.0;
  for (const auto &p : points)
    r2 += (p[0] - mx) * (p[0] - mx) + (p[1] - my) * (p[1] - my);
  const double scale = std::sqrt(r2 / static_cast<double>(n));
  // Coincident points (to rounding: the mean of equal values need not be exactly that value).
  if (!(scale > 1e-12 * (std::fabs(mx) + std::fabs(my))) || scale == 0.0)
    throw Exception(vpException::badValue, "hvs::fitEllipseFeatures: the " + std::to_string(n) +
                                               " contour points coincide (RMS radius " + num(scale) + ")");

  Eigen::Matrix<double, Eigen::Dynamic, 6> D(static_cast<Eigen::Index>(n), 6);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (points[i][0] - mx) / scale, y = (points[i][1] - my) / scale;
    D.row(static_cast<Eigen::Index>(i)) << x * x, x * y, y * y, x, y, 1.0;
  }
  // The conic is the right singular vector of the smallest singular value (the last column of V).
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(D, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 6, 1> q = svd.matrixV().col(5);
  vpColVector s;
  try {
    s = ellipseFeaturesFromConic({q[0], q[1], q[2], q[3], q[4], q[5]}, "hvs::fitEllipseFeatures");
  } catch (const Exception &e) {
    throw Exception(vpException::badValue,
                    e.getStringMessage() + " (fitted to " + std::to_string(n) + " contour points)");
  }
  // Back from the normalized frame: p = m + scale p'.
  s[0] = mx + scale * s[0];
  s[1] = my + scale * s[1];
  for (unsigned int i = 2; i < 5; ++i)
    s[i] *= scale * scale;
  return s;
}

} // namespace hvs
