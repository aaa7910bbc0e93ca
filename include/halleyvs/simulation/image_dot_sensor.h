/**
 * @file image_dot_sensor.h
 * @brief The paper's measurement chain (scenario measurement "image"): each frame rendered by DotRenderer
 *        (dot_renderer.h) and each dot tracked by ViSP's vpDot2, as in ViSP's tutorial-ibvs-4pts-image-tracking;
 *        the features are the dots' centres of gravity, by vpFeatureBuilder::create(p, cam, dot).
 *
 * The trackers start in the first frame from the dots' known positions (the exact projections of the points): each
 * dot is the blob that vpDot2::searchDotsInArea() finds nearest the projection with the size of the projected disc.
 * Then, each frame, as a careful ViSP user tracks white dots on black:
 *   - the parameters are what the dots are: gray levels [128, 255] (the mid-gray threshold between the black plane
 *     and the white discs), set again before every vpDot2::track(), because vpDot2 re-derives gray_level_min from
 *     the mean gray level it saw after each frame (grayLevelPrecision 0.8, gamma 1.5), which under the intensity
 *     noise put it near 168, where a pixel inside the dot falls below it far more often; size precision 0.65
 *     (vpDot2's default; a dot changes its size by a few % per frame); no ellipsoid test (with it on,
 *     searchDotsInArea() refuses dots the size test accepts; docs/image-measurement.md);
 *   - vpDot2 starts from the predicted centroid (setCog()): the last centroid plus the last displacement;
 *   - a dot refused by vpDot2, or whose tracked centroid is outside its gate (gatePx()) or nearer another dot's
 *     prediction, is searched again by searchDotsInArea() in the square of half side gatePx() about its prediction,
 *     on a grid finer than vpDot2's default; of the candidates, the one nearest its own prediction among those
 *     nearer it than any other dot's prediction is taken (never the one nearest the window's centre, which can swap
 *     two dots). Each such re-detection counts one recovery (recoveries()).
 * The run ends `lost-tracking`, naming the dot and the frame, only when a dot's bounding box touches the image
 * border (it leaves the image), when no candidate is found within its window, or when the bounding boxes of two
 * dots meet (they merge).
 *
 * s*: with image.desired "image", the mean centroid of image.desired_frames frames rendered at the desired pose
 * (their own noise stream) and each tracked by fresh trackers, as a user records s* by showing the goal; with
 * "exact", the exact projection.
 *
 * Frame f of a run is frame number f of stream noise_stream; the results depend only on the scenario and the stream.
 */
#pragma once

#include <memory>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

#include <halleyvs/simulation/dot_renderer.h>
#include <halleyvs/simulation/sensor.h>

namespace hvs {

/// See the file comment.
class ImageDotSensor final : public Sensor
{
public:
  /// Precondition: a valid scenario with a point target; `target` outlives the sensor.
  ImageDotSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream);
  /// s* (see the file comment). Throws hvs::Exception naming the dot and the frame if vpDot2 cannot track a dot
  /// of the desired frames (a scenario whose goal the camera cannot see).
  vpColVector teach(const vpHomogeneousMatrix &cdMo) override;
  /// Renders the next frame at cMo, tracks every dot; m.s = m.xy = their centroids (normalized).
  std::optional<Stop> measure(const vpHomogeneousMatrix &cMo, Measurement &m) override;
  /// The last frame measure() rendered.
  const vpImage<unsigned char> &frame() const { return I_; }
  /// Dots re-detected by searchDotsInArea() so far in this run (see the file comment).
  unsigned int recoveries() const { return recoveries_; }
  /// The gate radius (px) about dot i's prediction for the next frame: half the dot's size + 4 RMS prediction errors
  /// + 3 px (2 px of error assumed before the first). Within it a tracked centroid is accepted,
  /// and the re-detection window is the square of that half side.
  double gatePx(std::size_t i) const;

private:
  // Starts one tracker per dot at the exact projections at cMo in I into `dots`.
  std::optional<Stop> start(const vpImage<unsigned char> &I, const vpHomogeneousMatrix &cMo,
                            std::vector<vpDot2> &dots) const;
  // Tracks every dot of the run's trackers in I from their predictions (see the file comment).
  std::optional<Stop> follow(const vpImage<unsigned char> &I);
  // The image checks of `dots` (left the image, merged) and their centroids into xy (normalized).
  std::optional<Stop> finish(const vpImage<unsigned char> &I, const std::vector<vpDot2> &dots,
                             std::vector<std::array<double, 2>> &xy) const;

  Scenario sc_;
  const Target &target_;
  vpCameraParameters cam_;
  std::uint64_t stream_;
  DotRenderer renderer_;
  std::vector<vpDot2> dots_;
  std::vector<vpImagePoint> last_, previous_; // the centroids of the last two frames (px)
  std::vector<double> sigma2_;                // squared RMS of the prediction errors (px^2)
  vpImage<unsigned char> I_;
  std::uint64_t frame_ = 0;
  unsigned int recoveries_ = 0;
};

/**
 * @brief The first frame of the image sensor at cMo (stream 0), each dot tracked from its exact position, with a
 *        cross (gray 128) at each tracked centroid: the initial.png and desired.png of the apps in image mode.
 *        Precondition: a valid point scenario; a dot that cannot be tracked gets no cross.
 */
vpImage<unsigned char> trackedFrame(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

} // namespace hvs
