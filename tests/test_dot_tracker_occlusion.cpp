// hvs::DotTracker with partial frames (dot_tracker.h, getVisible(), lost_frames; issue 37) on ViSP's recorded `cube`
// sequence (Debian's visp-images-data; skipped, saying so, when it is absent): the 4 corner dots of the cube's face,
// 15 px from the ring's other dots, while the cube moves (frames 16 to 70). Something passes in front of the target:
// a black disc of radius 8 px is painted over a dot's true place (it covers the dot and none of its neighbours).
// The references, independent of the occlusion: the same tracker on the unpainted frames (itself proven against
// ViSP's pose within 0.3 px in test_dot_tracker) and the hand-checked centroids of the last frames (at rest).
// Proven: a hidden dot is reported not visible exactly on its painted frames, its prediction follows the target, it
// is found again on its own dot (not on a neighbour 15 px away, nor on a bright decoy), every dot hidden at once is
// found again together, and a dot hidden past lost_frames throws with the frames it was hidden.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/io/vpImageIo.h>

#include <halleyvs/dot_tracker.h>
#include <halleyvs/exception.h>

#include "cube_frames.h"
#include "exception_message.h"

namespace {

using hvs_test::cubeFrame;

// The 4 corner dots, clockwise from the top left (as test_dot_tracker.cpp seeds them), and their hand-checked
// centroids from frame 70 on (at rest).
const std::vector<vpImagePoint> kSeeds = {vpImagePoint(87, 193), vpImagePoint(83, 240), vpImagePoint(128, 243),
                                          vpImagePoint(132, 196)};
const std::vector<vpImagePoint> kAtRest = {vpImagePoint(80.8, 134.6), vpImagePoint(79.0, 195.8),
                                           vpImagePoint(129.9, 212.2), vpImagePoint(133.7, 148.1)};

void paintDisc(vpImage<unsigned char> &I, const vpImagePoint &c, double radius, unsigned char gray)
{
  for (int v = static_cast<int>(c.get_v() - radius) - 1; v <= static_cast<int>(c.get_v() + radius) + 1; ++v)
    for (int u = static_cast<int>(c.get_u() - radius) - 1; u <= static_cast<int>(c.get_u() + radius) + 1; ++u)
      if (u >= 0 && v >= 0 && u < static_cast<int>(I.getWidth()) && v < static_cast<int>(I.getHeight()) &&
          std::hypot(u - c.get_u(), v - c.get_v()) <= radius)
        I[static_cast<unsigned int>(v)][static_cast<unsigned int>(u)] = gray;
}

// The reference: the tracker on the unpainted frames 0..79, each frame's centroids.
const std::vector<std::vector<vpImagePoint>> &reference()
{
  static std::vector<std::vector<vpImagePoint>> ref;
  if (ref.empty()) {
    vpImage<unsigned char> I;
    vpImageIo::read(I, cubeFrame(0));
    hvs::DotTracker t;
    t.initTracking(I, kSeeds);
    ref.push_back(t.getCogs());
    for (int k = 1; k < 80; ++k) {
      vpImageIo::read(I, cubeFrame(k));
      ref.push_back(t.track(I));
    }
  }
  return ref;
}

// Tracks frames 0..79 with paint(k, I) applied to each frame; calls check(k, tracker, cogs) after each.
void run(const hvs::DotTrackerParams &params, const std::function<void(int, vpImage<unsigned char> &)> &paint,
         const std::function<void(int, const hvs::DotTracker &, const std::vector<vpImagePoint> &)> &check)
{
  vpImage<unsigned char> I;
  vpImageIo::read(I, cubeFrame(0));
  hvs::DotTracker t(params);
  t.initTracking(I, kSeeds);
  for (int k = 1; k < 80; ++k) {
    vpImageIo::read(I, cubeFrame(k));
    paint(k, I);
    check(k, t, t.track(I));
  }
}

} // namespace

TEST(DotTrackerOcclusion, ADotHiddenOnTheWayIsPredictedAndFoundAgainOnItsOwnDot)
{
  HVS_REQUIRE_CUBE();
  const auto &ref = reference();
  const int from = 25, to = 39; // 15 frames while the cube moves
  double worst_hidden = 0.0, worst_after = 0.0;
  run(
      {},
      [&](int k, vpImage<unsigned char> &I) {
        if (k >= from && k <= to)
          paintDisc(I, ref[static_cast<std::size_t>(k)][1], 8.0, 0);
      },
      [&](int k, const hvs::DotTracker &t, const std::vector<vpImagePoint> &c) {
        const bool hidden = k >= from && k <= to;
        ASSERT_EQ(t.getVisible()[1], !hidden)
            << "frame " << k << " at " << c[1].get_u() << ", " << c[1].get_v()
            << " (the unpainted track: " << ref[static_cast<std::size_t>(k)][1].get_u() << ", "
            << ref[static_cast<std::size_t>(k)][1].get_v() << ")";
        EXPECT_EQ(t.getStatus()[1].hidden_frames, hidden ? static_cast<unsigned int>(k - from + 1) : 0u);
        for (std::size_t i : {0u, 2u, 3u})
          EXPECT_TRUE(t.getVisible()[i]) << "dot " << i + 1 << " at frame " << k;
        const double e = vpImagePoint::distance(c[1], ref[static_cast<std::size_t>(k)][1]);
        if (hidden) {
          worst_hidden = std::max(worst_hidden, e);
        } else if (k > to) {
          worst_after = std::max(worst_after, e);
        }
      });
  std::cout << "dot 2 hidden for " << to - from + 1 << " frames: its prediction at most " << worst_hidden
            << " px from the unpainted track; found again, at most " << worst_after << " px" << std::endl;
  EXPECT_LT(worst_hidden, 3.0); // the ring's neighbours are 15 px away
  EXPECT_LT(worst_after, 0.1);
}

