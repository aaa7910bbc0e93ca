// "Never worse than vpDot2" (issue 35, item 3), linked with halleyvs::core alone: on ViSP's recorded dot sequences
// (Debian's visp-images-data, the folder HALLEYVS_VISP_IMAGES_DIR; skipped, saying so, when absent) at frame steps 1
// to 8, wherever plain vpDot2 (one vpDot2 per dot, initTracking(I, seed), then track()) keeps every dot,
// hvs::DotTracker keeps them too and each of its centroids is within 1 px of vpDot2's or nearer the sequence's
// independent reference (tests/sequence_check.h: the cube's dots followed by an instrument that the cube's model
// fits; mire-2: each dot on the line through the large disc and the opposite dot). One test per sequence and setting,
// so that each can be run alone; the premise (plain vpDot2 keeps every dot of mire-2 at every step) and the check's
// power (a shifted or lost dot fails it) are tested apart.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "sequence_check.h"

namespace {

hvs_seq::Sequence find(const std::string &prefix)
{
  for (const hvs_seq::Sequence &s : hvs_seq::sequences(HVS_VISP_IMAGES_DIR))
    if (s.name.rfind(prefix, 0) == 0)
      return s;
  throw std::runtime_error("no sequence " + prefix);
}

#define HVS_REQUIRE(seq)                                                                                               \
  if (!(seq).available())                                                                                              \
  GTEST_SKIP() << "the sequence is not at " << (seq).frame((seq).first)                                                \
               << " (install visp-images-data, or configure with -DHALLEYVS_VISP_IMAGES_DIR=<ViSP-images>)"

hvs::DotTrackerParams binarised()
{
  hvs::DotTrackerParams p;
  p.gray_level_centroid = false;
  return p;
}

// The check of `params` on seq at steps 1 to 8, each step's numbers printed.
void neverWorse(const hvs_seq::Sequence &seq, const hvs::DotTrackerParams &params, const std::string &setting)
{
  for (int step = 1; step <= 8; ++step) {
    const hvs_seq::Run r = hvs_seq::run(seq, step, {params});
    ASSERT_TRUE(r.reference_lost.empty()) << seq.name << ", step " << step << ": " << r.reference_lost;
    const hvs_seq::Verdict v = hvs_seq::check(seq, r, 0);
    std::cout << seq.name << ", step " << step << ", " << setting << ": vpDot2 keeps " << v.plain_kept << " of "
              << v.frames << " frames, DotTracker " << v.tracker_kept << "; to vpDot2 worst " << v.to_plain.worst
              << " RMS " << v.to_plain.rms << " px; to the reference vpDot2 " << v.plain_ref.worst << " / "
              << v.plain_ref.rms << ", DotTracker " << v.tracker_ref.worst << " / " << v.tracker_ref.rms << " px\n";
    EXPECT_EQ(v.violations, 0u) << seq.name << ", step " << step << ", " << setting << ": " << v.first_violation;
  }
}

} // namespace

TEST(SequenceCheck, CubeNeverWorseThanVpDot2)
{
  for (const std::string set : {"cube: 4 corner dots", "cube: the example's seeds", "cube: 12 dots"}) {
    const hvs_seq::Sequence seq = find(set);
    HVS_REQUIRE(seq);
    neverWorse(seq, {}, "defaults");
    neverWorse(seq, binarised(), "binarised");
  }
}

// Fails with the tracker of issue 31/29 (issue 35): its gray-level centroid of dot 2 drifts off the blob from frame
// ~200 (the bright wall in its window), and at step 7 its rigidity test refuses a dot.
TEST(SequenceCheck, Mire2DefaultsNeverWorseThanVpDot2)
{
  const hvs_seq::Sequence seq = find("mire-2");
  HVS_REQUIRE(seq);
  neverWorse(seq, {}, "defaults");
}

// Fails with the tracker of issue 31 (issue 35): at step 7 its rigidity test refuses a dot that vpDot2 tracks.
TEST(SequenceCheck, Mire2BinarisedNeverWorseThanVpDot2)
{
  const hvs_seq::Sequence seq = find("mire-2");
  HVS_REQUIRE(seq);
  neverWorse(seq, binarised(), "binarised");
}

