#include <halleyvs/pose_estimator.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <halleyvs/circle_image.h>
#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>

namespace hvs {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Points2 = std::vector<std::array<double, 2>>;
using MotionHistory = std::deque<std::pair<vpColVector, double>>; // the steps' twists and durations, newest first

template <typename T> std::string str(const T &value)
{
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

[[noreturn]] void fail(const std::string &where, const std::string &what, int code = vpException::badValue)
{
  throw Exception(code, "hvs::ThreePointPoseEstimator::" + where + ": " + what);
}

void checkFinitePose(const vpHomogeneousMatrix &M, const std::string &where, const char *name)
{
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      if (!std::isfinite(M[i][j]))
        fail(where, std::string(name) + " is not finite: entry (" + str(i) + "," + str(j) + ") = " + str(M[i][j]));
}

/// The checks of a frame's points; `visible` (may be null: every point) the ones measured, whose xy must be finite.
void checkPoints2(const Points2 &xy, std::size_t n, const std::string &where,
                  const std::vector<bool> *visible = nullptr)
{
  if (xy.size() != n)
    fail(where, "expected " + str(n) + " image points (one per target point), got " + str(xy.size()),
         vpException::dimensionError);
  if (visible && visible->size() != n)
    fail(where, "expected " + str(n) + " visibility flags (one per target point), got " + str(visible->size()),
         vpException::dimensionError);
  for (std::size_t i = 0; i < xy.size(); ++i)
    for (int c = 0; c < 2; ++c)
      if ((!visible || (*visible)[i]) && !std::isfinite(xy[i][c]))
        fail(where, "image point " + str(i) + ": " + (c == 0 ? "x" : "y") + " is not finite: " + str(xy[i][c]));
}

Vec6 toVec6(const vpColVector &v)
{
  Vec6 e;
  for (unsigned int k = 0; k < 6; ++k)
    e[k] = v[k];
  return e;
}

vpColVector toVp(const Vec6 &e)
{
  vpColVector v(6);
  for (unsigned int k = 0; k < 6; ++k)
    v[k] = e[k];
  return v;
}

/// exp(d)^-1 * M: the pose seen from the camera displaced by the twist d.
vpHomogeneousMatrix displace(const vpHomogeneousMatrix &M, const Vec6 &d)
{
  return vpExponentialMap::direct(toVp(d)).inverse() * M;
}

/// Error twist e of `est` relative to `ref`: ref = exp(e)^-1 est.
Vec6 errorTwist(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &ref)
{
  return toVec6(vpExponentialMap::inverse(est * ref.inverse()));
}

/// Adjoint of M = [R t] acting on twists (v, w): [R [t]x R; 0 R] (ViSP's vpVelocityTwistMatrix(M)).
Mat6 adjoint(const vpHomogeneousMatrix &M)
{
  Eigen::Matrix3d R, tx;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      R(i, j) = M[i][j];
  const double tx_ = M[0][3], ty = M[1][3], tz = M[2][3];
  tx << 0, -tz, ty, tz, 0, -tx_, -ty, tx_, 0;
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = tx * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

/// The target as the filter measures it: its points (object frame), and, for a target of dots, the radius of each
/// point's disc and the unit normal of their plane (PoseEstimatorParams::disc_radii, disc_normal).
struct ObjectModel {
  std::vector<Eigen::Vector3d> P;
  std::vector<double> radii; // empty: points
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  ObjectModel(std::vector<Eigen::Vector3d> points) : P(std::move(points)) {} // NOLINT: a target of points
  std::size_t size() const { return P.size(); }
  const Eigen::Vector3d &operator[](std::size_t i) const { return P[i]; }
  std::vector<Eigen::Vector3d>::const_iterator begin() const { return P.begin(); }
  std::vector<Eigen::Vector3d>::const_iterator end() const { return P.end(); }
};

/// Projection h(M) of the target (2N) and its interaction matrix L (2N x 6) at M; returns the smallest depth. For a
/// dot, h is the centroid of its disc's image, the centre of the image ellipse (circleImageCentre(), circle_image.h),
/// and L that of its centre point (the disc changes it by O(r^2 / Z^2)); a disc whose image is not an ellipse returns
/// -infinity, as a point behind the camera.
double project(const vpHomogeneousMatrix &M, const ObjectModel &oP, VecX &h, MatX &L)
{
  const auto n = static_cast<Eigen::Index>(oP.size());
  h.resize(2 * n);
  L.resize(2 * n, 6);
  double zmin = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d &o = oP[static_cast<std::size_t>(i)];
    const double X = M[0][0] * o[0] + M[0][1] * o[1] + M[0][2] * o[2] + M[0][3];
    const double Y = M[1][0] * o[0] + M[1][1] * o[1] + M[1][2] * o[2] + M[1][3];
    const double Z = M[2][0] * o[0] + M[2][1] * o[1] + M[2][2] * o[2] + M[2][3];
    zmin = std::min(zmin, Z);
    const double iZ = 1.0 / Z, x = X * iZ, y = Y * iZ;
    h[2 * i] = x;
    h[2 * i + 1] = y;
    if (!oP.radii.empty() && oP.radii[static_cast<std::size_t>(i)] > 0.0) {
      const Eigen::Vector3d &n = oP.normal;
      const std::optional<std::array<double, 2>> c = circleImageCentre(
          {X, Y, Z},
          {M[0][0] * n[0] + M[0][1] * n[1] + M[0][2] * n[2], M[1][0] * n[0] + M[1][1] * n[1] + M[1][2] * n[2],
           M[2][0] * n[0] + M[2][1] * n[1] + M[2][2] * n[2]},
          oP.radii[static_cast<std::size_t>(i)]);
      if (!c)
        zmin = -std::numeric_limits<double>::infinity();
      else {
        h[2 * i] = (*c)[0];
        h[2 * i + 1] = (*c)[1];
      }
    }
    L.row(2 * i) << -iZ, 0.0, x * iZ, x * y, -(1.0 + x * x), y;
    L.row(2 * i + 1) << 0.0, -iZ, y * iZ, 1.0 + y * y, -x * y, -x;
  }
  return zmin;
}

/// Whether `visible` (may be null: every point) leaves every point in.
bool allVisible(const std::vector<bool> *visible)
{
  return !visible || std::all_of(visible->begin(), visible->end(), [](bool b) { return b; });
}

/// The model of the visible points only (their points and radii, in order); the discs' normal stays the whole
/// target's.
ObjectModel visibleModel(const ObjectModel &all, const std::vector<bool> &visible)
{
  std::vector<Eigen::Vector3d> P;
  std::vector<double> radii;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (visible[i]) {
      P.push_back(all[i]);
      if (!all.radii.empty())
        radii.push_back(all.radii[i]);
    }
  ObjectModel m(std::move(P));
  m.radii = std::move(radii);
  m.normal = all.normal;
  return m;
}

/// The visible points of xy, in order (a hidden point's xy is never read).
Points2 visiblePoints(const Points2 &xy, const std::vector<bool> &visible)
{
  Points2 out;
  for (std::size_t i = 0; i < xy.size(); ++i)
    if (visible[i])
      out.push_back(xy[i]);
  return out;
}

VecX stack(const Points2 &xy)
{
  VecX z(2 * static_cast<Eigen::Index>(xy.size()));
  for (std::size_t i = 0; i < xy.size(); ++i) {
    z[static_cast<Eigen::Index>(2 * i)] = xy[i][0];
    z[static_cast<Eigen::Index>(2 * i + 1)] = xy[i][1];
  }
  return z;
}

/// The random walk of one step (the file comment's Q): the variance of each translation and each rotation axis.
std::array<double, 2> stepNoise(const PoseEstimatorParams &p, const vpColVector &v, double dt)
{
  const double dtr = std::hypot(std::hypot(v[0], v[1]), v[2]) * dt;
  const double drr = std::hypot(std::hypot(v[3], v[4]), v[5]) * dt;
  return {p.process_noise_t * p.process_noise_t + std::pow(p.process_noise_rel * dtr, 2),
          p.process_noise_r * p.process_noise_r + std::pow(p.process_noise_rel * drr, 2)};
}

/// Levenberg-Marquardt on |z - h(M)|^2 (no prior). Returns the refined pose; `rms` its RMS residual.
vpHomogeneousMatrix refine(vpHomogeneousMatrix M, const ObjectModel &oP, const VecX &z, unsigned int iterations,
                           double &rms)
{
  VecX h;
  MatX L;
  if (project(M, oP, h, L) <= 0.0) {
    rms = std::numeric_limits<double>::infinity();
    return M;
  }
  double cost = (z - h).squaredNorm();
  double mu = 1e-6 * (L.transpose() * L).diagonal().maxCoeff();
  bool done = false;
  for (unsigned int it = 0; it < iterations && cost > 0.0 && !done; ++it) {
    const Mat6 A = L.transpose() * L;
    const Vec6 g = L.transpose() * (z - h);
    bool accepted = false;
    for (int tries = 0; tries < 20 && !accepted; ++tries) {
      Mat6 Ad = A;
      Ad.diagonal().array() += mu;
      const Vec6 d = Ad.ldlt().solve(g);
      const vpHomogeneousMatrix Mn = displace(M, d);
      VecX hn;
      MatX Ln;
      if (project(Mn, oP, hn, Ln) > 0.0) {
        const double cn = (z - hn).squaredNorm();
        if (cn <= cost) {
          M = Mn;
          h = hn;
          L = Ln;
          const bool small = cost - cn <= 1e-16 * cost || d.norm() < 1e-14;
          cost = cn;
          mu = std::max(mu * 0.1, 1e-15);
          accepted = true;
          done = small;
          continue;
        }
      }
      mu *= 10.0;
    }
    done = done || !accepted;
  }
  rms = std::sqrt(cost / static_cast<double>(z.size()));
  return M;
}

/// Distance between two poses of the camera: |translation| + zmean * angle of M1 * M2^-1 (m).
double poseDistance(const vpHomogeneousMatrix &M1, const vpHomogeneousMatrix &M2, double zmean)
{
  const vpHomogeneousMatrix D = M1 * M2.inverse();
  const vpThetaUVector tu(D.getRotationMatrix());
  return D.getTranslationVector().frobeniusNorm() + zmean * tu.getTheta();
}

double meanDepth(const vpHomogeneousMatrix &M, const ObjectModel &oP)
{
  double s = 0.0;
  for (const Eigen::Vector3d &o : oP)
    s += M[2][0] * o[0] + M[2][1] * o[1] + M[2][2] * o[2] + M[2][3];
  return s / static_cast<double>(oP.size());
}

std::vector<vpHomogeneousMatrix> ap3p(const ObjectModel &oP, const Points2 &xy)
{
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (std::size_t i = 0; i < 3; ++i) {
    obj.emplace_back(oP[i][0], oP[i][1], oP[i][2]);
    img.emplace_back(xy[i][0], xy[i][1]);
  }
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  const int n = cv::solveP3P(obj, img, K, cv::noArray(), rvecs, tvecs, cv::SOLVEPNP_AP3P);
  std::vector<vpHomogeneousMatrix> out;
  for (int k = 0; k < n; ++k) {
    cv::Mat R;
    cv::Rodrigues(rvecs[static_cast<std::size_t>(k)], R);
    const cv::Mat &t = tvecs[static_cast<std::size_t>(k)];
    vpHomogeneousMatrix M;
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        M[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = R.at<double>(i, j);
      M[static_cast<unsigned int>(i)][3] = t.at<double>(i);
      for (int j = 0; j < 4; ++j)
        finite = finite && std::isfinite(M[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)]);
    }
    if (finite)
      out.push_back(M);
  }
  return out;
}

struct Choice {
  vpHomogeneousMatrix M;
  PoseInitInfo info;
};

/// The documented first-frame rule (see ThreePointPoseEstimator::initialize()).
Choice choosePose(const ObjectModel &oP, const VecX &z, const Points2 &xy, const vpHomogeneousMatrix &prior,
                  double sigma, const PoseEstimatorParams &p)
{
  std::vector<vpHomogeneousMatrix> cands = ap3p(oP, xy);
  Choice c;
  c.info.p3p_solutions = static_cast<unsigned int>(cands.size());
  cands.push_back(prior);
  const double zmean = std::max(meanDepth(prior, oP), 1e-6);
  double best_d = std::numeric_limits<double>::infinity(), best_rms = best_d;
  int best = -1, best_any = -1;
  std::vector<vpHomogeneousMatrix> refined(cands.size());
  std::vector<double> rms(cands.size());
  for (std::size_t k = 0; k < cands.size(); ++k) {
    refined[k] = refine(cands[k], oP, z, p.init_iterations, rms[k]);
    if (!std::isfinite(rms[k]))
      continue;
    ++c.info.candidates;
    if (rms[k] < best_rms) {
      best_rms = rms[k];
      best_any = static_cast<int>(k);
    }
    if (rms[k] <= p.consistency_gate * sigma) {
      ++c.info.consistent;
      const double d = poseDistance(refined[k], prior, zmean);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(k);
      }
    }
  }
  if (best < 0)
    best = best_any;
  if (best < 0)
    fail("initialize", "no pose puts the target in front of the camera (AP3P gave " + str(c.info.p3p_solutions) +
                           " solutions; the prior puts a point behind the camera)");
  const auto b = static_cast<std::size_t>(best);
  c.M = refined[b];
  c.info.from_prior = b + 1 == cands.size();
  c.info.residual_rms = rms[b];
  c.info.prior_distance = poseDistance(c.M, prior, zmean);
  return c;
}

