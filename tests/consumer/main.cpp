// Calls the library from outside the repository; exits non-zero if a result is wrong.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <halleyvs/halleyvs.h>
#include <halleyvs/simulation/scenario.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

namespace {

std::vector<vpFeaturePoint> project(const vpHomogeneousMatrix &cMo)
{
  std::vector<vpPoint> points = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  std::vector<vpFeaturePoint> features(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].track(cMo);
    vpFeatureBuilder::create(features[i], points[i]);
  }
  return features;
}

// The eight laws on the paper's initial state, from the consumer's own feature points.
bool lawsWork()
{
  const hvs::PointFeatures cur = hvs::stackPointFeatures(
      project(vpHomogeneousMatrix(vpTranslationVector(0.0022, 0.001, 0.501),
                                  vpThetaUVector(vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)))));
  const hvs::PointFeatures des = hvs::stackPointFeatures(project(vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0)));
  hvs::ServoState state;
  state.s = cur.s;
  state.L = cur.L;
  state.H = cur.H;
  state.s_star = des.s;
  state.L_star = des.L;
  state.H_star = des.H;
  const hvs::LawParams params;
  bool ok = true;
  for (const std::string &name : hvs::lawNames()) {
    const hvs::LawResult r = hvs::makeLaw(name, params)->compute(state);
    bool finite = r.v.size() == 6;
    for (unsigned int i = 0; i < r.v.size(); ++i)
      finite = finite && std::isfinite(r.v[i]);
    std::cout << "law " << name << ": rank " << r.rank << ", v = " << r.v.t() << (finite ? "" : " NOT FINITE")
              << std::endl;
    ok = ok && finite && r.rank <= 6;
  }
  // D is v = -lambda L*^+ e, with ViSP's own pseudo-inverse.
  const vpColVector ref =
      -params.lambda * (state.L_star.pseudoInverse(params.svd_threshold) * (state.s - state.s_star));
  const double dD = (hvs::makeLaw("D", params)->compute(state).v - ref).frobeniusNorm();
  const bool dOk = dD <= 1e-10 * ref.frobeniusNorm();
  std::cout << "|v_D - (-lambda L*^+ e)| = " << dD << (dOk ? " ok" : " WRONG") << std::endl;
  return ok && dOk;
}

} // namespace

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
  const bool lawsOk = lawsWork();
  // halleyvs::halleyvs links the simulation too: the paper's scenario, its three points.
  const hvs::Scenario sc;
  hvs::validateScenario(sc);
  const bool simOk = hvs::targetPoints(sc).size() == 3;
  std::cout << "simulation: the default scenario has " << hvs::targetPoints(sc).size() << " points"
            << (simOk ? " ok" : " WRONG") << std::endl;
  return ok && lawsOk && simOk ? 0 : 1;
}
