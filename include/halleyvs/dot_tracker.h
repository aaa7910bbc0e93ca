/**
 * @file dot_tracker.h
 * @brief hvs::DotTracker: the N dots of one rigid planar target tracked on a camera's frames by ViSP's vpDot2, in
 *        ViSP's shape (initTracking(I, seeds), then track(I) per frame); a dot it cannot see is hidden (getVisible())
 *        and predicted, one hidden past lost_frames throws hvs::Exception naming it.
 *
 * Each frame, for every dot:
 *   1. the prediction: the last centroid plus the last displacement; vpDot2 starts there (setCog()), with its gray
 *      levels set again to the ones learnt at initTracking() (or given): vpDot2 re-derives them after every frame from
 *      the mean gray level it saw, and under noise that drift makes it trace a noise pixel inside the dot instead of
 *      the dot (docs/image-measurement.md, "Why vpDot2 lost dots"). Where vpDot2 fails there, or traces a blob whose
 *      area is more than a quarter off the last frame's (a part of a dot that the held levels split, as on ViSP's
 *      mire-2 frames), vpDot2 starts again from the last centroid, as a plain vpDot2 does, and the blob whose area is
 *      nearer the last frame's is kept;
 *   2. the gate: the centroid vpDot2 returns is kept only within gate(i) of the prediction (half the dot's size,
 *      gate_sigmas RMS prediction errors and gate_floor_px) and nearer its own prediction than any other dot's;
 *      with fewer than 3 dots kept (params.rigid, 3 dots or more: nothing to check them against), only within the
 *      rigidity's tolerance of its prediction;
 *   3. the rigidity (params.rigid, with 3 or more dots kept): the points of a planar target move from frame to frame by
 *      one homography. The largest set of kept dots that one motion explains within the tolerance is found
 *      (hypotheses: the similarity of every pair; then the full motion refitted on that set: a homography with 5
 *      dots or more; with 3 or 4, an affine map whose projective row is the last frame's homography's (with 4 dots
 *      or more; 0 with 3), so that three dots of a plane turning in perspective predict a fourth; a similarity with
 *      2) and a kept dot that it does not explain, vpDot2 having landed on a neighbouring blob, is refused. Dot i's
 *      tolerance is rigidity_tolerance_px + rigidity_motion_fraction of the dots' mean displacement + gate_sigmas
 *      RMS of its own past rigidity residuals (its distance, in the frames it was tracked, to where the motion of
 *      the others put it): the tracker's own uncertainty of that prediction, which grows where the target turns in
 *      perspective, so that a dot the others' motion explains as well as it did is never refused (at a frame step
 *      of 7 on mire-2 that term keeps a correct dot that the fixed tolerance refused);
 *   4. the re-detection, when a dot was refused: every dot is placed again, jointly. The candidates are the blobs that
 *      vpDot2::searchDotsInArea() finds (a fresh searcher of each dot's size, on a grid finer than vpDot2's default)
 *      in the square of half side max(gate(i), search_widths dot sizes) about each prediction; the hypotheses of the
 *      motion, the motion of the kept dots, the similarity from every pair of dots to every pair of candidates of
 *      their windows and, if none places every dot, the affine map from every triple to every triple (8 candidates
 *      per dot at most, the nearest its prediction); under the best one (most dots placed, then the least squared
 *      distance to the predictions) each dot takes the nearest free candidate of its window within the tolerance of
 *      where the motion carries it, and the motion refitted on those places them again. A dot whose blob changed
 *      counts one recovery. Without params.rigid a refused dot takes the candidate of its window nearest its
 *      prediction among those nearer it than any other dot's prediction.
 *   5. the centroid (params.gray_level_centroid): since issue 44 first (params.centroid_edge_fit) the centre of the
 *      ellipse fitted to the dot's edge, each edge point where a row or a column of the frame, normalised between the
 *      dot's own gray level (a plane over its inner pixels) and its dark surround, integrates to the dot's part
 *      (src/core/tracking/edge_centroid.h): a light that scales the frame (a gain across the image, vignetting,
 *      flicker) and a bright room beyond the surround do not move it (0.011 px against the first moment's 0.14 px
 *      under a gain of 0.6 to 1.4 across the image, tests/test_gray_level_centroid.cpp); getStatus()'s edge_fitted.
 *      Where the fit is refused (no dark surround, too few edge points, an edge that is not one ellipse), as before:
 *      vpDot2's centroid is the mean of the pixels within its gray levels, a
 *      binarised disc whose edge pixels count 0 or 1 whatever part of them the dot covers (0.03 to 0.18 px off on
 *      ViSP's rendered discs, docs/image-measurement.md). It is replaced by the first moment of the gray levels above
 *      the local background (cv::moments) over the dot's own window: its binarised blob grown by centroid_margin_px
 *      (the pixels nearer another dot's blob left to that dot), the background a plane fitted robustly to the
 *      window's outer ring. A guard keeps vpDot2's centroid, and says so (getStatus(): centroid_fallback,
 *      getFallbacks()), where the window is not one dot on a locally uniform background: a ring too small, more
 *      than a tenth of it off the plane (a bright edge, clutter), a contrast below 8 ring sigmas, a window's flux not
 *      within [0.8, 1.6] times the blob's, or a centroid more than centroid_max_shift_px from vpDot2's
 *      (src/core/tracking/gray_level_centroid.h gives each rule). Step 5 changes only the centroids returned
 *      (track(), getCogs(), getDot(i)'s): steps 1 to 4 work on vpDot2's, so which blob is each dot does not depend
 *      on it.
 * A dot is hidden in a frame (getVisible()[i] false; getStatus()[i].hidden_frames counts the frames in a row) when
 * no candidate is found for it, when its bounding box touches the image border (it leaves the image), when the
 * bounding boxes of two dots meet (both: they merge), when (params.rigid, 3 dots or more) it is further than the
 * tolerance from where the motion of the others puts it even after step 4 ran with no dot kept, or when fewer than
 * 2 dots of a target of 3 or more were found (one dot alone, or two whose distance or direction changed by more than
 * 15 % or 0.15 rad: nothing checks them). Its centroid is then its prediction: where the visible dots' motion
 * carries it from the last frame every dot was seen, by its own motion when none is visible; its gate grows with
 * the time hidden. It is found again, at the next frames, only where the kept dots' motion puts it (step 4): a
 * hypothesis that would move kept dots confirmed by their own prediction is not admitted, and any other must place
 * min(n, 3) dots by a motion a rigid target makes in a frame. A dot hidden for more than params.lost_frames frames
 * in a row is lost: track() throws hvs::Exception (code vpException::fatalError, the message naming each such dot,
 * how long it was hidden and why) and leaves the tracker as it was after the last frame it tracked. Broken contracts
 * (an empty seed list, a seed outside the image, a frame of another size, track() before initTracking(), bad params)
 * throw hvs::Exception with code badValue, dimensionError or notInitialized.
 *
 * initTracking(I, seeds): seeds[i] is a pixel inside dot i, in the order of the target model's points. Each dot is
 * the blob that vpDot2 traces from the seed and from the 2 pixels above and below it (a noise pixel inside the dot
 * can stop vpDot2's border search, which then traces that pixel's outline instead): the blob traced from most of
 * them whose bounding box holds the seed. With sizes[i] > 0 (the dot's expected diameter in px, vpDot2's `size`),
 * the dot is instead the candidate of searchDotsInArea() nearest the seed within size / 2 + gate_sigmas
 * sigma_start_px + gate_floor_px of it, with the size of a disc of that diameter.
 */
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

