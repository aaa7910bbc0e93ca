// What the tests tell hvs::ReachTask of a camera they know exactly (tests/test_reach_task.cpp,
// tests/test_reach_partial_frames.cpp).
#pragma once

#include <halleyvs/reach_task.h>

namespace hvs_test {

// The tests' cameras are known exactly: the task is told so (ReachParams::focal_sigma 0; test_reach_calibration.cpp
// tells it a little wrong).
inline hvs::ReachParams knownCamera(hvs::ReachParams p = {})
{
  p.focal_sigma = 0.0;
  return p;
}

} // namespace hvs_test
