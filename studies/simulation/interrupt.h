#pragma once
// A request to stop, raised by SIGINT or SIGTERM and honoured between samples of a trial and
// between work items, so that a long campaign stops within a second and keeps what it finished.
//
// The signal handler only stores the signal number (an atomic int, which is async-signal-safe);
// the work notices it at its next check and unwinds with Interrupted, which the command line
// turns into a table marked "complete": false and the exit code 128 + signal (130, 143).

#include <csignal>
#include <stdexcept>

namespace uvms {

/// Thrown where work stops because a stop was requested; carries the signal.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Records the request. Async-signal-safe.
void RequestInterrupt(int signal) noexcept;
/// Whether a stop was requested, and by which signal (0 when none).
bool InterruptRequested() noexcept;
int InterruptSignal() noexcept;
/// Throws Interrupted when a stop was requested.
void ThrowIfInterrupted();
/// Installs RequestInterrupt as the handler of SIGINT and SIGTERM. The first signal asks for a
/// clean stop; a second one of the same kind ends the process at once (the default action).
void InstallInterruptHandlers();
/// Forgets a request (a host process that goes on after a stop, such as Python).
void ClearInterrupt() noexcept;

/// SIGINT as a stop request for the lifetime of the object, in a process that has its own
/// handler (Python's raises KeyboardInterrupt, but only once the work returns to the
/// interpreter, which a campaign with the GIL released never does). The constructor clears an
/// earlier request and installs RequestInterrupt, the destructor puts the previous handler
/// back and clears the request, so that the host sees the signal once, as the caller chooses to
/// report it. Construct it on the thread the host handles signals on (Python's main thread); a
/// second signal during the clean stop only repeats the request.
class ScopedInterruptHandler {
 public:
  ScopedInterruptHandler();
  ~ScopedInterruptHandler();
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;

 private:
  struct sigaction previous_ {};
};

}  // namespace uvms
