// The cost of hvs::DotTracker against plain vpDot2 (issue 35, item 5; docs/performance.md): the same frames tracked
// by one vpDot2 per dot (initTracking(I, seed), then track()) and by DotTracker (its defaults, and
// gray_level_centroid = false), ViSP's recorded mire-2 sequence (4 dots) at its 384 x 288 and upscaled to 640 x 480
// (vpImageTools::resize, bilinear, 5/3 in both directions: the same scene as a VGA camera sees it, each dot 2.8 times
// the pixels). The frames are read into memory first; each repetition times both trackers over the frames that both
// track, in alternating order (plain first on even repetitions), in the thread's CPU time, and gives one ratio; the
// table has the medians over the repetitions and the ratios' interquartile range. No frame is written.
//   build/apps/studies/tracker_cost_study VISP_IMAGES_DIR [REPETITIONS (default 31)]
// Linked with halleyvs::core alone.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImageTools.h>
#include <visp3/io/vpImageIo.h>

#include <halleyvs/dot_tracker.h>

namespace {

double cpuSeconds()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

// Plain vpDot2 over frames[0..n): CPU seconds of the track() calls; sets n to the frames tracked when it loses a dot;
// each frame's CPU seconds into per_frame when given.
double timePlain(const std::vector<vpImage<unsigned char>> &frames, const std::vector<vpImagePoint> &seeds,
                 std::size_t &n, std::vector<double> *per_frame = nullptr)
{
  std::vector<vpDot2> dots(seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i)
    dots[i].initTracking(frames[0], seeds[i]);
  const double t0 = cpuSeconds();
  for (std::size_t k = 1; k < n; ++k) {
    try {
      const double t = per_frame ? cpuSeconds() : 0.0;
      for (vpDot2 &d : dots)
        d.track(frames[k]);
      if (per_frame)
        per_frame->push_back(cpuSeconds() - t);
    } catch (const vpException &) {
      n = k;
      break;
    }
  }
  return cpuSeconds() - t0;
}

// The same with DotTracker under p; each frame's CPU seconds into per_frame when given.
double timeTracker(const std::vector<vpImage<unsigned char>> &frames, const std::vector<vpImagePoint> &seeds,
                   const hvs::DotTrackerParams &p, std::size_t &n, unsigned int &recoveries,
                   std::vector<double> *per_frame = nullptr)
{
  hvs::DotTracker tracker(p);
  tracker.initTracking(frames[0], seeds);
  const double t0 = cpuSeconds();
  for (std::size_t k = 1; k < n; ++k) {
    try {
      const double t = per_frame ? cpuSeconds() : 0.0;
      tracker.track(frames[k]);
      if (per_frame)
        per_frame->push_back(cpuSeconds() - t);
    } catch (const vpException &) {
      n = k;
      break;
    }
  }
  const double t = cpuSeconds() - t0;
  recoveries = tracker.getRecoveries();
  return t;
}

} // namespace

