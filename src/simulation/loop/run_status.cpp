#include <halleyvs/simulation/run_status.h>

#include <algorithm>
#include <cmath>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {

std::string toString(RunStatus status)
{
  switch (status) {
  case RunStatus::Converged:
    return "converged";
  case RunStatus::LocalMinimum:
    return "local-minimum";
  case RunStatus::WrongPose:
    return "wrong-pose";
  case RunStatus::Diverged:
    return "diverged";
  case RunStatus::MaxIterations:
    return "max-iterations";
  case RunStatus::LostTracking:
    return "lost-tracking";
  case RunStatus::DwellLimit:
    return "dwell-limit";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------------
StatusTracker::StatusTracker(const StatusCriteria &criteria, double sigma_px)
    : c_(criteria), image_tol_px_(criteria.image_tol_sigmas * sigma_px + criteria.image_tol_floor_px),
      cap_(std::max(std::max(criteria.hold, criteria.window), 2u))
{
  // Precondition: hold >= 1, window >= 2, positive tolerances.
  if (c_.hold < 1 || c_.window < 2 || !(c_.t_tol_mm > 0.0) || !(c_.r_tol_deg > 0.0))
    throw Exception(vpException::badValue, "hvs::StatusTracker: hold must be >= 1, window >= 2 and the tolerances > 0, "
                                           "got hold " +
                                               std::to_string(c_.hold) + ", window " + std::to_string(c_.window) +
                                               ", t_tol_mm " + formatNumber(c_.t_tol_mm) + ", r_tol_deg " +
                                               formatNumber(c_.r_tol_deg));
  t_.assign(cap_, 0.0);
  r_.assign(cap_, 0.0);
  e_.assign(cap_, 0.0);
  q_.assign(cap_, 0.0);
}

void StatusTracker::push(double t_err_mm, double r_err_deg, double e_px)
{
  const unsigned int i = static_cast<unsigned int>(n_ % cap_);
  t_[i] = t_err_mm;
  r_[i] = r_err_deg;
  e_[i] = e_px;
  q_[i] = t_err_mm / c_.t_tol_mm + r_err_deg / c_.r_tol_deg;
  ++n_;
}

// Mean of `count` samples ending `from_back` samples before the newest (from_back = 0: ends at the newest).
double StatusTracker::meanOf(const std::vector<double> &ring, unsigned int from_back, unsigned int count) const
{
  double sum = 0.0;
  for (unsigned int k = 0; k < count; ++k)
    sum += ring[static_cast<std::size_t>((n_ - 1 - from_back - k) % cap_)];
  return sum / count;
}

RunStatus StatusTracker::decided() const
{
  if (n_ < c_.hold)
    return RunStatus::MaxIterations;
  bool pose_ok = true, image_ok = true;
  for (unsigned int k = 0; k < c_.hold; ++k) {
    const std::size_t i = static_cast<std::size_t>((n_ - 1 - k) % cap_);
    pose_ok = pose_ok && t_[i] <= c_.t_tol_mm && r_[i] <= c_.r_tol_deg;
    image_ok = image_ok && e_[i] <= image_tol_px_;
  }
  if (pose_ok)
    return RunStatus::Converged;
  if (n_ < c_.window)
    return RunStatus::MaxIterations;
  const unsigned int half = c_.window / 2;
  auto stagnant = [&](const std::vector<double> &ring) {
    return meanOf(ring, 0, half) >= c_.stagnation_ratio * meanOf(ring, half, half);
  };
  if (image_ok && stagnant(q_))
    return RunStatus::WrongPose;
  if (meanOf(e_, 0, c_.hold) > image_tol_px_ && stagnant(e_))
    return RunStatus::LocalMinimum;
  return RunStatus::MaxIterations;
}

} // namespace hvs
