// The pose of a planar model from its image points, as ViSP's vpPose gives it: the tests' independent reference
// for tracked dots (test_dot_tracker, sequence_check.h). With `first`, the start is the lower-residual of Dementhon's
// and Lagrange's closed forms; otherwise cMo itself (the last frame's). Then virtual visual servoing from it.
#pragma once

#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

namespace hvs_test {

inline void fitPose(const std::vector<vpImagePoint> &ip, const std::vector<vpPoint> &model,
                    const vpCameraParameters &cam, vpHomogeneousMatrix &cMo, bool first)
{
  vpPose pose;
  for (std::size_t i = 0; i < model.size(); ++i) {
    vpPoint P = model[i];
    double x = 0, y = 0;
    vpPixelMeterConversion::convertPoint(cam, ip[i], x, y);
    P.set_x(x);
    P.set_y(y);
    pose.addPoint(P);
  }
  if (first) {
    vpHomogeneousMatrix a, b;
    pose.computePose(vpPose::DEMENTHON, a);
    pose.computePose(vpPose::LAGRANGE, b);
    cMo = pose.computeResidual(a) < pose.computeResidual(b) ? a : b;
  }
  pose.computePose(vpPose::VIRTUAL_VS, cMo);
}

} // namespace hvs_test