int main(int argc, char **argv)
{
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: tracker_cost_study VISP_IMAGES_DIR [REPETITIONS]\n";
    return 2;
  }
  const std::string dir = std::string(argv[1]) + "/mire-2";
  const int reps = argc > 2 ? std::atoi(argv[2]) : 31;
  if (reps < 1) {
    std::cerr << "tracker_cost_study: REPETITIONS must be an integer >= 1, got " << argv[2] << "\n";
    return 2;
  }
  try {
    std::vector<vpImage<unsigned char>> small, vga;
    small.reserve(501);
    vga.reserve(501);
    for (int k = 1; k <= 501; ++k) {
      std::ostringstream s;
      s << dir << "/image." << std::setw(4) << std::setfill('0') << k << ".pgm";
      small.emplace_back();
      vpImageIo::read(small.back(), s.str());
      vga.emplace_back();
      vpImageTools::resize(small.back(), vga.back(), 640, 480, vpImageTools::INTERPOLATION_LINEAR);
    }
    // mire-2's four small dots in frame 1 (tests/sequence_check.h), (v, u); at 640 x 480 scaled by 5/3.
    const std::vector<vpImagePoint> seeds = {vpImagePoint(179, 85), vpImagePoint(167, 215), vpImagePoint(248, 242),
                                             vpImagePoint(266, 93)};
    std::vector<vpImagePoint> seeds_vga;
    seeds_vga.reserve(seeds.size());
    for (const vpImagePoint &s : seeds)
      seeds_vga.emplace_back(std::round(s.get_i() * 5.0 / 3.0), std::round(s.get_j() * 5.0 / 3.0));
    hvs::DotTrackerParams binarised;
    binarised.gray_level_centroid = false;
    std::cout
        << "| frames | DotTracker | frames tracked | re-detections | vpDot2 per frame (ms) | DotTracker per frame "
           "(ms) | ratio (median, IQR) |\n|---|---|---|---|---|---|---|\n";
    std::ostringstream profile;
    for (int res = 0; res < 2; ++res) {
      const std::vector<vpImage<unsigned char>> &frames = res == 0 ? small : vga;
      const std::vector<vpImagePoint> &sd = res == 0 ? seeds : seeds_vga;
      for (int setting = 0; setting < 2; ++setting) {
        const hvs::DotTrackerParams p = setting == 0 ? hvs::DotTrackerParams() : binarised;
        // The frames both track (a dry run of each).
        std::size_t n = frames.size();
        unsigned int recoveries = 0;
        std::vector<double> plain_frame, per_frame;
        timePlain(frames, sd, n, &plain_frame);
        timeTracker(frames, sd, p, n, recoveries, &per_frame);
        // Where the time goes: the frames that cost over 10 times the median frame.
        const double typical = median(per_frame);
        double slow_time = 0.0, total = 0.0;
        std::string slow;
        for (std::size_t k = 0; k < per_frame.size(); ++k) {
          total += per_frame[k];
          if (per_frame[k] > 10.0 * typical) {
            slow_time += per_frame[k];
            slow += (slow.empty() ? "" : ", ") + std::to_string(k + 2);
          }
        }
        profile << frames[0].getWidth() << " x " << frames[0].getHeight() << ", "
                << (setting == 0 ? "defaults" : "binarised") << " (dry run): median frame " << std::fixed
                << std::setprecision(4) << 1e3 * typical << " ms (vpDot2 " << 1e3 * median(plain_frame)
                << " ms); frames over 10 times that: " << (slow.empty() ? "none" : slow) << ", " << std::setprecision(1)
                << 100.0 * slow_time / total << " % of the time\n";
        std::vector<double> plain, tracker, ratio;
        for (int r = 0; r < reps; ++r) {
          std::size_t m = n;
          double a = 0, b = 0;
          if (r % 2 == 0) {
            a = timePlain(frames, sd, m);
            b = timeTracker(frames, sd, p, m, recoveries);
          } else {
            b = timeTracker(frames, sd, p, m, recoveries);
            a = timePlain(frames, sd, m);
          }
          if (m != n)
            throw vpException(vpException::fatalError, "a tracker lost a dot on a timed repetition");
          plain.push_back(1e3 * a / static_cast<double>(n - 1));
          tracker.push_back(1e3 * b / static_cast<double>(n - 1));
          ratio.push_back(b / a);
        }
        std::cout << std::fixed << std::setprecision(4) << "| " << frames[0].getWidth() << " x "
                  << frames[0].getHeight() << " | " << (setting == 0 ? "defaults" : "binarised") << " | 1.." << n
                  << " | " << recoveries << " | " << median(plain) << " | " << median(tracker) << " | "
                  << std::setprecision(2) << median(ratio) << " (" << quantile(ratio, 0.25) << "-"
                  << quantile(ratio, 0.75) << ") |\n";
      }
    }
    std::cout << profile.str();
  } catch (const vpException &e) {
    std::cerr << "tracker_cost_study: " << e.getStringMessage() << "\n";
    return 1;
  }
  return 0;
}
