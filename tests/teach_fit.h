// The reference of teach_by_showing.h, shared by tests/test_teach_by_showing.cpp and apps/studies/sstar_study.cpp: a
// teaching s*_N drawn at the paper's goal, and the pose near the goal that best fits it (fitAlongNull(): the cost
// profile along the null twist n, minimised over the 5 other directions), over ViSP's projection (vpPoint::track); n
// and the other directions are the right singular vectors of ViSP's interaction matrix (vpFeaturePoint::interaction).
// None of the library's feature code is used.
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeaturePoint.h>

namespace hvs_teach {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// The target points of the paper (target frame, m) as vpPoints.
inline std::vector<vpPoint> target(const std::vector<std::array<double, 3>> &points)
{
  std::vector<vpPoint> t;
  for (const auto &p : points)
    t.emplace_back(p[0], p[1], p[2]);
  return t;
}

/// s = (x1, y1, ...) at cMo and ViSP's interaction matrix there (exact depths), by vpPoint::track and vpFeaturePoint.
inline void project(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cMo, Eigen::VectorXd &s,
                    Eigen::MatrixXd &J)
{
  const auto k = static_cast<Eigen::Index>(2 * pts.size());
  s.resize(k);
  J.resize(k, 6);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    vpPoint P = pts[i];
    P.track(cMo);
    vpFeaturePoint f;
    f.set_xyZ(P.get_x(), P.get_y(), P.get_Z());
    const vpMatrix Li = f.interaction();
    const auto r = static_cast<Eigen::Index>(2 * i);
    s[r] = P.get_x();
    s[r + 1] = P.get_y();
    for (unsigned int c = 0; c < 6; ++c) {
      J(r, c) = Li[0][c];
      J(r + 1, c) = Li[1][c];
    }
  }
}

/// The unit null twist of ViSP's L at cMo (right singular vector of the smallest singular value), its component of
/// largest magnitude > 0, and the singular values.
inline Vector6 nullTwist(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cMo, Eigen::VectorXd *sv = nullptr)
{
  Eigen::VectorXd s;
  Eigen::MatrixXd J;
  project(pts, cMo, s, J);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  Vector6 n = svd.matrixV().col(5);
  Eigen::Index largest = 0;
  n.cwiseAbs().maxCoeff(&largest);
  if (n[largest] < 0.0)
    n = -n;
  if (sv)
    *sv = svd.singularValues();
  return n;
}

/// The teaching error w = s*_N - s* (k) of N frames with Gaussian noise sigma per coordinate: the mean of N draws
/// (explicit), or, the noise being Gaussian, the mean drawn directly from N(0, sigma^2 / N).
inline Eigen::VectorXd teachingError(std::mt19937_64 &rng, Eigen::Index k, double sigma, unsigned int frames,
                                     bool explicit_mean)
{
  Eigen::VectorXd w = Eigen::VectorXd::Zero(k);
  if (explicit_mean) {
    std::normal_distribution<double> n(0.0, sigma);
    for (unsigned int f = 0; f < frames; ++f)
      for (Eigen::Index i = 0; i < k; ++i)
        w[i] += n(rng);
    w /= frames;
  } else {
    std::normal_distribution<double> n(0.0, sigma / std::sqrt(static_cast<double>(frames)));
    for (Eigen::Index i = 0; i < k; ++i)
      w[i] = n(rng);
  }
  return w;
}

