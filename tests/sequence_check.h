// "Never worse than vpDot2" (issue 35, item 3): plain vpDot2 and hvs::DotTracker over ViSP's recorded dot sequences
// (Debian's visp-images-data) at a frame step, against an independent geometric reference per sequence. Shared by
// tests/test_sequence_check.cpp (the check, as ctests) and apps/studies/sequence_study.cpp (the table and the
// picture of docs/image-measurement.md); it needs halleyvs::core alone.
//
// The sequences that fit (the other folders of visp-images-data hold no dot sequence: `ellipse-1`'s one large ellipse
// is cut by the image border in all 50 frames, so it is no dot and DotTracker refuses it by contract; `line` shows
// edges; `circle`, `ellipse`, `mire` are single images):
//   - `cube` (frames 0..79, 384 x 288): the dot sets of tests/test_dot_tracker.cpp (the four corner dots, the example's
//     seeds, the ring of 12). The reference is an instrument that is neither vpDot2 nor the tracker: every one of the
//     12 dots followed on every frame as the connected component of the pixels >= 150 nearest its last place
//     (ComponentReference), whose places the model fits (test SequenceCheck.CubeReferenceFitsTheModel: vpPose, the
//     intrinsics and square model of ViSP's poseVirtualVS example). A pose fitted to a tracker's own 4 dots cannot be
//     the reference: where plain vpDot2's dots landed on neighbours (11 to 33 px from DotTracker's, steps 4 to 8) it
//     left 1.8 to 4.5 px of residual (a development run);
//   - `mire-2` (frames 1..501, 384 x 288): the four small white dots of a hand-held card, clockwise from the top left,
//     round a large white disc. The reference is the card's own geometry: the disc's centre is where the dots'
//     diagonals meet (measured on near-frontal frame 400 by a separate script: 0.5 px apart), so each dot lies on the
//     line through the disc and the opposite dot (DiagonalReference: across the diagonal only; five such points carry
//     no other projective constraint). Plain vpDot2's dots are 1.4 px RMS (2.6 px at worst) from it over the 501
//     frames: the disc's centroid is not its centre's image under perspective and motion blur, an error common to
//     both trackers, whose dots share the disc. The dots' thresholded components cannot serve as on the cube: from
//     frame 202 the top-right dot's component at any threshold of 150 to 235 joins the bright wall above the card.
//
// The check (check()), on every frame where plain vpDot2 keeps every dot (no exception, each dot within kept_px
// of its reference, from the first frame on): DotTracker has tracked the frame, and each of its centroids is within
// 1 px of plain vpDot2's, or nearer its reference than vpDot2's is to its own.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/vision/vpPose.h>

#include <halleyvs/dot_tracker.h>
#include <halleyvs/exception.h>

#include "pose_fit.h"

