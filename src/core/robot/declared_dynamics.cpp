#include <halleyvs/declared_dynamics.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpExponentialMap.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {

DeclaredDynamics::DeclaredDynamics() = default;

DeclaredDynamics::DeclaredDynamics(unsigned int latency_frames, double time_constant, double dt, double relative_error)
    : model_(latency_frames, time_constant, dt), r_(relative_error)
{
  if (!std::isfinite(relative_error) || relative_error < 0.0 || relative_error >= 1.0)
    throw Exception("hvs::DeclaredDynamics: the time constant's relative error must be in [0, 1), got " +
                    formatNumber(relative_error));
  slower_ = VelocityLoop(latency_frames, time_constant * (1.0 + r_), dt);
  faster_ = VelocityLoop(latency_frames, time_constant * (1.0 - r_), dt);
  per_frame_ = VelocityLoop(latency_frames, time_constant, dt, 8, LagModel::PerFrame);
}

DynamicsStep DeclaredDynamics::step(const vpColVector &u)
{
  const double dt = model_.period();
  DynamicsStep s;
  s.twist = vpExponentialMap::inverse(model_.step(u), dt); // equation (1); VelocityLoop checks u
  if (model_.timeConstant() == 0.0)
    return s; // no lag to apply otherwise: every model of the file comment is the latency alone
  const vpColVector others[] = {vpExponentialMap::inverse(slower_.step(u), dt),
                                vpExponentialMap::inverse(faster_.step(u), dt),
                                vpExponentialMap::inverse(per_frame_.step(u), dt)}; // equation (2)
  for (const vpColVector &xi : others)                                              // equation (3)
    for (unsigned int j = 0; j < 6; ++j)
      s.variance[j] = std::max(s.variance[j], std::pow(dt * (xi[j] - s.twist[j]), 2));
  return s;
}

} // namespace hvs
