// Closed-loop harness for the pose estimators, shared by tests/test_pose_estimator.cpp and
// apps/studies/pose_study.cpp: a true camera moves from the paper's initial pose to its desired (singular)
// pose with a known velocity profile; estimators are fed noisy normalized image points and the applied
// twist; per-step depth and pose errors are recorded.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>
#include <visp3/core/vpVelocityTwistMatrix.h>

#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>

namespace hvs_pose {

using Points2 = std::vector<std::array<double, 2>>;

inline std::vector<vpPoint> paperTarget()
{
  return {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
}

inline vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg, double ry_deg, double rz_deg)
{
  return vpHomogeneousMatrix(vpTranslationVector(tx, ty, tz),
                             vpThetaUVector(vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg)));
}

inline vpHomogeneousMatrix paperInitial()
{
  return pose(0.0022, 0.001, 0.501, 0.8, 0.4, 0.6);
}
inline vpHomogeneousMatrix paperDesired()
{
  return pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
}

inline Points2 projectAll(const vpHomogeneousMatrix &cMo, const std::vector<vpPoint> &target)
{
  Points2 xy;
  for (const vpPoint &p : target) {
    const double X = cMo[0][0] * p.get_oX() + cMo[0][1] * p.get_oY() + cMo[0][2] * p.get_oZ() + cMo[0][3];
    const double Y = cMo[1][0] * p.get_oX() + cMo[1][1] * p.get_oY() + cMo[1][2] * p.get_oZ() + cMo[1][3];
    const double Z = cMo[2][0] * p.get_oX() + cMo[2][1] * p.get_oY() + cMo[2][2] * p.get_oZ() + cMo[2][3];
    xy.push_back({X / Z, Y / Z});
  }
  return xy;
}

inline std::vector<double> depthsOf(const vpHomogeneousMatrix &cMo, const std::vector<vpPoint> &target)
{
  std::vector<double> Z;
  for (const vpPoint &p : target)
    Z.push_back(cMo[2][0] * p.get_oX() + cMo[2][1] * p.get_oY() + cMo[2][2] * p.get_oZ() + cMo[2][3]);
  return Z;
}

/// Error twist of est relative to truth: truth = exp(e)^-1 est (the estimator's convention).
inline vpColVector errorTwist(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &truth)
{
  return vpExponentialMap::inverse(est * truth.inverse());
}

/// |translation| (m) and angle (rad) of est * truth^-1.
inline std::array<double, 2> poseError(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &truth)
{
  const vpHomogeneousMatrix D = est * truth.inverse();
  return {D.getTranslationVector().frobeniusNorm(), vpThetaUVector(D.getRotationMatrix()).getTheta()};
}

enum class Profile {
  Geodesic, ///< v = xi * d/dt(1 - exp(-lambda t)): the camera slides along the SE(3) geodesic to the goal
  LawC      ///< v = -lambda L^+ (s - s*), L with the measured points and TRUE depths, SVD threshold 1e-4
};

enum class Method {
  Filter,  ///< hvs::ThreePointPoseEstimator
  Naive,   ///< AP3P on each frame, the solution closest to the previous estimate (keep it if none)
  Vvs1,    ///< prediction with the applied twist + one damped Gauss-Newton (VVS) step
  VvsConv, ///< prediction with the applied twist + Gauss-Newton to convergence (restart from the last estimate)
  Window   ///< prototype: Levenberg-Marquardt over the last `window` motion-compensated frames
};

inline const char *methodName(Method m)
{
  switch (m) {
  case Method::Filter:
    return "filter";
  case Method::Naive:
    return "naive-ap3p";
  case Method::Vvs1:
    return "pred+1vvs";
  case Method::VvsConv:
    return "pred+vvs-conv";
  case Method::Window:
    return "window";
  }
  return "?";
}

struct RunConfig {
  double sigma_px = 0.1;     ///< image noise, pixels, each coordinate
  double px = 800.0;         ///< focal length (px)
  unsigned int steps = 1000; ///< servo steps after the first frame
  double dt = 0.04;          ///< sampling time (s)
  double lambda = 0.5;       ///< gain of the velocity profile (1/s)
  Profile profile = Profile::Geodesic;
  unsigned int seed = 1;        ///< seed of the image (and execution) noise
  double exec_noise_t = 0.0;    ///< std of a true execution error per step added to the motion (m), each axis
  double exec_noise_r = 0.0;    ///< same for the rotation (rad)
  unsigned int init_frames = 1; ///< frames at rest averaged by the filter's initialization
  unsigned int window = 100;    ///< frames of Method::Window
  double vvs_damping = 1e-2;    ///< damping of Vvs1: mu = (vvs_damping * largest singular value of L)^2
  vpHomogeneousMatrix cMo_initial = paperInitial();
  vpHomogeneousMatrix cdMo = paperDesired();
  bool prior_is_desired = true;    ///< the filter's initialization prior: cdMo, or else `prior`
  vpHomogeneousMatrix prior;       ///< used when prior_is_desired is false
  hvs::PoseEstimatorParams params; ///< filter parameters (sigma_image is set from sigma_px / px)
};