namespace hvs_seq {

/// The file of frame k in folder: image.%04d.pgm, as ViSP's sequences.
inline std::string frameFile(const std::string &folder, int k)
{
  std::ostringstream s;
  s << folder << "/image." << std::setw(4) << std::setfill('0') << k << ".pgm";
  return s.str();
}

/// An independent reference: where each dot should be in frame k, given a tracker's centroids there.
class Reference
{
public:
  virtual ~Reference() = default;
  /// The first frame, k its number (an instrument starts on it). Throws vpException when it cannot.
  virtual void start(const vpImage<unsigned char> &I, int k) = 0;
  /// Each further frame tracked. Throws vpException when the instrument is lost.
  virtual void next(const vpImage<unsigned char> &I, int k) = 0;
  /// Each dot's reference place (px) for the centroids cogs of one tracker in the current frame.
  virtual std::vector<vpImagePoint> places(const std::vector<vpImagePoint> &cogs) const = 0;
};

/// One dot sequence and one set of its dots.
struct Sequence {
  std::string name;                                      ///< "cube: 4 corner dots", ...
  std::string folder;                                    ///< the frames' folder (frameFile())
  int first = 0, last = 0;                               ///< first and last frame numbers
  std::vector<vpImagePoint> seeds;                       ///< in frame `first`, (v, u), whole pixels as a user clicks
  double kept_px = 5.0;                                  ///< a dot farther from its reference is on another blob (px)
  std::function<std::unique_ptr<Reference>()> reference; ///< a fresh reference for one run
  /// The file of frame k.
  std::string frame(int k) const { return frameFile(folder, k); }
  /// Whether the sequence is installed.
  bool available() const { return std::ifstream(frame(first)).good(); }
};

/// The cube's reference: each dot followed on every frame (step 1) by a separate instrument, neither vpDot2 nor the
/// tracker: the 8-connected component of the pixels >= threshold that holds the pixel >= threshold nearest the dot's
/// place in the frame before (within 5 px; the dots move 2 px a frame at most), its centroid the mean of its pixels
/// (as the hand-checked centroids of test_dot_tracker.cpp). tests/test_sequence_check.cpp checks its places against
/// the cube's model (vpPose). Lost (vpException) when no pixel is near or a component exceeds max_pixels.
class ComponentReference : public Reference
{
public:
  /// places: every dot's centroid in frame first; set: the indices of the dots of the sequence's set among them.
  ComponentReference(const std::string &folder, int first, int last, const std::vector<vpImagePoint> &places,
                     std::vector<std::size_t> set, unsigned char threshold = 150, std::size_t max_pixels = 200)
      : first_(first), set_(std::move(set))
  {
    std::vector<vpImagePoint> at = places;
    vpImage<unsigned char> I;
    for (int k = first; k <= last; ++k) {
      vpImageIo::read(I, frameFile(folder, k));
      for (vpImagePoint &p : at)
        p = component(I, p, threshold, max_pixels, k);
      track_.push_back(at);
    }
  }
  void start(const vpImage<unsigned char> &, int k) override { k_ = k - first_; }
  void next(const vpImage<unsigned char> &, int k) override { k_ = k - first_; }
  std::vector<vpImagePoint> places(const std::vector<vpImagePoint> &) const override
  {
    std::vector<vpImagePoint> out;
    for (std::size_t i : set_)
      out.push_back(track_.at(static_cast<std::size_t>(k_))[i]);
    return out;
  }
  /// Every dot's place in every frame, from the first.
  const std::vector<std::vector<vpImagePoint>> &track() const { return track_; }

  /// The centroid of the component near `near` (see the class comment).
  static vpImagePoint component(const vpImage<unsigned char> &I, const vpImagePoint &near, unsigned char threshold,
                                std::size_t max_pixels, int k)
  {
    const int w = static_cast<int>(I.getWidth()), h = static_cast<int>(I.getHeight());
    int seed_u = -1, seed_v = -1;
    double best = 5.0;
    for (int v = std::max(0, static_cast<int>(near.get_v()) - 6);
         v <= std::min(h - 1, static_cast<int>(near.get_v()) + 6); ++v)
      for (int u = std::max(0, static_cast<int>(near.get_u()) - 6);
           u <= std::min(w - 1, static_cast<int>(near.get_u()) + 6); ++u) {
        const double d = std::hypot(u - near.get_u(), v - near.get_v());
        if (I[v][u] >= threshold && d <= best) {
          best = d;
          seed_u = u;
          seed_v = v;
        }
      }
    if (seed_u < 0)
      throw vpException(vpException::fatalError, "the reference lost a dot at frame %d", k);
    std::vector<std::pair<int, int>> todo = {{seed_u, seed_v}};
    std::vector<bool> seen(static_cast<std::size_t>(w * h), false);
    seen[static_cast<std::size_t>(seed_v * w + seed_u)] = true;
    double su = 0, sv = 0;
    std::size_t n = 0;
    while (!todo.empty()) {
      const auto [u, v] = todo.back();
      todo.pop_back();
      su += u;
      sv += v;
      if (++n > max_pixels)
        throw vpException(vpException::fatalError, "the reference's component at frame %d exceeds %d px", k,
                          static_cast<int>(max_pixels));
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h || seen[static_cast<std::size_t>(vv * w + uu)] ||
              I[vv][uu] < threshold)
            continue;
          seen[static_cast<std::size_t>(vv * w + uu)] = true;
          todo.emplace_back(uu, vv);
        }
    }
    return vpImagePoint(sv / static_cast<double>(n), su / static_cast<double>(n));
  }

