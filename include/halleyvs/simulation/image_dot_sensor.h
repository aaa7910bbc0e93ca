/**
 * @file image_dot_sensor.h
 * @brief The paper's measurement chain (scenario measurement "image"): each frame rendered by DotRenderer
 *        (dot_renderer.h) and each dot tracked by ViSP's vpDot2, as in ViSP's tutorial-ibvs-4pts-image-tracking;
 *        the features are the dots' centres of gravity, by vpFeatureBuilder::create(p, cam, dot).
 *
 * The trackers are initialised headless in the first frame at the dots' known positions (the exact projections of
 * the points). A dot is lost, and the run ends `lost-tracking` naming the dot, when vpDot2 throws, when its bounding
 * box touches the image border (it leaves the image) or when the bounding boxes of two dots meet (they merge).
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

private:
  // Tracks every dot of I into xy; starts the trackers at the exact projections at cMo first when `start`.
  std::optional<Stop> track(const vpImage<unsigned char> &I, const vpHomogeneousMatrix &cMo, bool start,
                            std::vector<vpDot2> &dots, std::vector<std::array<double, 2>> &xy) const;

  Scenario sc_;
  const Target &target_;
  vpCameraParameters cam_;
  std::uint64_t stream_;
  DotRenderer renderer_;
  std::vector<vpDot2> dots_;
  vpImage<unsigned char> I_;
  std::uint64_t frame_ = 0;
};

/**
 * @brief The first frame of the image sensor at cMo (stream 0), each dot tracked from its exact position, with a
 *        cross (gray 128) at each tracked centroid: the initial.png and desired.png of the apps in image mode.
 *        Precondition: a valid point scenario; a dot that cannot be tracked gets no cross.
 */
vpImage<unsigned char> trackedFrame(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

} // namespace hvs
