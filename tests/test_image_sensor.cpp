// The image sensor (dot_renderer.h, image_dot_sensor.h): the rendered, vpDot2-tracked centroids against the
// closed-form image of each dot's circle, their noise against its confidence interval, lost dots, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include <visp3/core/vpImageFilter.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/io/vpImageIo.h>

#include <halleyvs/simulation/circle_target.h>
#include <halleyvs/simulation/dot_renderer.h>
#include <halleyvs/simulation/image_dot_sensor.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>

#include "../src/simulation/ziggurat.h" // the renderer's per-pixel normal, tested against the normal CDF
#include "exception_message.h"
#include "property_count.h"

namespace {

hvs::Scenario imageScenario(double intensity_sigma)
{
  hvs::Scenario sc;
  sc.measurement = hvs::MeasurementMode::Image;
  sc.image.intensity_sigma = intensity_sigma;
  return sc;
}

// Pixel coordinates of the centre of the ellipse that the disc of point i projects to at cMo (closed form).
vpImagePoint ellipseCentre(const hvs::Scenario &sc, std::size_t i, const vpHomogeneousMatrix &cMo)
{
  const hvs::CameraCircle k = hvs::circleInCamera(cMo, sc.target_points[i], {0, 0, 1}, sc.image.dot_radius);
  const vpColVector s = hvs::circleImageFeatures(k.centre, k.normal, k.radius);
  return vpImagePoint(sc.camera.v0 + sc.camera.py * s[1], sc.camera.u0 + sc.camera.px * s[0]);
}

// A random pose within 20 mm and 5 deg of the desired one.
vpHomogeneousMatrix nearGoal(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> t(-0.02, 0.02), r(-vpMath::rad(5), vpMath::rad(5));
  return vpHomogeneousMatrix(t(rng), t(rng), 0.5 + t(rng), r(rng), r(rng), r(rng));
}

} // namespace

// vpDot2 segments each dot into a binary blob; its centre of gravity differs from the centre of the imaged ellipse
// by a quantization error of the pixel grid. Measured over 100 random poses: about 0.08 px mean, 0.23 px worst
// (printed below: 0.091 and 0.255 px here); bounded at 0.15 px mean and 0.4 px worst, a fraction of the pixel it comes
// from. With image.centroid "gray-level" (issue 29: DotTracker's first moment of the gray levels) the error is that
// of the renderer's anti-aliased texture, a texel per pixel of the desired frame: 0.008 px mean, 0.029 px worst
// (printed), bounded at 0.015 and 0.05 px: about a tenth of the binarised one's.
TEST(ImageSensor, NoiseFreeCentroidsAreTheClosedFormEllipseCentresToPixelQuantization)
{
  for (const bool gray : {false, true}) {
    hvs::Scenario sc = imageScenario(0.0);
    sc.image.gray_level_centroid = gray;
    const auto target = hvs::makeTarget(sc);
    std::mt19937_64 rng(12);
    double sum = 0.0, worst = 0.0;
    int n = 0;
    const int poses = hvs_test::propertyCount(100);
    for (int k = 0; k < poses; ++k) {
      const vpHomogeneousMatrix cMo = nearGoal(rng);
      hvs::ImageDotSensor sensor(sc, *target, 0);
      hvs::Measurement m;
      ASSERT_FALSE(sensor.measure(cMo, m)) << "pose " << k;
      for (std::size_t i = 0; i < 3; ++i) {
        double u = 0, v = 0;
        vpMeterPixelConversion::convertPoint(vpCameraParameters(800, 800, 320, 240), m.xy[i][0], m.xy[i][1], u, v);
        const double err = vpImagePoint::distance(vpImagePoint(v, u), ellipseCentre(sc, i, cMo));
        sum += err;
        worst = std::max(worst, err);
        ++n;
      }
    }
    std::cout << (gray ? "gray-level" : "binarised") << " centroid - ellipse centre over " << poses << " poses: mean "
              << sum / n << " px, worst " << worst << " px\n";
    EXPECT_LT(sum / n, gray ? 0.015 : 0.15);
    EXPECT_LT(worst, gray ? 0.05 : 0.4);
  }
}

// The centroid's standard deviation at the desired pose with the default intensity noise, over 1000 frames and
// the 6 coordinates, with its 95 % confidence interval (chi-square, normal approximation): the README's 0.100 px
// lies inside it.
TEST(ImageSensor, CentroidSigmaAtTheDefaultIntensityNoiseIsTheREADMEValue)
{
  const hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  const auto target = hvs::makeTarget(sc);
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const vpColVector s0 = target->features(cdMo);
  hvs::ImageDotSensor sensor(sc, *target, 7);
  hvs::Measurement m;
  const int frames = 1000;
  double ss = 0.0, mean_abs = 0.0;
  for (int f = 0; f < frames; ++f) {
    ASSERT_FALSE(sensor.measure(cdMo, m)) << "frame " << f;
    for (unsigned int k = 0; k < 6; ++k) {
      const double d = (m.s[k] - s0[k]) * 800.0;
      ss += d * d;
      mean_abs += d;
    }
  }
  const double n = 6.0 * frames, sd = std::sqrt(ss / n), half = 1.96 / std::sqrt(2.0 * n);
  std::cout << "centroid sigma " << sd << " px, 95 % CI [" << sd * (1 - half) << ", " << sd * (1 + half) << "], mean "
            << mean_abs / n << " px\n";
  EXPECT_LE(sd * (1 - half), 0.100);
  EXPECT_GE(sd * (1 + half), 0.100);
}

