/**
 * @file sensor.h
 * @brief The camera and its image processing, as one part of the loop: from the true pose of the simulated camera
 *        to the measured features. Nothing after the sensor sees the true pose.
 *
 * Three sensors, one file each:
 *   - GaussianPointSensor (gaussian_point_sensor.h): exact projection of the points plus Gaussian noise (px);
 *   - ContourEllipseSensor (contour_ellipse_sensor.h): a circle's contour points, projected with the same noise,
 *     and the ellipse fitted to them;
 *   - ImageDotSensor (image_dot_sensor.h): the rendered 8-bit frame of white dots and vpDot2 tracking them.
 *
 * Occlusions (scenario key occlusions; FrameOcclusions): a point sensor does not measure a hidden dot (its noise is
 * drawn all the same, so that the other dots see the noise of a run without occlusions) and reports its last measured
 * point for it; the image sensor paints a black disc over its image and its tracker reports it hidden with its
 * prediction. Measurement::visible says which dots were measured.
 */
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/target.h>

namespace hvs {

/// A sensor (see the file comment). A sensor may keep state between frames (a tracker does); its results depend
/// only on the scenario, the stream index and the sequence of poses, never on time or threads.
class Sensor
{
public:
  virtual ~Sensor() = default;
  /**
   * @brief s* as the user records it at the desired pose cdMo: the exact projection, or the mean of frames
   *        (teach-by-showing). Called once, before the first measure().
   */
  virtual vpColVector teach(const vpHomogeneousMatrix &cdMo) = 0;
  /**
   * @brief One frame at the true pose cMo into `m` (m.s: k features; m.xy: the image points measured).
   * @return a Stop when there is no measurement: a point behind the camera or out of the image (`diverged`), a
   *         failed fit (`diverged`), a lost dot (`lost-tracking`).
   */
  virtual std::optional<Stop> measure(const vpHomogeneousMatrix &cMo, Measurement &m) = 0;
};

/**
 * @brief The scenario's occlusions (scenario key occlusions) as a sensor meets them, frame by frame: frame k of a run
 *        (the servo.rest_frames - 1 frames at rest first, then one per iteration) is iteration k - (rest_frames - 1);
 *        the frames at rest and iteration 0 see every dot.
 */
class FrameOcclusions
{
public:
  FrameOcclusions() = default;
  /// The occlusions of `scenario`, for its target points.
  explicit FrameOcclusions(const Scenario &scenario);
  /// Whether the scenario has any (without, a sensor measures as it did before the key existed).
  bool any() const { return !occlusions_.empty(); }
  /// Which dots frame `frame` of the run sees, one flag per target point, into `visible` (resized).
  void visibleAt(std::uint64_t frame, std::vector<bool> &visible) const;

private:
  std::vector<Occlusion> occlusions_;
  std::size_t points_ = 0;       // the target's points
  unsigned int rest_frames_ = 1; // servo.rest_frames
};

/// The scenario's sensor for its target and measurement. `noise_stream` selects the noise stream (simulation.h).
/// Precondition: a valid scenario; `target` outlives the sensor.
std::unique_ptr<Sensor> makeSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream);

} // namespace hvs
