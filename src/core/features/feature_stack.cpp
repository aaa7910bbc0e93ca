#include <halleyvs/feature_stack.h>

#include <string>

#include <halleyvs/exception.h>

namespace hvs {

ServoState servoState(const FeatureStack &current, const FeatureStack &desired)
{
  // Precondition: the same features at both poses.
  if (current.s.getRows() != desired.s.getRows())
    throw Exception(vpException::dimensionError,
                    "hvs::servoState: current has k = " + std::to_string(current.s.getRows()) +
                        " features, desired k = " + std::to_string(desired.s.getRows()));
  return {current.s, desired.s, current.L, desired.L, current.H, desired.H};
}

} // namespace hvs
