// Point interaction matrices and stacking, against ViSP's vpFeaturePoint, the true motion, and the
// paper's singular configuration (three points, optical centre on their cylinder).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/visual_features/vpFeatureBuilder.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>

#include "num_diff.h"

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(PointInteraction, EqualsViSPFeaturePoint)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uxy(-2.0, 2.0), uZ(0.01, 20.0);
  for (int n = 0; n < 2000; ++n) {
    const double x = uxy(rng), y = uxy(rng), Z = uZ(rng);
    vpFeaturePoint p;
    p.buildFrom(x, y, Z);
    const vpMatrix ref = p.interaction();
    const vpMatrix L = hvs::pointInteractionMatrix(x, y, Z);
    ASSERT_EQ(L.getRows(), 2u);
    ASSERT_EQ(L.getCols(), 6u);
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        ASSERT_NEAR(L[i][j], ref[i][j], 1e-14 * std::max(1.0, std::fabs(ref[i][j]))) << i << "," << j;
  }
}

TEST(PointInteraction, IsTheFirstDerivativeOfTheTrueMotion)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uxy(-1.0, 1.0), uZ(0.1, 5.0), uv(-1.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const double x = uxy(rng), y = uxy(rng), Z = uZ(rng);
    vpColVector v(6), P(3);
    for (unsigned int k = 0; k < 6; ++k)
      v[k] = uv(rng);
    P[0] = x * Z;
    P[1] = y * Z;
    P[2] = Z;
    const vpColVector sdot = hvs::pointInteractionMatrix(x, y, Z) * v;
    for (int which = 0; which < 2; ++which)
      ASSERT_NEAR(hvs_test::firstDerivative(P, v, which, 1e-3), sdot[which], 1e-8 * (1.0 + 1.0 / Z));
  }
}

TEST(PointStacking, OrderIsX1Y1X2Y2)
{
  const std::vector<hvs::ImagePoint> pts = {{0.1, -0.2, 0.5}, {-0.3, 0.4, 1.5}, {0.0, 0.0, 0.7}};
  const hvs::PointFeatures f = hvs::stackPointFeatures(pts);
  ASSERT_EQ(f.s.size(), 6u);
  ASSERT_EQ(f.L.getRows(), 6u);
  ASSERT_EQ(f.H.size(), 6u);
  for (unsigned int i = 0; i < pts.size(); ++i) {
    vpFeaturePoint p;
    p.buildFrom(pts[i].x, pts[i].y, pts[i].Z);
    const vpMatrix ref = p.interaction();
    EXPECT_EQ(f.s[2 * i], pts[i].x);
    EXPECT_EQ(f.s[2 * i + 1], pts[i].y);
    for (unsigned int j = 0; j < 6; ++j) {
      EXPECT_NEAR(f.L[2 * i][j], ref[0][j], 1e-15);
      EXPECT_NEAR(f.L[2 * i + 1][j], ref[1][j], 1e-15);
    }
    const vpMatrix Hx = hvs::pointHessianX(pts[i].x, pts[i].y, pts[i].Z);
    const vpMatrix Hy = hvs::pointHessianY(pts[i].x, pts[i].y, pts[i].Z);
    EXPECT_EQ((f.H[2 * i] - Hx).frobeniusNorm(), 0.0);
    EXPECT_EQ((f.H[2 * i + 1] - Hy).frobeniusNorm(), 0.0);
  }
}

TEST(PointStacking, FromViSPFeaturePointsEqualsFromPlainCoordinates)
{
  const std::vector<hvs::ImagePoint> pts = {{0.2, 0.1, 0.6}, {-0.1, 0.3, 0.9}};
  std::vector<vpFeaturePoint> fps(pts.size());
  for (size_t i = 0; i < pts.size(); ++i)
    fps[i].buildFrom(pts[i].x, pts[i].y, pts[i].Z);
  const hvs::PointFeatures a = hvs::stackPointFeatures(pts), b = hvs::stackPointFeatures(fps);
  EXPECT_EQ((a.s - b.s).frobeniusNorm(), 0.0);
  EXPECT_EQ((a.L - b.L).frobeniusNorm(), 0.0);
  for (size_t k = 0; k < a.H.size(); ++k)
    EXPECT_EQ((a.H[k] - b.H[k]).frobeniusNorm(), 0.0);
}

// --- Errors: Z <= 0 and non-finite input throw hvs::Exception (a vpException) naming the value ----

std::string messageOf(const std::function<void()> &f)
{
  try {
    f();
  } catch (const vpException &e) { // hvs::Exception must be catchable as ViSP's own exception
    return e.getStringMessage();
  }
  return "<no exception>";
}

TEST(PointErrors, NonPositiveDepthNamesTheValue)
{
  EXPECT_THROW(hvs::pointInteractionMatrix(0.1, 0.2, 0.0), hvs::Exception);
  EXPECT_NE(messageOf([] { hvs::pointInteractionMatrix(0.1, 0.2, -0.25); }).find("Z = -0.25"), std::string::npos);
  EXPECT_NE(messageOf([] { hvs::pointHessianX(0.1, 0.2, 0.0); }).find("behind the camera"), std::string::npos);
  EXPECT_NE(messageOf([] { hvs::pointHessianY(0.1, 0.2, -1.0); }).find("Z = -1"), std::string::npos);
}

