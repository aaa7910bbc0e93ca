#include <halleyvs/velocity_loop.h>

#include <cmath>
#include <string>

#include <visp3/core/vpExponentialMap.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {

const char *toString(LagModel model)
{
  return model == LagModel::PerFrame ? "per_frame" : "continuous";
}

VelocityLoop::VelocityLoop() : v_(6, 0.0) {}

VelocityLoop::VelocityLoop(unsigned int latency_frames, double time_constant, double dt, unsigned int substeps,
                           LagModel model)
    : latency_(latency_frames), substeps_(substeps), tau_(time_constant), dt_(dt), model_(model), v_(6, 0.0)
{
  // Precondition: tau finite and >= 0, dt finite and > 0, substeps >= 1.
  if (!std::isfinite(time_constant) || time_constant < 0.0)
    throw Exception("hvs::VelocityLoop: the time constant must be a finite number >= 0 (s), got " +
                    formatNumber(time_constant));
  if (!std::isfinite(dt) || !(dt > 0.0))
    throw Exception("hvs::VelocityLoop: the period must be a finite number > 0 (s), got " + formatNumber(dt));
  if (substeps == 0)
    throw Exception("hvs::VelocityLoop: substeps must be >= 1, got 0");
  if (model != LagModel::Continuous && model != LagModel::PerFrame)
    throw Exception("hvs::VelocityLoop: unknown lag model " + std::to_string(static_cast<int>(model)));
  reset();
}

void VelocityLoop::reset()
{
  queue_.assign(latency_, vpColVector(6, 0.0));
  v_ = vpColVector(6, 0.0);
  u_last_ = vpColVector(6, 0.0);
  v_start_ = vpColVector(6, 0.0);
}

vpHomogeneousMatrix VelocityLoop::step(const vpColVector &u_now)
{
  // Precondition: 6 finite components.
  if (u_now.size() != 6)
    throw Exception(vpException::dimensionError,
                    "hvs::VelocityLoop::step: expected a twist of 6 components, got " + std::to_string(u_now.size()));
  for (unsigned int k = 0; k < 6; ++k)
    if (!std::isfinite(u_now[k]))
      throw Exception("hvs::VelocityLoop::step: component " + std::to_string(k + 1) +
                      " of the command is not finite, got " + formatNumber(u_now[k]));
  vpColVector u = u_now;
  if (latency_ > 0) { // the command of L frames ago is the one executed now
    queue_.push_back(u_now);
    u = queue_.front();
    queue_.pop_front();
  }
  u_last_ = u;
  v_start_ = v_;
  if (tau_ == 0.0) { // no lag: v = u at once
    v_ = u;
    return vpExponentialMap::direct(u, dt_);
  }
  if (model_ == LagModel::PerFrame) { // equation (4): the lag's step once per period, held over it
    v_ = v_ + (1.0 - std::exp(-dt_ / tau_)) * (u - v_);
    return vpExponentialMap::direct(v_, dt_);
  }
  const double h = dt_ / substeps_, decay = std::exp(-h / tau_), mean = (tau_ / h) * (1.0 - decay);
  vpHomogeneousMatrix D;
  for (unsigned int k = 0; k < substeps_; ++k) {
    const vpColVector dv = v_ - u;
    D = D * vpExponentialMap::direct(u + mean * dv, h); // equation (3)
    v_ = u + decay * dv;
  }
  return D;
}

vpHomogeneousMatrix VelocityLoop::lastStepUntil(double s) const
{
  // Precondition: 0 <= s <= dt.
  if (!(s >= 0.0 && s <= dt_))
    throw Exception("hvs::VelocityLoop::lastStepUntil: the time into the period must be in [0, " + formatNumber(dt_) +
                    "] (s), got " + formatNumber(s));
  if (tau_ == 0.0)
    return vpExponentialMap::direct(u_last_, s);
  if (model_ == LagModel::PerFrame)
    return vpExponentialMap::direct(v_, s); // the twist held over the period
  const double h = dt_ / substeps_, decay = std::exp(-h / tau_), mean = (tau_ / h) * (1.0 - decay);
  vpHomogeneousMatrix D;
  vpColVector v = v_start_;
  unsigned int k = 0;
  const bool whole = s == dt_;
  for (; k < substeps_ && (whole || (k + 1) * h <= s); ++k) { // the whole substeps before s, as step()
    const vpColVector dv = v - u_last_;
    D = D * vpExponentialMap::direct(u_last_ + mean * dv, h);
    v = u_last_ + decay * dv;
  }
  const double r = s - k * h; // the rest of s in substep k: the exact mean of (2) over [0, r]
  if (k < substeps_ && r > 0.0)
    D = D * vpExponentialMap::direct(u_last_ + (tau_ / r) * (1.0 - std::exp(-r / tau_)) * (v - u_last_), r);
  return D;
}

} // namespace hvs