std::vector<Eigen::Vector3d> objectPoints(const std::vector<vpPoint> &target)
{
  std::vector<Eigen::Vector3d> oP;
  oP.reserve(target.size());
  for (const vpPoint &pt : target)
    oP.emplace_back(pt.get_oX(), pt.get_oY(), pt.get_oZ());
  return oP;
}

/// The target of the filter: its points, with the discs of params.disc_radii (in the plane of params.disc_normal, or
/// of the first three points when it is zero).
ObjectModel objectModel(const std::vector<vpPoint> &target, const PoseEstimatorParams &params)
{
  ObjectModel m(objectPoints(target));
  m.radii = params.disc_radii;
  Eigen::Vector3d n(params.disc_normal[0], params.disc_normal[1], params.disc_normal[2]);
  if (n.norm() == 0.0 && m.size() >= 3)
    n = (m[1] - m[0]).cross(m[2] - m[0]);
  if (n.norm() > 0.0)
    m.normal = n.normalized();
  return m;
}

/// The filter's error state as named blocks (the file comment), each where it lies in x (-1: not estimated):
///   pose   e, 6: the error twist of the pose, cMo_true = exp(e)^-1 cMo;
///   scale  deps, 6: the odometry's scale errors (scale_prior > 0), the robot applying diag(1 + eps) v;
///   focal  dc, 1: the camera's focal scale (focal_prior > 0), a frame measuring c h;
///   offset ddelta, 1: the encoders' time offset (time_offset_prior > 0), each frame exposed delta before its motion.
struct Blocks {
  int scale = -1, focal = -1, offset = -1;
  int size = 6; // the pose's 6 first
  explicit Blocks(const PoseEstimatorParams &p)
  {
    if (p.scale_prior > 0.0) {
      scale = size;
      size += 6;
    }
    if (p.focal_prior > 0.0)
      focal = size++;
    if (p.time_offset_prior > 0.0)
      offset = size++;
  }
};

