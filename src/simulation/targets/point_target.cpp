#include <halleyvs/simulation/point_target.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>

namespace hvs {

PointTarget::PointTarget(const std::vector<std::array<double, 3>> &points)
{
  for (const auto &p : points)
    points_.emplace_back(p[0], p[1], p[2]);
}

bool PointTarget::inFront(const vpHomogeneousMatrix &cMo) const
{
  for (const vpPoint &p : points_)
    if (!(cMo[2][0] * p.get_oX() + cMo[2][1] * p.get_oY() + cMo[2][2] * p.get_oZ() + cMo[2][3] > 0.0))
      return false;
  return true;
}

vpColVector PointTarget::features(const vpHomogeneousMatrix &cMo) const
{
  vpColVector s(static_cast<unsigned int>(featureCount()));
  for (std::size_t i = 0; i < points_.size(); ++i) {
    vpPoint P = points_[i];
    P.track(cMo);
    // Precondition: the point is in front of the camera.
    if (!(P.get_Z() > 0.0))
      throw Exception(vpException::badValue,
                      "hvs::PointTarget::features: point " + std::to_string(i + 1) +
                          " is behind the camera at this pose (Z = " + std::to_string(P.get_Z()) + " m)");
    s[2 * static_cast<unsigned int>(i)] = P.get_x();
    s[2 * static_cast<unsigned int>(i) + 1] = P.get_y();
  }
  return s;
}

void PointTarget::depths(const vpHomogeneousMatrix &cMo, std::vector<double> &Z) const
{
  Z.resize(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    vpPoint P = points_[i];
    P.track(cMo);
    Z[i] = P.get_Z();
  }
}

void PointTarget::poseErrors(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                             double &r_deg) const
{
  transformErrors(cdMo * cMo.inverse(), t_mm, r_deg);
}

std::vector<double> PointTarget::pixelScales(const CameraSpec &camera, const vpHomogeneousMatrix &) const
{
  std::vector<double> scales(featureCount());
  for (std::size_t k = 0; k < scales.size(); ++k)
    scales[k] = k % 2 == 0 ? camera.px : camera.py;
  return scales;
}

namespace {

// (x_i, y_i) from s, Z_i from Z.
std::vector<ImagePoint> imagePoints(const vpColVector &s, const std::vector<double> &Z)
{
  std::vector<ImagePoint> p(Z.size());
  for (std::size_t i = 0; i < Z.size(); ++i)
    p[i] = {s[2 * static_cast<unsigned int>(i)], s[2 * static_cast<unsigned int>(i) + 1], Z[i]};
  return p;
}

} // namespace

void PointTarget::linearizeDesired(const vpColVector &s_star, const vpHomogeneousMatrix &cdMo, ServoState &state) const
{
  std::vector<double> Z;
  depths(cdMo, Z);
  const PointFeatures fd = stackPointFeatures(imagePoints(s_star, Z));
  state.s_star = fd.s;
  state.L_star = fd.L;
  state.H_star = fd.H;
}

std::optional<Stop> PointTarget::linearize(const Measurement &m, const DepthEstimate &d, bool, ServoState &state) const
{
  const PointFeatures fc = stackPointFeatures(imagePoints(m.s, d.Z));
  state.L = fc.L; // assigned in place: same sizes at every iteration, no allocation
  state.H = fc.H;
  return std::nullopt;
}

} // namespace hvs