/// s = (x1, y1, ...) at the camera pose cdMc = exp(xi) (cMo = exp(xi)^-1 cdMo), by vpPoint::track.
inline Eigen::VectorXd featuresAt(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cdMo, const Vector6 &xi)
{
  vpColVector x(6);
  for (unsigned int i = 0; i < 6; ++i)
    x[i] = xi[i];
  const vpHomogeneousMatrix cMo = vpExponentialMap::direct(x, 1.0).inverse() * cdMo;
  Eigen::VectorXd s(static_cast<Eigen::Index>(2 * pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    vpPoint P = pts[i];
    P.track(cMo);
    s[static_cast<Eigen::Index>(2 * i)] = P.get_x();
    s[static_cast<Eigen::Index>(2 * i + 1)] = P.get_y();
  }
  return s;
}

/// The fit of s_taught at one alpha along n: cost P(alpha) = min over beta of |s(beta + alpha n) - s_taught|^2,
/// beta in the span of the 5 columns of V (orthogonal to n), and the twist xi = beta + alpha n reached.
struct ProfilePoint {
  double cost = 0.0;
  Vector6 xi = Vector6::Zero();
};

/// P(alpha) by Gauss-Newton over beta from xi_start's component in span(V), the Jacobian ds/dxi V by central
/// differences (step 1e-6) of the projection, each step at most max_step long and halved until the cost does not
/// rise; stops when |delta beta| < 1e-13 or after 60 steps.
inline ProfilePoint profileAt(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cdMo,
                              const Eigen::VectorXd &s_taught, const Vector6 &n, const Eigen::Matrix<double, 6, 5> &V,
                              double alpha, const Vector6 &xi_start, double max_step = 1e-2)
{
  Eigen::Matrix<double, 5, 1> beta = V.transpose() * xi_start;
  ProfilePoint p;
  const Eigen::Index k = s_taught.size();
  Eigen::MatrixXd Jb(k, 5);
  Eigen::VectorXd r = featuresAt(pts, cdMo, V * beta + alpha * n) - s_taught;
  p.cost = r.squaredNorm();
  for (int it = 0; it < 60; ++it) {
    const Vector6 xi = V * beta + alpha * n;
    constexpr double h = 1e-6;
    for (int j = 0; j < 5; ++j)
      Jb.col(j) = (featuresAt(pts, cdMo, xi + h * V.col(j)) - featuresAt(pts, cdMo, xi - h * V.col(j))) / (2.0 * h);
    Eigen::Matrix<double, 5, 1> delta = -(Jb.transpose() * Jb).ldlt().solve(Jb.transpose() * r);
    // Steps of at most max_step, halved until the cost does not rise: the minimum over beta nearest the start,
    // never a jump to another branch of solutions.
    if (delta.norm() > max_step)
      delta *= max_step / delta.norm();
    bool accepted = false;
    for (int half = 0; half < 30; ++half) {
      const Eigen::VectorXd r_new = featuresAt(pts, cdMo, V * (beta + delta) + alpha * n) - s_taught;
      if (r_new.squaredNorm() <= p.cost) {
        beta += delta;
        r = r_new;
        p.cost = r.squaredNorm();
        accepted = true;
        break;
      }
      delta *= 0.5;
    }
    if (!accepted || delta.norm() < 1e-13)
      break;
  }
  p.xi = V * beta + alpha * n;
  return p;
}

/// The pose that best fits s_taught near the goal: P(alpha) on `grid` points evenly spaced on [-range, range] (each
/// warm-started from its neighbour's beta, from the goal outwards), then a golden-section search on the two grid
/// intervals around the lowest point, to |interval| < 1e-7 range. A Gauss-Newton or Levenberg-Marquardt over the
/// whole pose is not used: the cost is quartic along n, and where its minimum is at the vertex (alpha ~ 0) the
/// Jacobian loses rank along n there and those methods stall before it (seen in trials).
struct Fit {
  Vector6 xi = Vector6::Zero(); ///< the best-fitting camera pose, cdMc = exp(xi)
  double alpha = 0.0;           ///< n^T xi
  double cost = 0.0;            ///< |s(xi) - s_taught|^2
  bool at_edge = false;         ///< the lowest grid point was +-range (the minimum may lie beyond)
};

inline Fit fitAlongNull(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cdMo,
                        const Eigen::VectorXd &s_taught, const Vector6 &n, const Eigen::Matrix<double, 6, 5> &V,
                        double range, int grid = 41)
{
  const int half = grid / 2;
  const double step = range / half;
  std::vector<ProfilePoint> P(static_cast<std::size_t>(2 * half + 1));
  P[static_cast<std::size_t>(half)] = profileAt(pts, cdMo, s_taught, n, V, 0.0, Vector6::Zero());
  for (int side : {1, -1})
    for (int i = 1; i <= half; ++i)
      P[static_cast<std::size_t>(half + side * i)] =
          profileAt(pts, cdMo, s_taught, n, V, side * i * step, P[static_cast<std::size_t>(half + side * (i - 1))].xi);
  std::size_t best = 0;
  for (std::size_t i = 1; i < P.size(); ++i)
    if (P[i].cost < P[best].cost)
      best = i;
  const double a0 = (static_cast<double>(best) - half) * step;
  double lo = std::max(-range, a0 - step), hi = std::min(range, a0 + step);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  ProfilePoint p1 = profileAt(pts, cdMo, s_taught, n, V, x1, P[best].xi),
               p2 = profileAt(pts, cdMo, s_taught, n, V, x2, P[best].xi);
  while (hi - lo > 1e-7 * range) {
    if (p1.cost < p2.cost) {
      hi = x2;
      x2 = x1;
      p2 = p1;
      x1 = hi - g * (hi - lo);
      p1 = profileAt(pts, cdMo, s_taught, n, V, x1, p2.xi);
    } else {
      lo = x1;
      x1 = x2;
      p1 = p2;
      x2 = lo + g * (hi - lo);
      p2 = profileAt(pts, cdMo, s_taught, n, V, x2, p1.xi);
    }
  }
  const ProfilePoint &q = p1.cost < p2.cost ? p1 : p2;
  Fit f;
  const bool grid_better = P[best].cost < q.cost;
  f.xi = grid_better ? P[best].xi : q.xi;
  f.cost = grid_better ? P[best].cost : q.cost;
  f.alpha = n.dot(f.xi);
  f.at_edge = best == 0 || best + 1 == P.size();
  return f;
}

/// The 5 right singular vectors of ViSP's L at cMo other than the null twist (columns, orthonormal, orthogonal to n).
inline Eigen::Matrix<double, 6, 5> rangeTwists(const std::vector<vpPoint> &pts, const vpHomogeneousMatrix &cMo)
{
  Eigen::VectorXd s;
  Eigen::MatrixXd J;
  project(pts, cMo, s, J);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  return svd.matrixV().leftCols(5);
}

inline vpHomogeneousMatrix poseOf(const Vector6 &xi)
{
  vpColVector x(6);
  for (unsigned int i = 0; i < 6; ++i)
    x[i] = xi[i];
  return vpExponentialMap::direct(x, 1.0);
}

/// Translation of the camera centre (mm) and rotation angle (deg) of cdMc.
inline std::array<double, 2> poseError(const vpHomogeneousMatrix &cdMc)
{
  return {1e3 * cdMc.getTranslationVector().frobeniusNorm(), vpMath::deg(vpThetaUVector(cdMc).getTheta())};
}

} // namespace hvs_teach