/// The nominal state the error state is about: the pose, and the blocks' values.
struct Nominal {
  vpHomogeneousMatrix cMo;
  std::array<double, 6> eps{};
  double focal = 1.0, offset = 0.0;
};

/// The nominal state moved by the error-state step d (the pose displaced by its block, the others added).
Nominal applyStep(const Nominal &x, const VecX &d, const Blocks &b)
{
  Nominal y = x;
  y.cMo = displace(x.cMo, d.head<6>());
  if (b.scale >= 0)
    for (int k = 0; k < 6; ++k)
      y.eps[static_cast<std::size_t>(k)] += d[b.scale + k];
  if (b.focal >= 0)
    y.focal += d[b.focal];
  if (b.offset >= 0)
    y.offset += d[b.offset];
  return y;
}

MatX loadP(const std::vector<double> &a, int n)
{
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(a.data(), n, n);
}

void storeP(const MatX &P, std::vector<double> &a)
{
  a.resize(static_cast<std::size_t>(P.size()));
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(a.data(), P.rows(), P.cols()) =
      0.5 * (P + P.transpose());
}

/// The prediction of one step (the file comment): the nominal state moved by the twist the robot applied (diag(1 +
/// eps) v with the scale block), the error state transported, F = [Ad diag(v dt); 0 I] on (pose, scale) and the
/// identity on the constant blocks, and the random walk Q on the pose.
struct Prediction {
  Nominal x;
  MatX P;
  vpColVector v; // the twist applied over the step, as the filter models it
};