private:
  int first_ = 0, k_ = 0;
  std::vector<std::size_t> set_;
  std::vector<std::vector<vpImagePoint>> track_;
};

/// The model reprojected by the pose that vpPose (Dementhon or Lagrange, the lower residual, then virtual visual
/// servoing) fits to the image points ip (px): the check of the cube's instrument.
inline std::vector<vpImagePoint> reprojected(const std::vector<vpImagePoint> &ip, const std::vector<vpPoint> &model,
                                             const vpCameraParameters &cam)
{
  vpHomogeneousMatrix cMo;
  hvs_test::fitPose(ip, model, cam, cMo, true);
  std::vector<vpImagePoint> out;
  for (vpPoint P : model) {
    P.track(cMo);
    vpImagePoint q;
    vpMeterPixelConversion::convertPoint(cam, P.get_x(), P.get_y(), q);
    out.push_back(q);
  }
  return out;
}

/// The cube's 12 dots: their frame-0 centroids (test_dot_tracker.cpp's, (u, v)), clockwise from the top left, and
/// the model (the example's square of side 2 L, L = 4 cm, the ring's dots a third of the side apart).
inline std::vector<vpImagePoint> cubeDots()
{
  const double s[12][2] = {{193.0, 86.8},  {208.8, 85.6},  {224.2, 84.6},  {239.8, 83.4},
                           {241.0, 98.5},  {242.2, 113.4}, {243.2, 128.4}, {227.7, 129.5},
                           {212.1, 130.6}, {196.3, 131.8}, {195.1, 116.9}, {194.1, 101.8}};
  std::vector<vpImagePoint> out;
  for (const auto &p : s)
    out.emplace_back(p[1], p[0]);
  return out;
}
inline std::vector<vpPoint> cubeModel()
{
  const double L = 0.04;
  const double g[12][2] = {{-3, -3}, {-1, -3}, {1, -3}, {3, -3}, {3, -1}, {3, 1},
                           {3, 3},   {1, 3},   {-1, 3}, {-3, 3}, {-3, 1}, {-3, -1}};
  std::vector<vpPoint> out;
  for (const auto &p : g)
    out.emplace_back(p[0] * L / 3, p[1] * L / 3, 0);
  return out;
}
/// The example's intrinsics (ViSP's poseVirtualVS).
inline vpCameraParameters cubeCamera()
{
  return vpCameraParameters(600, 600, 192, 144);
}

/// mire-2's reference: the four dots are the corners of a parallelogram, clockwise, and the disc its centre, where
/// the diagonals meet; a homography keeps that incidence, so in every frame dot i lies on the line through the disc's
/// centroid and the opposite dot (i + 2). Its place is the foot of the perpendicular from its centroid onto that line,
/// drawn through the same tracker's opposite dot and the disc's centroid, which one plain vpDot2 tracks from
/// disc_seed. Five such points carry no other projective constraint: the reference sees a dot's error across its
/// diagonal, not along it.
class DiagonalReference : public Reference
{
public:
  explicit DiagonalReference(const vpImagePoint &disc_seed) : seed_(disc_seed) {}
  void start(const vpImage<unsigned char> &I, int) override { disc_.initTracking(I, seed_); }
  void next(const vpImage<unsigned char> &I, int) override { disc_.track(I); }
  std::vector<vpImagePoint> places(const std::vector<vpImagePoint> &cogs) const override
  {
    std::vector<vpImagePoint> out;
    const vpImagePoint o = disc_.getCog();
    for (std::size_t i = 0; i < 4; ++i) {
      const vpImagePoint &q = cogs[(i + 2) % 4], &p = cogs[i];
      const double du = q.get_u() - o.get_u(), dv = q.get_v() - o.get_v(), n2 = du * du + dv * dv;
      const double t = ((p.get_u() - o.get_u()) * du + (p.get_v() - o.get_v()) * dv) / n2;
      out.emplace_back(o.get_v() + t * dv, o.get_u() + t * du);
    }
    return out;
  }

private:
  vpImagePoint seed_;
  vpDot2 disc_;
};

