#include <halleyvs/point_features.h>

#include <cmath>
#include <sstream>
#include <string>

#include <halleyvs/exception.h>

namespace hvs {
namespace {

// Precondition of every point function: finite x, y and a finite, positive depth.
void checkPoint(double x, double y, double Z, const char *where, const std::string &which = "")
{
  auto fail = [&](const char *what, double value, int code) {
    std::ostringstream os;
    os.precision(17);
    os << where << ": " << which << what << value;
    throw Exception(code, os.str());
  };
  if (!std::isfinite(x))
    fail("x is not finite: x = ", x, vpException::badValue);
  if (!std::isfinite(y))
    fail("y is not finite: y = ", y, vpException::badValue);
  if (!std::isfinite(Z))
    fail("depth is not finite: Z = ", Z, vpException::badValue);
  if (Z <= 0.0)
    fail("point is behind the camera (depth must be > 0): Z = ", Z, vpException::badValue);
}

// Postcondition of every point function: its results are finite. Finite inputs can still overflow (x = 1e308 gives
// 1 + x^2 = inf; Z = 1e-200 gives 1/Z^2 = inf): such a point breaks the contract as a non-finite input does.
bool finiteEntries(const double *v, unsigned int n)
{
  bool finite = true;
  for (unsigned int k = 0; k < n; ++k)
    finite = finite && std::isfinite(v[k]);
  return finite;
}

[[noreturn]] void notFinite(double x, double y, double Z, const char *where, const std::string &which = "")
{
  std::ostringstream os;
  os.precision(17);
  os << where << ": " << which << "the result is not finite (x, y or 1/Z too large for double precision): x = " << x
     << ", y = " << y << ", Z = " << Z;
  throw Exception(vpException::badValue, os.str());
}

void fillInteraction(double x, double y, double Z, vpMatrix &L, unsigned int row)
{
  const double iZ = 1.0 / Z;
  double *Lx = L[row];
  Lx[0] = -iZ;
  Lx[1] = 0.0;
  Lx[2] = x * iZ;
  Lx[3] = x * y;
  Lx[4] = -(1.0 + x * x);
  Lx[5] = y;
  double *Ly = L[row + 1];
  Ly[0] = 0.0;
  Ly[1] = -iZ;
  Ly[2] = y * iZ;
  Ly[3] = 1.0 + y * y;
  Ly[4] = -x * y;
  Ly[5] = -x;
}

// Writes the upper triangle given as (i, j, value) and mirrors it.
void setSym(vpMatrix &H, unsigned int i, unsigned int j, double value)
{
  H[i][j] = value;
  H[j][i] = value;
}

// H_x: half the second partial derivatives of d2x/dt2 with respect to v, for dP/dt = -v - w x P.
// Indices: 0..2 = vx, vy, vz; 3..5 = wx, wy, wz.
vpMatrix hessianX(double x, double y, double Z)
{
  const double iZ = 1.0 / Z, iZ2 = iZ * iZ;
  vpMatrix H(6, 6, 0.0);
  setSym(H, 0, 2, -iZ2);
  setSym(H, 0, 3, -y * iZ);
  setSym(H, 0, 4, 1.5 * x * iZ);
  setSym(H, 1, 3, -0.5 * x * iZ);
  setSym(H, 1, 5, -0.5 * iZ);
  setSym(H, 2, 2, 2.0 * x * iZ2);
  setSym(H, 2, 3, 2.0 * x * y * iZ);
  setSym(H, 2, 4, -0.5 * (1.0 + 4.0 * x * x) * iZ); // the paper prints -(1 - 4x^2)/(2Z)
  setSym(H, 2, 5, y * iZ);
  setSym(H, 3, 3, x * (1.0 + 2.0 * y * y));
  setSym(H, 3, 4, -y * (0.5 + 2.0 * x * x));
  setSym(H, 3, 5, 0.5 * (1.0 - x * x + 2.0 * y * y));
  setSym(H, 4, 4, 2.0 * x * (1.0 + x * x));
  setSym(H, 4, 5, -1.5 * x * y);
  setSym(H, 5, 5, -x);
  return H;
}

vpMatrix hessianY(double x, double y, double Z)
{
  const double iZ = 1.0 / Z, iZ2 = iZ * iZ;
  vpMatrix H(6, 6, 0.0);
  setSym(H, 0, 4, 0.5 * y * iZ);
  setSym(H, 0, 5, 0.5 * iZ);
  setSym(H, 1, 2, -iZ2);
  setSym(H, 1, 3, -1.5 * y * iZ);
  setSym(H, 1, 4, x * iZ);
  setSym(H, 2, 2, 2.0 * y * iZ2);
  setSym(H, 2, 3, 0.5 * (1.0 + 4.0 * y * y) * iZ);
  setSym(H, 2, 4, -2.0 * x * y * iZ);
  setSym(H, 2, 5, -x * iZ);
  setSym(H, 3, 3, 2.0 * y * (1.0 + y * y));
  setSym(H, 3, 4, -x * (0.5 + 2.0 * y * y));
  setSym(H, 3, 5, -1.5 * x * y);
  setSym(H, 4, 4, y * (1.0 + 2.0 * x * x));
  setSym(H, 4, 5, 0.5 * (1.0 - y * y + 2.0 * x * x));
  setSym(H, 5, 5, -y);
  return H;
}

} // namespace

vpMatrix pointInteractionMatrix(double x, double y, double Z)
{
  checkPoint(x, y, Z, "hvs::pointInteractionMatrix");
  vpMatrix L(2, 6);
  fillInteraction(x, y, Z, L, 0);
  if (!finiteEntries(L.data, 12))
    notFinite(x, y, Z, "hvs::pointInteractionMatrix");
  return L;
}

vpMatrix pointHessianX(double x, double y, double Z)
{
  checkPoint(x, y, Z, "hvs::pointHessianX");
  vpMatrix H = hessianX(x, y, Z);
  if (!finiteEntries(H.data, 36))
    notFinite(x, y, Z, "hvs::pointHessianX");
  return H;
}

vpMatrix pointHessianY(double x, double y, double Z)
{
  checkPoint(x, y, Z, "hvs::pointHessianY");
  vpMatrix H = hessianY(x, y, Z);
  if (!finiteEntries(H.data, 36))
    notFinite(x, y, Z, "hvs::pointHessianY");
  return H;
}

PointFeatures stackPointFeatures(const std::vector<ImagePoint> &points)
{
  if (points.empty())
    throw Exception(vpException::dimensionError, "hvs::stackPointFeatures: no point given (N = 0)");
  const auto n = static_cast<unsigned int>(points.size());
  PointFeatures f;
  f.s.resize(2 * n);
  f.L.resize(2 * n, 6);
  f.H.reserve(2 * static_cast<std::size_t>(n));
  for (unsigned int i = 0; i < n; ++i) {
    const ImagePoint &p = points[i];
    checkPoint(p.x, p.y, p.Z, "hvs::stackPointFeatures", "point " + std::to_string(i) + ": ");
    f.s[2 * i] = p.x;
    f.s[2 * i + 1] = p.y;
    fillInteraction(p.x, p.y, p.Z, f.L, 2 * i);
    f.H.push_back(hessianX(p.x, p.y, p.Z));
    f.H.push_back(hessianY(p.x, p.y, p.Z));
    // Rows 2i and 2i + 1 of L are contiguous; then the two Hessians.
    if (!(finiteEntries(f.L[2 * i], 12) && finiteEntries(f.H[f.H.size() - 2].data, 36) &&
          finiteEntries(f.H.back().data, 36)))
      notFinite(p.x, p.y, p.Z, "hvs::stackPointFeatures", "point " + std::to_string(i) + ": ");
  }
  return f;
}

PointFeatures stackPointFeatures(const std::vector<vpFeaturePoint> &points)
{
  std::vector<ImagePoint> plain;
  plain.reserve(points.size());
  for (const vpFeaturePoint &p : points)
    plain.push_back({p.get_x(), p.get_y(), p.get_Z()});
  return stackPointFeatures(plain);
}

} // namespace hvs