Prediction predict(const Nominal &x, const MatX &P, const Blocks &b, const PoseEstimatorParams &p,
                   const vpColVector &v_applied, double dt)
{
  Prediction out;
  out.v = v_applied;
  if (b.scale >= 0)
    for (unsigned int k = 0; k < 6; ++k)
      out.v[k] = (1.0 + x.eps[k]) * v_applied[k];
  const vpHomogeneousMatrix Einv = vpExponentialMap::direct(out.v, dt).inverse();
  out.x = x;
  out.x.cMo = Einv * x.cMo;
  MatX F = MatX::Identity(b.size, b.size);
  F.topLeftCorner<6, 6>() = adjoint(Einv);
  if (b.scale >= 0)
    for (int k = 0; k < 6; ++k)
      F(k, b.scale + k) = v_applied[static_cast<unsigned int>(k)] * dt;
  const std::array<double, 2> q = stepNoise(p, out.v, dt);
  out.P = F * P * F.transpose();
  for (int k = 0; k < 3; ++k) {
    out.P(k, k) += q[0];
    out.P(k + 3, k + 3) += q[1];
  }
  return out;
}

/// Where the frame was exposed (the file comment): the camera delta before the motion's last reading, back along the
/// measured motion, the steps' twists newest first (history[0] the last step's). The exposure's pose is T cMo,
///   T = exp(r v_k) exp(dt_{k-1} v_{k-1}) ... exp(dt_0 v_0),
/// the exposure inside step k (r = delta - dt_0 - ... - dt_{k-1}; beyond the history, along its oldest twist); v its
/// step's twist: d(T cMo) / d delta moves the exposure's camera by -v.
struct Exposure {
  vpHomogeneousMatrix T;
  vpColVector v;
};

Exposure exposureOf(const MotionHistory &history, double delta)
{
  Exposure e{vpHomogeneousMatrix(), history.front().first};
  if (delta < 0.0) { // ahead of the last reading (the pose older than the frame): extrapolated
    // The step after the last one, dt_0 long, and what follows it, with the twist changing from step to step as it
    // did over the last one: v_{+1} = v_0 + (v_0 - v_1), then v_{+2} = v_0 + 2 (v_0 - v_1) held (the prior's +-2
    // frames): T = exp(-(a - dt_0) v_{+2}) exp(-dt_0 v_{+1}) for a = -delta beyond dt_0, exp(-a v_{+1}) within it.
    const vpColVector &v0 = history.front().first;
    const vpColVector dv = history.size() > 1 ? vpColVector(v0 - history[1].first) : vpColVector(6, 0.0);
    const double step = history.front().second, ahead = -delta;
    e.v = v0 + dv;
    e.T = vpExponentialMap::direct(e.v, -std::min(ahead, step));
    if (ahead > step) {
      e.v = v0 + 2.0 * dv;
      e.T = vpExponentialMap::direct(e.v, step - ahead) * e.T;
    }
    return e;
  }
  if (delta <= history.front().second || history.size() == 1) { // within the last step
    e.T = vpExponentialMap::direct(history.front().first, delta);
    return e;
  }
  double left = delta;
  for (std::size_t k = 0; k < history.size(); ++k) {
    const vpColVector &v = history[k].first;
    if (left <= history[k].second || k + 1 == history.size()) {
      e.T = vpExponentialMap::direct(v, left) * e.T;
      e.v = v;
      return e;
    }
    e.T = vpExponentialMap::direct(v, history[k].second) * e.T;
    left -= history[k].second;
  }
  return e;
}

