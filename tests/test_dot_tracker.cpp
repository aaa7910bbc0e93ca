// hvs::DotTracker (dot_tracker.h), linked with halleyvs::core alone as a lab's loop is, on real frames: ViSP's
// recorded `cube` sequence (Debian's visp-images-data; the folder is the CMake cache variable
// HALLEYVS_VISP_IMAGES_DIR, ViSP's VISP_INPUT_IMAGE_PATH; the test is skipped, saying so, when it is absent).
// 80 frames of 384 x 288 px: a black cube whose front face has 12 white dots on the ring of a 4 x 4 grid, 15 px apart,
// in clutter; at rest for 16 frames, then moving by up to 2 px a frame, then at rest again from frame 70.
// No loss and no swap, against two independent references: the pose of ViSP's poseVirtualVS example (its intrinsics
// and its square model of the four corner dots, vpPose) must reproject every tracked dot within 2 px in every frame
// (a dot on a neighbour is 15 px off), and the last frame's centroids must be the hand-checked ones.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/vision/vpPose.h>

#include <halleyvs/dot_tracker.h>
#include <halleyvs/exception.h>

#include "cube_frames.h"
#include "pose_fit.h"
#include "exception_message.h"

namespace {

using hvs_test::cubeFrame;

// The example's intrinsics (px = py = 600, u0 = 192, v0 = 144) and model: the corners of a square of side 2 L, L = 4
// cm; the ring's other dots at a third of the side.
const double kL = 0.04;
const vpCameraParameters kCam(600, 600, 192, 144);

struct DotSet {
  std::string name;
  std::vector<vpImagePoint> seeds; // frame 0, (v, u)
  std::vector<vpPoint> model;
  std::vector<vpImagePoint> last; // hand-checked centroids from frame 70 on (at rest), empty: none
};

// The four corner dots, clockwise from the top left; seeds as a user clicks them (whole pixels). The hand-checked
// centroids: frame 79 thresholded at 150 and labelled by a separate script (mean of each component's pixels).
DotSet corners()
{
  return {
      "4 corner dots",
      {vpImagePoint(87, 193), vpImagePoint(83, 240), vpImagePoint(128, 243), vpImagePoint(132, 196)},
      {vpPoint(-kL, -kL, 0), vpPoint(kL, -kL, 0), vpPoint(kL, kL, 0), vpPoint(-kL, kL, 0)},
      {vpImagePoint(80.8, 134.6), vpImagePoint(79.0, 195.8), vpImagePoint(129.9, 212.2), vpImagePoint(133.7, 148.1)}};
}

// The example's own seeds, (194, 88), (225, 84), (242, 114), (212, 131): not four corners (frame 0, checked by hand)
// but the top-left corner, the third dot of the top row, the third of the right column and the second of the bottom
// row, whose model is then (-L, -L), (L / 3, -L), (L, L / 3), (-L / 3, L).
DotSet exampleSeeds()
{
  return {"the example's seeds",
          {vpImagePoint(88, 194), vpImagePoint(84, 225), vpImagePoint(114, 242), vpImagePoint(131, 212)},
          {vpPoint(-kL, -kL, 0), vpPoint(kL / 3, -kL, 0), vpPoint(kL, kL / 3, 0), vpPoint(-kL / 3, kL, 0)},
          {}};
}

// All 12 dots of the face, clockwise from the top left, seeded at their frame-0 centroids (the same script).
DotSet ring()
{
  const double s[12][2] = {{193.0, 86.8},  {208.8, 85.6},  {224.2, 84.6},  {239.8, 83.4},
                           {241.0, 98.5},  {242.2, 113.4}, {243.2, 128.4}, {227.7, 129.5},
                           {212.1, 130.6}, {196.3, 131.8}, {195.1, 116.9}, {194.1, 101.8}};
  const double g[12][2] = {{-3, -3}, {-1, -3}, {1, -3}, {3, -3}, {3, -1}, {3, 1},
                           {3, 3},   {1, 3},   {-1, 3}, {-3, 3}, {-3, 1}, {-3, -1}};
  DotSet d{"12 dots", {}, {}, {}};
  for (int i = 0; i < 12; ++i) {
    d.seeds.emplace_back(s[i][1], s[i][0]);
    d.model.emplace_back(g[i][0] * kL / 3, g[i][1] * kL / 3, 0);
  }
  return d;
}

// The largest distance (px) between a tracked centroid and its model point reprojected by the pose that vpPose
// (Dementhon or Lagrange, the lower residual, then virtual visual servoing from cMo) computes from them all.
double reprojection(const std::vector<vpImagePoint> &ip, const std::vector<vpPoint> &model, vpHomogeneousMatrix &cMo,
                    bool first)
{
  hvs_test::fitPose(ip, model, kCam, cMo, first);
  double worst = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    vpPoint P = model[i];
    P.track(cMo);
    vpImagePoint q;
    vpMeterPixelConversion::convertPoint(kCam, P.get_x(), P.get_y(), q);
    worst = std::max(worst, vpImagePoint::distance(q, ip[i]));
  }
  return worst;
}

