#include <halleyvs/simulation/image_dot_sensor.h>

#include <algorithm>

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/visual_features/vpFeatureBuilder.h>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/simulation.h>

namespace hvs {
namespace {

constexpr std::uint64_t kTeachStream = 0x7465616368ull; // "teach": the desired frames' own noise stream

// The tracker of the chain (dot_tracker.h): white dots on black, the gray levels [128, 255] (the mid-gray threshold
// between the black plane and the white discs; with a card, [(room_gray + 256) / 2, 255], between the room and the
// discs; under image.light each dot's own, learnt) held, the centroid image.centroid's (its window's margin at least
// the blurred edge, 2 px + 3 blur sigmas); its other defaults are this chain's (see the header).
DotTrackerParams chainParams(const ImageSpec &image, bool occlusions = false)
{
  DotTrackerParams p;
  p.learn_gray_levels = false;
  p.gray_level_min = ((image.hasCard() ? image.room_gray : 0u) + 256u) / 2u; // 128 without a card
  p.gray_level_max = 255;
  // Under image.light no level separates the dots from the room everywhere (a dot at gain 0.6 is 153, the room 200 at
  // gain 1.4 saturates): each dot's levels learnt from its own gray level, as vpDot2 learns them, then held.
  p.learn_gray_levels = image.hasLight();
  p.gray_level_centroid = image.gray_level_centroid;
  p.centroid_edge_fit = image.edge_fit;
  // The paper's chain: a dot the tracker cannot measure ends the run (lost-tracking). With occlusions, a lab's: a dot
  // it cannot measure is hidden, and lost after DotTrackerParams' lost_frames frames in a row.
  p.lost_frames = occlusions ? DotTrackerParams().lost_frames : 0;
  p.centroid_margin_px = std::max(p.centroid_margin_px, 2.0 + 3.0 * image.blur_sigma_px); // the blurred edge inside
  return p;
}

} // namespace

ImageDotSensor::ImageDotSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : sc_(sc), target_(target), cam_(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0), stream_(noise_stream),
      renderer_(sc, noise_stream), tracker_(chainParams(sc.image, !sc.occlusions.empty())), occlusions_(sc)
{
}

std::optional<Stop> ImageDotSensor::start(const vpImage<unsigned char> &I, const vpHomogeneousMatrix &cMo,
                                          DotTracker &tracker) const
{
  const std::vector<vpPoint> &points = target_.imagedPoints();
  std::vector<vpImagePoint> seeds;
  std::vector<double> sizes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    vpPoint P = points[i];
    P.track(cMo);
    double u = 0, v = 0;
    vpMeterPixelConversion::convertPoint(cam_, P.get_x(), P.get_y(), u, v);
    if (!(P.get_Z() > 0.0) || !(u >= 0 && u < I.getWidth() && v >= 0 && v < I.getHeight()))
      return Stop{RunStatus::LostTracking, "dot " + std::to_string(i + 1) + " is not in the first frame (u = " +
                                               formatNumber(u) + ", v = " + formatNumber(v) + " px)"};
    // The dot as the disc it is: diameter 2 r at the point's depth (vpDot2's size test at 0.65 covers the tilt).
    seeds.emplace_back(v, u);
    sizes.push_back(2.0 * std::max(sc_.camera.px, sc_.camera.py) * sc_.image.dot_radius / P.get_Z());
  }
  try {
    tracker.initTracking(I, seeds, sizes);
  } catch (const Exception &e) {
    return Stop{RunStatus::LostTracking, e.getStringMessage()};
  }
  return std::nullopt;
}

void ImageDotSensor::features(const DotTracker &tracker, std::vector<std::array<double, 2>> &xy) const
{
  xy.resize(tracker.getDotCount());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    vpFeaturePoint p;
    vpFeatureBuilder::create(p, cam_, tracker.getDot(i));
    xy[i] = {p.get_x(), p.get_y()};
  }
}

vpColVector ImageDotSensor::teach(const vpHomogeneousMatrix &cdMo)
{
  if (sc_.image.desired == DesiredSource::Exact)
    return target_.features(cdMo);
  DotRenderer teacher(sc_, stream_ ^ kTeachStream);
  vpColVector s(static_cast<unsigned int>(target_.featureCount()), 0.0);
  vpImage<unsigned char> I;
  std::vector<std::array<double, 2>> xy;
  for (unsigned int f = 0; f < sc_.image.desired_frames; ++f) {
    teacher.render(cdMo, f, I);
    DotTracker tracker(chainParams(sc_.image));
    const std::optional<Stop> stop = start(I, cdMo, tracker);
    if (!stop)
      features(tracker, xy);
    if (stop)
      throw Exception(vpException::badValue,
                      "image: cannot record s* in desired frame " + std::to_string(f) + ": " + stop->reason);
    for (std::size_t i = 0; i < xy.size(); ++i) {
      s[2 * static_cast<unsigned int>(i)] += xy[i][0] / sc_.image.desired_frames;
      s[2 * static_cast<unsigned int>(i) + 1] += xy[i][1] / sc_.image.desired_frames;
    }
  }
  return s;
}

std::optional<Stop> ImageDotSensor::measure(const vpHomogeneousMatrix &cMo, Measurement &m)
{
  if (occlusions_.any())
    occlusions_.visibleAt(frame_, seen_);
  renderer_.render(cMo, frame_, I_, false, occlusions_.any() ? &seen_ : nullptr);
  std::optional<Stop> stop;
  if (frame_ == 0)
    stop = start(I_, cMo, tracker_);
  else
    try {
      tracker_.track(I_);
    } catch (const Exception &e) {
      stop = Stop{RunStatus::LostTracking, e.getStringMessage()};
    }
  ++frame_;
  if (stop)
    return stop;
  features(tracker_, m.xy);
  stackImagePoints(m.xy, m.s);
  m.recoveries = tracker_.getRecoveries();
  if (occlusions_.any())
    m.visible = tracker_.getVisible(); // what the tracker measured, not what the scenario hid
  return std::nullopt;
}

vpImage<unsigned char> trackedFrame(const Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  const std::unique_ptr<Target> target = makeTarget(sc);
  ImageDotSensor sensor(sc, *target, 0);
  Measurement m;
  const std::optional<Stop> stop = sensor.measure(cMo, m);
  vpImage<unsigned char> I = sensor.frame();
  if (!stop)
    for (const auto &p : m.xy) {
      double u = 0, v = 0;
      vpMeterPixelConversion::convertPoint(vpCameraParameters(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0),
                                           p[0], p[1], u, v);
      vpImageDraw::drawCross(I, vpImagePoint(v, u), 9, 128, 1);
    }
  return I;
}

} // namespace hvs
