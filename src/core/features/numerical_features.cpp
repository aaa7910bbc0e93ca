#include <halleyvs/numerical_features.h>

#include <cmath>
#include <sstream>
#include <string>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeatureLine.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/circle_image.h>
#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>

namespace hvs {
namespace {

std::string number(double value)
{
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Samples of f along one probing twist, relative to s0, with angles unwrapped to the branch of s0.
class Sampler
{
public:
  Sampler(const FeatureFunction &f, const vpHomogeneousMatrix &cMo, const DifferentiationOptions &o)
      : f_(f), cMo_(cMo), o_(o)
  {
    s0_ = evaluate(cMo);
    if (s0_.getRows() == 0)
      throw Exception(vpException::dimensionError, "hvs::differentiateFeatures: the feature function returned k = 0 "
                                                   "values, at least one is needed");
    for (unsigned int a : o.angles)
      if (a >= s0_.getRows())
        throw Exception(vpException::dimensionError, "hvs::differentiateFeatures: angle index " + std::to_string(a) +
                                                         " is out of range (k = " + std::to_string(s0_.getRows()) +
                                                         ")");
  }

  const vpColVector &s0() const { return s0_; }

  // s(t) - s(0) along the twist v (angles modulo 2 pi, in (-pi, pi]).
  vpColVector delta(const vpColVector &v, double t) const
  {
    vpColVector d = evaluate(moveCamera(cMo_, v, t));
    if (d.getRows() != s0_.getRows())
      throw Exception(vpException::dimensionError, "hvs::differentiateFeatures: the feature function returned " +
                                                       std::to_string(d.getRows()) + " values after a motion, " +
                                                       std::to_string(s0_.getRows()) + " at cMo");
    d -= s0_;
    for (unsigned int a : o_.angles)
      d[a] -= kTwoPi * std::round(d[a] / kTwoPi);
    return d;
  }

private:
  vpColVector evaluate(const vpHomogeneousMatrix &cMo) const
  {
    vpColVector s = f_(cMo);
    for (unsigned int i = 0; i < s.getRows(); ++i)
      if (!std::isfinite(s[i]))
        throw Exception(vpException::badValue, "hvs::differentiateFeatures: the feature function returned s[" +
                                                   std::to_string(i) + "] = " + number(s[i]));
    return s;
  }

  const FeatureFunction &f_;
  vpHomogeneousMatrix cMo_;
  const DifferentiationOptions &o_;
  vpColVector s0_;
};

vpColVector unit(unsigned int j, double length)
{
  vpColVector v(6, 0.0);
  v[j] = length;
  return v;
}

} // namespace

vpHomogeneousMatrix moveCamera(const vpHomogeneousMatrix &cMo, const vpColVector &v, double t)
{
  // Precondition: a 6-vector twist.
  if (v.getRows() != 6)
    throw Exception(vpException::dimensionError,
                    "hvs::moveCamera: the twist has " + std::to_string(v.getRows()) + " rows, expected 6");
  return vpExponentialMap::direct(v, t).inverse() * cMo;
}

FeatureDerivatives differentiateFeatures(const FeatureFunction &f, const vpHomogeneousMatrix &cMo,
                                         const DifferentiationOptions &options)
{
  const double hL = options.jacobian_step, h = options.hessian_step;
  // Precondition: finite positive steps and twist lengths.
  for (const auto &[name, value] : {std::pair<const char *, double>{"jacobian_step", hL}, {"hessian_step", h}})
    if (!std::isfinite(value) || value <= 0.0)
      throw Exception(vpException::badValue, std::string("hvs::differentiateFeatures: ") + name +
                                                 " must be finite and > 0, got " + name + " = " + number(value));
  for (unsigned int j = 0; j < 6; ++j)
    if (!std::isfinite(options.twist_scale[j]) || options.twist_scale[j] <= 0.0)
      throw Exception(vpException::badValue, "hvs::differentiateFeatures: twist_scale[" + std::to_string(j) +
                                                 "] must be finite and > 0, got " + number(options.twist_scale[j]));
  if (!f)
    throw Exception(vpException::badValue, "hvs::differentiateFeatures: the feature function is empty");

  const Sampler sample(f, cMo, options);
  const unsigned int k = sample.s0().getRows();
  FeatureDerivatives out;
  out.s = sample.s0();
  out.L.resize(k, 6);
  out.H.assign(k, vpMatrix(6, 6));

  // Fourth-order central stencils on the samples d(t) = s(t) - s(0) (d(0) = 0):
  //   d'(0)  = (-d(2h) + 8 d(h) - 8 d(-h) + d(-2h)) / (12 h)
  //   d''(0) = (-d(2h) + 16 d(h) + 16 d(-h) - d(-2h)) / (12 h^2)      (the -30 d(0) term vanishes)
  auto second = [&](const vpColVector &v) {
    return (-1.0 * sample.delta(v, 2 * h) + 16.0 * sample.delta(v, h) + 16.0 * sample.delta(v, -h) -
            sample.delta(v, -2 * h)) /
           (12.0 * h * h);
  };
  for (unsigned int j = 0; j < 6; ++j) {
    const double cj = options.twist_scale[j];
    const vpColVector v = unit(j, cj);
    const vpColVector p2 = sample.delta(v, 2 * hL), p1 = sample.delta(v, hL), m1 = sample.delta(v, -hL),
                      m2 = sample.delta(v, -2 * hL);
    for (unsigned int i = 0; i < k; ++i)
      out.L[i][j] = (-p2[i] + 8.0 * p1[i] - 8.0 * m1[i] + m2[i]) / (12.0 * hL * cj);
    if (options.hessians) {
      const vpColVector q = second(v);
      for (unsigned int i = 0; i < k; ++i)
        out.H[i][j][j] = q[i] / (cj * cj);
    }
  }
  for (unsigned int j = 0; j < 6 && options.hessians; ++j)
    for (unsigned int l = j + 1; l < 6; ++l) {
      const double cj = options.twist_scale[j], cl = options.twist_scale[l];
      const vpColVector plus = unit(j, cj) + unit(l, cl), minus = unit(j, cj) - unit(l, cl);
      const vpColVector q = (second(plus) - second(minus)) / (4.0 * cj * cl);
      for (unsigned int i = 0; i < k; ++i)
        out.H[i][j][l] = out.H[i][l][j] = q[i];
    }
  return out;
}

FeatureFunction pointFeatures(const std::vector<vpPoint> &points)
{
  return [points](const vpHomogeneousMatrix &cMo) {
    vpColVector s(2 * static_cast<unsigned int>(points.size()));
    for (std::size_t n = 0; n < points.size(); ++n) {
      vpPoint P = points[n];
      P.track(cMo);
      // Precondition: the point is in front of the camera.
      if (!(P.get_Z() > 0.0))
        throw Exception(vpException::badValue, "hvs::pointFeatures: point " + std::to_string(n) +
                                                   " has Z = " + number(P.get_Z()) + " <= 0 (behind the camera)");
      vpFeaturePoint p;
      vpFeatureBuilder::create(p, P);
      s[2 * static_cast<unsigned int>(n)] = p.get_x();
      s[2 * static_cast<unsigned int>(n) + 1] = p.get_y();
    }
    return s;
  };
}

FeatureFunction circleFeatures(const vpCircle &circle)
{
  const vpColVector oP = circle.oP; // (A, B, C, X0, Y0, Z0, R): plane normal, centre, radius
  if (oP.getRows() != 7)
    throw Exception(vpException::dimensionError,
                    "hvs::circleFeatures: the circle's oP has " + std::to_string(oP.getRows()) + " values, expected 7");
  const double nn = std::sqrt(oP[0] * oP[0] + oP[1] * oP[1] + oP[2] * oP[2]);
  // Precondition: a plane normal and a radius.
  if (!(nn > 0.0) || !(oP[6] > 0.0))
    throw Exception(vpException::badValue, "hvs::circleFeatures: the circle needs a non-zero normal (A, B, C) and a "
                                           "radius > 0, got |(A, B, C)| = " +
                                               number(nn) + ", R = " + number(oP[6]));
  const std::array<double, 3> centre{oP[3], oP[4], oP[5]}, normal{oP[0], oP[1], oP[2]};
  const double radius = oP[6];
  return [centre, normal, radius](const vpHomogeneousMatrix &cMo) {
    const CameraCircle k = circleInCamera(cMo, centre, normal, radius);
    return circleImageFeatures(k.centre, k.normal, k.radius);
  };
}

FeatureFunction lineFeatures(const vpLine &line)
{
  return [line](const vpHomogeneousMatrix &cMo) {
    vpLine l = line;
    l.track(cMo);
    vpFeatureLine fl;
    vpFeatureBuilder::create(fl, l);
    return fl.get_s();
  };
}

DifferentiationOptions lineOptions()
{
  DifferentiationOptions o;
  o.angles = {1};
  return o;
}

} // namespace hvs
