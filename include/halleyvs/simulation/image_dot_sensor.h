/**
 * @file image_dot_sensor.h
 * @brief The paper's measurement chain (scenario measurement "image"): each frame rendered by DotRenderer
 *        (dot_renderer.h) and each dot tracked by ViSP's vpDot2, as in ViSP's tutorial-ibvs-4pts-image-tracking;
 *        the features are the dots' centres of gravity, by vpFeatureBuilder::create(p, cam, dot).
 *
 * The dots are tracked by the core's hvs::DotTracker (dot_tracker.h), as a lab's loop tracks them: started in the
 * first frame from the dots' known positions (the exact projections of the points) with the size of each projected
 * disc (diameter 2 px r / Z), each dot being the blob that vpDot2::searchDotsInArea() finds nearest the projection;
 * then, each frame, white dots on black as a careful ViSP user tracks them: the gray levels [128, 255] (the mid-gray
 * threshold between the black plane and the white discs; on a card, image.card_margin, [(room_gray + 256) / 2, 255],
 * the threshold between the room and the discs) set again before every vpDot2::track() (vpDot2 moves them
 * after each frame: near 168 under the intensity noise, where a pixel inside the dot falls below it far more often),
 * size precision 0.65, no ellipsoid test (with it on, searchDotsInArea() refuses dots the size test accepts;
 * docs/image-measurement.md), the start from the predicted centroid, the gate, the target's rigidity and the gated
 * re-detection on a fine grid of dot_tracker.h. Each re-detection counts one recovery (recoveries()).
 * The run ends `lost-tracking`, naming the dot and the frame, when the tracker loses a dot (its bounding box touches
 * the image border, no candidate within its window, two dots merge, or it drifts from the others' motion).
 *
 * Occlusions (scenario key occlusions, FrameOcclusions): the frame is rendered with a black disc over each hidden
 * dot (DotRenderer's occluder), and the tracker is a lab's (DotTrackerParams::lost_frames at its default, 25 frames):
 * a dot it cannot measure is hidden, its centroid its prediction, and Measurement::visible is its getVisible(). The
 * run then ends `lost-tracking` only for a dot hidden more than lost_frames frames in a row. Without occlusions the
 * chain is the paper's: lost_frames 0, the first dot the tracker cannot measure ends the run.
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

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

#include <halleyvs/dot_tracker.h>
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
  /// Dots re-detected by searchDotsInArea() so far in this run (DotTracker::getRecoveries()).
  unsigned int recoveries() const { return tracker_.getRecoveries(); }
  /// Centroids for which the tracker's guard kept vpDot2's so far in this run (DotTracker::getFallbacks()).
  unsigned int fallbacks() const { return tracker_.getFallbacks(); }

private:
  // Starts `tracker` at the exact projections at cMo in I.
  std::optional<Stop> start(const vpImage<unsigned char> &I, const vpHomogeneousMatrix &cMo, DotTracker &tracker) const;
  // The tracked centroids of `tracker` into xy (normalized), by vpFeatureBuilder::create(p, cam, dot).
  void features(const DotTracker &tracker, std::vector<std::array<double, 2>> &xy) const;

  Scenario sc_;
  const Target &target_;
  vpCameraParameters cam_;
  std::uint64_t stream_;
  DotRenderer renderer_;
  DotTracker tracker_;
  vpImage<unsigned char> I_;
  std::uint64_t frame_ = 0;
  FrameOcclusions occlusions_;
  std::vector<bool> seen_; // the dots this frame shows (not hidden by an occluder)
};

/**
 * @brief The first frame of the image sensor at cMo (stream 0), each dot tracked from its exact position, with a
 *        cross (gray 128) at each tracked centroid: the initial.png and desired.png of the apps in image mode.
 *        Precondition: a valid point scenario; a dot that cannot be tracked gets no cross.
 */
vpImage<unsigned char> trackedFrame(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

} // namespace hvs
