// The number of random cases of a property test: HVS_PROPERTY_COUNT if set (tests/run.sh --sanitize lowers it),
// else the test's own count.
#pragma once

#include <algorithm>
#include <cstdlib>

namespace hvs_test {

inline int propertyCount(int fallback)
{
  const char *env = std::getenv("HVS_PROPERTY_COUNT");
  return env ? std::max(1, std::atoi(env)) : fallback;
}

} // namespace hvs_test
