/**
 * @file noisy_projection_sensor.h
 * @brief The model sensors' common part: each of the target's imaged points (Target::imagedPoints()) projected
 *        exactly at the true pose, plus Gaussian noise of noise.sigma_px on u and v; s* the exact projection at the
 *        desired pose. What the features of those points are is the subclass's: GaussianPointSensor stacks them,
 *        ContourEllipseSensor fits an ellipse to them.
 *
 * Noise stream: std::mt19937_64 seeded with splitmix64(splitmix64(noise.seed) ^ noise_stream); one Box-Muller pair
 * per imaged point per frame, in order (simulation.h gives the scheme). A point behind the camera or out of the
 * image stops the run (`diverged`), naming the point and its pixel coordinates.
 *
 * Occlusions (FrameOcclusions, point targets): a hidden point's pair is drawn all the same and the point checked in
 * front and in the image as every other (it is there, behind the occluder), but not measured: m.visible says so and
 * its m.xy is its last measured point (the frames at rest and iteration 0 see every point).
 */
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <halleyvs/simulation/sensor.h>

namespace hvs {

/// See the file comment.
class NoisyProjectionSensor : public Sensor
{
public:
  ~NoisyProjectionSensor() override;
  /// The exact s* = target.features(cdMo).
  vpColVector teach(const vpHomogeneousMatrix &cdMo) final;
  /// m.xy: the noisy image points; m.s: the subclass's features of them.
  std::optional<Stop> measure(const vpHomogeneousMatrix &cMo, Measurement &m) final;

protected:
  /// Precondition: a valid scenario; `target` outlives the sensor.
  NoisyProjectionSensor(const Scenario &scenario, const Target &target, std::uint64_t noise_stream);
  /// m.s from the noisy image points m.xy; a Stop when there is none (a failed fit).
  virtual std::optional<Stop> features(Measurement &m) const = 0;

private:
  struct Noise;
  const Target &target_;
  CameraSpec camera_;
  double sigma_px_;
  std::unique_ptr<Noise> noise_;
  FrameOcclusions occlusions_;
  std::uint64_t frame_ = 0;                 // frames measured so far
  std::vector<std::array<double, 2>> held_; // each point's last measured xy (with occlusions)
};

} // namespace hvs