/// The measurement of the visible points at the nominal state x (the file comment): h of the pose at the exposure,
/// T cMo (exposureOf()), times c; H its Jacobian in the error state (pose, scale, focal, offset blocks). Returns the
/// smallest depth (<= 0: a point behind the camera). `flow` (may be null): c L v, how the image moves per second at
/// the exposure, for the jitter of the exposure's time (time_jitter). `ahead` (may be null): for an exposure ahead of
/// the last reading (delta < 0), c L a (v_0 - 2 v_1 + v_2), a = -delta, the image's error of the extrapolated motion
/// taken at the size of the twist's last second difference (zero otherwise, or with fewer than three steps).
double measure(const Nominal &x, const Blocks &b, const MotionHistory &history, const ObjectModel &oP, VecX &h, MatX &H,
               VecX *flow = nullptr, VecX *ahead = nullptr)
{
  MatX L;
  const bool offset = b.offset >= 0 && x.offset != 0.0;
  Exposure ex{vpHomogeneousMatrix(), vpColVector(6, 0.0)};
  if (!history.empty()) // the history holds the last step at least (time offset or jitter)
    ex = offset ? exposureOf(history, x.offset) : Exposure{vpHomogeneousMatrix(), history.front().first};
  const vpHomogeneousMatrix &T = ex.T;
  const vpColVector &v = ex.v;
  const double zmin = project(offset ? T * x.cMo : x.cMo, oP, h, L);
  H = MatX::Zero(h.size(), b.size);
  H.leftCols(6) = offset ? MatX(L * adjoint(T)) : L;
  if (b.offset >= 0)
    H.col(b.offset) = -(L * toVec6(v));
  if (b.focal >= 0) {
    H.col(b.focal) = h;
    H.leftCols(6) *= x.focal;
    if (b.offset >= 0)
      H.col(b.offset) *= x.focal;
    h *= x.focal;
  }
  if (flow)
    *flow = x.focal * (L * toVec6(v));
  if (ahead) {
    *ahead = VecX::Zero(h.size());
    if (offset && x.offset < 0.0 && history.size() >= 3) {
      const vpColVector dd = history[0].first - 2.0 * history[1].first + history[2].first;
      *ahead = (x.focal * -x.offset) * (L * toVec6(dd));
    }
  }
  return zmin;
}

Mat6 priorCovariance(const PoseEstimatorParams &p)
{
  Vec6 d;
  d << p.prior_sigma_t, p.prior_sigma_t, p.prior_sigma_t, p.prior_sigma_r, p.prior_sigma_r, p.prior_sigma_r;
  return d.array().square().matrix().asDiagonal();
}

void checkParam(double value, const char *name, bool strictly_positive)
{
  if (!std::isfinite(value) || value < 0.0 || (strictly_positive && value == 0.0))
    fail("ThreePointPoseEstimator",
         std::string(name) + " must be finite and " + (strictly_positive ? "> 0" : ">= 0") + ", got " + str(value));
}

/// The iterated correction of one update (the file comment), written once for every block: Gauss-Newton on the MAP
/// cost, linearised at each iterate d_i,
///   d_{i+1} = K_i (z - h(x- + d_i) + H_i d_i),  K_i = P- H_i^T (H_i P- H_i^T + R)^-1,
/// then the Joseph form P = (I - K H) P- (I - K H)^T + K R K^T.
struct Correction {
  VecX d;              ///< the step from the prediction, in the error state
  MatX P;              ///< the corrected covariance
  PoseUpdateInfo info; ///< nis (at the prediction) and iterations
};

Correction correct(const Prediction &pred, const MotionHistory &history, const Blocks &b, const ObjectModel &oP,
                   const VecX &z, double r2, unsigned int iterations, double jitter)
{
  const auto m = static_cast<Eigen::Index>(z.size());
  const MatX &Pp = pred.P;
  Correction c;
  c.d = VecX::Zero(b.size);
  MatX K, H, R;
  VecX h, flow, ahead;
  bool full_r = false; // R is not sigma^2 I
  for (unsigned int it = 0; it < iterations; ++it) {
    if (measure(applyStep(pred.x, c.d, b), b, history, oP, h, H, &flow, &ahead) <= 0.0)
      fail("update", "the estimate puts a target point behind the camera (the filter diverged; re-initialize)",
           vpException::fatalError);
    MatX S = H * Pp * H.transpose();
    const bool extrapolated = !ahead.isZero(0.0);
    full_r = jitter > 0.0 || extrapolated;
    if (full_r) { // R = sigma^2 I + j^2 f f^T (+ e e^T ahead of the last reading): the file comment
      R = (jitter * jitter) * (flow * flow.transpose());
      if (extrapolated)
        R += ahead * ahead.transpose();
      R.diagonal().array() += r2;
      S += R;
    } else {
      S.diagonal().array() += r2;
    }
    const Eigen::LDLT<MatX> Sf(S);
    K = Pp * H.transpose() * Sf.solve(MatX::Identity(m, m));
    if (it == 0) {
      const VecX innov = z - h;
      c.info.nis = innov.dot(Sf.solve(innov));
    }
    const VecX dn = K * (z - h + H * c.d);
    const double step = (dn - c.d).norm();
    c.d = dn;
    c.info.iterations = it + 1;
    if (step < 1e-12)
      break;
  }
  const MatX IKH = MatX::Identity(b.size, b.size) - K * H;
  c.P = full_r ? MatX(IKH * Pp * IKH.transpose() + K * R * K.transpose())
               : MatX(IKH * Pp * IKH.transpose() + r2 * K * K.transpose());
  return c;
}

} // namespace

std::vector<vpHomogeneousMatrix> p3pSolutions(const std::vector<vpPoint> &target, const Points2 &xy)
{
  if (target.size() < 3)
    throw Exception(vpException::dimensionError,
                    "hvs::p3pSolutions: needs at least 3 target points, got " + str(target.size()));
  if (xy.size() != target.size())
    throw Exception(vpException::dimensionError, "hvs::p3pSolutions: expected " + str(target.size()) +
                                                     " image points (one per target point), got " + str(xy.size()));
  for (std::size_t i = 0; i < xy.size(); ++i)
    if (!std::isfinite(xy[i][0]) || !std::isfinite(xy[i][1]) || !std::isfinite(target[i].get_oX()) ||
        !std::isfinite(target[i].get_oY()) || !std::isfinite(target[i].get_oZ()))
      throw Exception(vpException::badValue, "hvs::p3pSolutions: point " + str(i) + " is not finite");
  return ap3p(objectPoints(target), xy);
}