TEST(DotTrackerOcclusion, EveryDotHiddenAtOnceIsFoundAgainTogether)
{
  HVS_REQUIRE_CUBE();
  const auto &ref = reference();
  const int from = 30, to = 37; // 8 frames
  double worst_hidden = 0.0;
  std::vector<vpImagePoint> last;
  run(
      {},
      [&](int k, vpImage<unsigned char> &I) {
        if (k >= from && k <= to) { // a hand over the whole face: its 12 dots
          vpImagePoint centre(0.0, 0.0);
          for (const vpImagePoint &p : ref[static_cast<std::size_t>(k)])
            centre += p * 0.25;
          paintDisc(I, centre, 45.0, 0);
        }
      },
      [&](int k, const hvs::DotTracker &t, const std::vector<vpImagePoint> &c) {
        const bool hidden = k >= from && k <= to;
        for (std::size_t i = 0; i < 4; ++i) {
          ASSERT_EQ(t.getVisible()[i], !hidden)
              << "dot " << i + 1 << " at frame " << k << ": " << c[i].get_u() << ", " << c[i].get_v()
              << " (the unpainted track: " << ref[static_cast<std::size_t>(k)][i].get_u() << ", "
              << ref[static_cast<std::size_t>(k)][i].get_v() << ")";
          if (hidden) {
            worst_hidden = std::max(worst_hidden, vpImagePoint::distance(c[i], ref[static_cast<std::size_t>(k)][i]));
          } else if (k > to) {
            EXPECT_LT(vpImagePoint::distance(c[i], ref[static_cast<std::size_t>(k)][i]), 0.1)
                << "dot " << i + 1 << " at frame " << k;
          }
        }
        last = c;
      });
  std::cout << "every dot hidden for " << to - from + 1 << " frames: predictions by their own motion at most "
            << worst_hidden << " px from the unpainted track; all found again at frame " << to + 1 << std::endl;
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT(vpImagePoint::distance(last[i], kAtRest[i]), 0.5) << "dot " << i + 1;
}

TEST(DotTrackerOcclusion, AHiddenDotIsNotTakenForADecoyBesideIt)
{
  HVS_REQUIRE_CUBE();
  const auto &ref = reference();
  // Dot 3 hidden on frames 20..44; from frame 30 a white decoy of the dot's size 9 px beside its true place (towards
  // the face's outside: no ring dot there), and it stays after the dot comes back.
  const int from = 20, to = 44, decoy = 30;
  double worst_after = 0.0;
  run(
      {},
      [&](int k, vpImage<unsigned char> &I) {
        const vpImagePoint p = ref[static_cast<std::size_t>(k)][2];
        if (k >= from && k <= to)
          paintDisc(I, p, 8.0, 0);
        if (k >= decoy)
          paintDisc(I, vpImagePoint(p.get_v() + 9.0, p.get_u() + 3.0), 3.0, 255);
      },
      [&](int k, const hvs::DotTracker &t, const std::vector<vpImagePoint> &c) {
        const bool hidden = k >= from && k <= to;
        ASSERT_EQ(t.getVisible()[2], !hidden) << "frame " << k << ": " << c[2].get_u() << ", " << c[2].get_v();
        if (k > to)
          worst_after = std::max(worst_after, vpImagePoint::distance(c[2], ref[static_cast<std::size_t>(k)][2]));
      });
  std::cout << "dot 3 found again beside a decoy 9.5 px away: at most " << worst_after << " px from its own dot"
            << std::endl;
  EXPECT_LT(worst_after, 1.0);
}

TEST(DotTrackerOcclusion, ADotHiddenPastLostFramesThrowsNamingIt)
{
  HVS_REQUIRE_CUBE();
  const auto &ref = reference();
  hvs::DotTrackerParams p;
  p.lost_frames = 10;
  int thrown_at = -1;
  std::string message;
  try {
    run(
        p,
        [&](int k, vpImage<unsigned char> &I) {
          if (k >= 20)
            paintDisc(I, ref[static_cast<std::size_t>(k)][3], 8.0, 0);
        },
        [&](int k, const hvs::DotTracker &, const std::vector<vpImagePoint> &) { thrown_at = k + 1; });
  } catch (const hvs::Exception &e) {
    message = e.getStringMessage();
  }
  EXPECT_EQ(thrown_at, 30); // frames 20..29 hidden and returned; the 11th, frame 30, throws
  EXPECT_NE(message.find("lost (more than lost_frames 10 frames hidden in a row): dot 4 hidden for 11 frames"),
            std::string::npos)
      << message;
}
