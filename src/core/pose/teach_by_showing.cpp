#include <halleyvs/teach_by_showing.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/SVD>

#include <visp3/core/vpPoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/format_number.h>

namespace hvs {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Phi^-1(p) for p in (0, 1), by bisection on Phi(x) = erfc(-x / sqrt 2) / 2 (to the last bits of a double).
double normalQuantile(double p)
{
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::fabs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

vpColVector toVp(const Eigen::VectorXd &v)
{
  vpColVector r(static_cast<unsigned int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    r[static_cast<unsigned int>(i)] = v[i];
  return r;
}

vpMatrix toVp(const Eigen::MatrixXd &m)
{
  vpMatrix r(static_cast<unsigned int>(m.rows()), static_cast<unsigned int>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      r[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = m(i, j);
  return r;
}

void checkSize(const TeachingAmbiguity &a, const vpColVector &w, const char *who)
{
  if (w.size() != a.h.size())
    throw Exception(vpException::dimensionError, std::string(who) + ": w must have " + std::to_string(a.h.size()) +
                                                     " entries, got " + std::to_string(w.size()));
}

} // namespace

TeachingAmbiguity teachingAmbiguity(const vpMatrix &L, const std::vector<vpMatrix> &H, double threshold)
{
  const char *who = "hvs::teachingAmbiguity";
  const unsigned int k = L.getRows();
  if (L.getCols() != 6 || k < 6)
    throw Exception(vpException::dimensionError, std::string(who) + ": L must be k x 6 with k >= 6, got " +
                                                     std::to_string(k) + " x " + std::to_string(L.getCols()));
  if (H.size() != k)
    throw Exception(vpException::dimensionError, std::string(who) + ": needs one Hessian per row of L (" +
                                                     std::to_string(k) + "), got " + std::to_string(H.size()));
  for (std::size_t i = 0; i < H.size(); ++i)
    if (H[i].getRows() != 6 || H[i].getCols() != 6)
      throw Exception(vpException::dimensionError, std::string(who) + ": H[" + std::to_string(i) +
                                                       "] must be 6 x 6, got " + std::to_string(H[i].getRows()) +
                                                       " x " + std::to_string(H[i].getCols()));
  if (!(threshold > 0.0 && threshold < 1.0))
    throw Exception(vpException::badValue,
                    std::string(who) + ": threshold must be in (0, 1), got " + formatNumber(threshold));
  Eigen::MatrixXd Le(k, 6);
  for (unsigned int i = 0; i < k; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      Le(i, j) = L[i][j];
  if (!Le.allFinite())
    throw Exception(vpException::badValue, std::string(who) + ": L has a non-finite entry");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Le, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd &sv = svd.singularValues(); // largest first
  unsigned int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    rank += sv[i] > threshold * sv[0] ? 1u : 0u;
  if (rank != 5)
    throw Exception(vpException::badValue, std::string(who) + ": L must have rank 5 (one null twist), got rank " +
                                               std::to_string(rank) + " (threshold " + formatNumber(threshold) +
                                               ", sigma_6 / sigma_1 " + formatNumber(sv[5] / sv[0]) + ")");
  TeachingAmbiguity a;
  Eigen::VectorXd n = svd.matrixV().col(5);
  Eigen::Index largest = 0;
  n.cwiseAbs().maxCoeff(&largest);
  if (n[largest] < 0.0)
    n = -n;
  const Eigen::MatrixXd U5 = svd.matrixU().leftCols(5);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(k, k) - U5 * U5.transpose();
  Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(6, k);
  for (Eigen::Index i = 0; i < 5; ++i)
    pinv += svd.matrixV().col(i) * svd.matrixU().col(i).transpose() / sv[i];
  Eigen::VectorXd h(k);
  for (unsigned int i = 0; i < k; ++i) {
    double q = 0.0;
    for (unsigned int r = 0; r < 6; ++r)
      for (unsigned int c = 0; c < 6; ++c)
        q += n[r] * H[i][r][c] * n[c];
    h[i] = q;
  }
  if (!h.allFinite())
    throw Exception(vpException::badValue, std::string(who) + ": a Hessian has a non-finite entry");
  const Eigen::VectorXd hp = P * h;
  if (!(hp.norm() > 0.0))
    throw Exception(vpException::badValue, std::string(who) +
                                               ": the null twist is not seen at second order "
                                               "either (|P h| = " +
                                               formatNumber(hp.norm()) + ")");
  const Eigen::VectorXd e = hp / hp.norm();
  Eigen::MatrixXd He = Eigen::MatrixXd::Zero(6, 6); // sum_i e_i H_i
  for (unsigned int i = 0; i < k; ++i)
    for (unsigned int r = 0; r < 6; ++r)
      for (unsigned int c = 0; c < 6; ++c)
        He(r, c) += e[i] * H[i][r][c];
  a.hessian_e = toVp(He);
  a.null_twist = toVp(n);
  a.h = toVp(h);
  a.h_perp = toVp(hp);
  a.projector = toVp(P);
  a.L_pinv = toVp(pinv);
  a.smallest_kept = sv[4];
  a.dropped = sv[5];
  a.translation_per_alpha = n.head<3>().norm();
  a.tilt_per_alpha = n.tail<3>().norm();
  return a;
}

TeachingAmbiguity teachingAmbiguity(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo,
                                    double threshold)
{
  std::vector<ImagePoint> points;
  for (vpPoint P : target) {
    P.track(cdMo);
    if (!(P.get_Z() > 0.0))
      throw Exception(vpException::badValue, "hvs::teachingAmbiguity: a target point is behind the camera (Z " +
                                                 formatNumber(P.get_Z()) + ")");
    points.push_back({P.get_x(), P.get_y(), P.get_Z()});
  }
  const PointFeatures f = stackPointFeatures(points);
  return teachingAmbiguity(f.L, f.H, threshold);
}

double teachingAlphaSquared(const TeachingAmbiguity &a, const vpColVector &w)
{
  checkSize(a, w, "hvs::teachingAlphaSquared");
  const double hp2 = a.h_perp.sumSquare();
  return std::max(0.0, 2.0 * vpColVector::dotProd(a.h_perp, w) / hp2);
}

vpColVector teachingPose(const TeachingAmbiguity &a, const vpColVector &w, int branch)
{
  checkSize(a, w, "hvs::teachingPose");
  if (branch != 1 && branch != -1)
    throw Exception(vpException::badValue, "hvs::teachingPose: branch must be +1 or -1, got " + std::to_string(branch));
  const double alpha2 = teachingAlphaSquared(a, w);
  return a.L_pinv * (w - 0.5 * alpha2 * a.h) + (branch * std::sqrt(alpha2)) * a.null_twist;
}

double teachingAlphaScale(const TeachingAmbiguity &a, double sigma, unsigned int frames)
{
  if (!std::isfinite(sigma) || sigma <= 0.0)
    throw Exception(vpException::badValue,
                    "hvs::teachingAlphaScale: sigma must be a finite number > 0, got " + formatNumber(sigma));
  if (frames < 1)
    throw Exception(vpException::badValue, "hvs::teachingAlphaScale: frames must be >= 1, got 0");
  return std::sqrt(2.0 * sigma / (std::sqrt(a.h_perp.sumSquare()) * std::sqrt(static_cast<double>(frames))));
}

double teachingAlphaSquaredNextOrder(const TeachingAmbiguity &a, const vpColVector &w)
{
  checkSize(a, w, "hvs::teachingAlphaSquaredNextOrder");
  const double hp = std::sqrt(a.h_perp.sumSquare());
  const vpColVector beta = a.L_pinv * w;
  const double quad = vpColVector::dotProd(beta, a.hessian_e * beta);
  return std::max(0.0, 2.0 * (vpColVector::dotProd(a.h_perp, w) / hp - 0.5 * quad) / hp);
}

double teachingNextOrderRatio(const TeachingAmbiguity &a, double sigma, unsigned int frames)
{
  teachingAlphaScale(a, sigma, frames); // checks sigma and frames
  const vpMatrix M = a.L_pinv.t() * a.hessian_e * a.L_pinv;
  return sigma / std::sqrt(static_cast<double>(frames)) * M.frobeniusNorm() / std::sqrt(2.0);
}

double teachingAlphaQuantile(double p)
{
  if (!(p >= 0.0 && p < 1.0))
    throw Exception(vpException::badValue, "hvs::teachingAlphaQuantile: p must be in [0, 1), got " + formatNumber(p));
  return p <= 0.5 ? 0.0 : std::sqrt(normalQuantile(p));
}

double teachingAlphaMean()
{
  return std::pow(2.0, -0.25) * std::tgamma(0.75) / std::sqrt(2.0 * kPi);
}

double teachingAlphaRms()
{
  return std::pow(2.0 * kPi, -0.25);
}

} // namespace hvs