ThreePointPoseEstimator::ThreePointPoseEstimator(std::vector<vpPoint> target, const PoseEstimatorParams &p)
    : target_(std::move(target)), params_(p)
{
  if (target_.size() < 3)
    fail("ThreePointPoseEstimator", "needs at least 3 target points, got " + str(target_.size()),
         vpException::dimensionError);
  if (target_.size() > kMaxPoseTargetPoints)
    fail("ThreePointPoseEstimator",
         "at most " + str(kMaxPoseTargetPoints) + " target points (the work of one frame), got " + str(target_.size()),
         vpException::dimensionError);
  for (std::size_t i = 0; i < target_.size(); ++i) {
    const double c[3] = {target_[i].get_oX(), target_[i].get_oY(), target_[i].get_oZ()};
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c[k]))
        fail("ThreePointPoseEstimator",
             "target point " + str(i) + ": coordinate " + "XYZ"[k] + " is not finite: " + str(c[k]));
  }
  const ObjectModel oP = objectModel(target_, params_);
  double scale = 0.0, area = 0.0;
  for (std::size_t i = 1; i < oP.size(); ++i)
    scale = std::max(scale, (oP[i] - oP[0]).norm());
  for (std::size_t i = 1; i < oP.size(); ++i)
    for (std::size_t j = i + 1; j < oP.size(); ++j)
      area = std::max(area, (oP[i] - oP[0]).cross(oP[j] - oP[0]).norm());
  if (!(area > 1e-9 * scale * scale))
    fail("ThreePointPoseEstimator", "target points are collinear or coincident (largest triangle: twice area " +
                                        str(area) + " m^2, extent " + str(scale) + " m)");
  checkParam(p.sigma_image, "sigma_image", true);
  checkParam(p.process_noise_t, "process_noise_t", false);
  checkParam(p.process_noise_r, "process_noise_r", false);
  checkParam(p.process_noise_rel, "process_noise_rel", false);
  checkParam(p.prior_sigma_t, "prior_sigma_t", true);
  checkParam(p.prior_sigma_r, "prior_sigma_r", true);
  checkParam(p.consistency_gate, "consistency_gate", true);
  checkParam(p.scale_prior, "scale_prior", false);
  checkParam(p.focal_prior, "focal_prior", false);
  checkParam(p.time_offset_prior, "time_offset_prior", false);
  checkParam(p.time_jitter, "time_jitter", false);
  if (p.iterations == 0)
    fail("ThreePointPoseEstimator", "iterations must be >= 1, got 0");
  if (p.init_iterations == 0)
    fail("ThreePointPoseEstimator", "init_iterations must be >= 1, got 0");
  if (!p.disc_radii.empty() && p.disc_radii.size() != target_.size())
    fail("ThreePointPoseEstimator",
         "expected " + str(target_.size()) + " disc radii (one per target point), got " + str(p.disc_radii.size()),
         vpException::dimensionError);
  for (std::size_t i = 0; i < p.disc_radii.size(); ++i)
    checkParam(p.disc_radii[i], ("disc_radii[" + str(i) + "]").c_str(), false);
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(p.disc_normal[static_cast<std::size_t>(k)]))
      fail("ThreePointPoseEstimator", std::string("disc_normal: component ") + "xyz"[k] +
                                          " is not finite: " + str(p.disc_normal[static_cast<std::size_t>(k)]));
}

vpHomogeneousMatrix ThreePointPoseEstimator::initialize(const Points2 &xy, const vpHomogeneousMatrix &cMo_prior)
{
  checkPoints2(xy, target_.size(), "initialize");
  checkFinitePose(cMo_prior, "initialize", "cMo_prior");
  return initializeWithSigma(xy, cMo_prior, params_.sigma_image);
}

vpHomogeneousMatrix ThreePointPoseEstimator::initialize(const std::vector<Points2> &frames,
                                                        const vpHomogeneousMatrix &cMo_prior)
{
  if (frames.empty())
    fail("initialize", "needs at least one frame, got 0", vpException::dimensionError);
  Points2 mean(target_.size(), {0.0, 0.0});
  for (std::size_t f = 0; f < frames.size(); ++f) {
    checkPoints2(frames[f], target_.size(), "initialize (frame " + str(f) + ")");
    for (std::size_t i = 0; i < mean.size(); ++i)
      for (int c = 0; c < 2; ++c)
        mean[i][c] += frames[f][i][c] / static_cast<double>(frames.size());
  }
  checkFinitePose(cMo_prior, "initialize", "cMo_prior");
  return initializeWithSigma(mean, cMo_prior, params_.sigma_image / std::sqrt(static_cast<double>(frames.size())));
}