// The noise is a function of the pixel: adding it to every pixel instead of the windows about the dots changes
// nothing that vpDot2 reads.
TEST(ImageSensor, NoiseInTheWindowsTracksAsNoiseEverywhere)
{
  const hvs::Scenario sc = imageScenario(35.0);
  const auto target = hvs::makeTarget(sc);
  hvs::DotRenderer renderer(sc, 3);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 10; ++k) {
    const vpHomogeneousMatrix cMo = nearGoal(rng);
    vpImage<unsigned char> Iw, Ie;
    renderer.render(cMo, k, Iw, false);
    renderer.render(cMo, k, Ie, true);
    std::vector<vpDot2> dw(3), de(3);
    for (std::size_t i = 0; i < 3; ++i) {
      const vpImagePoint c = ellipseCentre(sc, i, cMo);
      const vpImagePoint seed(std::round(c.get_i()), std::round(c.get_j()));
      dw[i].setGraphics(false);
      de[i].setGraphics(false);
      dw[i].initTracking(Iw, seed, 128, 255);
      de[i].initTracking(Ie, seed, 128, 255);
      EXPECT_EQ(dw[i].getCog().get_u(), de[i].getCog().get_u()) << "pose " << k << " dot " << i;
      EXPECT_EQ(dw[i].getCog().get_v(), de[i].getCog().get_v()) << "pose " << k << " dot " << i;
    }
  }
}

// Rendering only the windows about the dots gives, in the windows, the same pixels byte for byte as the full-frame
// render with the same noise on every pixel, and black elsewhere; rendering into the frame of the last render
// (only the pixels it wrote cleared) gives the same frame as rendering into a fresh one.
TEST(ImageSensor, TheWindowRenderIsTheFullRenderOnTheWindows)
{
  const hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  hvs::DotRenderer renderer(sc, 3);
  const hvs::ReachController reach(sc);
  std::mt19937_64 rng(9);
  vpImage<unsigned char> reused;
  const int poses = hvs_test::propertyCount(40);
  for (int k = 0; k < poses; ++k) {
    const vpHomogeneousMatrix cMo = k % 4 == 3 ? reach.waypoint() : nearGoal(rng);
    vpImage<unsigned char> Iw, Ie;
    renderer.render(cMo, k, Iw, false);
    const std::vector<vpRect> windows = renderer.windows();
    ASSERT_EQ(windows.size(), 3u);
    renderer.render(cMo, k, Ie, true);
    long in = 0;
    for (unsigned int i = 0; i < Iw.getHeight(); ++i)
      for (unsigned int j = 0; j < Iw.getWidth(); ++j) {
        bool inside = false;
        for (const vpRect &r : windows)
          inside = inside || r.isInside(vpImagePoint(i, j));
        if (inside) {
          ++in;
          ASSERT_EQ(Iw[i][j], Ie[i][j]) << "pose " << k << ", pixel (" << i << ", " << j << ")";
        } else
          ASSERT_EQ(Iw[i][j], 0) << "pose " << k << ", pixel (" << i << ", " << j << ") outside the windows";
      }
    EXPECT_GT(in, 3 * 20 * 20) << "pose " << k; // each window holds its disc, 12 to 20 px across
    renderer.render(cMo, k, reused, false);
    EXPECT_TRUE(reused == Iw) << "pose " << k;
  }
}

// The renderer's per-pixel noise: 2^20 draws of keys 0, 1, ... against the standard normal, its CDF by std::erfc:
// mean and variance within 4 standard errors, and a chi-square over 34 bins (width 0.25 from -4 to 4 and the two
// tails) under its 99.9 % quantile for 33 degrees of freedom, 63.87; the tail beyond 3 sigma (0.27 %) within
// 4 standard errors too.
TEST(ImageSensor, ThePixelNoiseIsAStandardNormal)
{
  const hvs::detail::Ziggurat normal;
  const std::size_t n = std::size_t{1} << 20;
  const int bins = 34;
  std::vector<double> count(bins, 0.0);
  double sum = 0.0, sum2 = 0.0, beyond3 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = normal(k);
    sum += x;
    sum2 += x * x;
    beyond3 += std::fabs(x) > 3.0 ? 1.0 : 0.0;
    const int b = x < -4.0 ? 0 : x >= 4.0 ? bins - 1 : 1 + static_cast<int>(std::floor((x + 4.0) / 0.25));
    count[static_cast<std::size_t>(b)] += 1.0;
  }
  const double N = static_cast<double>(n), mean = sum / N, var = sum2 / N - mean * mean;
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double chi2 = 0.0;
  for (int b = 0; b < bins; ++b) {
    const double lo = b == 0 ? -INFINITY : -4.0 + 0.25 * (b - 1), hi = b == bins - 1 ? INFINITY : -4.0 + 0.25 * b;
    const double expected = N * ((std::isinf(hi) ? 1.0 : cdf(hi)) - (std::isinf(lo) ? 0.0 : cdf(lo)));
    chi2 +=
        (count[static_cast<std::size_t>(b)] - expected) * (count[static_cast<std::size_t>(b)] - expected) / expected;
  }
  const double p3 = 2.0 * cdf(-3.0), se3 = std::sqrt(p3 * (1.0 - p3) / N);
  std::cout << "mean " << mean << ", variance " << var << ", chi-square " << chi2 << " (33 dof), beyond 3 sigma "
            << beyond3 / N << " against " << p3 << "\n";
  EXPECT_LT(std::fabs(mean), 4.0 / std::sqrt(N));
  EXPECT_LT(std::fabs(var - 1.0), 4.0 * std::sqrt(2.0 / N));
  EXPECT_LT(chi2, 63.87);
  EXPECT_LT(std::fabs(beyond3 / N - p3), 4.0 * se3);
}

