// A lab arm as the tests model it, apart from hvs::VelocityLoop (tests/test_robot_dynamics.cpp,
// tests/test_reach_partial_frames.cpp): each command is executed L periods late through a first-order lag of tau,
// integrated at the midpoints of 200 substeps; the joints execute diag(1 + eps) of it; the encoders report
// fMc = fMw wMc with each increment's twist read as diag(1 + kappa) of it.
#pragma once

#include <cmath>
#include <deque>
#include <random>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>

namespace hvs_test {

/// The target's centroids (px) as the camera `cam` sees it at cMo, each coordinate with the noise `noise` added (u
/// then v, point by point, from `rng`).
inline std::vector<vpImagePoint> noisyCentroids(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo,
                                                const vpCameraParameters &cam, std::normal_distribution<double> &noise,
                                                std::mt19937 &rng)
{
  std::vector<vpImagePoint> cogs;
  for (vpPoint q : target) {
    q.track(cMo);
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam, q.get_x(), q.get_y(), ip);
    ip.set_uv(ip.get_u() + noise(rng), ip.get_v() + noise(rng));
    cogs.push_back(ip);
  }
  return cogs;
}

class LabArm
{
public:
  LabArm(const vpHomogeneousMatrix &cMo0, unsigned int latency, double tau, double eps, double kappa, std::mt19937 &rng)
      : queue_(latency, vpColVector(6, 0.0)), tau_(tau), wMc_(cMo0.inverse()), v_(6, 0.0)
  {
    std::normal_distribution<double> n(0.0, 1.0);
    for (double &e : eps_)
      e = 1.0 + eps * n(rng);
    for (double &k : kappa_)
      k = 1.0 + kappa * n(rng);
    fMc_ = fMw_ * wMc_;
  }
  vpHomogeneousMatrix cMo() const { return wMc_.inverse(); } // wMo = identity
  const vpHomogeneousMatrix &fMc() const { return fMc_; }
  void send(const vpColVector &cmd)
  {
    queue_.push_back(cmd);
    vpColVector u = queue_.front();
    queue_.pop_front();
    for (unsigned int k = 0; k < 6; ++k)
      u[k] *= eps_[k];
    const vpHomogeneousMatrix before = wMc_;
    const int fine = 200;
    const double h = 0.04 / fine;
    for (int k = 0; k < fine; ++k) {
      if (tau_ == 0.0) {
        v_ = u;
      } else {
        const vpColVector vm = u + std::exp(-0.5 * h / tau_) * (v_ - u);
        v_ = u + std::exp(-h / tau_) * (v_ - u);
        wMc_ = wMc_ * vpExponentialMap::direct(vm, h);
        continue;
      }
      wMc_ = wMc_ * vpExponentialMap::direct(u, h);
    }
    vpColVector xi = vpExponentialMap::inverse(before.inverse() * wMc_, 1.0);
    for (unsigned int k = 0; k < 6; ++k)
      xi[k] *= kappa_[k];
    fMc_ = fMc_ * vpExponentialMap::direct(xi, 1.0);
  }

private:
  std::deque<vpColVector> queue_;
  double tau_;
  vpHomogeneousMatrix wMc_, fMc_;
  const vpHomogeneousMatrix fMw_ = vpHomogeneousMatrix(0.3, -0.2, 0.6, 0.4, -0.3, 0.2); // the arm's base
  vpColVector v_;
  double eps_[6], kappa_[6];
};

} // namespace hvs_test