vpHomogeneousMatrix ThreePointPoseEstimator::initializeWithSigma(const Points2 &xy, const vpHomogeneousMatrix &prior,
                                                                 double sigma)
{
  const ObjectModel oP = objectModel(target_, params_);
  const VecX z = stack(xy);
  const Choice chosen = choosePose(oP, z, xy, prior, sigma, params_);
  const Mat6 P_prior = priorCovariance(params_);
  Mat6 P;
  if (params_.init_samples > 0) {
    // Parametric bootstrap: the same rule on synthetic images of the chosen pose.
    VecX h0;
    MatX L0;
    project(chosen.M, oP, h0, L0);
    std::mt19937 rng(params_.seed);
    std::normal_distribution<double> noise(0.0, sigma);
    Mat6 S = Mat6::Zero();
    unsigned int used = 0;
    for (unsigned int m = 0; m < params_.init_samples; ++m) {
      Points2 xs(xy.size());
      for (std::size_t i = 0; i < xs.size(); ++i)
        for (int c = 0; c < 2; ++c)
          xs[i][c] = h0[static_cast<Eigen::Index>(2 * i + static_cast<std::size_t>(c))] + noise(rng);
      try {
        const Choice cm = choosePose(oP, stack(xs), xs, prior, sigma, params_);
        const Vec6 e = errorTwist(cm.M, chosen.M);
        S += e * e.transpose();
        ++used;
      } catch (const Exception &) {
        // a sample without any valid pose adds nothing
      }
    }
    if (used == 0)
      fail("initialize", "no Monte-Carlo sample gave a valid pose (init_samples = " + str(params_.init_samples) + ")");
    // Second moment about the chosen pose (includes the bias), regularised by the prior.
    const Mat6 Pmc = S / static_cast<double>(used);
    P = Pmc + 1e-6 * P_prior;
  } else {
    VecX h;
    MatX L;
    project(chosen.M, oP, h, L);
    const Mat6 info = L.transpose() * L / (sigma * sigma) + P_prior.inverse();
    P = info.inverse();
  }
  // The error state's prior (the file comment): the pose's, the scale errors' N(0, scale_prior^2), the focal scale's
  // N(1, focal_prior^2) with the pose's correlation J s^2, the time offset's N(0, time_offset_prior^2).
  const Blocks b(params_);
  MatX Pa = MatX::Zero(b.size, b.size);
  Pa.topLeftCorner<6, 6>() = P;
  if (b.scale >= 0)
    Pa.block(b.scale, b.scale, 6, 6).diagonal().setConstant(params_.scale_prior * params_.scale_prior);
  if (b.focal >= 0) {
    const double s2 = params_.focal_prior * params_.focal_prior, dc = 1e-4;
    double rms = 0.0; // the pose that fits the frame had the focal scale been 1 + dc: z / (1 + dc)
    const vpHomogeneousMatrix Mc = refine(chosen.M, oP, z / (1.0 + dc), params_.init_iterations, rms);
    const Vec6 J = errorTwist(chosen.M, Mc) / dc;
    Pa.topLeftCorner<6, 6>() += s2 * J * J.transpose();
    Pa.block(0, b.focal, 6, 1) = s2 * J;
    Pa.block(b.focal, 0, 1, 6) = s2 * J.transpose();
    Pa(b.focal, b.focal) = s2;
  }
  if (b.offset >= 0)
    Pa(b.offset, b.offset) = params_.time_offset_prior * params_.time_offset_prior;
  cMo_ = chosen.M;
  history_.clear();
  eps_.fill(0.0);
  focal_ = 1.0;
  offset_ = 0.0;
  deferred_.reset();
  storeP(Pa, P_);
  init_info_ = chosen.info;
  last_update_ = PoseUpdateInfo{};
  last_update_.residual_rms = chosen.info.residual_rms;
  initialized_ = true;
  return cMo_;
}

vpHomogeneousMatrix ThreePointPoseEstimator::update(const vpColVector &v_applied, double dt, const Points2 &xy)
{
  return updateMasked(v_applied, dt, xy, nullptr);
}

vpHomogeneousMatrix ThreePointPoseEstimator::update(const vpColVector &v_applied, double dt, const Points2 &xy,
                                                    const std::vector<bool> &visible)
{
  return updateMasked(v_applied, dt, xy, &visible);
}

