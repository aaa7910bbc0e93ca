// Progress of a batch of runs, on stderr, for the apps (hvs-sweep, hvs-fig2). Header-only.
//
// With done runs of total after t seconds: rate = done / t runs per second, time left = (total - done) / rate.
// On a terminal: one line redrawn in place, "[#####.....] done/total runs, R runs/s, M:SS left", ended by a
// newline when done == total. Otherwise (a scheduler's log, a pipe, a file): one plain line
// "<prefix>: done / total runs, R runs/s, M:SS left" every `period` and one when done == total. Quiet: nothing.
// Progress never goes to stdout, so what an app writes there and in its files does not change.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>

#include <unistd.h>

namespace hvs_apps {

class Progress
{
public:
  /// `prefix` starts the plain lines ("hvs-sweep", "hvs-fig2: seeds"); `tty` chooses the in-place line.
  explicit Progress(std::string prefix, bool quiet = false, bool tty = isatty(STDERR_FILENO) != 0,
                    std::chrono::steady_clock::duration period = std::chrono::seconds(5))
      : prefix_(std::move(prefix)), quiet_(quiet), tty_(tty), period_(period), t0_(std::chrono::steady_clock::now()),
        last_(t0_)
  {
  }

  /// Reports done of total runs (call it as often as wanted: plain lines come at most once per period).
  void operator()(std::size_t done, std::size_t total)
  {
    if (quiet_ || finished_)
      return;
    const auto now = std::chrono::steady_clock::now();
    const bool end = done >= total;
    if (!tty_ && !end && now - last_ < period_)
      return;
    last_ = now;
    finished_ = end;
    const double s = std::chrono::duration<double>(now - t0_).count();
    const double rate = s > 0.0 ? static_cast<double>(done) / s : 0.0;
    const std::string left = end ? clock(0.0) : rate > 0.0 ? clock(static_cast<double>(total - done) / rate) : "?";
    char line[256];
    if (tty_) {
      const int width = 30;
      const int full = total ? static_cast<int>(width * std::min(done, total) / total) : width;
      std::snprintf(line, sizeof(line), "\r%s [%s%s] %zu/%zu runs, %.1f runs/s, %s left ", prefix_.c_str(),
                    std::string(full, '#').c_str(), std::string(width - full, '.').c_str(), done, total, rate,
                    left.c_str());
      std::cerr << line << (end ? "\n" : "") << std::flush;
    } else {
      std::snprintf(line, sizeof(line), "%s: %zu / %zu runs, %.1f runs/s, %s left", prefix_.c_str(), done, total, rate,
                    left.c_str());
      std::cerr << line << std::endl;
    }
  }

  /// "M:SS", or "H:MM:SS" from one hour.
  static std::string clock(double seconds)
  {
    const long t = std::lround(seconds);
    char b[48];
    if (t >= 3600)
      std::snprintf(b, sizeof(b), "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
      std::snprintf(b, sizeof(b), "%ld:%02ld", t / 60, t % 60);
    return b;
  }

private:
  std::string prefix_;
  bool quiet_, tty_;
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point t0_, last_;
  bool finished_ = false;
};

} // namespace hvs_apps