namespace hvs {

/// The options of DotTracker; the defaults are those of the simulation's image chain (docs/image-measurement.md).
struct DotTrackerParams {
  /// true: each dot's gray levels learnt at initTracking() as vpDot2::initTracking(I, ip) learns them (from the seed
  /// pixel, then from the dot's mean gray level: white on black or black on white), then held (learnt again each
  /// frame from DotStatus::level, they lost 18 of 20 runs under a flicker of 15 %, docs/image-measurement.md); false:
  /// the two below
  bool learn_gray_levels = true;
  unsigned int gray_level_min = 128;      ///< with learn_gray_levels false: least gray level of a dot pixel (0..255)
  unsigned int gray_level_max = 255;      ///< with learn_gray_levels false: largest one (gray_level_min..255)
  double gray_level_precision = 0.8;      ///< vpDot2's, to learn the levels: (0, 1], 1 the narrowest band
  double size_precision = 0.65;           ///< vpDot2's size test against the last frame's dot, [0, 1]; 0: no test
  double ellipsoid_shape_precision = 0.0; ///< vpDot2's ellipse test, [0, 1]; 0: none (it refused good noisy dots)
  double search_grid_precision = 0.2;     ///< vpDot2::setMaxSizeSearchDistancePrecision() of a re-detection, [0.05, 1]
  double search_widths = 4.0;  ///< a re-detection's window: at least this many dot sizes about the prediction, >= 0
  double gate_sigmas = 4.0;    ///< gate(i): half the dot's size + gate_sigmas RMS prediction errors...
  double gate_floor_px = 3.0;  ///< ...+ gate_floor_px (px), >= 0
  double sigma_start_px = 2.0; ///< RMS prediction error assumed before any was measured (px), > 0
  double sigma_forget = 0.1;   ///< weight of the newest squared prediction error in its running mean, (0, 1]
  bool rigid = true;           ///< the dots are points of one rigid planar target (steps 3 and 4, the loss)
  double rigidity_tolerance_px = 3.0;    ///< farthest a dot may be from where the others' motion puts it (px), > 0...
  double rigidity_motion_fraction = 0.2; ///< ...+ this fraction of the dots' mean displacement since the last frame
  /// true: each centroid the first moment of the gray levels above the background (step 5); false: vpDot2's, of the
  /// binarised dot
  bool gray_level_centroid = true;
  /// step 5's window: the dot's binarised blob grown by this (px), >= 2; at least the dot's blurred edge (2 px plus 3
  /// blur sigmas) so that the outer ring is background
  double centroid_margin_px = 3.0;
  /// a dot hidden (not found, refused by the rigidity, at the border or merged) for more than this many frames in a
  /// row is lost: track() throws (25: 1 s at 25 Hz; 0: at the first hidden frame), at most 100000
  unsigned int lost_frames = 25;
  /// step 5's guard: farthest the gray-level centroid may be from vpDot2's before vpDot2's is kept (px), > 0
  double centroid_max_shift_px = 1.0;
  /// with gray_level_centroid, step 5 first fits the dot's edge: each centroid the centre of the ellipse through
  /// the points where the frame crosses the half level between the dot's own gray level and its dark surround
  /// (src/core/tracking/edge_centroid.h), which a light that scales the frame or a bright room beyond the surround
  /// does not move; where that fit is refused, the first moment; false: the first moment alone
  bool centroid_edge_fit = true;
};

/// What DotTracker did with one dot in the last frame (getStatus()).
struct DotStatus {
  bool visible = true;            ///< measured in this frame; false: hidden, its centroid the prediction
  unsigned int hidden_frames = 0; ///< frames in a row it has been hidden (0 when visible)
  bool redetected = false;        ///< placed by the re-detection (step 4) in this frame: its blob was refused or lost
  bool centroid_fallback = false; ///< step 5's guard kept vpDot2's centroid in this frame (gray_level_centroid only)
  bool edge_fitted = false;       ///< step 5's centroid is the fitted edge's centre (centroid_edge_fit only)
  /// the dot's own gray level the edge fit measured (the median of its inner pixels, 0..255); -1 without a fit
  double level = -1.0;
  std::string fallback_reason; ///< why (empty unless centroid_fallback)
};

/// See the file comment.
class DotTracker
{
public:
  /// Precondition: valid params (each field within the range its comment gives); throws hvs::Exception naming it.
  explicit DotTracker(const DotTrackerParams &params = DotTrackerParams());