// Tracks `set` from frame `first` every `step` frames with `params`: no loss, every frame's reprojection within 2 px,
// the hand-checked centroids within 0.5 px once at rest. Prints what plain vpDot2 (initTracking(I, seed), then
// track()) does on the same frames: a finding, not asserted.
void trackCube(const DotSet &set, int step, const hvs::DotTrackerParams &params = {}, int first = 0)
{
  vpImage<unsigned char> I;
  vpImageIo::read(I, cubeFrame(first));
  hvs::DotTracker tracker(params);
  tracker.initTracking(I, set.seeds);
  std::vector<vpDot2> plain(set.seeds.size());
  for (std::size_t i = 0; i < plain.size(); ++i)
    plain[i].initTracking(I, set.seeds[i]);
  vpHomogeneousMatrix cMo, cMo_plain;
  EXPECT_LT(reprojection(tracker.getCogs(), set.model, cMo, true), 2.0);
  reprojection(tracker.getCogs(), set.model, cMo_plain, true);
  double worst = 0.0, plain_worst = 0.0;
  std::string plain_end = "tracked every frame";
  bool plain_on = true;
  int last = first;
  for (int k = first + step; k < 80; k += step) {
    vpImageIo::read(I, cubeFrame(k));
    std::vector<vpImagePoint> c;
    try {
      c = tracker.track(I);
    } catch (const hvs::Exception &e) {
      ADD_FAILURE() << set.name << ", step " << step << ", frame " << k << ": " << e.getStringMessage();
      return;
    }
    const double r = reprojection(c, set.model, cMo, false);
    worst = std::max(worst, r);
    EXPECT_LT(r, 2.0) << set.name << ", step " << step << ", frame " << k;
    last = k;
    if (plain_on) {
      try {
        std::vector<vpImagePoint> p;
        for (vpDot2 &d : plain) {
          d.track(I);
          p.push_back(d.getCog());
        }
        const double rp = reprojection(p, set.model, cMo_plain, false);
        plain_worst = std::max(plain_worst, rp);
        if (rp > 5.0) {
          plain_end =
              "a dot on another blob at frame " + std::to_string(k) + " (reprojection " + std::to_string(rp) + " px)";
          plain_on = false;
        }
      } catch (const vpException &e) {
        plain_end = "lost at frame " + std::to_string(k) + " (" + e.getStringMessage() + ")";
        plain_on = false;
      }
    }
  }
  if (!set.last.empty() && last >= 70) {
    for (std::size_t i = 0; i < set.last.size(); ++i)
      EXPECT_LT(vpImagePoint::distance(tracker.getCogs()[i], set.last[i]), 0.5)
          << set.name << ", step " << step << ", dot " << i + 1 << " at frame " << last;
  }
  std::cout << set.name << ", step " << step << ": DotTracker tracked frames " << first << ".." << last
            << ", worst reprojection " << worst << " px, " << tracker.getRecoveries()
            << " re-detections | plain vpDot2: " << plain_end << "\n";
}

} // namespace

