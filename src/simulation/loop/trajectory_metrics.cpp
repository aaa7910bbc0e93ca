#include <halleyvs/simulation/trajectory_metrics.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {

namespace {

vpColVector opticalCentre(const vpHomogeneousMatrix &cMo)
{
  return -1.0 * (cMo.getRotationMatrix().t() * vpColVector(cMo.getTranslationVector()));
}

// Distance of p to the segment [a, b].
double segmentDistance(const vpColVector &p, const vpColVector &a, const vpColVector &b)
{
  const vpColVector ab = b - a;
  const double l2 = ab.sumSquare();
  const double u = l2 > 0.0 ? std::clamp(vpColVector::dotProd(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).frobeniusNorm();
}

} // namespace

TrajectoryMetrics::TrajectoryMetrics(const vpHomogeneousMatrix &cdMo, double dt, double t_tol_mm, double r_tol_deg)
    : c_star_(opticalCentre(cdMo)), dt_(dt), t_tol_(t_tol_mm), r_tol_(r_tol_deg)
{
  if (!(std::isfinite(dt) && dt > 0.0) || !(std::isfinite(t_tol_mm) && t_tol_mm > 0.0) ||
      !(std::isfinite(r_tol_deg) && r_tol_deg > 0.0))
    throw Exception(vpException::badValue, "hvs::TrajectoryMetrics: dt, t_tol_mm and r_tol_deg must be finite and > 0, "
                                           "got " +
                                               formatNumber(dt) + ", " + formatNumber(t_tol_mm) + ", " +
                                               formatNumber(r_tol_deg));
}

void TrajectoryMetrics::push(const IterationRow &row)
{
  const vpColVector c = opticalCentre(row.cMo);
  const vpRotationMatrix R = row.cMo.getRotationMatrix();
  if (t_.rows == 0) {
    c0_ = c;
    t_.straight_mm = 1e3 * (c - c_star_).frobeniusNorm();
  } else {
    t_.path_mm += 1e3 * (c - c_prev_).frobeniusNorm();
    t_.rotation_deg += vpMath::deg(vpThetaUVector(R * R_prev_.t()).getTheta());
  }
  t_.excursion_mm = std::max(t_.excursion_mm, 1e3 * segmentDistance(c, c0_, c_star_));
  const bool within = row.t_err_mm <= t_tol_ && row.r_err_deg <= r_tol_;
  if (!within)
    first_within_ = -1;
  else if (first_within_ < 0)
    first_within_ = static_cast<long long>(row.iter);
  t_.peak_e_px = std::max(t_.peak_e_px, row.e_px);
  e_sum_ += row.e_px;
  c_prev_ = c;
  R_prev_ = R;
  ++t_.rows;
}

Trajectory TrajectoryMetrics::result() const
{
  Trajectory t = t_;
  t.time_to_goal_s = first_within_ < 0 ? -1.0 : dt_ * static_cast<double>(first_within_);
  t.mean_e_px = t.rows ? e_sum_ / static_cast<double>(t.rows) : 0.0;
  return t;
}

} // namespace hvs
