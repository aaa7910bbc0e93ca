// The circle target (the paper's centered-circle question): pose errors modulo the turn about the circle's axis,
// pixel scales of the ellipse errors, the image, the CSV, and closed-loop runs at the centered-circle goal where the
// interaction matrix has rank 3 under the paper's threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpThetaUVector.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/control_law.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/simulation.h>

namespace {

hvs::Scenario circleScenario()
{
  return hvs::loadScenario(HVS_DATA_DIR "/centered-circle.json");
}

vpHomogeneousMatrix rotZ(double rad)
{
  return vpHomogeneousMatrix(vpTranslationVector(0, 0, 0), vpThetaUVector(0, 0, rad));
}

double plainRotationErrorDeg(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo)
{
  const vpThetaUVector tu = (cdMo * cMo.inverse()).getThetaUVector();
  return vpMath::deg(std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]));
}

TEST(CircleTarget, PoseErrorIgnoresTheTurnAboutTheAxisAndOnlyThat)
{
  hvs::Scenario sc = circleScenario();
  sc.circle.center = {0.01, -0.02, 0.0};
  sc.circle.normal = {0.1, 0.2, 1.0};
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix(), oMa = hvs::circleFrame(sc.circle);
  // Turned about the axis: the same image, no error.
  double t = 1, r = 1;
  hvs::poseErrors(sc, cdMo, cdMo * oMa * rotZ(vpMath::rad(37)) * oMa.inverse(), t, r);
  EXPECT_LT(t, 1e-9);
  EXPECT_LT(r, 1e-9);
  // Any pose: the closed-form phi gives the smallest rotation error of a search over phi (a 0.5 deg grid, then
  // 0.001 deg around its best).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 20; ++n) {
    const vpHomogeneousMatrix cMo =
        vpHomogeneousMatrix(vpTranslationVector(0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)),
                            vpThetaUVector(0.3 * u(rng), 0.3 * u(rng), 3 * u(rng))) *
        cdMo;
    hvs::poseErrors(sc, cdMo, cMo, t, r);
    auto err = [&](double phi_deg) {
      return plainRotationErrorDeg(cdMo, cMo * oMa * rotZ(vpMath::rad(phi_deg)) * oMa.inverse());
    };
    double best = 1e9, at = 0;
    for (int k = 0; k < 720; ++k)
      if (err(0.5 * k) < best) {
        best = err(0.5 * k);
        at = 0.5 * k;
      }
    for (int k = -500; k <= 500; ++k)
      best = std::min(best, err(at + 0.001 * k));
    EXPECT_LE(r, best + 1e-9) << "pose " << n;
    EXPECT_GE(r, best - 1e-6) << "pose " << n; // the error is quadratic in phi near its minimum
  }
  // A point target has no such symmetry: the plain errors.
  const hvs::Scenario pts;
  const vpHomogeneousMatrix cMo = hvs::moveCamera(cdMo, vpColVector({0, 0, 0, 0, 0, 0.1}), 1.0);
  hvs::poseErrors(pts, cdMo, cMo, t, r);
  EXPECT_NEAR(r, vpMath::deg(0.1), 1e-9);
}

TEST(CircleTarget, PixelScalesTurnMomentErrorsIntoContourPixels)
{
  const hvs::Scenario sc = circleScenario(); // image radius 800 * 0.05 / 0.5 = 80 px
  const std::vector<double> scale = hvs::featurePixelScales(sc);
  ASSERT_EQ(scale.size(), 5u);
  EXPECT_EQ(scale[0], 800.0);
  EXPECT_EQ(scale[1], 800.0);
  // Back away until the image radius is 79 px: the moment errors stand for a 1 px inward contour motion.
  hvs::PoseSpec back = sc.desired_pose;
  back.t[2] = 0.5 * 80.0 / 79.0;
  const vpColVector e = hvs::targetFeatures(sc, back.matrix()) - hvs::targetFeatures(sc, sc.desired_pose.matrix());
  EXPECT_NEAR(e[0] * scale[0], 0.0, 1e-9);
  EXPECT_NEAR(e[2] * scale[2], -1.0, 0.02); // first order: dr = dn20 / sqrt(n20), 1/80 relative second-order term
  EXPECT_NEAR(e[4] * scale[4], -1.0, 0.02);
  EXPECT_NEAR(e[3] * scale[3], 0.0, 1e-9);
}

TEST(CircleTarget, CsvHasFiveFeaturesAndTheCentresDepth)
{
  EXPECT_EQ(hvs::csvHeader(circleScenario()),
            "iter,vx,vy,vz,wx,wy,wz,e1,e2,e3,e4,e5,rank,t_err_mm,r_err_deg,sv1,sv2,sv3,sv4,sv5,sv6,Z1,Zerr1,saturated,"
            "e_norm,e_px");
  EXPECT_EQ(hvs::featureCount(circleScenario()), 5u);
  EXPECT_EQ(hvs::depthCount(circleScenario()), 1u);
}

