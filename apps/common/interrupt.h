// Ctrl-C for the apps (hvs-servo, hvs-fig2): SIGINT and SIGTERM only set a flag; the run checks it once per
// iteration and throws Interrupted, so the stack unwinds and every hvs::AtomicFile removes its temporary
// file; the final names are never touched. Header-only, for the apps.
#pragma once

#include <csignal>
#include <string>

#include <signal.h> // NOLINT(modernize-deprecated-headers): sigaction() is POSIX, declared here only

#include <halleyvs/exception.h>

namespace hvs_apps {

inline volatile std::sig_atomic_t g_signal = 0; // the signal received, 0 if none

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
  g_signal = sig;
}

/// Installs the handler for SIGINT and SIGTERM.
inline void installInterruptHandler()
{
  struct sigaction sa = {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// Throws Interrupted if a signal was received.
inline void throwIfInterrupted()
{
  if (g_signal != 0)
    throw Interrupted(g_signal);
}

} // namespace hvs_apps
