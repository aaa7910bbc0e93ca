// A dot seen as a disc (issue 29): the centroid of its image is the centre of the image ellipse
// (circleImageCentre(), circle_image.h), not the projection of the disc's centre. Proven against a fine numerical
// integration of the projected disc and against vpImageSimulator's rendering measured by vpDot2; then the pose filter
// told the radii (PoseEstimatorParams::disc_radii) is unbiased on such centroids, where the filter of points is not.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpImageSimulator.h>

#include <halleyvs/circle_image.h>
#include <halleyvs/pose_estimator.h>

namespace {

const double kF = 800.0; // focal length (px)

struct Disc {
  std::array<double, 3> centre, e1, e2, normal; // camera frame: centre, two unit axes of its plane, the normal
  double radius;
};

// The disc of object-frame centre P (in the plane Z = 0 of the object frame) and radius r seen from cMo.
Disc discAt(const vpHomogeneousMatrix &cMo, const std::array<double, 3> &P, double r)
{
  Disc d{};
  d.radius = r;
  for (unsigned int i = 0; i < 3; ++i) {
    d.centre[i] = cMo[i][0] * P[0] + cMo[i][1] * P[1] + cMo[i][2] * P[2] + cMo[i][3];
    d.e1[i] = cMo[i][0];
    d.e2[i] = cMo[i][1];
    d.normal[i] = cMo[i][2];
  }
  return d;
}

// The centroid of the disc's image by the midpoint rule on a polar grid of the disc, each cell weighted by the area
// of its image: |det d(x, y) / d(u, v)| of the perspective map (u, v) -> (x, y) of its plane.
std::array<double, 2> integratedCentroid(const Disc &d, int radial, int angular)
{
  double area = 0.0, sx = 0.0, sy = 0.0;
  for (int i = 0; i < radial; ++i) {
    const double rho = (i + 0.5) / radial * d.radius;
    for (int j = 0; j < angular; ++j) {
      const double phi = (j + 0.5) / angular * 2.0 * M_PI;
      const double u = rho * std::cos(phi), v = rho * std::sin(phi);
      double P[3];
      for (int k = 0; k < 3; ++k)
        P[k] = d.centre[k] + u * d.e1[k] + v * d.e2[k];
      const double x = P[0] / P[2], y = P[1] / P[2];
      const double xu = (d.e1[0] - x * d.e1[2]) / P[2], yu = (d.e1[1] - y * d.e1[2]) / P[2];
      const double xv = (d.e2[0] - x * d.e2[2]) / P[2], yv = (d.e2[1] - y * d.e2[2]) / P[2];
      const double w = std::fabs(xu * yv - xv * yu) * rho; // rho: the polar cell's area element
      area += w;
      sx += w * x;
      sy += w * y;
    }
  }
  return {sx / area, sy / area};
}

// A pose of the camera 0.1 to 0.3 m from the plane, tilted up to 40 deg, looking near the disc.
vpHomogeneousMatrix tiltedPose(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> z(0.1, 0.3), t(-0.02, 0.02), tilt(-vpMath::rad(40), vpMath::rad(40));
  return vpHomogeneousMatrix(t(rng), t(rng), z(rng), tilt(rng), tilt(rng), tilt(rng) / 4);
}

} // namespace

// The closed form against the integral of the projected disc over 200 poses and radii of 2 to 10 mm: they agree to
// 1e-4 px (the midpoint rule's own error), while the projection of the centre is off by up to px (printed) where the
// disc is tilted and near. circleImageCentre() is also circleImageFeatures()'s centre, to rounding.
TEST(DiscCentroid, TheEllipseCentreIsTheCentroidOfTheProjectedDisc)
{
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> radius(0.002, 0.01), at(-0.03, 0.03);
  double worst = 0.0, largest_bias = 0.0;
  for (int k = 0; k < 200; ++k) {
    const vpHomogeneousMatrix cMo = tiltedPose(rng);
    const Disc d = discAt(cMo, {at(rng), at(rng), 0.0}, radius(rng));
    ASSERT_GT(d.centre[2], 0.05);
    const std::optional<std::array<double, 2>> c = hvs::circleImageCentre(d.centre, d.normal, d.radius);
    ASSERT_TRUE(c);
    const vpColVector f = hvs::circleImageFeatures(d.centre, d.normal, d.radius);
    EXPECT_NEAR((*c)[0], f[0], 1e-12);
    EXPECT_NEAR((*c)[1], f[1], 1e-12);
    const std::array<double, 2> g = integratedCentroid(d, 200, 400);
    worst = std::max(worst, kF * std::hypot((*c)[0] - g[0], (*c)[1] - g[1]));
    largest_bias =
        std::max(largest_bias, kF * std::hypot(d.centre[0] / d.centre[2] - g[0], d.centre[1] / d.centre[2] - g[1]));
  }
  std::cout << "ellipse centre - integrated centroid: worst " << worst
            << " px; projected centre - integrated centroid: worst " << largest_bias << " px\n";
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(largest_bias, 1.0); // the bias the closed form removes is real at these poses
}