TEST(PointErrors, NonFiniteInputNamesTheValue)
{
  EXPECT_NE(messageOf([] { hvs::pointInteractionMatrix(kNaN, 0.2, 1.0); }).find("x = nan"), std::string::npos);
  EXPECT_NE(messageOf([] { hvs::pointHessianX(0.1, kInf, 1.0); }).find("y = inf"), std::string::npos);
  EXPECT_NE(messageOf([] { hvs::pointHessianY(0.1, 0.2, kInf); }).find("Z = inf"), std::string::npos);
  EXPECT_NE(messageOf([] { hvs::pointHessianY(0.1, 0.2, kNaN); }).find("Z = nan"), std::string::npos);
}

TEST(PointErrors, StackingNamesThePoint)
{
  const std::string m = messageOf([] { hvs::stackPointFeatures(std::vector<hvs::ImagePoint>{{0, 0, 1}, {0, 0, -2}}); });
  EXPECT_NE(m.find("point 1"), std::string::npos) << m;
  EXPECT_NE(m.find("Z = -2"), std::string::npos) << m;
  EXPECT_NE(messageOf([] { hvs::stackPointFeatures(std::vector<hvs::ImagePoint>{}); }).find("N = 0"),
            std::string::npos);
}

// Finite inputs whose features overflow (issue 30): a result that is not finite breaks the contract, as an input that
// is not finite does; just inside, the closed form (paper eq. 15-16) is kept.
TEST(PointErrors, AResultThatIsNotFiniteIsABrokenContract)
{
  EXPECT_EQ(messageOf([] { hvs::pointInteractionMatrix(1e308, 0.1, 1.0); }),
            "hvs::pointInteractionMatrix: the result is not finite (x, y or 1/Z too large for double precision): "
            "x = 1e+308, y = 0.10000000000000001, Z = 1");
  EXPECT_NE(messageOf([] { hvs::pointHessianX(1e150, 0.1, 1.0); }).find("hvs::pointHessianX: the result is not finite"),
            std::string::npos); // 2 x (1 + x^2)
  EXPECT_NE(messageOf([] { hvs::pointHessianY(0.1, 1e150, 1.0); }).find("hvs::pointHessianY: the result is not finite"),
            std::string::npos); // 2 y (1 + y^2)
  EXPECT_NE(
      messageOf([] { hvs::pointHessianX(0.1, 0.1, 1e-200); }).find("hvs::pointHessianX: the result is not finite"),
      std::string::npos); // 1/Z^2
  const std::string m = messageOf([] {
    hvs::stackPointFeatures(std::vector<hvs::ImagePoint>{{0, 0, 1}, {0.1, 0.1, 1e-200}});
  });
  EXPECT_EQ(m.rfind("hvs::stackPointFeatures: point 1: the result is not finite", 0), 0U) << m;
  const double x = 1e150, y = 0.5, Z = 2.0;
  const vpMatrix L = hvs::pointInteractionMatrix(x, y, Z);
  EXPECT_EQ(L[0][4], -(1.0 + x * x));
  EXPECT_EQ(L[0][3], x * y);
  EXPECT_EQ(L[1][5], -x);
  EXPECT_EQ(hvs::pointHessianX(0.1, 0.2, 1e-100)[0][2], -(1e100 * 1e100));
}

// --- The singular configuration of the paper (Michel & Rives) -------------------------------------

const std::vector<vpPoint> &paperTarget()
{
  static const std::vector<vpPoint> target = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  return target;
}

// Smallest over largest singular value of the stacked 6 x 6 interaction matrix of the target seen from cMo.
double conditionRatio(const vpHomogeneousMatrix &cMo)
{
  std::vector<hvs::ImagePoint> pts;
  for (vpPoint p : paperTarget()) {
    p.track(cMo);
    pts.push_back({p.get_x(), p.get_y(), p.get_Z()});
  }
  vpMatrix L = hvs::stackPointFeatures(pts).L;
  vpColVector sv;
  vpMatrix V;
  L.svd(sv, V);
  return sv.getMinValue() / sv.getMaxValue();
}

// Rank under ViSP's pseudo-inverse with a relative threshold of 1e-6.
unsigned int rankOf(const vpMatrix &L)
{
  vpMatrix Lp;
  return L.pseudoInverse(Lp, 1e-6);
}

// Camera with optical centre C (target frame) and orientation oRc.
vpHomogeneousMatrix cameraAt(const vpTranslationVector &C, const vpRotationMatrix &oRc)
{
  return vpHomogeneousMatrix(C, oRc).inverse();
}

TEST(SingularConfiguration, PaperDesiredPoseHasRank5)
{
  // Camera parallel to the target at 0.5 m, point 1 at the principal point.
  const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0);
  EXPECT_LT(conditionRatio(cdMo), 1e-12);
  EXPECT_EQ(
      rankOf(hvs::stackPointFeatures(std::vector<hvs::ImagePoint>{{0, 0, 0.5}, {0.12, 0, 0.5}, {0, 0.12, 0.5}}).L), 5u);
}

