// Ctrl-C for the apps (hvs-servo, hvs-fig2, hvs-sweep): SIGINT and SIGTERM set a flag, which the runs check once per
// iteration: they throw Interrupted, the stack unwinds, every hvs::OutputFile removes its temporary file, and the
// final names are never touched. Where no check comes in time (a long step between iterations: the rest frames
// before the pose filter starts, s* taught from many frames, reading the parts of a large merge), a watchdog thread
// ends the process kGrace after the signal: it removes every unfinished temporary file
// (hvs::discardUnfinishedFiles()), interrupts a running plot script, prints the same line and _exit()s with
// 128 + signal. Either way the app stops within a second of the signal and writes nothing partial.
// Header-only, for the apps.
#pragma once

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <string>
#include <thread>

#include <fcntl.h>
#include <signal.h> // NOLINT(modernize-deprecated-headers): sigaction() is POSIX, declared here only
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/simulation.h>

namespace hvs_apps {

inline volatile std::sig_atomic_t g_signal = 0;  // the signal received, 0 if none
inline volatile std::sig_atomic_t g_child = 0;   // the plot script running (its pid), 0 if none
inline int g_wake[2] = {-1, -1};                 // the handler writes a byte to g_wake[1], the watchdog reads it
constexpr std::chrono::milliseconds kGrace{500}; // the cooperative stop's time before the watchdog ends the process

/// Thrown when SIGINT or SIGTERM was received; the app exits with 128 + signal().
class Interrupted : public hvs::Exception
{
public:
  explicit Interrupted(int sig)
      : hvs::Exception(vpException::fatalError, std::string("interrupted by ") +
                                                    (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                                                    "; unfinished output files were discarded"),
        sig_(sig)
  {
  }
  int signal() const { return sig_; }

private:
  int sig_;
};

extern "C" inline void onSignal(int sig)
{
  if (g_signal == 0)
    g_signal = sig;
  const int saved = errno; // write() is async-signal-safe; errno is the interrupted code's
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(g_wake[1], &byte, 1);
  errno = saved;
}

/// The watchdog (see the file comment); `app` prefixes its line ("hvs-sweep: interrupted by SIGTERM; ...").
inline void watchdog(const std::string &app)
{
  char byte = 0;
  while (::read(g_wake[0], &byte, 1) < 0 && errno == EINTR) {
  }
  if (const pid_t child = g_child; child > 0)
    ::kill(child, SIGINT); // Python: KeyboardInterrupt, its temporary file removed by its own `finally`
  const auto end = std::chrono::steady_clock::now() + kGrace;
  while (std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (const pid_t child = g_child; child > 0 && ::waitpid(child, nullptr, WNOHANG) == child)
      g_child = 0;
  }
  hvs::discardUnfinishedFiles(); // from here on no file is created, committed or removed: the process ends
  if (const pid_t child = g_child; child > 0)
    ::kill(child, SIGKILL);
  const std::string line = app + ": " + Interrupted(g_signal).getStringMessage() + "\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
  ::_exit(128 + g_signal);
}

/// Installs the handler for SIGINT and SIGTERM, ignores SIGPIPE and starts the watchdog. `app` names the app in the
/// watchdog's line.
inline void installInterruptHandler(const std::string &app)
{
  if (::pipe2(g_wake, O_CLOEXEC) != 0)
    throw hvs::Exception(vpException::fatalError, app + ": cannot create a pipe (" + std::strerror(errno) + ")");
  std::thread(watchdog, app).detach();
  struct sigaction sa = {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // An output FIFO or pipe whose reader has gone: the write fails with EPIPE and the app says so (exit 1), instead
  // of the process ending silently on SIGPIPE.
  struct sigaction ignore = {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, nullptr);
}

/// Throws Interrupted if a signal was received.
inline void throwIfInterrupted()
{
  if (g_signal != 0)
    throw Interrupted(g_signal);
}

} // namespace hvs_apps