// The premise: plain vpDot2 keeps every dot of mire-2 at every step (no loss, and every dot on every frame within
// kept_px, 10 px, of its reference: it is 2.6 px at worst).
TEST(SequenceCheck, PlainVpDot2KeepsEveryDotOfMire2)
{
  const hvs_seq::Sequence seq = find("mire-2");
  HVS_REQUIRE(seq);
  for (int step = 1; step <= 8; ++step) {
    const hvs_seq::Run r = hvs_seq::run(seq, step, {});
    ASSERT_TRUE(r.reference_lost.empty()) << "step " << step << ": " << r.reference_lost;
    EXPECT_TRUE(r.plain.lost.empty()) << "step " << step << ": " << r.plain.lost;
    EXPECT_EQ(hvs_seq::keptFrames(r.plain, seq.kept_px), r.frames.size()) << "step " << step;
  }
}

// The cube's reference: in every frame the instrument's 12 places fit the model (the pose that vpPose fits to them
// reprojects each within 0.5 px; a neighbour is 15 px away) and they never come within 10 px of each other.
TEST(SequenceCheck, CubeReferenceFitsTheModel)
{
  const hvs_seq::Sequence seq = find("cube: 12 dots");
  HVS_REQUIRE(seq);
  const hvs_seq::ComponentReference ref(seq.folder, seq.first, seq.last, hvs_seq::cubeDots(), {});
  ASSERT_EQ(ref.track().size(), 80u);
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.track().size(); ++k) {
    const std::vector<vpImagePoint> &p = ref.track()[k];
    const std::vector<vpImagePoint> q = hvs_seq::reprojected(p, hvs_seq::cubeModel(), hvs_seq::cubeCamera());
    for (std::size_t i = 0; i < p.size(); ++i) {
      worst = std::max(worst, vpImagePoint::distance(p[i], q[i]));
      EXPECT_LT(vpImagePoint::distance(p[i], q[i]), 0.5) << "frame " << k << ", dot " << i + 1;
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GT(vpImagePoint::distance(p[i], p[j]), 10.0) << "frame " << k << ", dots " << j + 1 << ", " << i + 1;
    }
  }
  std::cout << "the cube's reference: worst reprojection " << worst << " px over 80 frames\n";
}

// The check's power, on a real run (the cube's corners, step 1): a centroid moved 1.5 px from vpDot2's, away from the
// reference, on one frame, is caught; one moved 0.9 px is not (within 1 px of vpDot2's); a tracker lost before the end
// is caught.
TEST(SequenceCheck, TheCheckCatchesAShiftedOrLostDot)
{
  const hvs_seq::Sequence seq = find("cube: 4 corner dots");
  HVS_REQUIRE(seq);
  const hvs_seq::Run r = hvs_seq::run(seq, 1, {hvs::DotTrackerParams()});
  ASSERT_EQ(hvs_seq::check(seq, r, 0).violations, 0u);
  for (double shift : {0.9, 1.5}) {
    hvs_seq::Run bad = r;
    const vpImagePoint away = r.plain.cogs[40][2] - r.plain.ref[40][2];
    const double n = std::hypot(away.get_u(), away.get_v());
    ASSERT_GT(n, 0.0);
    bad.trackers[0].cogs[40][2] =
        r.plain.cogs[40][2] + vpImagePoint(shift * away.get_v() / n, shift * away.get_u() / n);
    const hvs_seq::Verdict v = hvs_seq::check(seq, bad, 0);
    EXPECT_EQ(v.violations, shift > 1.0 ? 1u : 0u) << shift << " px: " << v.first_violation;
  }
  hvs_seq::Run lost = r;
  lost.trackers[0].cogs.resize(60);
  lost.trackers[0].ref.resize(60);
  lost.trackers[0].lost = "dot 1 could not be found again";
  const hvs_seq::Verdict v = hvs_seq::check(seq, lost, 0);
  EXPECT_EQ(v.violations, 1u);
  EXPECT_NE(v.first_violation.find("frame 60: DotTracker lost a dot (dot 1 could not"), std::string::npos)
      << v.first_violation;
}