struct RunResult {
  std::vector<double> depth_err; ///< |Z_est - Z_true| (m), 3 per step, steps 1..N
  std::vector<double> t_err;     ///< pose translation error per step (m)
  std::vector<double> r_err;     ///< pose rotation error per step (rad)
  std::vector<double> nees;      ///< filter only: e^T P^-1 e per step
  double init_depth_err = 0.0;   ///< max depth error of the initial estimate (m)
  double final_goal_t = 0.0;     ///< distance of the true camera to the goal at the end (m)
};

/// Runs one estimator over one closed-loop trajectory.
inline RunResult run(Method method, const RunConfig &cfg)
{
  const std::vector<vpPoint> target = paperTarget();
  hvs::PoseEstimatorParams params = cfg.params;
  params.sigma_image = std::max(cfg.sigma_px, 1e-6) / cfg.px;
  std::mt19937 rng(cfg.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sig = cfg.sigma_px / cfg.px;
  auto measure = [&](const vpHomogeneousMatrix &M) {
    Points2 xy = projectAll(M, target);
    for (auto &p : xy) {
      p[0] += sig * gauss(rng);
      p[1] += sig * gauss(rng);
    }
    return xy;
  };

  vpHomogeneousMatrix cMo = cfg.cMo_initial;
  hvs::ThreePointPoseEstimator filter(target, params);
  std::vector<Points2> frames;
  for (unsigned int f = 0; f < std::max(1u, cfg.init_frames); ++f)
    frames.push_back(measure(cMo));
  vpHomogeneousMatrix est = filter.initialize(frames, cfg.prior_is_desired ? cfg.cdMo : cfg.prior);

  RunResult res;
  {
    const std::vector<double> Zt = depthsOf(cMo, target), Ze = depthsOf(est, target);
    for (std::size_t i = 0; i < Zt.size(); ++i)
      res.init_depth_err = std::max(res.init_depth_err, std::fabs(Ze[i] - Zt[i]));
  }

  // Geodesic profile: body twist xi brings the camera from cMo_initial to cdMo in unit "time".
  const vpColVector xi = vpExponentialMap::inverse(cfg.cMo_initial * cfg.cdMo.inverse());
  const Points2 s_star = projectAll(cfg.cdMo, target);
  const double zmean = 0.5;
  Points2 xy = frames.back();
  std::vector<std::pair<Points2, vpHomogeneousMatrix>> win; // (z_j, B_j): cMo_j = B_j cMo_now

  for (unsigned int k = 0; k < cfg.steps; ++k) {
    vpColVector v(6, 0.0);
    if (cfg.profile == Profile::Geodesic) {
      const double a = std::exp(-cfg.lambda * k * cfg.dt) - std::exp(-cfg.lambda * (k + 1) * cfg.dt);
      v = xi * (a / cfg.dt);
    } else {
      std::vector<hvs::ImagePoint> pts;
      const std::vector<double> Zt = depthsOf(cMo, target);
      for (std::size_t i = 0; i < target.size(); ++i)
        pts.push_back({xy[i][0], xy[i][1], Zt[i]});
      const hvs::PointFeatures f = hvs::stackPointFeatures(pts);
      vpColVector e(6);
      for (unsigned int i = 0; i < 3; ++i) {
        e[2 * i] = xy[i][0] - s_star[i][0];
        e[2 * i + 1] = xy[i][1] - s_star[i][1];
      }
      v = -cfg.lambda * (f.L.pseudoInverse(1e-4) * e);
    }
    // True motion (plus an optional execution error, in the new camera frame).
    cMo = vpExponentialMap::direct(v, cfg.dt).inverse() * cMo;
    if (cfg.exec_noise_t > 0.0 || cfg.exec_noise_r > 0.0) {
      vpColVector w(6);
      for (unsigned int j = 0; j < 6; ++j)
        w[j] = (j < 3 ? cfg.exec_noise_t : cfg.exec_noise_r) * gauss(rng);
      cMo = vpExponentialMap::direct(w).inverse() * cMo;
    }
    xy = measure(cMo);

    const vpHomogeneousMatrix pred = vpExponentialMap::direct(v, cfg.dt).inverse() * est;
    const vpHomogeneousMatrix Estep = vpExponentialMap::direct(v, cfg.dt);
    for (auto &f : win)
      f.second = f.second * Estep;
    win.emplace_back(xy, vpHomogeneousMatrix());
    if (win.size() > cfg.window)
      win.erase(win.begin());
    switch (method) {
    case Method::Window: {
      // Levenberg-Marquardt with cost-decrease acceptance on sum_j |z_j - h(B_j T)|^2.
      auto assemble = [&](const vpHomogeneousMatrix &T, vpMatrix *A, vpColVector *g) {
        double cost = 0.0;
        for (const auto &f : win) {
          const vpHomogeneousMatrix Mj = f.second * T;
          const Points2 h = projectAll(Mj, target);
          const std::vector<double> Z = depthsOf(Mj, target);
          if (*std::min_element(Z.begin(), Z.end()) <= 0.0)
            return 1e300;
          vpColVector r(6);
          for (unsigned int i = 0; i < 3; ++i) {
            r[2 * i] = f.first[i][0] - h[i][0];
            r[2 * i + 1] = f.first[i][1] - h[i][1];
          }
          cost += r.sumSquare();
          if (A) {
            std::vector<hvs::ImagePoint> pts;
            for (std::size_t i = 0; i < target.size(); ++i)
              pts.push_back({h[i][0], h[i][1], Z[i]});
            const vpMatrix J = hvs::stackPointFeatures(pts).L * vpMatrix(vpVelocityTwistMatrix(f.second));
            *A += J.AtA();
            *g += J.t() * r;
          }
        }
        return cost;
      };
      est = pred;
      double mu_rel = 1e-3;
      for (unsigned int it = 0; it < 5; ++it) {
        vpMatrix A(6, 6, 0.0);
        vpColVector g(6, 0.0);
        const double c0 = assemble(est, &A, &g);
        double mx = 0;
        for (unsigned int j = 0; j < 6; ++j)
          mx = std::max(mx, A[j][j]);
        bool ok = false;
        for (int t = 0; t < 10 && !ok; ++t) {
          vpMatrix Ad = A;
          for (unsigned int j = 0; j < 6; ++j)
            Ad[j][j] += mu_rel * mx;
          const vpColVector d = Ad.inverseByLU() * g;
          const vpHomogeneousMatrix Tn = vpExponentialMap::direct(d).inverse() * est;
          if (assemble(Tn, nullptr, nullptr) < c0) {
            est = Tn;
            ok = true;
            mu_rel = std::max(mu_rel * 0.3, 1e-9);
          } else {
            mu_rel *= 10;
          }
        }
        if (!ok)
          break;
      }
      break;
    }
    case Method::Filter:
      est = filter.update(v, cfg.dt, xy);
      break;
    case Method::Naive: {
      const std::vector<vpHomogeneousMatrix> sols = hvs::p3pSolutions(target, xy);
      double best = 1e300;
      for (const vpHomogeneousMatrix &S : sols) {
        const std::array<double, 2> d = poseError(S, est);
        if (d[0] + zmean * d[1] < best) {
          best = d[0] + zmean * d[1];
          est = S;
        }
      }
      if (sols.empty())
        est = pred;
      break;
    }
    case Method::Vvs1:
    case Method::VvsConv: {
      est = pred;
      const unsigned int iters = method == Method::Vvs1 ? 1 : 30;
      for (unsigned int it = 0; it < iters; ++it) {
        std::vector<hvs::ImagePoint> pts;
        const Points2 h = projectAll(est, target);
        const std::vector<double> Z = depthsOf(est, target);
        if (*std::min_element(Z.begin(), Z.end()) <= 0.0) { // diverged behind the camera: keep the prediction
          est = pred;
          break;
        }
        for (std::size_t i = 0; i < target.size(); ++i)
          pts.push_back({h[i][0], h[i][1], Z[i]});
        const hvs::PointFeatures f = hvs::stackPointFeatures(pts);
        vpColVector r(6);
        for (unsigned int i = 0; i < 3; ++i) {
          r[2 * i] = xy[i][0] - h[i][0];
          r[2 * i + 1] = xy[i][1] - h[i][1];
        }
        vpColVector d;
        if (method == Method::Vvs1) {
          vpMatrix A = f.L.AtA();
          vpColVector sv;
          vpMatrix U = f.L, V;
          U.svd(sv, V);
          const double mu = std::pow(cfg.vvs_damping * sv.getMaxValue(), 2);
          for (unsigned int j = 0; j < 6; ++j)
            A[j][j] += mu;
          d = A.inverseByLU() * (f.L.t() * r);
        } else {
          d = f.L.pseudoInverse(1e-6) * r;
        }
        est = vpExponentialMap::direct(d).inverse() * est;
        if (d.frobeniusNorm() < 1e-13)
          break;
      }
      break;
    }
    }

    const std::vector<double> Zt = depthsOf(cMo, target), Ze = depthsOf(est, target);
    for (std::size_t i = 0; i < Zt.size(); ++i)
      res.depth_err.push_back(std::fabs(Ze[i] - Zt[i]));
    const std::array<double, 2> pe = poseError(est, cMo);
    res.t_err.push_back(pe[0]);
    res.r_err.push_back(pe[1]);
    if (method == Method::Filter) {
      const vpColVector e = errorTwist(est, cMo);
      Eigen::Matrix<double, 6, 6> P;
      Eigen::Matrix<double, 6, 1> ee;
      const vpMatrix C = filter.covariance();
      for (unsigned int i = 0; i < 6; ++i) {
        ee[i] = e[i];
        for (unsigned int j = 0; j < 6; ++j)
          P(i, j) = C[i][j];
      }
      res.nees.push_back(ee.dot(P.ldlt().solve(ee)));
    }
  }
  res.final_goal_t = poseError(cMo, cfg.cdMo)[0];
  return res;
}

/// q-quantile (0..1) of the values, by nearest rank on a sorted copy.
inline double quantile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), std::ceil(q * static_cast<double>(v.size())) - 1));
  return v[std::max<std::size_t>(i, 0)];
}

} // namespace hvs_pose
