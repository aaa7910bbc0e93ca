#include <halleyvs/simulation/image_dot_sensor.h>

#include <algorithm>
#include <cmath>
#include <list>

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
// (255), set before every track() (vpDot2 moves it after each frame, see the header).
constexpr unsigned int kGrayMin = 128;
constexpr unsigned int kGrayMax = 255;
constexpr double kSizePrecision = 0.65; // vpDot2's default: a dot changes its size by a few % per frame at most
// No ellipsoid test: with it on (vpDot2's 0.65, even with 2 of its 20 samples allowed on noise pixels),
// searchDotsInArea() refuses, at 50 gray levels of noise, the dot that the size test alone accepts
// (docs/image-measurement.md); the gates below keep the wrong blobs out instead.
constexpr double kShapePrecision = 0.0;
// The re-detection's grid: searchDotsInArea() starts a dot at every grid node and follows the border from the
// first pixel under the threshold to its right; at vpDot2's default (0.65: a node every 0.46 dot widths) the
// 2 to 4 nodes in a dot 12 to 22 px across can each meet a noise pixel inside it, and trace that instead
// (docs/image-measurement.md). 0.2: a node every 0.14 widths (1 px at 12 px, 3 px at 22 px).
constexpr double kSearchGridPrecision = 0.2;
constexpr double kGateSigmas = 4.0;                     // the gate: half the dot's size + 4 prediction sigmas...
constexpr double kGateFloorPx = 3.0;                    // ...+ 3 px
constexpr double kSigmaStartPx = 2.0;                   // the prediction sigma before any prediction was checked (px)
constexpr double kSigmaForget = 0.1;                    // weight of the newest squared prediction error in sigma^2
constexpr std::uint64_t kTeachStream = 0x7465616368ull; // "teach": the desired frames' own noise stream

bool meets(const vpRect &a, const vpRect &b)
{
  return a.getLeft() <= b.getRight() && b.getLeft() <= a.getRight() && a.getTop() <= b.getBottom() &&
         b.getTop() <= a.getBottom();
}

void configure(vpDot2 &dot)
{
  dot.setGraphics(false);
  dot.setGrayLevelMin(kGrayMin);
  dot.setGrayLevelMax(kGrayMax);
  dot.setSizePrecision(kSizePrecision);
  dot.setEllipsoidShapePrecision(kShapePrecision);
}

double distance(const vpImagePoint &a, const vpImagePoint &b)
{
  return vpImagePoint::distance(a, b);
}

// The index of the prediction nearest p.
std::size_t nearest(const std::vector<vpImagePoint> &predictions, const vpImagePoint &p)
{
  std::size_t best = 0;
  for (std::size_t j = 1; j < predictions.size(); ++j)
    if (distance(predictions[j], p) < distance(predictions[best], p))
      best = j;
  return best;
}

} // namespace

ImageDotSensor::ImageDotSensor(const Scenario &sc, const Target &target, std::uint64_t noise_stream)
    : sc_(sc), target_(target), cam_(sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0), stream_(noise_stream),
      renderer_(sc, noise_stream)
{
}

double ImageDotSensor::gatePx(std::size_t i) const
{
  const double half_size = 0.5 * std::max(dots_[i].getWidth(), dots_[i].getHeight());
  return half_size + kGateSigmas * std::sqrt(sigma2_[i]) + kGateFloorPx;
}

std::optional<Stop> ImageDotSensor::start(const vpImage<unsigned char> &I, const vpHomogeneousMatrix &cMo,
                                          std::vector<vpDot2> &dots) const
{
  const std::vector<vpPoint> &points = target_.imagedPoints();
  const std::size_t n = points.size();
  dots.assign(n, vpDot2());
  for (std::size_t i = 0; i < n; ++i) {
    vpPoint P = points[i];
    P.track(cMo);
    double u = 0, v = 0;
    vpMeterPixelConversion::convertPoint(cam_, P.get_x(), P.get_y(), u, v);
    configure(dots[i]);
    if (!(P.get_Z() > 0.0) || !(u >= 0 && u < I.getWidth() && v >= 0 && v < I.getHeight()))
      return Stop{RunStatus::LostTracking, "dot " + std::to_string(i + 1) + " is not in the first frame (u = " +
                                               formatNumber(u) + ", v = " + formatNumber(v) + " px)"};
    // The dot as the disc it is (diameter 2 r, area pi r^2 at the point's depth, vpDot2's size test at 0.65
    // covers the tilt), found by searchDotsInArea() about the projection: initTracking() from one pixel would
    // take whatever blob that pixel is in, a noise pixel's outline included.
    const double r = std::max(sc_.camera.px, sc_.camera.py) * sc_.image.dot_radius / P.get_Z();
    const double half = r + kGateSigmas * kSigmaStartPx + kGateFloorPx;
    vpDot2 searcher;
    configure(searcher);
    searcher.setMaxSizeSearchDistancePrecision(kSearchGridPrecision);
    searcher.setWidth(2.0 * r);
    searcher.setHeight(2.0 * r);
    searcher.setArea(M_PI * r * r);
    std::list<vpDot2> candidates;
    const unsigned int side = static_cast<unsigned int>(std::ceil(2.0 * half)) + 1;
    searcher.searchDotsInArea(I, static_cast<int>(std::floor(u - half)), static_cast<int>(std::floor(v - half)), side,
                              side, candidates);
    const vpImagePoint projected(v, u);
    const vpDot2 *best = nullptr;
    for (const vpDot2 &c : candidates)
      if (distance(c.getCog(), projected) <= half &&
          (!best || distance(c.getCog(), projected) < distance(best->getCog(), projected)))
        best = &c;
    if (!best)
      return Stop{RunStatus::LostTracking, "vpDot2 could not find dot " + std::to_string(i + 1) + " within " +
                                               formatNumber(half) + " px of its projection (u = " + formatNumber(u) +
                                               ", v = " + formatNumber(v) + " px)"};
    dots[i] = *best;
  }
  return std::nullopt;
}