// The three points lie on the circle of centre (0.03, 0.03) and radius 0.03 sqrt(2): any optical centre
// on the right cylinder built on it, whatever the orientation (target in front), gives rank 5.
TEST(SingularConfiguration, AnyOpticalCentreOnTheCylinderHasRank5)
{
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uphi(-M_PI, M_PI), uh(0.3, 1.0), urot(-0.3, 0.3);
  const double R = 0.03 * std::sqrt(2.0);
  for (int n = 0; n < 200; ++n) {
    const double phi = uphi(rng), h = uh(rng);
    const vpTranslationVector C(0.03 + R * std::cos(phi), 0.03 + R * std::sin(phi), -h);
    // Looking roughly at the target (+Z of the camera towards +Z of the target), tilted at random.
    const vpRotationMatrix oRc(vpThetaUVector(urot(rng), urot(rng), urot(rng)));
    EXPECT_LT(conditionRatio(cameraAt(C, oRc)), 1e-10) << "phi = " << phi << ", h = " << h;
  }
}

// At the singular goal the image is insensitive to the null twist n of L* at first order: moving the
// camera by exp(d n) changes the image as d^2 (not d). This is why no law can get the camera within about a
// millimetre of this goal from the image (README, "Why no law gets within a millimetre").
TEST(SingularConfiguration, NullTwistMovesTheImageOnlyAtSecondOrder)
{
  const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0);
  std::vector<hvs::ImagePoint> pts;
  for (vpPoint p : paperTarget()) {
    p.track(cdMo);
    pts.push_back({p.get_x(), p.get_y(), p.get_Z()});
  }
  vpMatrix L = hvs::stackPointFeatures(pts).L, V;
  vpColVector sv;
  L.svd(sv, V); // ViSP: sv unsorted in general; take the column of the smallest one
  unsigned int k = 0;
  for (unsigned int i = 1; i < 6; ++i)
    if (sv[i] < sv[k])
      k = i;
  const vpColVector n = V.getCol(k);
  auto rmsPx = [&](double d) {
    const vpHomogeneousMatrix cMo = vpExponentialMap::direct(n, d).inverse() * cdMo;
    double sum = 0.0;
    for (size_t i = 0; i < paperTarget().size(); ++i) {
      vpPoint p = paperTarget()[i];
      p.track(cMo);
      sum += std::pow(800.0 * (p.get_x() - pts[i].x), 2) + std::pow(800.0 * (p.get_y() - pts[i].y), 2);
    }
    return std::sqrt(sum / 6.0);
  };
  const double small = rmsPx(0.003), large = rmsPx(0.03);
  // Quadratic: 10 times the motion, 100 times the image change (a first-order change would give 10).
  EXPECT_NEAR(large / small, 100.0, 5.0);
  // 0.003 along the unit twist is 1.35 mm and 0.15 deg of camera motion: 1e-4 px RMS in the image.
  EXPECT_LT(small, 2e-4);
  EXPECT_GT(small, 5e-5);
  // A generic twist of the same size moves the image at first order, by about a pixel.
  vpColVector g(6, 0.0);
  g[0] = 1.0;
  const vpHomogeneousMatrix cMo = vpExponentialMap::direct(g, 0.00135).inverse() * cdMo;
  vpPoint p = paperTarget()[0];
  p.track(cMo);
  EXPECT_GT(800.0 * std::fabs(p.get_x() - pts[0].x), 1.0);
}

TEST(SingularConfiguration, OffTheCylinderHasRank6)
{
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> uphi(-M_PI, M_PI), uh(0.3, 1.0), urot(-0.3, 0.3), ur(0.0, 0.6);
  const double R = 0.03 * std::sqrt(2.0);
  for (int n = 0; n < 200; ++n) {
    const double phi = uphi(rng), h = uh(rng);
    // 20% to 60% of the radius inside or outside the cylinder.
    const double r = R * (ur(rng) < 0.3 ? 0.4 + ur(rng) / 3 : 1.2 + ur(rng) / 1.5);
    const vpTranslationVector C(0.03 + r * std::cos(phi), 0.03 + r * std::sin(phi), -h);
    const vpRotationMatrix oRc(vpThetaUVector(urot(rng), urot(rng), urot(rng)));
    EXPECT_GT(conditionRatio(cameraAt(C, oRc)), 1e-5) << "phi = " << phi << ", r/R = " << r / R;
  }
  // The paper's initial pose p_i = (0.0022, 0.001, 0.501 m; 0.8, 0.4, 0.6 deg) is near, not on, the cylinder.
  const vpHomogeneousMatrix cMo(vpTranslationVector(0.0022, 0.001, 0.501),
                                vpThetaUVector(vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)));
  EXPECT_GT(conditionRatio(cMo), 1e-6);
  EXPECT_EQ(
      rankOf(
          hvs::stackPointFeatures(std::vector<hvs::ImagePoint>{{0.3, 0.1, 0.5}, {0.4, 0.1, 0.5}, {0.3, 0.2, 0.5}}).L),
      6u);
}

} // namespace