TEST(CircleTarget, ImageIsTheFilledEllipse)
{
  const hvs::Scenario sc = circleScenario();
  const vpImage<unsigned char> I = hvs::renderDots(sc, sc.desired_pose.matrix());
  EXPECT_EQ(I[240][320], 255);
  EXPECT_EQ(I[240][320 + 78], 255);
  EXPECT_EQ(I[240][320 + 82], 0);
  double sum = 0.0;
  for (unsigned int i = 0; i < I.getHeight(); ++i)
    for (unsigned int j = 0; j < I.getWidth(); ++j)
      sum += I[i][j] / 255.0;
  EXPECT_NEAR(sum, M_PI * 80 * 80, 0.005 * M_PI * 80 * 80);
}

// Rows of a run, kept.
std::vector<hvs::IterationRow> run(const hvs::Scenario &sc, const std::string &law, hvs::RunSummary *sum = nullptr)
{
  std::vector<hvs::IterationRow> rows;
  const auto l = hvs::makeLaw(law, hvs::lawParams(sc));
  const hvs::RunSummary m = hvs::runServo(sc, *l, {}, [&](const hvs::IterationRow &r) { rows.push_back(r); });
  if (sum)
    *sum = m;
  return rows;
}

// At the start L has sigma4/sigma1 = 2e-5: under the paper's threshold 1e-4 the two weak directions are cut, C reaches
// the image goal (noise-free) on the valley where the image error is second order, mm away from the goal pose;
// under 1e-6 they are kept and C converges.
TEST(CircleTarget, ThresholdDecidesWhetherTheWeakDirectionsAreCorrected)
{
  hvs::Scenario sc = circleScenario();
  sc.noise.sigma_px = 0.0;
  hvs::RunSummary m;
  const auto rows = run(sc, "C", &m);
  ASSERT_EQ(rows.size(), sc.servo.iterations);
  const auto &r0 = rows.front();
  std::cout << "C at the start: sigma = " << r0.sv[0] << ", " << r0.sv[1] << ", " << r0.sv[2] << ", " << r0.sv[3]
            << ", " << r0.sv[4] << "; t_err " << r0.t_err_mm << " mm, e " << r0.e_px << " px" << std::endl;
  EXPECT_EQ(r0.rank, 3u);
  EXPECT_GT(r0.sv[3], 1e-6 * r0.sv[0]);
  EXPECT_LT(r0.sv[3], 1e-4 * r0.sv[0]);
  std::cout << "threshold 1e-4: " << hvs::toString(m.status) << ", t_err " << m.t_err_mm << " mm, r_err " << m.r_err_deg
            << " deg, e " << m.e_px << " px" << std::endl;
  EXPECT_LT(m.e_px, 0.01);
  EXPECT_GT(m.t_err_mm, 0.5 * r0.t_err_mm); // the pose error hardly changes
  EXPECT_EQ(m.status, hvs::RunStatus::WrongPose);

  sc.servo.svd_threshold = 1e-6;
  const auto rows6 = run(sc, "C", &m);
  std::cout << "threshold 1e-6: " << hvs::toString(m.status) << ", t_err " << m.t_err_mm << " mm, r_err " << m.r_err_deg
            << " deg" << std::endl;
  EXPECT_EQ(rows6.front().rank, 5u);
  EXPECT_EQ(m.status, hvs::RunStatus::Converged);
}

// "desired": L = L* at every iteration (the singular values of C's control matrix never change and are L*'s).
TEST(CircleTarget, DesiredDepthUsesTheDesiredMatrix)
{
  hvs::Scenario sc = circleScenario();
  sc.depth = hvs::DepthMode::Desired;
  sc.servo.iterations = 30;
  const auto rows = run(sc, "C");
  vpCircle circle;
  circle.setWorldCoordinates(sc.circle.normal[0], sc.circle.normal[1], sc.circle.normal[2], sc.circle.center[0],
                             sc.circle.center[1], sc.circle.center[2], sc.circle.radius);
  const hvs::FeatureDerivatives d = hvs::differentiateFeatures(hvs::circleFeatures(circle), sc.desired_pose.matrix());
  vpColVector sv;
  vpMatrix L = d.L, V;
  L.svd(sv, V);
  for (const auto &r : rows)
    for (unsigned int i = 0; i < 5; ++i)
      EXPECT_NEAR(r.sv[i], sv[i], 1e-12) << "iteration " << r.iter;
  EXPECT_EQ(rows.back().Z[0], 0.5);
}

TEST(CircleTarget, SameSeedSameRunAndTheNoiseReachesTheFeatures)
{
  hvs::Scenario sc = circleScenario();
  sc.servo.iterations = 20;
  const auto a = run(sc, "Ki"), b = run(sc, "Ki");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_EQ(hvs::csvRow(a[k]), hvs::csvRow(b[k]));
  sc.noise.sigma_px = 0.0;
  const auto c = run(sc, "Ki");
  double diff = 0;
  for (unsigned int i = 0; i < 5; ++i)
    diff = std::max(diff, std::fabs(a[0].e[i] - c[0].e[i]) * hvs::featurePixelScales(sc)[i]);
  std::cout << "largest feature change by the 0.1 px contour noise, first iteration: " << diff << " px" << std::endl;
  EXPECT_GT(diff, 1e-3);
  EXPECT_LT(diff, 0.1); // the fit averages 36 points: sigma sqrt(2/36) = 0.024 px for the centre
}

} // namespace