/// The folder that holds cube/ and mire-2/ (ViSP's VISP_INPUT_IMAGE_PATH).
inline std::vector<Sequence> sequences(const std::string &images)
{
  std::vector<Sequence> out;
  // cube: the sets of tests/test_dot_tracker.cpp (seeds in frame 0), each dot one of the 12 that the instrument
  // follows.
  const std::string cube_folder = images + "/cube";
  auto cube = [&](const std::string &set, std::vector<vpImagePoint> seeds, std::vector<std::size_t> dots) {
    Sequence s;
    s.name = "cube: " + set;
    s.folder = cube_folder;
    s.first = 0;
    s.last = 79;
    s.seeds = std::move(seeds);
    s.kept_px = 5.0; // a third of the 15 px between neighbours
    s.reference = [cube_folder, dots]() {
      return std::make_unique<ComponentReference>(cube_folder, 0, 79, cubeDots(), dots);
    };
    out.push_back(s);
  };
  cube("4 corner dots", {vpImagePoint(87, 193), vpImagePoint(83, 240), vpImagePoint(128, 243), vpImagePoint(132, 196)},
       {0, 3, 6, 9});
  cube("the example's seeds",
       {vpImagePoint(88, 194), vpImagePoint(84, 225), vpImagePoint(114, 242), vpImagePoint(131, 212)}, {0, 2, 5, 8});
  cube("12 dots", cubeDots(), {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
  // mire-2: the four small dots in frame 1, clockwise from the top left (whole pixels near the centroids of frame 1
  // thresholded at 150 and labelled by a separate script: (85.3, 178.8), (215.3, 166.8), (242.3, 248.1), (93.0,
  // 266.0)); the disc's (159.5, 212.9).
  Sequence m;
  m.name = "mire-2: 4 dots";
  m.folder = images + "/mire-2";
  m.first = 1;
  m.last = 501;
  m.seeds = {vpImagePoint(179, 85), vpImagePoint(167, 215), vpImagePoint(248, 242), vpImagePoint(266, 93)};
  m.kept_px = 10.0; // 4 times plain vpDot2's worst distance to the reference; the dots are 47 px apart or more
  m.reference = []() { return std::make_unique<DiagonalReference>(vpImagePoint(213, 160)); };
  out.push_back(m);
  return out;
}

/// What one tracker did over a run's frames.
struct Track {
  std::vector<std::vector<vpImagePoint>> cogs; ///< per frame tracked (the run's frames, from its first)
  std::vector<std::vector<vpImagePoint>> ref;  ///< the reference places for them
  std::string lost;                            ///< empty, or the exception that ended it (at frame cogs.size())
};

/// One run: a sequence at a frame step, plain vpDot2 and DotTracker under each setting on the same frames.
struct Run {
  std::vector<int> frames;     ///< the frame numbers, from the first
  Track plain;                 ///< one vpDot2 per dot: initTracking(I, seed), then track() per frame
  std::vector<Track> trackers; ///< hvs::DotTracker, one per setting
  std::string reference_lost;  ///< empty, or why the instrument was lost (frames then ends there)
};

/// Runs seq every step frames from its first; settings: DotTracker's params, one Track each.
inline Run run(const Sequence &seq, int step, const std::vector<hvs::DotTrackerParams> &settings)
{
  Run r;
  std::unique_ptr<Reference> ref = seq.reference();
  std::vector<vpDot2> plain(seq.seeds.size());
  std::vector<hvs::DotTracker> trackers;
  for (const hvs::DotTrackerParams &p : settings)
    trackers.emplace_back(p);
  r.trackers.resize(settings.size());
  vpImage<unsigned char> I;
  for (int k = seq.first; k <= seq.last; k += step) {
    vpImageIo::read(I, seq.frame(k));
    const bool first = k == seq.first;
    try {
      if (first)
        ref->start(I, k);
      else
        ref->next(I, k);
    } catch (const vpException &e) {
      r.reference_lost = "frame " + std::to_string(k) + ": " + e.getStringMessage();
      break;
    }
    r.frames.push_back(k);
    if (r.plain.lost.empty()) {
      try {
        std::vector<vpImagePoint> c;
        for (std::size_t i = 0; i < plain.size(); ++i) {
          if (first)
            plain[i].initTracking(I, seq.seeds[i]);
          else
            plain[i].track(I);
          c.push_back(plain[i].getCog());
        }
        r.plain.ref.push_back(ref->places(c));
        r.plain.cogs.push_back(c);
      } catch (const vpException &e) {
        r.plain.lost = e.getStringMessage();
      }
    }
    for (std::size_t t = 0; t < trackers.size(); ++t) {
      Track &tr = r.trackers[t];
      if (!tr.lost.empty())
        continue;
      try {
        std::vector<vpImagePoint> c;
        if (first) {
          trackers[t].initTracking(I, seq.seeds);
          c = trackers[t].getCogs();
        } else {
          c = trackers[t].track(I);
        }
        tr.ref.push_back(ref->places(c));
        tr.cogs.push_back(c);
      } catch (const vpException &e) { // hvs::Exception is a vpException
        tr.lost = e.getStringMessage();
      }
    }
  }
  return r;
}

/// The frames (from the run's first) on which a track keeps every dot: tracked, each within kept_px of its reference.
inline std::size_t keptFrames(const Track &t, double kept_px)
{
  for (std::size_t f = 0; f < t.cogs.size(); ++f)
    for (std::size_t i = 0; i < t.cogs[f].size(); ++i)
      if (vpImagePoint::distance(t.cogs[f][i], t.ref[f][i]) > kept_px)
        return f;
  return t.cogs.size();
}

/// Worst and RMS of a set of distances (px).
struct Spread {
  double worst = 0.0, rms = 0.0;
  std::size_t count = 0;
  void add(double d)
  {
    worst = std::max(worst, d);
    rms = std::sqrt((rms * rms * static_cast<double>(count) + d * d) / static_cast<double>(count + 1));
    ++count;
  }
};

/// The check of one DotTracker setting in a run, and the table's numbers.
struct Verdict {
  std::size_t frames = 0;        ///< frames in the run
  std::size_t plain_kept = 0;    ///< frames (from the first) on which plain vpDot2 keeps every dot
  std::size_t tracker_kept = 0;  ///< the same for DotTracker
  Spread to_plain;               ///< DotTracker's distance to vpDot2's centroids, over the plain_kept frames tracked
  Spread plain_ref, tracker_ref; ///< each one's distance to its reference, over the same frames
  std::size_t violations = 0;    ///< (frame, dot) pairs that break the check
  std::string first_violation;   ///< the first of them, said
  std::string tracker_lost;      ///< DotTracker's exception, if any
};

/// The check of trackers[t] in r (see the file comment).
inline Verdict check(const Sequence &seq, const Run &r, std::size_t t, double near_px = 1.0)
{
  const Track &p = r.plain, &d = r.trackers[t];
  Verdict v;
  v.frames = r.frames.size();
  v.plain_kept = keptFrames(p, seq.kept_px);
  v.tracker_kept = keptFrames(d, seq.kept_px);
  v.tracker_lost = d.lost;
  for (std::size_t f = 0; f < v.plain_kept; ++f) {
    if (f >= d.cogs.size()) {
      ++v.violations;
      if (v.first_violation.empty())
        v.first_violation = "frame " + std::to_string(r.frames[f]) + ": DotTracker lost a dot (" +
                            (d.lost.empty() ? std::string("?") : d.lost) + ") where plain vpDot2 kept every dot";
      break;
    }
    for (std::size_t i = 0; i < p.cogs[f].size(); ++i) {
      const double to_plain = vpImagePoint::distance(d.cogs[f][i], p.cogs[f][i]);
      const double err_d = vpImagePoint::distance(d.cogs[f][i], d.ref[f][i]);
      const double err_p = vpImagePoint::distance(p.cogs[f][i], p.ref[f][i]);
      v.to_plain.add(to_plain);
      v.plain_ref.add(err_p);
      v.tracker_ref.add(err_d);
      if (to_plain > near_px && !(err_d < err_p)) {
        ++v.violations;
        if (v.first_violation.empty()) {
          std::ostringstream s;
          s << std::setprecision(3) << "frame " << r.frames[f] << ", dot " << i + 1 << ": DotTracker " << to_plain
            << " px from vpDot2's centroid and " << err_d << " px from its reference, vpDot2 " << err_p << " px";
          v.first_violation = s.str();
        }
      }
    }
  }
  return v;
}

} // namespace hvs_seq