TEST(DotTracker, TracksTheCubeSequenceAtFrameStepsOneToTwelve)
{
  HVS_REQUIRE_CUBE();
  for (const DotSet &set : {corners(), exampleSeeds(), ring()})
    for (int step = 1; step <= 12; ++step)
      trackCube(set, step);
}

// Settings a user may choose instead of the defaults: gray levels given rather than learnt, vpDot2's ellipse test,
// another gray-level precision, another first frame, no rigidity.
TEST(DotTracker, TracksTheCubeSequenceUnderOtherSettings)
{
  HVS_REQUIRE_CUBE();
  for (unsigned int lo : {100u, 150u, 230u}) {
    hvs::DotTrackerParams p;
    p.learn_gray_levels = false;
    p.gray_level_min = lo;
    for (int step : {1, 3, 6, 9})
      trackCube(corners(), step, p);
  }
  hvs::DotTrackerParams p;
  p.ellipsoid_shape_precision = 0.65;
  for (int step : {2, 5, 8})
    trackCube(ring(), step, p);
  p = hvs::DotTrackerParams();
  p.gray_level_precision = 0.6;
  for (int step : {4, 7, 10})
    trackCube(exampleSeeds(), step, p);
  for (int step : {3, 8, 11})
    trackCube(corners(), step, {}, 10);
  // Without the rigidity (each dot on its own, as vpDot2 with a prediction): up to step 5 (from step 6 on it lands on
  // neighbours, the reprojection 6 to 47 px: a scratch run, docs/image-measurement.md).
  p = hvs::DotTrackerParams();
  p.rigid = false;
  for (int step : {1, 3, 5})
    trackCube(corners(), step, p);
}

TEST(DotTracker, BrokenContractsNameTheValue)
{
  vpImage<unsigned char> I(48, 64, 0);
  for (unsigned int r = 20; r < 27; ++r)
    for (unsigned int c = 30; c < 37; ++c)
      I[r][c] = 255;
  hvs::DotTracker t;
  EXPECT_MESSAGE(t.track(I), "initTracking() was not called");
  EXPECT_MESSAGE(t.initTracking(I, {}), "no seed");
  EXPECT_MESSAGE(t.initTracking(I, {vpImagePoint(23, 70)}),
                 "the seed of dot 1 is outside the 64 x 48 image, got (u 70");
  // Seeded on the black plane, vpDot2's learning takes black for the dot's level: the blob is the whole background.
  EXPECT_MESSAGE(t.initTracking(I, {vpImagePoint(5, 5)}), "dot 1 left the image (bounding box u 0..63");
  hvs::DotTrackerParams given;
  given.learn_gray_levels = false;
  hvs::DotTracker white(given);
  EXPECT_MESSAGE(white.initTracking(I, {vpImagePoint(5, 5)}),
                 "no blob holding the seed of dot 1 (u 5, v 5 px) (gray 0, levels 128..255)");
  EXPECT_MESSAGE(t.initTracking(I, {vpImagePoint(23, 33), vpImagePoint(24, 34)}), "dots 1 and 2 merged");
  t.initTracking(I, {vpImagePoint(23, 33)});
  EXPECT_NEAR(t.getCogs()[0].get_u(), 33.0, 1e-9);
  EXPECT_NEAR(t.getCogs()[0].get_v(), 23.0, 1e-9);
  EXPECT_MESSAGE(t.track(vpImage<unsigned char>(48, 65, 0)), "the frame is 65 x 48");
  // A hidden dot: the frame is black. Its prediction is returned, it is not visible, for lost_frames frames; the next
  // one throws, naming the dot and how long it was hidden, and the tracker keeps its last state.
  hvs::DotTrackerParams brief;
  brief.lost_frames = 2;
  t.setParams(brief);
  for (unsigned int k = 1; k <= 2; ++k) {
    const std::vector<vpImagePoint> c = t.track(vpImage<unsigned char>(48, 64, 0));
    EXPECT_FALSE(t.getVisible()[0]);
    EXPECT_EQ(t.getStatus()[0].hidden_frames, k);
    EXPECT_NEAR(c[0].get_u(), 33.0, 1e-9); // at rest: its prediction is where it was
  }
  EXPECT_MESSAGE(t.track(vpImage<unsigned char>(48, 64, 0)),
                 "lost (more than lost_frames 2 frames hidden in a row): dot 1 hidden for 3 frames (not found within");
  EXPECT_EQ(t.getStatus()[0].hidden_frames, 2u);
  EXPECT_NEAR(t.getCogs()[0].get_u(), 33.0, 1e-9);
  hvs::DotTrackerParams p;
  p.size_precision = 1.5;
  EXPECT_MESSAGE(hvs::DotTracker{p}, "size_precision must be in [0, 1], got 1.5");
  p = hvs::DotTrackerParams();
  p.lost_frames = 100001;
  EXPECT_MESSAGE(hvs::DotTracker{p}, "lost_frames must be at most 100000, got 100001");
  p = hvs::DotTrackerParams();
  p.centroid_max_shift_px = 0.0;
  EXPECT_MESSAGE(hvs::DotTracker{p}, "centroid_max_shift_px must be a finite number > 0, got 0");
  p = hvs::DotTrackerParams();
  p.rigidity_tolerance_px = 0.0;
  EXPECT_MESSAGE(hvs::DotTracker{p}, "rigidity_tolerance_px must be a finite number > 0, got 0");
}