// Teach-by-showing: s* is the mean of the desired frames, within 4 sigma / sqrt(N) of the exact projection at
// N = 100; "exact" is the projection itself.
TEST(ImageSensor, TaughtDesiredFeaturesAverageTheFrames)
{
  hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  sc.image.desired_frames = 100;
  const auto target = hvs::makeTarget(sc);
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  vpColVector exact(6); // ViSP's projection of the points at the goal
  for (unsigned int i = 0; i < 3; ++i) {
    vpPoint P(sc.target_points[i][0], sc.target_points[i][1], sc.target_points[i][2]);
    P.track(cdMo);
    exact[2 * i] = P.get_x();
    exact[2 * i + 1] = P.get_y();
  }
  hvs::ImageDotSensor taught(sc, *target, 0);
  const vpColVector s = taught.teach(cdMo);
  for (unsigned int k = 0; k < 6; ++k)
    EXPECT_LT(std::fabs(s[k] - exact[k]) * 800.0, 4 * 0.1 / std::sqrt(100.0)) << "coordinate " << k;
  sc.image.desired = hvs::DesiredSource::Exact;
  hvs::ImageDotSensor exact_sensor(sc, *target, 0);
  const vpColVector se = exact_sensor.teach(cdMo);
  for (unsigned int k = 0; k < 6; ++k)
    EXPECT_EQ(se[k], exact[k]);
}

namespace {
// Moves the camera sideways at a constant 0.1 m/s, whatever it sees.
class Sideways : public hvs::Controller
{
public:
  hvs::LawResult step(const hvs::ServoState &) override
  {
    hvs::LawResult r;
    r.v = vpColVector({0.1, 0, 0, 0, 0, 0});
    return r;
  }
  bool usesHessians() const override { return false; }
  std::string name() const override { return "sideways"; }
};
} // namespace

TEST(ImageSensor, ADotPushedOutOfTheImageIsLostTracking)
{
  hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  sc.image.desired = hvs::DesiredSource::Exact;
  sc.servo.iterations = 200;
  Sideways away;
  unsigned int rows = 0;
  hvs::RunOptions opt;
  opt.criteria.diverge_floor_px = 1e9; // no blow-up stop: the dot must leave the image first
  const hvs::RunSummary m = hvs::runServo(sc, away, opt, [&](const hvs::IterationRow &) { ++rows; });
  EXPECT_EQ(m.status, hvs::RunStatus::LostTracking) << m.reason;
  EXPECT_EQ(hvs::toString(m.status), "lost-tracking");
  EXPECT_NE(m.reason.find("dot "), std::string::npos) << m.reason;
  EXPECT_NE(m.reason.find("at iteration " + std::to_string(rows)), std::string::npos) << m.reason;
  // Moving at 0.1 m/s at 0.5 m, the image moves by 6.4 px per frame: dot 1, at u = 320, leaves the 640 px image
  // after some 50 frames; the run must not go on much longer nor stop at once.
  EXPECT_GT(rows, 30u);
  EXPECT_LT(rows, 80u);
}