vpHomogeneousMatrix ThreePointPoseEstimator::updateMasked(const vpColVector &v_applied, double dt, const Points2 &xy,
                                                          const std::vector<bool> *visible)
{
  if (!initialized_)
    fail("update", "called before initialize()", vpException::notInitialized);
  if (v_applied.size() != 6)
    fail("update", "v_applied must have 6 components (vx, vy, vz, wx, wy, wz), got " + str(v_applied.size()),
         vpException::dimensionError);
  for (unsigned int k = 0; k < 6; ++k)
    if (!std::isfinite(v_applied[k]))
      fail("update", "v_applied[" + str(k) + "] is not finite: " + str(v_applied[k]));
  if (!std::isfinite(dt) || dt <= 0.0)
    fail("update", "dt must be finite and > 0 (s), got " + str(dt));
  checkPoints2(xy, target_.size(), "update", visible);
  if (allVisible(visible))
    visible = nullptr; // a full frame: the update of every point, exactly

  // Prediction with the applied twist; the error state is transported to the new camera frame.
  const Blocks b(params_);
  const Nominal x{cMo_, eps_, focal_, offset_};
  const Prediction pred = predict(x, loadP(P_, b.size), b, params_, v_applied, dt);
  if (b.offset >= 0 ||
      params_.time_jitter > 0.0) { // the motion the exposures lie on (exposureOf()), to the prior's reach
    history_.emplace_front(pred.v, dt);
    double span = 0.0;
    for (std::size_t k = 0; k < history_.size(); ++k)
      if ((span += history_[k].second) > 1.0 + 5.0 * params_.time_offset_prior) {
        history_.resize(k + 1);
        break;
      }
  }
  const auto keep = [this](const Nominal &y, const MatX &P) {
    cMo_ = y.cMo;
    eps_ = y.eps;
    focal_ = y.focal;
    offset_ = y.offset;
    storeP(P, P_);
  };

  // Iterated correction: Gauss-Newton on the MAP cost, linearised at each iterate, on the visible points' rows. A frame
  // whose exposure is known to be ahead of the last reading (the file comment) waits for the next step's reading, and
  // is corrected then, its exposure delta + dt before the new one: inside the measured step.
  const ObjectModel all = objectModel(target_, params_);
  const double r2 = params_.sigma_image * params_.sigma_image;
  Prediction now = pred;
  PoseUpdateInfo info;
  VecX z_last, h_last; // the last frame corrected, and its model at the corrected state
  const ObjectModel *oP_last = nullptr;
  ObjectModel oP_deferred(std::vector<Eigen::Vector3d>{});
  if (deferred_) { // the frame of the last update, its exposure now delta + dt before this reading
    const Deferred d = std::move(*deferred_);
    deferred_.reset();
    oP_deferred = d.visible.empty() ? all : visibleModel(all, d.visible);
    const VecX z = stack(d.visible.empty() ? d.xy : visiblePoints(d.xy, d.visible));
    now.x.offset += dt;
    const Correction c = correct(now, history_, b, oP_deferred, z, r2, params_.iterations, params_.time_jitter);
    now.x = applyStep(now.x, c.d, b);
    now.P = c.P;
    now.x.offset -= dt;
    info = c.info;
    info.rows = static_cast<unsigned int>(z.size());
    z_last = z;
    oP_last = &oP_deferred;
    h_last.resize(0);
    Nominal at = now.x;
    at.offset += dt;
    MatX H;
    measure(at, b, history_, oP_deferred, h_last, H);
  }
  const ObjectModel oP = visible ? visibleModel(all, *visible) : all;
  const double offset_sigma = b.offset >= 0 ? std::sqrt(now.P(b.offset, b.offset)) : 0.0;
  if (oP.size() > 0 && b.offset >= 0 && now.x.offset < -3.0 * offset_sigma) {
    deferred_ = Deferred{xy, visible ? *visible : std::vector<bool>()}; // corrected at the next update
  } else if (oP.size() > 0) {
    const VecX z = stack(visible ? visiblePoints(xy, *visible) : xy);
    const Correction c = correct(now, history_, b, oP, z, r2, params_.iterations, params_.time_jitter);
    now.x = applyStep(now.x, c.d, b);
    now.P = c.P;
    const unsigned int rows = info.rows + static_cast<unsigned int>(z.size());
    info.nis += c.info.nis; // the two corrections' innovations are independent: their NIS add, as their rows
    info.iterations = std::max(info.iterations, c.info.iterations);
    info.rows = rows;
    z_last = z;
    oP_last = &oP;
    MatX H;
    measure(now.x, b, history_, oP, h_last, H);
  }
  keep(now.x, now.P);
  last_update_ = info;
  if (oP_last) // the residual at the corrected state, as the last frame corrected measures it
    last_update_.residual_rms = std::sqrt((z_last - h_last).squaredNorm() / static_cast<double>(z_last.size()));
  return cMo_;
}

vpMatrix ThreePointPoseEstimator::covariance() const
{
  const auto n = static_cast<std::size_t>(Blocks(params_).size);
  vpMatrix C(6, 6);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      C[i][j] = P_.empty() ? 0.0 : P_[n * i + j];
  return C;
}

double ThreePointPoseEstimator::focalScaleSigma() const
{
  const Blocks b(params_);
  return b.focal < 0 || P_.empty()
             ? 0.0
             : std::sqrt(P_[(static_cast<std::size_t>(b.size) + 1) * static_cast<std::size_t>(b.focal)]);
}

double ThreePointPoseEstimator::timeOffsetSigma() const
{
  const Blocks b(params_);
  return b.offset < 0 || P_.empty()
             ? 0.0
             : std::sqrt(P_[(static_cast<std::size_t>(b.size) + 1) * static_cast<std::size_t>(b.offset)]);
}

void ThreePointPoseEstimator::addProcessNoise(const std::array<double, 6> &q)
{
  if (!initialized_)
    fail("addProcessNoise", "not initialized", vpException::notInitialized);
  for (unsigned int j = 0; j < 6; ++j)
    if (!std::isfinite(q[j]) || q[j] < 0.0)
      fail("addProcessNoise",
           "variance " + std::to_string(j + 1) + " must be finite and >= 0, got " + formatNumber(q[j]));
  const auto n = static_cast<std::size_t>(Blocks(params_).size);
  for (std::size_t j = 0; j < 6; ++j)
    P_[(n + 1) * j] += q[j]; // the pose block's diagonal, in the row-major n x n
}

std::vector<double> ThreePointPoseEstimator::depths() const
{
  std::vector<double> Z;
  for (const vpPoint &pt : target_)
    Z.push_back(cMo_[2][0] * pt.get_oX() + cMo_[2][1] * pt.get_oY() + cMo_[2][2] * pt.get_oZ() + cMo_[2][3]);
  return Z;
}

} // namespace hvs