// A white disc of radius 8 mm on black, rendered by vpImageSimulator (bilinear) 0.15 m away with the plane tilted by
// 30 deg either way, measured by vpDot2: its centroid is the ellipse's centre to 0.1 px (the segmentation's
// quantization: 0.007 and 0.065 px measured, printed), and 1.0-1.2 px from the projection of the disc's centre.
TEST(DiscCentroid, VpDot2OnVpImageSimulatorMeasuresTheEllipseCentre)
{
  const double side = 0.06, r = 0.008;
  const unsigned int texels = 1201; // 50 um each; vpImageSimulator maps texel c to c / (texels - 1) of the side
  vpImage<unsigned char> T(texels, texels, 0);
  for (unsigned int i = 0; i < texels; ++i)
    for (unsigned int j = 0; j < texels; ++j) {
      const double X = -side / 2 + side * j / (texels - 1), Y = -side / 2 + side * i / (texels - 1);
      if (std::hypot(X, Y) <= r)
        T[i][j] = 255;
    }
  std::vector<vpPoint> corners = {vpPoint(-side / 2, -side / 2, 0), vpPoint(side / 2, -side / 2, 0),
                                  vpPoint(side / 2, side / 2, 0), vpPoint(-side / 2, side / 2, 0)};
  vpImageSimulator sim;
  sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
  sim.init(T, corners);
  const vpCameraParameters cam(kF, kF, 320, 240);
  for (const double tilt : {30.0, -30.0}) {
    const vpHomogeneousMatrix cMo =
        vpHomogeneousMatrix(0.03, -0.02, 0.15, 0, 0, 0) * vpHomogeneousMatrix(0, 0, 0, vpMath::rad(tilt), 0.3, 0);
    vpImage<unsigned char> I(480, 640, 0);
    sim.setCameraPosition(cMo);
    sim.getImage(I, cam);
    const Disc d = discAt(cMo, {0, 0, 0}, r);
    vpImagePoint projected;
    vpMeterPixelConversion::convertPoint(cam, d.centre[0] / d.centre[2], d.centre[1] / d.centre[2], projected);
    const std::array<double, 2> c = *hvs::circleImageCentre(d.centre, d.normal, d.radius);
    vpImagePoint ellipse;
    vpMeterPixelConversion::convertPoint(cam, c[0], c[1], ellipse);
    vpDot2 dot;
    dot.initTracking(I, projected);
    const vpImagePoint cog = dot.getCog();
    const double to_ellipse = vpImagePoint::distance(cog, ellipse), to_centre = vpImagePoint::distance(cog, projected);
    std::cout << "tilt " << tilt << " deg: vpDot2's centroid is " << to_ellipse << " px from the ellipse's centre, "
              << to_centre << " px from the projected centre (dot " << std::sqrt(dot.m00 / M_PI) * 2 << " px across)\n";
    EXPECT_LT(to_ellipse, 0.1);
    EXPECT_GT(to_centre, 10 * to_ellipse);
  }
}

// The pose filter on exact disc centroids, at a pose where they differ from the projected centres (0.2 m, tilted by
// 25 deg, dots of radius 5 mm): told the radii, its first pose (25 frames) is the true one to 1e-6 mm; as points, it
// is biased by the perspective (printed), more than 100 times that.
TEST(DiscCentroid, TheFilterToldTheRadiiIsUnbiasedOnDiscCentroids)
{
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  const double r = 0.005;
  const vpHomogeneousMatrix cMo =
      vpHomogeneousMatrix(-0.03, -0.02, 0.2, 0, 0, 0) * vpHomogeneousMatrix(0, 0, 0, vpMath::rad(25), 0.2, 0.1);
  std::vector<std::array<double, 2>> xy;
  for (const vpPoint &p : pts) {
    const Disc d = discAt(cMo, {p.get_oX(), p.get_oY(), 0}, r);
    xy.push_back(*hvs::circleImageCentre(d.centre, d.normal, d.radius));
  }
  const std::vector<std::vector<std::array<double, 2>>> frames(25, xy);
  const vpHomogeneousMatrix rough = vpHomogeneousMatrix(0.002, 0.001, -0.002, 0.01, -0.01, 0.005) * cMo;
  const auto errorMm = [&](const hvs::PoseEstimatorParams &ep) {
    hvs::ThreePointPoseEstimator f(pts, ep);
    f.initialize(frames, rough);
    return 1e3 * vpExponentialMap::inverse(f.cMo() * cMo.inverse(), 1.0).extract(0, 3).frobeniusNorm();
  };
  hvs::PoseEstimatorParams discs;
  discs.disc_radii = {r, r, r};
  const double with = errorMm(discs), without = errorMm(hvs::PoseEstimatorParams{});
  std::cout << "first pose from disc centroids: " << with << " mm told the radii, " << without << " mm as points\n";
  EXPECT_LT(with, 1e-6);
  EXPECT_GT(without, 100 * 1e-6);
}

// The filter refuses radii that do not fit its target, naming the value.
TEST(DiscCentroid, BadRadiiAreNamed)
{
  const std::vector<vpPoint> pts = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  hvs::PoseEstimatorParams ep;
  ep.disc_radii = {0.004, 0.004};
  try {
    hvs::ThreePointPoseEstimator f(pts, ep);
    FAIL();
  } catch (const vpException &e) {
    EXPECT_NE(std::string(e.what()).find("expected 3 disc radii (one per target point), got 2"), std::string::npos)
        << e.what();
  }
  ep.disc_radii = {0.004, -1.0, 0.004};
  try {
    hvs::ThreePointPoseEstimator f(pts, ep);
    FAIL();
  } catch (const vpException &e) {
    EXPECT_NE(std::string(e.what()).find("disc_radii[1] must be finite and >= 0, got -1"), std::string::npos)
        << e.what();
  }
}
