#include <halleyvs/taught_goal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/core.hpp>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/input_file.h>
#include <halleyvs/output_file.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>

#include "spd_inverse.h"

namespace hvs {

namespace {

[[noreturn]] void fail(const std::string &who, const std::string &what, int code = vpException::badValue)
{
  throw Exception(code, "hvs::" + who + ": " + what);
}

// The projections (2N) and the interaction matrix (2N x 6) of the target at cMo.
FeatureStack projectAt(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo, const char *who)
{
  std::vector<ImagePoint> points;
  for (std::size_t i = 0; i < target.size(); ++i) {
    vpPoint q = target[i];
    q.track(cMo);
    if (!(q.get_Z() > 0.0))
      fail(who,
           "target point " + std::to_string(i + 1) + " is behind the camera (Z = " + formatNumber(q.get_Z()) + " m)");
    points.push_back({q.get_x(), q.get_y(), q.get_Z()});
  }
  return stackPointFeatures(points);
}

cv::Mat toMat(const vpMatrix &M)
{
  cv::Mat out(static_cast<int>(M.getRows()), static_cast<int>(M.getCols()), CV_64F);
  for (unsigned int i = 0; i < M.getRows(); ++i)
    for (unsigned int j = 0; j < M.getCols(); ++j)
      out.at<double>(static_cast<int>(i), static_cast<int>(j)) = M[i][j];
  return out;
}

vpMatrix readMatrix(const cv::FileStorage &fs, const std::string &path, const char *key, int rows, int cols)
{
  const cv::FileNode node = fs[key];
  if (node.empty())
    fail("loadTaughtGoal", path + ": key '" + key + "' is missing");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception &) {
    fail("loadTaughtGoal", path + ": key '" + key + "' is not a matrix");
  }
  if (m.rows != rows || m.cols != cols || m.channels() != 1)
    fail("loadTaughtGoal", path + ": key '" + key + "' must be " + std::to_string(rows) + " x " + std::to_string(cols) +
                               ", got " + std::to_string(m.rows) + " x " + std::to_string(m.cols));
  m.convertTo(m, CV_64F);
  vpMatrix out(static_cast<unsigned int>(rows), static_cast<unsigned int>(cols));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const double x = m.at<double>(i, j);
      if (!std::isfinite(x))
        fail("loadTaughtGoal", path + ": key '" + key + "' entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                   ") is not finite, got " + formatNumber(x));
      out[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = x;
    }
  return out;
}

} // namespace

TaughtGoal goalFromImage(const std::vector<vpPoint> &target,
                         const std::vector<std::vector<std::array<double, 2>>> &frames, double sigma,
                         const vpHomogeneousMatrix &rough)
{
  if (frames.empty())
    fail("goalFromImage", "needs at least one frame", vpException::dimensionError);
  if (!(std::isfinite(sigma) && sigma > 0.0))
    fail("goalFromImage", "sigma must be finite and > 0, got " + formatNumber(sigma));
  std::vector<std::array<double, 2>> mean(target.size(), {0.0, 0.0});
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].size() != target.size())
      fail("goalFromImage",
           "frame " + std::to_string(f + 1) + " has " + std::to_string(frames[f].size()) + " points, expected " +
               std::to_string(target.size()),
           vpException::dimensionError);
    for (std::size_t i = 0; i < target.size(); ++i)
      for (int c = 0; c < 2; ++c)
        mean[i][c] += frames[f][i][c] / static_cast<double>(frames.size());
  }
  PoseEstimatorParams p;
  p.sigma_image = sigma;
  ThreePointPoseEstimator filter(target, p);
  TaughtGoal g;
  g.cdMo = filter.initialize(frames, rough);
  g.covariance = filter.covariance();
  g.frames = static_cast<unsigned int>(frames.size());
  return g;
}