  /// Precondition: as the constructor's. The gray levels take effect at the next initTracking(), the rest at the next
  /// track().
  void setParams(const DotTrackerParams &params);
  /// The options in use.
  const DotTrackerParams &getParams() const { return params_; }

  /**
   * Starts one dot per seed in I (see the file comment). Precondition: at least one seed, each inside I; sizes empty
   * or one finite value >= 0 per seed (0: unknown). Throws hvs::Exception naming the dot when no blob is found at its
   * seed, when two seeds give one blob, or when a dot touches the image border.
   */
  void initTracking(const vpImage<unsigned char> &I, const std::vector<vpImagePoint> &seeds,
                    const std::vector<double> &sizes = {});
  /// Tracks every dot in the next frame and returns their centroids (px), in the seeds' order (see the file
  /// comment). Precondition: initTracking() done, I of its size.
  std::vector<vpImagePoint> track(const vpImage<unsigned char> &I);

  /// Number of dots (0 before initTracking()).
  std::size_t getDotCount() const { return dots_.size(); }
  /// The vpDot2 of dot i in the last frame (for vpFeatureBuilder::create(p, cam, dot)): its centroid is the one
  /// track() returned (step 5's), its area, box, border and moments vpDot2's binarised dot's. Precondition: i < count.
  const vpDot2 &getDot(std::size_t i) const;
  /// The centroids of the last frame (px).
  std::vector<vpImagePoint> getCogs() const { return cogs_; }
  /// Dots re-detected by searchDotsInArea() since initTracking() (step 4).
  unsigned int getRecoveries() const { return recoveries_; }
  /// Which dots were measured in the last frame, in the seeds' order; a hidden one's centroid is its prediction.
  const std::vector<bool> &getVisible() const { return visible_; }
  /// What the tracker did with each dot in the last frame, in the seeds' order.
  const std::vector<DotStatus> &getStatus() const { return status_; }
  /// Centroids for which step 5's guard kept vpDot2's, since initTracking() (one per dot and frame).
  unsigned int getFallbacks() const { return fallbacks_; }
  /// The gate radius of dot i for the next frame (px): half its size + gate_sigmas RMS prediction errors +
  /// gate_floor_px. Precondition: i < count.
  double getGate(std::size_t i) const;

private:
  // Dot i found in I at its seed (see the file comment), with its gray levels; size 0: unknown.
  vpDot2 start(const vpImage<unsigned char> &I, std::size_t i, const vpImagePoint &seed, double size) const;
  // Sets the gray levels of dot i and the params' tests on d.
  void configure(vpDot2 &d, std::size_t i) const;
  // Throws the loss of a dot whose bounding box touches the image border or meets another's.
  void checkDots(const std::vector<vpDot2> &dots) const;
  // Step 5 on every visible dot of dots, whose cogs become the centroids returned; cogs as dots' unless
  // gray_level_centroid (a hidden dot's: its prediction). Each dot's fallback into status.
  std::vector<vpImagePoint> centroids(const vpImage<unsigned char> &I, std::vector<vpDot2> &dots,
                                      const std::vector<bool> &visible, std::vector<DotStatus> &status) const;
  // Step 4: the refused dots found again, into dots and cogs (redetected[i] set for each); why[i] says why dot i was
  // placed nowhere (empty when it was). Returns how many were placed again.
  unsigned int redetect(const vpImage<unsigned char> &I, const std::vector<vpImagePoint> &predicted,
                        const std::vector<double> &gate, const std::vector<bool> &kept, std::vector<vpDot2> &dots,
                        std::vector<vpImagePoint> &cogs, std::vector<bool> &redetected,
                        std::vector<std::string> &why) const;
  // rigidity_tolerance_px + rigidity_motion_fraction times the mean distance from last_ to now over idx (px).
  double tolerance(const std::vector<vpImagePoint> &now, const std::vector<std::size_t> &idx) const;
  // The distance of each dot to where the motion of the others from last_ puts it (0 unless rigid with 3 dots or more).
  // Over the visible dots only; 0 for a hidden one or with fewer than 3 visible.
  std::vector<double> rigidityResiduals(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible) const;
  // The rigidity residual of the visible dot furthest beyond its tolerance (worst), and that tolerance (0 and 0 with
  // fewer than 3 visible).
  double rigidityError(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &visible, std::size_t &worst,
                       double &tol) const;
  // Hides (visible false, why set) a visible dot whose bounding box touches the image border, and two that meet.
  void hideUnmeasurable(const std::vector<vpDot2> &dots, std::vector<bool> &visible,
                        std::vector<std::string> &why) const;
  // Dot i's own share of the rigidity tolerance: gate_sigmas RMS of its past rigidity residuals (px).
  double slack(std::size_t i) const;
  // Of the kept dots (centroids cogs), those that one motion from last_ explains (step 3).
  std::vector<bool> consensus(const std::vector<vpImagePoint> &cogs, const std::vector<bool> &kept,
                              const std::vector<vpImagePoint> &predicted) const;

  DotTrackerParams params_;
  std::vector<vpDot2> dots_;
  std::vector<unsigned int> level_min_, level_max_; // each dot's gray levels, held
  std::vector<vpImagePoint> last_, previous_;       // vpDot2's centroids of the last two frames (px)
  std::vector<vpImagePoint> cogs_;                  // the last frame's centroids returned (step 5)
  std::vector<double> sigma2_;                      // squared RMS of the prediction errors (px^2)
  std::vector<double> rigid2_;                      // squared RMS of the rigidity residuals (px^2)
  std::array<double, 2> perspective_{{0.0, 0.0}};   // the last frame's homography's projective row (4 dots or more)
  unsigned int width_ = 0, height_ = 0;             // the frames' size
  unsigned int recoveries_ = 0;
  std::vector<DotStatus> status_;           // the last frame's
  std::vector<bool> visible_;               // the last frame's: measured
  std::vector<unsigned int> hidden_frames_; // frames in a row each dot has been hidden
  std::vector<vpImagePoint> anchor_;        // vpDot2's centroids of the last frame where every dot was visible
  unsigned int fallbacks_ = 0;
};

} // namespace hvs
