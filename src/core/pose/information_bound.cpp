#include <halleyvs/information_bound.h>

#include <cmath>
#include <string>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/format_number.h>
#include <halleyvs/goal_prediction.h>

namespace hvs {

InformationBound informationBound(const vpMatrix &L, double sigma, unsigned int frames, double threshold)
{
  if (L.getCols() != 6 || L.getRows() < 1)
    throw Exception(vpException::dimensionError, "hvs::informationBound: L must be k x 6, got " +
                                                     std::to_string(L.getRows()) + " x " + std::to_string(L.getCols()));
  if (!std::isfinite(sigma) || sigma <= 0.0)
    throw Exception(vpException::badValue,
                    "hvs::informationBound: sigma must be a finite number > 0, got " + formatNumber(sigma));
  if (frames < 1)
    throw Exception(vpException::badValue, "hvs::informationBound: frames must be >= 1, got 0");
  if (!(threshold > 0.0 && threshold < 1.0))
    throw Exception(vpException::badValue,
                    "hvs::informationBound: threshold must be in (0, 1), got " + formatNumber(threshold));
  vpMatrix U = L; // k x 6, overwritten by U
  vpColVector s;
  vpMatrix V;
  U.svd(s, V);
  double s_max = 0.0;
  for (unsigned int i = 0; i < s.size(); ++i)
    s_max = std::max(s_max, s[i]);
  InformationBound b;
  b.covariance.resize(6, 6, true);
  const double scale = sigma * sigma / frames;
  for (unsigned int i = 0; i < s.size(); ++i) {
    if (!(s[i] > threshold * s_max))
      continue;
    ++b.rank;
    b.smallest_kept = b.rank == 1 ? s[i] : std::min(b.smallest_kept, s[i]);
    for (unsigned int r = 0; r < 6; ++r)
      for (unsigned int c = 0; c < 6; ++c)
        b.covariance[r][c] += scale * V[r][i] * V[c][i] / (s[i] * s[i]);
  }
  const PoseSigma one = poseSigma(b.covariance); // sqrt(trace) of each block
  b.t_mm = one.t_mm;
  b.r_deg = one.r_deg;
  return b;
}

InformationBound informationBound(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo,
                                  const vpCameraParameters &cam, double sigma_px, unsigned int frames, double threshold)
{
  if (target.empty())
    throw Exception(vpException::badValue, "hvs::informationBound: needs at least one target point, got none");
  if (!std::isfinite(sigma_px) || sigma_px <= 0.0)
    throw Exception(vpException::badValue,
                    "hvs::informationBound: sigma_px must be a finite number > 0, got " + formatNumber(sigma_px));
  vpMatrix L(static_cast<unsigned int>(2 * target.size()), 6);
  unsigned int row = 0;
  for (vpPoint P : target) {
    P.track(cMo);
    if (!(P.get_Z() > 0.0))
      throw Exception(vpException::badValue,
                      "hvs::informationBound: a target point is behind the camera (Z " + formatNumber(P.get_Z()) + ")");
    const vpMatrix Li = pointInteractionMatrix(P.get_x(), P.get_y(), P.get_Z());
    for (unsigned int r = 0; r < 2; ++r, ++row)
      for (unsigned int c = 0; c < 6; ++c)
        L[row][c] = Li[r][c];
  }
  return informationBound(L, sigma_px / std::sqrt(cam.get_px() * cam.get_py()), frames, threshold);
}

} // namespace hvs