TaughtGoal fuseTaughtImage(const vpHomogeneousMatrix &cdMo_A, const vpMatrix &P_A, const std::vector<vpPoint> &target,
                           const std::vector<std::array<double, 2>> &mean, double sigma, unsigned int frames)
{
  const char *who = "fuseTaughtImage";
  if (P_A.getRows() != 6 || P_A.getCols() != 6)
    fail(who,
         "expected a 6 x 6 covariance, got " + std::to_string(P_A.getRows()) + " x " + std::to_string(P_A.getCols()),
         vpException::dimensionError);
  if (mean.size() != target.size())
    fail(who, "expected " + std::to_string(target.size()) + " points, got " + std::to_string(mean.size()),
         vpException::dimensionError);
  if (!(std::isfinite(sigma) && sigma > 0.0) || frames == 0)
    fail(who,
         "sigma must be finite and > 0 and frames >= 1, got " + formatNumber(sigma) + " and " + std::to_string(frames));
  const unsigned int k = static_cast<unsigned int>(2 * target.size());
  vpColVector z(k);
  for (std::size_t i = 0; i < mean.size(); ++i) {
    z[static_cast<unsigned int>(2 * i)] = mean[i][0];
    z[static_cast<unsigned int>(2 * i + 1)] = mean[i][1];
  }
  const double r = sigma * sigma / frames;
  vpColVector d(6, 0.0);
  vpMatrix K, L;
  for (int it = 0; it < 20; ++it) {
    const FeatureStack f = projectAt(target, vpExponentialMap::direct(d, 1.0).inverse() * cdMo_A, who);
    L = f.L;
    vpMatrix S = L * P_A * L.t();
    for (unsigned int j = 0; j < k; ++j)
      S[j][j] += r;
    K = P_A * L.t() * inverseSpd(S, std::string("hvs::") + who);
    const vpColVector next = K * (z - f.s + L * d);
    const double step = (next - d).frobeniusNorm();
    d = next;
    if (step < 1e-12)
      break;
  }
  vpMatrix IKL = -1.0 * (K * L);
  for (unsigned int j = 0; j < 6; ++j)
    IKL[j][j] += 1.0;
  TaughtGoal g;
  g.cdMo = vpExponentialMap::direct(d, 1.0).inverse() * cdMo_A;
  const vpMatrix P = IKL * P_A * IKL.t() + r * (K * K.t());
  g.covariance = 0.5 * (P + P.t());
  g.frames = frames;
  return g;
}

void saveTaughtGoal(const std::string &path, const TaughtGoal &goal)
{
  std::string text;
  try {
    cv::FileStorage fs(".json", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_JSON);
    vpMatrix M(4, 4);
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        M[i][j] = goal.cdMo[i][j];
    fs << "cdMo" << toMat(M) << "covariance" << toMat(goal.covariance) << "frames" << static_cast<int>(goal.frames);
    text = fs.releaseAndGetString();
  } catch (const cv::Exception &e) {
    fail("saveTaughtGoal", path + ": cannot be written (" + e.msg + ")", vpException::ioError);
  }
  try {
    writeFileAtomically(path, text); // a file replaced once complete; a link's target; a device written directly
  } catch (const Exception &e) {
    fail("saveTaughtGoal", e.getStringMessage(), vpException::ioError);
  }
}

TaughtGoal loadTaughtGoal(const std::string &path)
{
  std::string text;
  try {
    text = readFileBounded(path, "the taught goal", kMaxTaughtGoalBytes);
  } catch (const Exception &e) {
    fail("loadTaughtGoal", e.getStringMessage(), vpException::ioError);
  }
  cv::FileStorage fs;
  try {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos ||
        !fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_JSON))
      fail("loadTaughtGoal", path + ": not a taught goal (invalid JSON)", vpException::ioError);
  } catch (const cv::Exception &) {
    fail("loadTaughtGoal", path + ": not a taught goal (invalid JSON)", vpException::ioError);
  }
  TaughtGoal g;
  const vpMatrix M = readMatrix(fs, path, "cdMo", 4, 4);
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      g.cdMo[i][j] = M[i][j];
  const vpMatrix RtR = vpMatrix(g.cdMo.getRotationMatrix()).t() * vpMatrix(g.cdMo.getRotationMatrix());
  double off = std::fabs(M[3][0]) + std::fabs(M[3][1]) + std::fabs(M[3][2]) + std::fabs(M[3][3] - 1.0);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      off = std::max(off, std::fabs(RtR[i][j] - (i == j ? 1.0 : 0.0)));
  if (off > 1e-9)
    fail("loadTaughtGoal", path + ": key 'cdMo' is not a rigid transformation (deviation " + formatNumber(off) + ")");
  g.covariance = readMatrix(fs, path, "covariance", 6, 6);
  for (unsigned int i = 0; i < 6; ++i) {
    if (g.covariance[i][i] < 0.0)
      fail("loadTaughtGoal", path + ": key 'covariance' has a negative variance at (" + std::to_string(i) + ", " +
                                 std::to_string(i) + "): " + formatNumber(g.covariance[i][i]));
    for (unsigned int j = 0; j < i; ++j)
      if (std::fabs(g.covariance[i][j] - g.covariance[j][i]) >
          1e-12 * (std::fabs(g.covariance[i][j]) + std::fabs(g.covariance[j][i])) + 1e-300)
        fail("loadTaughtGoal",
             path + ": key 'covariance' is not symmetric at (" + std::to_string(i) + ", " + std::to_string(j) + ")");
  }
  const cv::FileNode frames = fs["frames"];
  if (frames.empty() || !frames.isInt() || static_cast<int>(frames) < 0)
    fail("loadTaughtGoal", path + ": key 'frames' must be a whole number >= 0");
  g.frames = static_cast<unsigned int>(static_cast<int>(frames));
  return g;
}

} // namespace hvs
