#include <halleyvs/simulation/image_dot_sensor.h>

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpTrackingException.h>
#include <visp3/visual_features/vpFeatureBuilder.h>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/simulation.h>

namespace hvs {
namespace {

// The dot is the pixels from mid-gray up: the threshold halfway between the black plane (0) and the white discs
// (255), set at the start instead of read off one noisy seed pixel (vpDot2::initTracking(I, ip)).
constexpr unsigned int kGrayMin = 128;
constexpr std::uint64_t kTeachStream = 0x7465616368ull; // "teach": the desired frames' own noise stream

bool meets(const vpRect &a, const vpRect &b)
{
  return a.getLeft() <= b.getRight() && b.getLeft() <= a.getRight() && a.getTop() <= b.getBottom() &&
         b.getTop() <= a.getBottom();
}

} // namespace

ImageDotSensor::ImageDotSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : sc_(sc), target_(target), cam_(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0), stream_(noise_stream),
      renderer_(sc, noise_stream)
{
}

std::optional<Stop> ImageDotSensor::track(const vpImage<unsigned char> &I, const vpHomogeneousMatrix &cMo, bool start,
                                          std::vector<vpDot2> &dots, std::vector<std::array<double, 2>> &xy) const
{
  const std::vector<vpPoint> &points = target_.imagedPoints();
  const std::size_t n = points.size();
  xy.resize(n);
  if (start) {
    dots.assign(n, vpDot2());
    for (std::size_t i = 0; i < n; ++i) {
      vpPoint P = points[i];
      P.track(cMo);
      double u = 0, v = 0;
      vpMeterPixelConversion::convertPoint(cam_, P.get_x(), P.get_y(), u, v);
      dots[i].setGraphics(false);
      dots[i].setEllipsoidShapePrecision(0.0); // no shape test: under strong intensity noise the border is jagged
      if (!(P.get_Z() > 0.0) || !(u >= 0 && u < I.getWidth() && v >= 0 && v < I.getHeight()))
        return Stop{RunStatus::LostTracking, "dot " + std::to_string(i + 1) + " is not in the first frame (u = " +
                                                 formatNumber(u) + ", v = " + formatNumber(v) + " px)"};
      try {
        dots[i].initTracking(I, vpImagePoint(std::round(v), std::round(u)), kGrayMin, 255);
      } catch (const vpException &e) {
        return Stop{RunStatus::LostTracking,
                    "vpDot2 could not start on dot " + std::to_string(i + 1) + " (" + e.getStringMessage() + ")"};
      }
    }
  } else {
    for (std::size_t i = 0; i < n; ++i)
      try {
        dots[i].track(I);
      } catch (const vpException &e) {
        return Stop{RunStatus::LostTracking,
                    "vpDot2 lost dot " + std::to_string(i + 1) + " (" + e.getStringMessage() + ")"};
      }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const vpRect b = dots[i].getBBox();
    if (b.getLeft() <= 0 || b.getTop() <= 0 || b.getRight() >= I.getWidth() - 1.0 ||
        b.getBottom() >= I.getHeight() - 1.0)
      return Stop{RunStatus::LostTracking, "dot " + std::to_string(i + 1) + " left the image (bounding box u " +
                                               formatNumber(b.getLeft()) + ".." + formatNumber(b.getRight()) + ", v " +
                                               formatNumber(b.getTop()) + ".." + formatNumber(b.getBottom()) + " px)"};
    for (std::size_t j = 0; j < i; ++j)
      if (meets(b, dots[j].getBBox()))
        return Stop{RunStatus::LostTracking, "dots " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                                                 " merged (bounding boxes meet)"};
    vpFeaturePoint p;
    vpFeatureBuilder::create(p, cam_, dots[i]);
    xy[i] = {p.get_x(), p.get_y()};
  }
  return std::nullopt;
}

vpColVector ImageDotSensor::teach(const vpHomogeneousMatrix &cdMo)
{
  if (sc_.image.desired == DesiredSource::Exact)
    return target_.features(cdMo);
  DotRenderer teacher(sc_, stream_ ^ kTeachStream);
  vpColVector s(static_cast<unsigned int>(target_.featureCount()), 0.0);
  vpImage<unsigned char> I;
  std::vector<vpDot2> dots;
  std::vector<std::array<double, 2>> xy;
  for (unsigned int f = 0; f < sc_.image.desired_frames; ++f) {
    teacher.render(cdMo, f, I);
    if (auto stop = track(I, cdMo, true, dots, xy))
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
  renderer_.render(cMo, frame_, I_);
  const bool start = frame_ == 0;
  ++frame_;
  if (auto stop = track(I_, cMo, start, dots_, m.xy))
    return stop;
  stackImagePoints(m.xy, m.s);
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
