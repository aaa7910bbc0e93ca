#include <halleyvs/simulation/target.h>

#include <cmath>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/simulation/point_target.h>

namespace hvs {

std::unique_ptr<Target> makeTarget(const Scenario &sc)
{
  if (sc.target == TargetKind::Circle)
    return std::make_unique<CircleTarget>(sc.circle);
  return std::make_unique<PointTarget>(sc.target_points);
}

void stackImagePoints(const std::vector<std::array<double, 2>> &xy, vpColVector &s)
{
  s.resize(static_cast<unsigned int>(2 * xy.size()), false);
  for (std::size_t i = 0; i < xy.size(); ++i) {
    s[2 * static_cast<unsigned int>(i)] = xy[i][0];
    s[2 * static_cast<unsigned int>(i) + 1] = xy[i][1];
  }
}

void transformErrors(const vpHomogeneousMatrix &cdMc, double &t_mm, double &r_deg)
{
  const vpTranslationVector t = cdMc.getTranslationVector();
  const vpThetaUVector tu = cdMc.getThetaUVector();
  t_mm = 1000.0 * std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  r_deg = vpMath::deg(std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]));
}

} // namespace hvs