TEST(ImageSensor, ASeedGivesTheSameRunByteForByte)
{
  hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  sc.servo.iterations = 60;
  sc.depth = hvs::DepthMode::Pose;
  const auto law = hvs::makeLaw("Ki", hvs::lawParams(sc));
  auto run = [&](std::uint64_t seed) {
    hvs::Scenario s = sc;
    s.noise.seed = seed;
    std::string text;
    hvs::runServo(s, *law, {}, [&](const hvs::IterationRow &row) { text += hvs::csvRow(row) + "\n"; });
    return text;
  };
  const std::string a = run(4), b = run(4), c = run(5);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Issue 22, the loss reproduced: vpDot2 used as the sensor of issue 12 did (initTracking() at 128..255, then
// track() alone), at rest at Reach's waypoint, loses a dot that is in the image. The check that refuses it is the
// size test: after each frame vpDot2 moves gray_level_min up from the mean gray level it saw (here above 128),
// the border search from the centroid stops at the first pixel below it, a noise pixel inside the disc, and the
// outline of that pixel is a blob of a few px^2 against the dot's hundreds. The tracker of ImageDotSensor keeps
// every dot over the same frames.
TEST(ImageSensor, TheSizeTestRefusesADotWhoseBorderSearchStopsInsideItAndTheSensorKeepsIt)
{
  hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  const hvs::ReachController reach(sc);
  const vpHomogeneousMatrix cMo = reach.waypoint();
  const vpCameraParameters cam(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0);
  const int frames = 1500;
  bool reproduced = false;
  for (unsigned int seed = 100; seed < 110 && !reproduced; ++seed) {
    sc.noise.seed = seed;
    hvs::DotRenderer renderer(sc, 3);
    vpImage<unsigned char> I;
    std::vector<vpDot2> dots(3);
    for (int f = 0; f < frames && !reproduced; ++f) {
      renderer.render(cMo, static_cast<std::uint64_t>(f), I);
      for (std::size_t i = 0; i < 3 && !reproduced; ++i) {
        const vpImagePoint c = ellipseCentre(sc, i, cMo);
        if (f == 0) {
          dots[i].setGraphics(false);
          dots[i].setEllipsoidShapePrecision(0.0);
          dots[i].initTracking(I, vpImagePoint(std::round(c.get_i()), std::round(c.get_j())), 128, 255);
          continue;
        }
        const vpDot2 wanted = dots[i];
        try {
          dots[i].track(I);
          continue;
        } catch (const vpException &) {
        }
        reproduced = true;
        // The same start without the size test: the blob vpDot2 traced.
        vpDot2 probe = wanted;
        probe.setSizePrecision(0.0);
        probe.track(I);
        const double p = wanted.getSizePrecision(), area_min = wanted.getArea() * p * p - 0.001;
        // The pixel that stopped the border search: the first one right of the start below gray_level_min.
        const unsigned int v = static_cast<unsigned int>(wanted.getCog().get_v());
        unsigned int u = static_cast<unsigned int>(wanted.getCog().get_u());
        while (I[v][u + 1] >= wanted.getGrayLevelMin())
          ++u;
        const double r_px = sc.camera.px * sc.image.dot_radius / cMo[2][3];
        const double inside = r_px - vpImagePoint::distance(vpImagePoint(v, u + 1.0), c);
        std::cout << "seed " << seed << ", frame " << f << ", dot " << i + 1 << ": gray_level_min "
                  << wanted.getGrayLevelMin() << "; the border search stops at pixel (u " << u + 1 << ", v " << v
                  << "), gray " << static_cast<int>(I[v][u + 1]) << ", " << inside
                  << " px inside the disc's edge; the blob traced: area " << probe.getArea() << " px^2, "
                  << probe.getWidth() << " x " << probe.getHeight() << " px, against the dot's " << wanted.getArea()
                  << " px^2, " << wanted.getWidth() << " x " << wanted.getHeight() << " px (the size test's least area "
                  << area_min << ")\n";
        EXPECT_GT(wanted.getGrayLevelMin(), 128u);
        EXPECT_LT(I[v][u + 1], wanted.getGrayLevelMin());
        EXPECT_GT(inside, 2.0);
        EXPECT_LT(probe.getArea(), area_min);
        // The sensor over the same frames (the same renderer stream): no dot lost.
        const auto target = hvs::makeTarget(sc);
        hvs::ImageDotSensor sensor(sc, *target, 3);
        hvs::Measurement m;
        for (int g = 0; g < frames; ++g) {
          const std::optional<hvs::Stop> stop = sensor.measure(cMo, m);
          ASSERT_FALSE(stop) << "frame " << g << ": " << stop->reason;
        }
        std::cout << "the sensor kept the 3 dots over the " << frames << " frames, " << sensor.recoveries()
                  << " recoveries\n";
      }
    }
  }
  EXPECT_TRUE(reproduced) << "vpDot2 alone lost no dot in 10 runs of " << frames << " frames";
}

// No swaps: the camera slides along the line of dots 1 and 2 (96 px apart in the image) to and fro, from rest, the
// image moving by up to 56 px a frame and accelerating by up to 22 px a frame squared. At the fastest frames the dot
// nearest where dot 1 was is dot 2 (the test checks that it tempts so), and the constant-displacement prediction is off
// by up to 22 px; every tracked centroid must stay within 1 px of the true projection of its own point.
TEST(ImageSensor, DotsKeepTheirIdentitiesWhenTheImageMovesFasterThanHalfTheirSpacing)
{
  const hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
  const auto target = hvs::makeTarget(sc);
  hvs::ImageDotSensor sensor(sc, *target, 11);
  const double amplitude_px = 140.0, omega = 0.4, z = sc.desired_pose.t[2];
  auto pose = [&](int k) {
    vpHomogeneousMatrix cMo = sc.desired_pose.matrix();
    // The image moves to the left by this many px: u = u0 + px (X + t_x) / Z.
    cMo[0][3] -= amplitude_px * (1.0 - std::cos(omega * k)) * z / sc.camera.px;
    return cMo;
  };
  auto pixel = [&](const vpHomogeneousMatrix &cMo, std::size_t i) {
    vpPoint P(sc.target_points[i][0], sc.target_points[i][1], sc.target_points[i][2]);
    P.track(cMo);
    double u = 0, v = 0;
    vpMeterPixelConversion::convertPoint(vpCameraParameters(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0),
                                         P.get_x(), P.get_y(), u, v);
    return vpImagePoint(v, u);
  };
  hvs::Measurement m;
  int tempting = 0;
  double worst = 0.0;
  const int frames = 100;
  for (int k = 0; k < frames; ++k) {
    const vpHomogeneousMatrix cMo = pose(k);
    const std::optional<hvs::Stop> stop = sensor.measure(cMo, m);
    ASSERT_FALSE(stop) << "frame " << k << ": " << stop->reason;
    if (k > 0 && vpImagePoint::distance(pixel(cMo, 1), pixel(pose(k - 1), 0)) <
                     vpImagePoint::distance(pixel(cMo, 0), pixel(pose(k - 1), 0)))
      ++tempting;
    for (std::size_t i = 0; i < 3; ++i) {
      const vpImagePoint truth = pixel(cMo, i);
      const vpImagePoint got(sc.camera.v0 + sc.camera.py * m.xy[i][1], sc.camera.u0 + sc.camera.px * m.xy[i][0]);
      const double err = vpImagePoint::distance(got, truth);
      worst = std::max(worst, err);
      EXPECT_LT(err, 1.0) << "frame " << k << ", dot " << i + 1;
    }
  }
  std::cout << tempting << " frames of " << frames << " where dot 2 is nearer dot 1's last position than dot 1; "
            << sensor.recoveries() << " recoveries; worst centroid error " << worst << " px\n";
  EXPECT_GT(tempting, 10);
}

// image.centroid "gray-level" under the default intensity noise (50 gray levels), 1000 frames at rest at each of
// three poses, against the binarised centroid on the same frames (RMS over the 6 coordinates, printed): as precise at
// the desired pose (0.102 against 0.101 px; within 5 %), more precise nearer, where the dots are larger (0.3 m: 0.084
// against 0.099 px; 0.2 m: 0.077 against 0.106 px). Its window is a disc: a square one was 0.124 px at the desired
// pose (a scratch run).
TEST(ImageSensor, GrayLevelCentroidIsAsPreciseUnderTheChainsNoise)
{
  for (const double z : {0.5, 0.3, 0.2}) {
    double rms[2];
    for (const bool gray : {false, true}) {
      hvs::Scenario sc = imageScenario(hvs::ImageSpec{}.intensity_sigma);
      sc.image.gray_level_centroid = gray;
      const auto target = hvs::makeTarget(sc);
      // Straight on, at depth z; nearer than 0.3 m the target off the axis so that it stays in the image.
      const vpHomogeneousMatrix cMo(z < 0.3 ? -0.03 : 0.0, z < 0.3 ? -0.03 : 0.0, z, 0, 0, 0);
      const vpColVector s0 = target->features(cMo);
      hvs::ImageDotSensor sensor(sc, *target, 7);
      hvs::Measurement m;
      const int frames = 1000;
      double ss = 0.0;
      for (int f = 0; f < frames; ++f) {
        ASSERT_FALSE(sensor.measure(cMo, m)) << "frame " << f;
        for (unsigned int k = 0; k < 6; ++k)
          ss += std::pow((m.s[k] - s0[k]) * 800.0, 2);
      }
      rms[gray] = std::sqrt(ss / (6.0 * frames));
    }
    std::cout << "at z " << z << " m: centroid RMS binarised " << rms[0] << " px, gray-level " << rms[1] << " px\n";
    EXPECT_LT(rms[1], 1.05 * rms[0]) << "z " << z;
    if (z < 0.5) {
      EXPECT_LT(rms[1], rms[0]) << "z " << z;
    }
  }
}

namespace {

// The card scene (image.card_margin): the paper's chain with the dots on a black card ending `margin` m beyond their
// edges, in front of the room (image.room_gray 200).
hvs::Scenario cardScenario(double margin, double intensity_sigma, bool gray)
{
  hvs::Scenario sc = imageScenario(intensity_sigma);
  sc.image.card_margin = margin;
  sc.image.gray_level_centroid = gray;
  return sc;
}

// The distance (m) on the target plane z = 0 from (X, Y) to the triangle of the scenario's three points (0 inside):
// written here again, apart from the renderer's hull.
double triangleDistance(const hvs::Scenario &sc, double X, double Y)
{
  const auto &t = sc.target_points;
  const auto cross = [](double ax, double ay, double bx, double by) { return ax * by - ay * bx; };
  const double area = cross(t[1][0] - t[0][0], t[1][1] - t[0][1], t[2][0] - t[0][0], t[2][1] - t[0][1]);
  bool inside = true;
  double d = 1e9;
  for (std::size_t k = 0; k < 3; ++k) {
    const auto &a = t[k], &b = t[(k + 1) % 3];
    const double ex = b[0] - a[0], ey = b[1] - a[1], px = X - a[0], py = Y - a[1];
    inside = inside && cross(ex, ey, px, py) * area >= 0.0;
    const double s = std::clamp((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    d = std::min(d, std::hypot(px - s * ex, py - s * ey));
  }
  return inside ? 0.0 : d;
}

// From the initial pose of the paper (8 mm, 1 deg) and from 20 mm, 4 deg away to the goal in `frames` frames: the
// pose of frame f (translation and rotation interpolated).
vpHomogeneousMatrix approach(unsigned int f, unsigned int frames)
{
  const double s = 1.0 - static_cast<double>(f) / (frames - 1);
  return vpHomogeneousMatrix(0.02 * s, -0.015 * s, 0.5 + 0.01 * s, vpMath::rad(4.0 * s), vpMath::rad(-3.0 * s),
                             vpMath::rad(2.0 * s));
}

} // namespace

// The card scene's frames, noise-free, at 20 poses (the approach below and tilted ones): every pixel whose ray meets
// the target plane more than 1.5 px (at f / Z px per m, over the tilt's cosine) beyond the card's edge is the room,
// 200; every pixel more than 1.5 px inside it and 1.5 px away from every disc's square is the card, 0; the pixels
// between are the anti-aliased edge. The plane points are found with ViSP's vpPixelMeterConversion and the
// triangle's distance written again above.
TEST(ImageSensor, TheCardSceneIsTheRoomBeyondTheCardsEdgeAndBlackOnIt)
{
  for (const double margin : {0.001, 0.0015, 0.01}) {
    const hvs::Scenario sc = cardScenario(margin, 0.0, false);
    hvs::DotRenderer renderer(sc, 0);
    const vpCameraParameters cam(800, 800, 320, 240);
    const double reach = sc.image.dot_radius + margin, R = sc.image.dot_radius;
    unsigned long room = 0, card = 0;
    for (unsigned int k = 0; k < 20; ++k) {
      const vpHomogeneousMatrix cMo = k < 10 ? approach(9 * k, 90)
                                             : vpHomogeneousMatrix(0.01, 0.01, 0.45, vpMath::rad(25.0 - 5.0 * (k - 10)),
                                                                   vpMath::rad(10.0), vpMath::rad(3.0 * k));
      vpImage<unsigned char> I;
      renderer.render(cMo, k, I);
      const vpHomogeneousMatrix oMc = cMo.inverse();
      const double cosine = std::fabs(cMo[2][2]); // the plane's normal against the optical axis
      for (unsigned int i = 0; i < I.getHeight(); ++i)
        for (unsigned int j = 0; j < I.getWidth(); ++j) {
          double x = 0, y = 0;
          vpPixelMeterConversion::convertPoint(cam, j, i, x, y);
          // The ray o + l d in the object frame, on z = 0.
          const double d[3] = {oMc[0][0] * x + oMc[0][1] * y + oMc[0][2], oMc[1][0] * x + oMc[1][1] * y + oMc[1][2],
                               oMc[2][0] * x + oMc[2][1] * y + oMc[2][2]};
          const double l = -oMc[2][3] / d[2];
          ASSERT_GT(l, 0.0);
          const double X = oMc[0][3] + l * d[0], Y = oMc[1][3] + l * d[1];
          const double Z = cMo[2][0] * X + cMo[2][1] * Y + cMo[2][3]; // the point's depth
          const double px_per_m = 800.0 / Z * cosine, beyond = (triangleDistance(sc, X, Y) - reach) * px_per_m;
          double near_square = 1e9; // distance to the nearest disc's square (side 4 R), in px
          for (const auto &p : sc.target_points)
            near_square =
                std::min(near_square, (std::max(std::fabs(X - p[0]), std::fabs(Y - p[1])) - 2.0 * R) * px_per_m);
          if (beyond > 1.5) {
            ASSERT_EQ(I[i][j], 200) << "margin " << margin << " pose " << k << " pixel " << i << ", " << j;
            ++room;
          } else if (beyond < -1.5 && near_square > 1.5) {
            ASSERT_EQ(I[i][j], 0) << "margin " << margin << " pose " << k << " pixel " << i << ", " << j;
            ++card;
          }
        }
    }
    std::cout << "margin " << margin * 1e3 << " mm: " << room << " room pixels, " << card << " card pixels checked\n";
    EXPECT_GT(card, 20u * 1000u);
  }
}

// The chain on the card scene (image.card_margin 1 and 1.5 mm, the room 200): 150 frames approaching the goal, each
// dot's centroid against the centre of its disc's image (closed form), with the binarised centroid (vpDot2's) and
// the gray-level one on the same frames (one sensor each, the same noise stream). Both track without loss. Noise-free,
// every gray-level centroid is within vpDot2's error: the bound to which
// NoiseFreeCentroidsAreTheClosedFormEllipseCentresToPixelQuantization holds vpDot2's quantization (0.4 px worst, 0.15
// px mean), and the worst binarised error of the same frames. Under noise of 10 gray levels (the card's threshold,
// 228, is 27 levels from the dots' 255 and 28 from the room's 200), the RMS within 5 % of the binarised one's.
// Printed: the errors, the re-detections, the fallbacks of step 5's guard (where the window reaches the room) and the
// largest excess of a gray-level centroid's error over the binarised one's in the same frame (measured: 0.116 px at 1
// mm and 0.097 px at 1.5 mm noise-free, 0.19 and 0.17 px under noise: centroids that the guard keeps and that the
// room pulls a little). With the centroid before issue 35 (commit e0ab4ed's tracker: no guard, the window a disc) it
// fails: gray-level mean 1.77 px and worst 2.98 px at 1 mm, 0.37 and 0.95 px at 1.5 mm, noise-free.
TEST(ImageSensor, TheCardSceneTracksWithoutLossAndTheGrayLevelCentroidStaysWithinVpDot2sError)
{
  const unsigned int frames = 150;
  const vpCameraParameters cam(800, 800, 320, 240);
  for (const double sigma : {0.0, 10.0})
    for (const double margin : {0.001, 0.0015}) {
      const hvs::Scenario sc[2] = {cardScenario(margin, sigma, false), cardScenario(margin, sigma, true)};
      const auto target = hvs::makeTarget(sc[0]);
      hvs::ImageDotSensor binarised(sc[0], *target, 3), gray(sc[1], *target, 3);
      hvs::ImageDotSensor *sensor[2] = {&binarised, &gray};
      double sum[2] = {0, 0}, ss[2] = {0, 0}, worst[2] = {0, 0}, excess = -1e9;
      for (unsigned int f = 0; f < frames; ++f) {
        const vpHomogeneousMatrix cMo = approach(f, frames);
        double e[2][3];
        for (int g = 0; g < 2; ++g) {
          hvs::Measurement m;
          const auto stop = sensor[g]->measure(cMo, m);
          ASSERT_FALSE(stop) << (g ? "gray-level" : "binarised") << ", margin " << margin << ", sigma " << sigma
                             << ", frame " << f << ": " << stop->reason;
          for (std::size_t i = 0; i < 3; ++i) {
            double u = 0, v = 0;
            vpMeterPixelConversion::convertPoint(cam, m.xy[i][0], m.xy[i][1], u, v);
            e[g][i] = vpImagePoint::distance(vpImagePoint(v, u), ellipseCentre(sc[g], i, cMo));
            sum[g] += e[g][i];
            ss[g] += e[g][i] * e[g][i];
            worst[g] = std::max(worst[g], e[g][i]);
          }
        }
        for (std::size_t i = 0; i < 3; ++i)
          excess = std::max(excess, e[1][i] - e[0][i]);
      }
      for (int g = 0; g < 2; ++g)
        std::cout << "card " << margin * 1e3 << " mm, noise " << sigma << ": " << (g ? "gray-level" : "binarised")
                  << " centroid - disc image centre: mean " << sum[g] / (3.0 * frames) << " px, RMS "
                  << std::sqrt(ss[g] / (3.0 * frames)) << " px, worst " << worst[g] << " px; "
                  << sensor[g]->recoveries() << " re-detections, " << sensor[g]->fallbacks() << " fallbacks\n";
      std::cout << "  gray-level error - binarised error, worst over the dots and frames: " << excess << " px\n";
      if (sigma == 0.0) {
        EXPECT_LT(worst[1], 0.4) << "margin " << margin;
        EXPECT_LT(sum[1] / (3.0 * frames), 0.15) << "margin " << margin;
        EXPECT_LE(worst[1], worst[0]) << "margin " << margin;
      } else {
        EXPECT_LE(std::sqrt(ss[1]), 1.05 * std::sqrt(ss[0])) << "margin " << margin;
      }
    }
}

// The card scene blurred (image.blur_sigma_px 1.5): in each noise window, away from the frame's border by the kernel's
// half width, the renderer's pixels are those of ViSP's vpImageFilter::gaussianBlur() of the whole unblurred frame,
// rounded, byte for byte (each window is blurred from a crop grown by that half width, where the room is not black);
// beyond the windows the frame is the unblurred one. 10 poses of the approach.
TEST(ImageSensor, TheCardSceneBlurredIsTheWholeFramesBlurInTheWindows)
{
  hvs::Scenario sharp = cardScenario(0.0015, 0.0, false), blurred = sharp;
  blurred.image.blur_sigma_px = 1.5;
  hvs::DotRenderer rs(sharp, 0), rb(blurred, 0);
  const unsigned int size = 2 * static_cast<unsigned int>(std::ceil(3.0 * 1.5)) + 1, half = size / 2;
  long compared = 0;
  for (unsigned int k = 0; k < 10; ++k) {
    const vpHomogeneousMatrix cMo = approach(10 * k, 100);
    vpImage<unsigned char> S, B;
    rs.render(cMo, k, S);
    rb.render(cMo, k, B);
    vpImage<double> whole;
    vpImageFilter::gaussianBlur(S, whole, size, 1.5);
    for (unsigned int i = 0; i < B.getHeight(); ++i)
      for (unsigned int j = 0; j < B.getWidth(); ++j) {
        bool inside = false;
        for (const vpRect &r : rb.windows())
          inside = inside || r.isInside(vpImagePoint(i, j));
        if (!inside) {
          ASSERT_EQ(B[i][j], S[i][j]) << "pose " << k << ", pixel (" << i << ", " << j << ") outside the windows";
        } else if (i >= half && j >= half && i + half < B.getHeight() && j + half < B.getWidth()) {
          ASSERT_EQ(B[i][j], std::clamp(std::lround(whole[i][j]), 0L, 255L))
              << "pose " << k << ", pixel (" << i << ", " << j << ")";
          ++compared;
        }
      }
  }
  EXPECT_GT(compared, 10L * 3 * 20 * 20);
}

// The light (image.light, issue 44) on the card scene, noise-free: every pixel of 5 frames (3 poses) is the frame
// rendered without it times g = G V F, rounded and clamped at 255, with G, V and F written again here from their
// closed forms (dot_renderer.h): the gain 0.6 to 1.4 along 30 deg, 30 % vignetting about the principal point, a
// flicker of 15 % at 10 Hz. The checks of G at the frame's corners: G is gain_min and gain_max at the two ends.
TEST(ImageSensor, TheLightIsTheClosedFormGainOnEveryPixel)
{
  hvs::Scenario plain = cardScenario(0.001, 0.0, false), lit = plain;
  lit.image.light.gain_min = 0.6;
  lit.image.light.gain_max = 1.4;
  lit.image.light.direction_deg = 30.0;
  lit.image.light.vignetting = 0.3;
  lit.image.light.flicker = 0.15;
  lit.image.light.flicker_hz = 10.0;
  ASSERT_TRUE(lit.image.hasLight());
  ASSERT_FALSE(plain.image.hasLight());
  hvs::DotRenderer a(plain, 0), b(lit, 0);
  const double W = 640, H = 480, t = vpMath::rad(30.0);
  const double extent = (W - 1) * std::cos(t) + (H - 1) * std::sin(t);
  const auto G = [&](double u, double v) {
    return 0.6 + 0.8 * (((u - (W - 1) / 2) * std::cos(t) + (v - (H - 1) / 2) * std::sin(t)) / extent + 0.5);
  };
  EXPECT_NEAR(G(0, 0), 0.6, 1e-12);
  EXPECT_NEAR(G(W - 1, H - 1), 1.4, 1e-12);
  // The farthest corner from the principal point (320, 240) is (0, 0) (or any: it is central): r_c^2 = 320^2 + 240^2.
  const auto V = [&](double u, double v) {
    return 1.0 - 0.3 * ((u - 320) * (u - 320) + (v - 240) * (v - 240)) / (320.0 * 320.0 + 240.0 * 240.0);
  };
  unsigned long saturated = 0, checked = 0;
  for (unsigned int k = 0; k < 5; ++k) {
    const vpHomogeneousMatrix cMo = approach(20 * (k % 3), 60);
    vpImage<unsigned char> I, J;
    a.render(cMo, k, I);
    b.render(cMo, k, J);
    const double F = 1.0 + 0.15 * std::sin(2.0 * M_PI * 10.0 * k * plain.servo.sampling_time);
    for (unsigned int i = 0; i < I.getHeight(); ++i)
      for (unsigned int j = 0; j < I.getWidth(); ++j) {
        const double g = I[i][j] * G(j, i) * V(j, i) * F;
        const long want = std::min(255L, std::lround(g));
        // The renderer's map is single precision: a product within 1e-4 of a half level may round either way.
        const bool tie = std::fabs(g - std::floor(g) - 0.5) < 1e-4;
        ASSERT_NEAR(J[i][j], want, tie ? 1 : 0) << "frame " << k << " pixel " << i << ", " << j;
        saturated += want == 255 && g > 255.0 ? 1 : 0;
        ++checked;
      }
  }
  std::cout << checked << " pixels checked, " << saturated << " saturated\n";
  EXPECT_GT(saturated, 0u); // the gain saturates somewhere: the clamp was tested
}

// A picture beyond the card (image.room_image: ViSP's Klimt.pgm, 0.5 m wide on the plane), noise-free, at 3 poses
// (frontal and tilted by up to 12 deg): every pixel whose ray meets the plane more than 1.5 px beyond the card's edge
// (as TheCardSceneIsTheRoomBeyondTheCardsEdgeAndBlackOnIt finds it) is the picture's bilinear sample at that plane
// point, written again here (the target's points span the plane's x and y axes, so its axes are the object frame's),
// and the card's pixels are as without the picture. A file that cannot be read is refused naming the key and file.
TEST(ImageSensor, ThePictureBeyondTheCardIsSampledWhereEachPixelSeesThePlane)
{
  const std::string file = HVS_VISP_IMAGES_DIR "/Klimt/Klimt.pgm";
  if (!std::ifstream(file).good())
    GTEST_SKIP() << "no " << file << " (visp-images-data)";
  vpImage<unsigned char> K;
  vpImageIo::read(K, file);
  hvs::Scenario plain = cardScenario(0.001, 0.0, false), painted = plain;
  painted.image.room_image = file;
  painted.image.room_image_width = 0.5;
  ASSERT_NO_THROW(hvs::validateScenario(painted));
  hvs::DotRenderer a(plain, 0), b(painted, 0);
  const vpCameraParameters cam(800, 800, 320, 240);
  const double texel = 0.5 / K.getWidth(), cx = 0.02, cy = 0.02; // the points' centroid: (0.06 / 3, 0.06 / 3)
  const double reach = plain.image.dot_radius + 0.001;
  unsigned long picture = 0, same = 0;
  for (unsigned int k = 0; k < 3; ++k) {
    const vpHomogeneousMatrix cMo =
        vpHomogeneousMatrix(0.01 * k, -0.005 * k, 0.5, vpMath::rad(6.0 * k), vpMath::rad(-4.0 * k), 0.1 * k);
    vpImage<unsigned char> I, J;
    a.render(cMo, k, I);
    b.render(cMo, k, J);
    const vpHomogeneousMatrix oMc = cMo.inverse();
    const double cosine = std::fabs(cMo[2][2]);
    for (unsigned int i = 0; i < J.getHeight(); ++i)
      for (unsigned int j = 0; j < J.getWidth(); ++j) {
        double x = 0, y = 0;
        vpPixelMeterConversion::convertPoint(cam, j, i, x, y);
        const double d[3] = {oMc[0][0] * x + oMc[0][1] * y + oMc[0][2], oMc[1][0] * x + oMc[1][1] * y + oMc[1][2],
                             oMc[2][0] * x + oMc[2][1] * y + oMc[2][2]};
        const double l = -oMc[2][3] / d[2];
        const double X = oMc[0][3] + l * d[0], Y = oMc[1][3] + l * d[1];
        const double Z = cMo[2][0] * X + cMo[2][1] * Y + cMo[2][3];
        const double beyond = (triangleDistance(plain, X, Y) - reach) * 800.0 / Z * cosine;
        if (beyond > 1.5) {
          const double tx = (X - cx) / texel + 0.5 * (K.getWidth() - 1.0),
                       ty = (Y - cy) / texel + 0.5 * (K.getHeight() - 1.0);
          if (!(tx >= 0 && ty >= 0 && tx < K.getWidth() - 1.0 && ty < K.getHeight() - 1.0))
            continue;
          const unsigned int x0 = static_cast<unsigned int>(tx), y0 = static_cast<unsigned int>(ty);
          const double fx = tx - x0, fy = ty - y0;
          const double want = (1 - fy) * ((1 - fx) * K[y0][x0] + fx * K[y0][x0 + 1]) +
                              fy * ((1 - fx) * K[y0 + 1][x0] + fx * K[y0 + 1][x0 + 1]);
          // The two computations of the plane point differ by rounding: a sample within 1e-6 of a half level may round
          // either way.
          ASSERT_NEAR(J[i][j], std::lround(want), std::fabs(want - std::floor(want) - 0.5) < 1e-6 ? 1 : 0)
              << "pose " << k << " pixel " << i << ", " << j;
          ++picture;
        } else if (beyond < -1.5) {
          ASSERT_EQ(J[i][j], I[i][j]) << "pose " << k << " pixel " << i << ", " << j;
          ++same;
        }
      }
  }
  std::cout << picture << " pixels of the picture checked, " << same << " card pixels as without it\n";
  EXPECT_GT(picture, 3u * 200000u);
  hvs::Scenario missing = painted;
  missing.image.room_image = "/no/such/picture.pgm";
  EXPECT_MESSAGE(hvs::validateScenario(missing), "image.room_image: cannot read '/no/such/picture.pgm'");
  hvs::Scenario no_card = painted;
  no_card.image.card_margin = 0.0;
  EXPECT_MESSAGE(hvs::validateScenario(no_card), "image.room_image: needs image.card_margin");
}
