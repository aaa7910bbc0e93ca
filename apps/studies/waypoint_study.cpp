// waypoint_study: where Reach's waypoint should be (reach.h). For camera positions translated from the desired pose
// (same orientation) on a grid, the predicted error of the tilt along the goal's null twist n (L* n = 0, scaled to
// 1 rad of rotation) after dwelling at the waypoint and coming back:
//
//   var = sigma^2 / frames * a^T Ad (L_w^T L_w)^-1 Ad^T a       (Cramer-Rao at the waypoint, carried to the goal)
//       + sum_j (a_j D_j s)^2                                    (odometry scale error s of each component of the
//                                                                 trip back D = log(cwMo cdMo^-1))
//
// with a = n / |n|^2 the component of an error twist along n, Ad the adjoint of the trip; over the positions whose
// three points stay 20 px inside the image and whose RMS image error is at most E_MAX px (the loop calls a run
// diverged above 50 px and 10 times the initial error). Prints the best positions and the two of docs/reach.md.
//   waypoint_study [E_MAX [SIGMA_PX [FRAMES [SCALE_ERROR]]]]   (default 45 0.1 500 0.005)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpVelocityTwistMatrix.h>

#include <halleyvs/information_bound.h>
#include <halleyvs/point_features.h>
#include <halleyvs/simulation/scenario.h>

namespace {

struct Candidate {
  double dx, dy, dz;             // optical centre moved by (m), target frame
  double e_px, crb_deg, odo_deg; // RMS image error; the two terms (1 sigma, deg of tilt)
  double total() const { return std::hypot(crb_deg, odo_deg); }
};

// s and L of the scenario's points at cMo: ViSP's projection, the library's stack (point_features.h).
hvs::PointFeatures stackAt(const hvs::Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  std::vector<hvs::ImagePoint> points;
  for (const auto &q : sc.target_points) {
    vpPoint p(q[0], q[1], q[2]);
    p.track(cMo);
    points.push_back({p.get_x(), p.get_y(), p.get_Z()});
  }
  return hvs::stackPointFeatures(points);
}

} // namespace

int main(int argc, char **argv)
{
  const double e_max = argc > 1 ? std::atof(argv[1]) : 45.0;
  const double sigma_px = argc > 2 ? std::atof(argv[2]) : 0.1;
  const double frames = argc > 3 ? std::atof(argv[3]) : 500.0;
  const double scale_error = argc > 4 ? std::atof(argv[4]) : 0.005;
  const hvs::Scenario sc;
  const double f = sc.camera.px;
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const hvs::PointFeatures goal = stackAt(sc, cdMo);
  const vpColVector &s_star = goal.s;
  vpMatrix U = goal.L, V;
  vpColVector sv;
  U.svd(sv, V);
  unsigned int k = 0;
  for (unsigned int i = 1; i < 6; ++i)
    k = sv[i] < sv[k] ? i : k;
  vpColVector n = V.getCol(k);
  n /= std::sqrt(n[3] * n[3] + n[4] * n[4] + n[5] * n[5]); // 1 rad of tilt
  const vpColVector a = n / n.sumSquare();
  std::printf("null twist of L* (sv %.2g), per rad of tilt: v = (%.4f, %.4f, %.4f) m, w = (%.4f, %.4f, %.4f)\n", sv[k],
              n[0], n[1], n[2], n[3], n[4], n[5]);

  const vpRotationMatrix R = cdMo.getRotationMatrix();
  const vpColVector c_star = -1.0 * (R.t() * vpColVector(cdMo.getTranslationVector()));
  const auto evaluate = [&](double dx, double dy, double dz, Candidate &out) {
    vpColVector c = c_star;
    c[0] += dx;
    c[1] += dy;
    c[2] += dz;
    const vpColVector t = -1.0 * (vpMatrix(R) * c);
    const vpHomogeneousMatrix cwMo(vpTranslationVector(t[0], t[1], t[2]), R);
    const vpColVector s = stackAt(sc, cwMo).s;
    double e2 = 0.0;
    for (unsigned int i = 0; i < 6; ++i) {
      const double pix = (i % 2 ? sc.camera.v0 : sc.camera.u0) + f * s[i];
      const double size = i % 2 ? sc.camera.height : sc.camera.width;
      if (pix < 20.0 || pix > size - 20.0)
        return false;
      e2 += std::pow(f * (s[i] - s_star[i]), 2);
    }
    out = {dx, dy, dz, std::sqrt(e2 / 6.0), 0.0, 0.0};
    // sigma^2 / frames (L_w^T L_w)^-1, where L_w has rank 6 (singular values above 1e-6 of the largest)
    const hvs::InformationBound b = hvs::informationBound(hvs::targetPoints(sc), cwMo, hvs::cameraParameters(sc),
                                                          sigma_px, static_cast<unsigned int>(frames), 1e-6);
    if (b.rank < 6)
      return false; // on the cylinder again
    const vpHomogeneousMatrix E = cwMo * cdMo.inverse();
    const vpMatrix Ad(vpVelocityTwistMatrix(E.inverse()));
    const double crb = a.t() * (Ad * b.covariance * Ad.t()) * a;
    const vpColVector D = vpExponentialMap::inverse(E, 1.0);
    double odo = 0.0;
    for (unsigned int j = 0; j < 6; ++j)
      odo += std::pow(a[j] * D[j] * scale_error, 2);
    out.crb_deg = vpMath::deg(std::sqrt(crb));
    out.odo_deg = vpMath::deg(std::sqrt(odo));
    return true;
  };

  std::vector<Candidate> kept;
  for (int ix = -12; ix <= 12; ++ix)
    for (int iy = -12; iy <= 12; ++iy)
      for (int iz = -4; iz <= 12; ++iz) {
        Candidate c;
        if (evaluate(0.01 * ix, 0.01 * iy, 0.025 * iz, c) && c.e_px <= e_max)
          kept.push_back(c);
      }
  // By total, rounded to 1e-9 deg so that mirror-image positions (equal but for rounding) keep a fixed order: by x.
  const auto key = [](const Candidate &c) { return std::make_tuple(std::llround(1e9 * c.total()), c.dx, c.dy, c.dz); };
  std::sort(kept.begin(), kept.end(), [&](const Candidate &l, const Candidate &r) { return key(l) < key(r); });
  std::printf("sigma %g px, %g frames at the waypoint, odometry scale error %g; RMS image error <= %g px: %zu "
              "positions\n\n| optical centre moved (mm) | RMS image error (px) | CRB (deg) | odometry (deg) | total "
              "(deg) |\n|---|---|---|---|---|\n",
              sigma_px, frames, scale_error, e_max, kept.size());
  const auto row = [](const char *label, const Candidate &c) {
    std::printf("| %s(%.0f, %.0f, %.0f) | %.1f | %.4f | %.4f | %.4f |\n", label, 1e3 * c.dx, 1e3 * c.dy, 1e3 * c.dz,
                c.e_px, c.crb_deg, c.odo_deg, c.total());
  };
  for (std::size_t i = 0; i < std::min<std::size_t>(5, kept.size()); ++i)
    row("", kept[i]);
  Candidate c;
  if (evaluate(0.02, 0.02, 0.2, c))
    row("Reach's default: ", c);
  if (evaluate(0.03, 0.03, 0.0, c))
    row("over the circumcentre, goal's depth: ", c);
  return 0;
}
