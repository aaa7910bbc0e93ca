#include <halleyvs/simulation/circle_target.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>

namespace hvs {

vpHomogeneousMatrix circleFrame(const CircleSpec &c)
{
  const vpColVector n = vpColVector({c.normal[0], c.normal[1], c.normal[2]}).normalize();
  // e: the target axis least aligned with the normal, so that x = n x e is far from zero.
  unsigned int least = 0;
  for (unsigned int i = 1; i < 3; ++i)
    if (std::fabs(n[i]) < std::fabs(n[least]))
      least = i;
  vpColVector e(3, 0.0);
  e[least] = 1.0;
  const vpColVector x = vpColVector::crossProd(n, e).normalize();
  const vpColVector y = vpColVector::crossProd(n, x);
  vpHomogeneousMatrix oMa;
  for (unsigned int i = 0; i < 3; ++i) {
    oMa[i][0] = x[i];
    oMa[i][1] = y[i];
    oMa[i][2] = n[i];
    oMa[i][3] = c.center[i];
  }
  return oMa;
}

std::vector<std::array<double, 3>> circleContour(const CircleSpec &c)
{
  const vpHomogeneousMatrix oMa = circleFrame(c);
  std::vector<std::array<double, 3>> out(c.contour_points);
  for (unsigned int k = 0; k < c.contour_points; ++k) {
    const double a = 2.0 * M_PI * k / c.contour_points, px = c.radius * std::cos(a), py = c.radius * std::sin(a);
    for (unsigned int i = 0; i < 3; ++i)
      out[k][i] = oMa[i][0] * px + oMa[i][1] * py + oMa[i][3];
  }
  return out;
}

CircleTarget::CircleTarget(const CircleSpec &circle) : circle_(circle), oMa_(circleFrame(circle))
{
  for (const auto &p : circleContour(circle))
    contour_.emplace_back(p[0], p[1], p[2]);
}

bool CircleTarget::inFront(const vpHomogeneousMatrix &cMo) const
{
  return circleInCamera(cMo, circle_.center, circle_.normal, circle_.radius).smallestDepth() > 0.0;
}

vpColVector CircleTarget::features(const vpHomogeneousMatrix &cMo) const
{
  // Precondition: the whole circle in front (a circle behind gives the ellipse of its mirror image).
  if (!inFront(cMo))
    throw Exception(vpException::badValue,
                    "hvs::CircleTarget::features: a contour point of the circle is behind the camera at this pose");
  return featureFunction()(cMo);
}

FeatureFunction CircleTarget::featureFunction() const
{
  const CircleSpec c = circle_;
  return [c](const vpHomogeneousMatrix &cMo) {
    const CameraCircle k = circleInCamera(cMo, c.center, c.normal, c.radius);
    return circleImageFeatures(k.centre, k.normal, k.radius);
  };
}

void CircleTarget::depths(const vpHomogeneousMatrix &cMo, std::vector<double> &Z) const
{
  const auto &c = circle_.center;
  Z.assign(1, cMo[2][0] * c[0] + cMo[2][1] * c[1] + cMo[2][2] * c[2] + cMo[2][3]);
}

void CircleTarget::poseErrors(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                              double &r_deg) const
{
  // The image of the circle is that of cMo * oMa * Rz(phi) * aMo for every phi. With N = R_a^T R^T R_d R_a, the
  // rotation error of cdMo (cMo oMa Rz(phi) aMo)^-1 is smallest where trace(N Rz(-phi)) is largest:
  // -phi = atan2(N01 - N10, N00 + N11).
  const vpRotationMatrix N =
      oMa_.getRotationMatrix().t() * cMo.getRotationMatrix().t() * cdMo.getRotationMatrix() * oMa_.getRotationMatrix();
  const double psi = std::atan2(N[0][1] - N[1][0], N[0][0] + N[1][1]);
  const vpHomogeneousMatrix turn(vpTranslationVector(0, 0, 0), vpThetaUVector(0, 0, -psi)); // Rz(phi)
  const vpHomogeneousMatrix cMo_closest = cMo * oMa_ * turn * oMa_.inverse();
  transformErrors(cdMo * cMo_closest.inverse(), t_mm, r_deg);
}

std::vector<double> CircleTarget::pixelScales(const CameraSpec &camera, const vpHomogeneousMatrix &cdMo) const
{
  const vpColVector sd = features(cdMo);
  const double f = std::sqrt(camera.px * camera.py), m = 0.5 * (sd[2] + sd[4]);
  return {camera.px, camera.py, f / std::sqrt(sd[2]), f / std::sqrt(m), f / std::sqrt(sd[4])};
}

void CircleTarget::linearizeDesired(const vpColVector &s_star, const vpHomogeneousMatrix &cdMo, ServoState &state) const
{
  const FeatureDerivatives fd = differentiateFeatures(featureFunction(), cdMo);
  state.s_star = s_star;
  state.L_star = fd.L;
  state.H_star = fd.H;
}

std::optional<Stop> CircleTarget::linearize(const Measurement &, const DepthEstimate &d, bool hessians,
                                            ServoState &state) const
{
  if (d.at_desired) {
    state.L = state.L_star;
    state.H = state.H_star;
    return std::nullopt;
  }
  DifferentiationOptions diff;
  diff.hessians = hessians;
  try { // the stencils probe poses up to 2 h away, where the ellipse may already be degenerate
    const FeatureDerivatives fc = differentiateFeatures(featureFunction(), d.cMo, diff);
    state.L = fc.L;
    state.H = fc.H;
  } catch (const Exception &e) {
    return Stop{RunStatus::Diverged, "the numerical derivatives failed (" + e.getStringMessage() + ")"};
  }
  return std::nullopt;
}

} // namespace hvs
