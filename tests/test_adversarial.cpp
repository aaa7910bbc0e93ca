// Adversarial inputs, many seeded states: every law of hvs::lawNames(), the point features and the pose
// estimator must not crash, must give finite output from finite input, and must throw hvs::Exception naming
// the bad entry when an entry is NaN or infinite. The states: depths log-uniform in [1e-6, 1e6] m, nearly
// collinear points, points far off the optical axis, exactly singular L (coincident points, L = 0, a zero
// column), all-zero e, random matrices of entries spanning 12 decades. HVS_PROPERTY_COUNT sets the count.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>

#include "property_count.h"

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

using hvs_test::propertyCount;

// The library writes doubles in its messages with 17 significant digits ("nan", "inf", "-inf").
std::string text(double value)
{
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

double uniform(std::mt19937_64 &rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double logUniform(std::mt19937_64 &rng, double lo, double hi)
{
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}
double signedLog(std::mt19937_64 &rng, double lo, double hi)
{
  return (rng() & 1 ? 1.0 : -1.0) * logUniform(rng, lo, hi);
}

// Runs f; returns the message of the hvs::Exception it throws, fails the test on any other exception.
std::string thrownMessage(const std::function<void()> &f, bool &threw)
{
  threw = false;
  try {
    f();
  } catch (const hvs::Exception &e) {
    threw = true;
    return e.getStringMessage();
  } catch (const std::exception &e) {
    ADD_FAILURE() << "threw something else than hvs::Exception: " << e.what();
    threw = true;
  } catch (...) {
    ADD_FAILURE() << "threw something else than hvs::Exception";
    threw = true;
  }
  return "";
}

bool finite(const vpColVector &v)
{
  for (unsigned int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}
bool finite(const vpMatrix &M)
{
  for (unsigned int i = 0; i < M.size(); ++i)
    if (!std::isfinite(M.data[i]))
      return false;
  return true;
}
bool finite(const vpHomogeneousMatrix &M)
{
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      if (!std::isfinite(M[i][j]))
        return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Generated servo states.

enum class Kind {
  Random,          // points in the field of view, depths log-uniform in [1e-6, 1e6] m
  TinyDepth,       // depths in [1e-6, 1e-4] m
  HugeDepth,       // depths in [1e4, 1e6] m
  NearlyCollinear, // image points on a line, off it by 1e-12 .. 1e-6
  FarOffAxis,      // |x|, |y| in [10, 1e3] (70 to 90 degrees off the axis)
  Coincident,      // all current points identical: L has rank 2, exactly
  ZeroL,           // L = L* = 0 and zero Hessians: exactly singular
  ZeroColumn,      // one column of L and L* zeroed: rank <= 5, exactly
  ZeroError,       // s = s*: e = 0 exactly
  RandomMatrices   // s, L, H with independent entries of magnitude 1e-6 .. 1e6, random signs
};
const std::vector<std::pair<Kind, const char *>> kKinds{{Kind::Random, "random"},
                                                        {Kind::TinyDepth, "tiny-depth"},
                                                        {Kind::HugeDepth, "huge-depth"},
                                                        {Kind::NearlyCollinear, "collinear"},
                                                        {Kind::FarOffAxis, "far-off-axis"},
                                                        {Kind::Coincident, "coincident"},
                                                        {Kind::ZeroL, "zero-L"},
                                                        {Kind::ZeroColumn, "zero-column"},
                                                        {Kind::ZeroError, "zero-error"},
                                                        {Kind::RandomMatrices, "random-matrices"}};

std::vector<hvs::ImagePoint> points(Kind kind, std::mt19937_64 &rng, unsigned int n)
{
  std::vector<hvs::ImagePoint> p(n);
  const double a = uniform(rng, -2, 2), b = uniform(rng, -0.5, 0.5), off = logUniform(rng, 1e-12, 1e-6);
  for (unsigned int i = 0; i < n; ++i) {
    double Z = logUniform(rng, 1e-6, 1e6);
    if (kind == Kind::TinyDepth)
      Z = logUniform(rng, 1e-6, 1e-4);
    else if (kind == Kind::HugeDepth)
      Z = logUniform(rng, 1e4, 1e6);
    double x = uniform(rng, -0.5, 0.5), y = uniform(rng, -0.5, 0.5);
    if (kind == Kind::NearlyCollinear)
      y = a * x + b + (i == 1 ? off : 0.0);
    else if (kind == Kind::FarOffAxis) {
      x = signedLog(rng, 10, 1e3);
      y = signedLog(rng, 10, 1e3);
    }
    p[i] = {x, y, Z};
  }
  if (kind == Kind::Coincident)
    std::fill(p.begin() + 1, p.end(), p[0]);
  return p;
}

hvs::ServoState makeState(Kind kind, std::mt19937_64 &rng)
{
  const unsigned int n = 3 + static_cast<unsigned int>(rng() % 3); // 3 to 5 points
  hvs::ServoState st;
  if (kind == Kind::RandomMatrices) {
    const unsigned int k = 2 * n;
    st.s.resize(k);
    st.s_star.resize(k);
    st.L.resize(k, 6);
    st.L_star.resize(k, 6);
    for (unsigned int i = 0; i < k; ++i) {
      st.s[i] = signedLog(rng, 1e-6, 1e6);
      st.s_star[i] = signedLog(rng, 1e-6, 1e6);
      for (unsigned int j = 0; j < 6; ++j) {
        st.L[i][j] = signedLog(rng, 1e-6, 1e6);
        st.L_star[i][j] = signedLog(rng, 1e-6, 1e6);
      }
      for (auto *H : {&st.H, &st.H_star}) {
        vpMatrix M(6, 6);
        for (unsigned int r = 0; r < 6; ++r)
          for (unsigned int c = r; c < 6; ++c)
            M[r][c] = M[c][r] = signedLog(rng, 1e-6, 1e6);
        H->push_back(M);
      }
    }
    return st;
  }
  const hvs::PointFeatures fc = hvs::stackPointFeatures(points(kind, rng, n));
  const Kind desired = kind == Kind::Coincident ? Kind::Random : kind;
  const hvs::PointFeatures fd = kind == Kind::ZeroError ? fc : hvs::stackPointFeatures(points(desired, rng, n));
  st.s = fc.s;
  st.L = fc.L;
  st.H = fc.H;
  st.s_star = fd.s;
  st.L_star = fd.L;
  st.H_star = fd.H;
  if (kind == Kind::ZeroL) {
    st.L = 0.0;
    st.L_star = 0.0;
    for (auto *H : {&st.H, &st.H_star})
      for (vpMatrix &M : *H)
        M = 0.0;
  } else if (kind == Kind::ZeroColumn) {
    const unsigned int c = static_cast<unsigned int>(rng() % 6);
    for (unsigned int i = 0; i < st.L.getRows(); ++i)
      st.L[i][c] = st.L_star[i][c] = 0.0;
  }
  return st;
}

TEST(AdversarialLaws, EveryLawGivesAFiniteTwistOnFiniteStates)
{
  const int count = propertyCount(600);
  const std::vector<std::string> names = hvs::lawNames();
  ASSERT_GE(names.size(), 8u);
  std::mt19937_64 rng(20260813);
  for (const std::string &name : names) {
    const auto law = hvs::makeLaw(name);
    std::map<std::string, int> bad;
    for (int t = 0; t < count; ++t)
      for (const auto &[kind, kind_name] : kKinds) {
        const hvs::ServoState st = makeState(kind, rng);
        bool threw = false;
        hvs::LawResult r;
        const std::string msg = thrownMessage([&] { r = law->compute(st); }, threw);
        if (threw) {
          ++bad[std::string(kind_name) + " threw: " + msg];
          continue;
        }
        const bool ok =
            r.v.size() == 6 && finite(r.v) && finite(r.singular_values) && finite(r.control_matrix) && r.rank <= 6;
        if (!ok)
          ++bad[std::string(kind_name) + ": non-finite output or rank > 6"];
        if (kind == Kind::ZeroError && r.v.size() == 6)
          for (unsigned int i = 0; i < 6; ++i)
            if (r.v[i] != 0.0)
              ++bad["zero-error: v != 0"];
      }
    for (const auto &[what, n] : bad)
      ADD_FAILURE() << "law " << name << ": " << n << " of " << count << " states: " << what;
  }
}

// Where an entry is injected, and the name the message must give it (the library's "s[3]", "L(2,5)", "H[4](1,2)").
struct Injection {
  std::string field;
  std::string entry;
};

Injection inject(hvs::ServoState &st, std::mt19937_64 &rng, double value)
{
  const unsigned int k = st.s.size();
  const auto rows = [&](unsigned int m) { return static_cast<unsigned int>(rng() % m); };
  switch (rng() % 6) {
  case 0: {
    const unsigned int i = rows(k);
    st.s[i] = value;
    return {"s", "s[" + std::to_string(i) + "]"};
  }
  case 1: {
    const unsigned int i = rows(k);
    st.s_star[i] = value;
    return {"s_star", "s_star[" + std::to_string(i) + "]"};
  }
  case 2:
  case 3: {
    vpMatrix &L = rng() % 2 ? st.L : st.L_star;
    const std::string name = &L == &st.L ? "L" : "L_star";
    const unsigned int i = rows(k), j = rows(6);
    L[i][j] = value;
    return {name, name + "(" + std::to_string(i) + "," + std::to_string(j) + ")"};
  }
  default: {
    std::vector<vpMatrix> &H = rng() % 2 ? st.H : st.H_star;
    const std::string name = &H == &st.H ? "H" : "H_star";
    const unsigned int h = rows(k), i = rows(6), j = rows(6);
    H[h][i][j] = value;
    return {name, name + "[" + std::to_string(h) + "](" + std::to_string(i) + "," + std::to_string(j) + ")"};
  }
  }
}

TEST(AdversarialLaws, EveryLawNamesAnInjectedNaNOrInf)
{
  const int count = propertyCount(600);
  std::mt19937_64 rng(7);
  const double values[3] = {kNaN, kInf, -kInf};
  for (const std::string &name : hvs::lawNames()) {
    const auto law = hvs::makeLaw(name);
    int failures = 0;
    for (int t = 0; t < count && failures < 5; ++t) {
      hvs::ServoState st = makeState(kKinds[rng() % kKinds.size()].first, rng);
      const double value = values[rng() % 3];
      const Injection in = inject(st, rng, value);
      bool threw = false;
      const std::string msg = thrownMessage([&] { law->compute(st); }, threw);
      const std::string want = ": " + in.entry + " = " + text(value);
      if (!threw || msg.find(want) == std::string::npos) {
        ++failures;
        ADD_FAILURE() << "law " << name << ", " << in.entry << " = " << text(value)
                      << (threw ? ": message '" + msg + "' does not contain '" + want + "'" : ": nothing thrown");
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Point features.

TEST(AdversarialPointFeatures, FiniteAndExactOverExtremeDepthsAndOffAxisPoints)
{
  const int count = 10 * propertyCount(2000); // about a microsecond each
  std::mt19937_64 rng(11);
  int bad = 0;
  for (int t = 0; t < count && bad < 5; ++t) {
    const double x = t % 2 ? signedLog(rng, 1e-9, 1e3) : 0.0, y = t % 3 ? signedLog(rng, 1e-9, 1e3) : -0.0;
    const double Z = logUniform(rng, 1e-6, 1e6);
    const vpMatrix L = hvs::pointInteractionMatrix(x, y, Z);
    const vpMatrix Hx = hvs::pointHessianX(x, y, Z), Hy = hvs::pointHessianY(x, y, Z);
    // The paper's eq. 15-16, written out here.
    const double ref[2][6] = {{-1 / Z, 0, x / Z, x * y, -(1 + x * x), y}, {0, -1 / Z, y / Z, 1 + y * y, -x * y, -x}};
    bool ok = finite(L) && finite(Hx) && finite(Hy) && L.getRows() == 2 && L.getCols() == 6;
    for (unsigned int i = 0; i < 2 && ok; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        ok = ok && std::fabs(L[i][j] - ref[i][j]) <= 4 * std::numeric_limits<double>::epsilon() * std::fabs(ref[i][j]);
    for (unsigned int i = 0; i < 6 && ok; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        ok = ok && Hx[i][j] == Hx[j][i] && Hy[i][j] == Hy[j][i];
    if (!ok) {
      ++bad;
      ADD_FAILURE() << "x = " << text(x) << ", y = " << text(y) << ", Z = " << text(Z);
    }
  }
}

TEST(AdversarialPointFeatures, BadCoordinatesAreNamed)
{
  struct Case {
    double x, y, Z;
    std::string want;
  };
  const std::vector<Case> cases{
      {kNaN, 0, 1, "x = nan"},          {kInf, 0, 1, "x = inf"},           {0, -kInf, 1, "y = -inf"},
      {0, kNaN, 1, "y = nan"},          {0, 0, kNaN, "Z = nan"},           {0, 0, kInf, "Z = inf"},
      {0, 0, 0.0, "behind the camera"}, {0, 0, -0.0, "behind the camera"}, {0, 0, -1e-300, "Z = " + text(-1e-300)}};
  for (const Case &c : cases) {
    for (const auto &f : std::vector<std::function<void()>>{[&] { hvs::pointInteractionMatrix(c.x, c.y, c.Z); },
                                                            [&] { hvs::pointHessianX(c.x, c.y, c.Z); },
                                                            [&] { hvs::pointHessianY(c.x, c.y, c.Z); }}) {
      bool threw = false;
      const std::string msg = thrownMessage(f, threw);
      EXPECT_TRUE(threw && msg.find(c.want) != std::string::npos) << "'" << msg << "' lacks '" << c.want << "'";
    }
  }
  // Stacked: a bad point at a random index is named by its index.
  std::mt19937_64 rng(12);
  const double values[4] = {kNaN, kInf, -kInf, -1.0};
  for (int t = 0; t < propertyCount(500); ++t) {
    std::vector<hvs::ImagePoint> p = points(Kind::Random, rng, 1 + static_cast<unsigned int>(rng() % 8));
    const std::size_t i = rng() % p.size();
    const int which = static_cast<int>(rng() % 3);
    const double value = values[rng() % 4];
    (which == 0 ? p[i].x : which == 1 ? p[i].y : p[i].Z) = value;
    const bool is_bad = which == 2 || std::isnan(value) || std::isinf(value);
    bool threw = false;
    const std::string msg = thrownMessage([&] { hvs::stackPointFeatures(p); }, threw);
    if (!is_bad) { // x or y = -1: a valid point
      EXPECT_FALSE(threw) << msg;
      continue;
    }
    const std::string want = "point " + std::to_string(i) + ": ";
    const std::string coord = std::string(which == 0 ? "x" : which == 1 ? "y" : "Z") + " = " + text(value);
    ASSERT_TRUE(threw && msg.find(want) != std::string::npos && msg.find(coord) != std::string::npos)
        << "'" << msg << "' lacks '" << want << "' or '" << coord << "'";
  }
}

// ---------------------------------------------------------------------------------------------
// Pose estimator.

vpHomogeneousMatrix randomPose(std::mt19937_64 &rng, double depth)
{
  const vpTranslationVector t(uniform(rng, -0.3, 0.3) * depth, uniform(rng, -0.3, 0.3) * depth, depth);
  const vpThetaUVector tu(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -3, 3));
  return vpHomogeneousMatrix(t, tu);
}

std::vector<vpPoint> randomTarget(std::mt19937_64 &rng, double size, bool nearly_collinear)
{
  std::vector<vpPoint> pts;
  const unsigned int n = 3 + static_cast<unsigned int>(rng() % 3);
  for (unsigned int i = 0; i < n; ++i) {
    const double u = uniform(rng, -1, 1);
    if (nearly_collinear) // a tenth of a percent off a line: above the 1e-9 area floor of the estimator
      pts.emplace_back(u * size, (0.3 * u + (i == 1 ? 1e-3 : 0.0)) * size, 0.0);
    else
      pts.emplace_back(u * size, uniform(rng, -1, 1) * size, uniform(rng, -0.2, 0.2) * size);
  }
  return pts;
}

std::vector<std::array<double, 2>> project(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cMo)
{
  std::vector<std::array<double, 2>> xy;
  for (vpPoint P : target) {
    P.track(cMo);
    xy.push_back({P.get_x(), P.get_y()});
  }
  return xy;
}

TEST(AdversarialPoseEstimator, FiniteOutputOrTheLibraryExceptionOnFiniteInput)
{
  const int count = std::max(10, propertyCount(2000) / 20);
  std::mt19937_64 rng(13);
  hvs::PoseEstimatorParams params;
  params.init_samples = 20;
  int threw_count = 0, runs = 0;
  std::map<std::string, int> reasons; // what ended the runs that threw (documented outcomes)
  for (int t = 0; t < count; ++t) {
    const double depth = logUniform(rng, 1e-3, 1e3);
    const double size = depth * logUniform(rng, 1e-3, 1.0);
    const std::vector<vpPoint> target = randomTarget(rng, size, t % 4 == 1);
    const vpHomogeneousMatrix cMo = randomPose(rng, depth);
    std::vector<std::array<double, 2>> xy = project(target, cMo);
    bool in_front = true;
    for (vpPoint P : target) {
      P.track(cMo);
      in_front = in_front && P.get_Z() > 0.0;
    }
    if (t % 4 == 3) // garbage image: finite, far off the axis
      for (auto &p : xy)
        p = {signedLog(rng, 1e-6, 1e3), signedLog(rng, 1e-6, 1e3)};
    if (!in_front && t % 4 != 3)
      continue;
    ++runs;
    bool threw = false;
    std::unique_ptr<hvs::ThreePointPoseEstimator> owner; // the constructor may reject a near-degenerate target
    std::string msg =
        thrownMessage([&] { owner = std::make_unique<hvs::ThreePointPoseEstimator>(target, params); }, threw);
    if (!threw)
      msg = thrownMessage([&] { owner->initialize(xy, randomPose(rng, depth)); }, threw);
    if (threw) {
      ++threw_count;
      ++reasons[msg.substr(0, msg.find(" ("))];
      continue;
    }
    hvs::ThreePointPoseEstimator &est = *owner;
    EXPECT_TRUE(finite(est.cMo()) && finite(est.covariance())) << "initialize, case " << t;
    for (double z : est.depths())
      EXPECT_TRUE(std::isfinite(z)) << "initialize, case " << t;
    // Updates with finite twists up to 1e3 m/s, rad/s, and finite images.
    for (int k = 0; k < 5 && !threw; ++k) {
      vpColVector v(6);
      for (unsigned int i = 0; i < 6; ++i)
        v[i] = signedLog(rng, 1e-9, 1e3);
      const double dt = logUniform(rng, 1e-6, 1.0);
      msg = thrownMessage([&] { est.update(v, dt, xy); }, threw);
      if (threw) {
        ++threw_count;
        ++reasons[msg.substr(0, msg.find(" ("))];
        break;
      }
      EXPECT_TRUE(finite(est.cMo()) && finite(est.covariance())) << "update, case " << t;
      for (double z : est.depths())
        EXPECT_TRUE(std::isfinite(z)) << "update, case " << t;
    }
  }
  EXPECT_GT(runs, count / 2);
  std::cout << "pose estimator: " << runs << " runs, " << threw_count << " ended by hvs::Exception:" << std::endl;
  for (const auto &[what, n] : reasons)
    std::cout << "  " << n << " x " << what << std::endl;
}

TEST(AdversarialPoseEstimator, NaNOrInfIsNamed)
{
  std::mt19937_64 rng(14);
  const double values[3] = {kNaN, kInf, -kInf};
  hvs::PoseEstimatorParams params;
  params.init_samples = 5;
  for (int t = 0; t < std::max(10, propertyCount(2000) / 20); ++t) {
    const double value = values[rng() % 3];
    std::vector<vpPoint> target = randomTarget(rng, 0.1, false);
    const vpHomogeneousMatrix cMo = randomPose(rng, 1.0);
    std::vector<std::array<double, 2>> xy = project(target, cMo);
    bool threw = false;
    std::string msg;

    // A target coordinate.
    {
      std::vector<vpPoint> bad = target;
      const std::size_t i = rng() % bad.size();
      const int c = static_cast<int>(rng() % 3);
      double X[3] = {bad[i].get_oX(), bad[i].get_oY(), bad[i].get_oZ()};
      X[c] = value;
      bad[i].setWorldCoordinates(X[0], X[1], X[2]);
      msg = thrownMessage([&] { hvs::ThreePointPoseEstimator e(bad, params); }, threw);
      const std::string want =
          "target point " + std::to_string(i) + ": coordinate " + "XYZ"[c] + " is not finite: " + text(value);
      EXPECT_TRUE(threw && msg.find(want) != std::string::npos) << "'" << msg << "' lacks '" << want << "'";
    }
    // An image coordinate, at initialize() and at update().
    hvs::ThreePointPoseEstimator est(target, params);
    std::vector<std::array<double, 2>> bad = xy;
    const std::size_t i = rng() % bad.size();
    const int c = static_cast<int>(rng() % 2);
    bad[i][static_cast<std::size_t>(c)] = value;
    const std::string want_xy =
        "image point " + std::to_string(i) + ": " + (c == 0 ? "x" : "y") + " is not finite: " + text(value);
    msg = thrownMessage([&] { est.initialize(bad, cMo); }, threw);
    EXPECT_TRUE(threw && msg.find("initialize: " + want_xy) != std::string::npos) << msg;
    ASSERT_NO_THROW(est.initialize(xy, cMo));
    msg = thrownMessage([&] { est.update(vpColVector(6, 0.0), 0.04, bad); }, threw);
    EXPECT_TRUE(threw && msg.find("update: " + want_xy) != std::string::npos) << msg;
    // A twist component and dt.
    vpColVector v(6, 0.0);
    const unsigned int k = static_cast<unsigned int>(rng() % 6);
    v[k] = value;
    msg = thrownMessage([&] { est.update(v, 0.04, xy); }, threw);
    EXPECT_TRUE(threw &&
                msg.find("v_applied[" + std::to_string(k) + "] is not finite: " + text(value)) != std::string::npos)
        << msg;
    msg = thrownMessage([&] { est.update(vpColVector(6, 0.0), value, xy); }, threw);
    EXPECT_TRUE(threw && msg.find("dt must be finite and > 0 (s), got " + text(value)) != std::string::npos) << msg;
    // The rejected calls left the estimate as it was: a valid update still works and is finite.
    ASSERT_NO_THROW(est.update(vpColVector(6, 0.0), 0.04, xy));
    EXPECT_TRUE(finite(est.cMo()));
  }
}

} // namespace