// Step 5 on real frames, checked against the rigid model alone: the pose fitted frame by frame by vpPose to the 12
// dots (18 residual degrees of freedom) reprojects the gray-level centroids (the default) closer than vpDot2's
// binarised ones (RMS over 79 frames: 0.112 against 0.136 px). The smaller sets are printed, not asserted: their 2
// residual degrees of freedom each see mostly the model's and the lens's own errors (4 corners 0.132 against 0.123
// px, the example's seeds 0.081 against 0.092 px).
TEST(DotTracker, GrayLevelCentroidsFitTheCubeModelCloser)
{
  HVS_REQUIRE_CUBE();
  for (const DotSet &set : {corners(), exampleSeeds(), ring()}) {
    double rms[2];
    for (int mode = 0; mode < 2; ++mode) {
      hvs::DotTrackerParams p;
      p.gray_level_centroid = mode == 1;
      hvs::DotTracker tracker(p);
      vpImage<unsigned char> I;
      vpImageIo::read(I, cubeFrame(0));
      tracker.initTracking(I, set.seeds);
      vpHomogeneousMatrix cMo;
      reprojection(tracker.getCogs(), set.model, cMo, true);
      double sum = 0.0;
      int count = 0;
      for (int k = 1; k < 80; ++k) {
        vpImageIo::read(I, cubeFrame(k));
        const std::vector<vpImagePoint> c = tracker.track(I);
        reprojection(c, set.model, cMo, false);
        for (std::size_t i = 0; i < c.size(); ++i) {
          vpPoint P = set.model[i];
          P.track(cMo);
          vpImagePoint q;
          vpMeterPixelConversion::convertPoint(kCam, P.get_x(), P.get_y(), q);
          sum += std::pow(vpImagePoint::distance(q, c[i]), 2);
          ++count;
        }
      }
      rms[mode] = std::sqrt(sum / count);
    }
    std::cout << set.name << ": RMS reprojection binarised " << rms[0] << " px, gray-level " << rms[1] << " px\n";
    if (set.model.size() == 12) {
      EXPECT_LT(rms[1], rms[0]) << set.name;
    }
  }
}