std::optional<Stop> ImageDotSensor::follow(const vpImage<unsigned char> &I)
{
  const std::size_t n = dots_.size();
  std::vector<vpImagePoint> predicted(n);
  std::vector<double> gate(n);
  for (std::size_t i = 0; i < n; ++i) {
    predicted[i] = last_[i] + (last_[i] - previous_[i]);
    gate[i] = gatePx(i);
  }
  // vpDot2 from each prediction; a refused dot, or one found outside its gate or nearer another's prediction
  // (vpDot2's own fallback takes the candidate nearest its window's centre), is searched again below.
  std::vector<std::size_t> refused;
  for (std::size_t i = 0; i < n; ++i) {
    const vpDot2 before = dots_[i];
    configure(dots_[i]);
    dots_[i].setCog(predicted[i]);
    bool ok = true;
    try {
      dots_[i].track(I);
    } catch (const vpException &) {
      ok = false;
    }
    if (ok) {
      const vpImagePoint c = dots_[i].getCog();
      ok = distance(c, predicted[i]) <= gate[i] && nearest(predicted, c) == i;
    }
    if (!ok) {
      dots_[i] = before;
      refused.push_back(i);
    }
  }
  for (std::size_t i : refused) {
    // The window: the square of half side gate[i] about the prediction, within the image.
    const double g = gate[i];
    const int left = static_cast<int>(std::floor(predicted[i].get_u() - g)),
              top = static_cast<int>(std::floor(predicted[i].get_v() - g));
    const unsigned int side = static_cast<unsigned int>(std::ceil(2.0 * g)) + 1;
    vpDot2 searcher = dots_[i];
    configure(searcher);
    searcher.setMaxSizeSearchDistancePrecision(kSearchGridPrecision);
    std::list<vpDot2> candidates;
    searcher.searchDotsInArea(I, left, top, side, side, candidates);
    const vpDot2 *best = nullptr;
    for (const vpDot2 &c : candidates) {
      const vpImagePoint p = c.getCog();
      if (distance(p, predicted[i]) > g || nearest(predicted, p) != i)
        continue;
      if (!best || distance(p, predicted[i]) < distance(best->getCog(), predicted[i]))
        best = &c;
    }
    if (!best)
      return Stop{RunStatus::LostTracking, "dot " + std::to_string(i + 1) + " could not be found again within " +
                                               formatNumber(g) + " px of its prediction (u " +
                                               formatNumber(predicted[i].get_u()) + ", v " +
                                               formatNumber(predicted[i].get_v()) + " px; " +
                                               std::to_string(candidates.size()) + " candidates in the window)"};
    dots_[i] = *best;
    ++recoveries_;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double e = distance(dots_[i].getCog(), predicted[i]);
    sigma2_[i] = (1.0 - kSigmaForget) * sigma2_[i] + kSigmaForget * e * e;
    previous_[i] = last_[i];
    last_[i] = dots_[i].getCog();
  }
  return std::nullopt;
}

std::optional<Stop> ImageDotSensor::finish(const vpImage<unsigned char> &I, const std::vector<vpDot2> &dots,
                                           std::vector<std::array<double, 2>> &xy) const
{
  const std::size_t n = dots.size();
  xy.resize(n);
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
    std::optional<Stop> stop = start(I, cdMo, dots);
    if (!stop)
      stop = finish(I, dots, xy);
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
  renderer_.render(cMo, frame_, I_);
  std::optional<Stop> stop;
  if (frame_ == 0) {
    stop = start(I_, cMo, dots_);
    if (!stop) {
      last_.resize(dots_.size());
      for (std::size_t i = 0; i < dots_.size(); ++i)
        last_[i] = dots_[i].getCog();
      previous_ = last_;
      sigma2_.assign(dots_.size(), kSigmaStartPx * kSigmaStartPx);
    }
  } else
    stop = follow(I_);
  ++frame_;
  if (!stop)
    stop = finish(I_, dots_, m.xy);
  if (stop)
    return stop;
  stackImagePoints(m.xy, m.s);
  m.recoveries = recoveries_;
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
