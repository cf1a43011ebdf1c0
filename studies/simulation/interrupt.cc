#include "studies/simulation/interrupt.h"

#include <atomic>
#include <csignal>
#include <string>

namespace uvms {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may store only lock-free");

extern "C" void HandleStopSignal(int signal) { RequestInterrupt(signal); }

}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error("interrupted by signal " + std::to_string(signal)), signal_(signal) {}

void RequestInterrupt(int signal) noexcept { g_signal.store(signal, std::memory_order_relaxed); }

bool InterruptRequested() noexcept { return g_signal.load(std::memory_order_relaxed) != 0; }

int InterruptSignal() noexcept { return g_signal.load(std::memory_order_relaxed); }

void ThrowIfInterrupted() {
  if (const int signal = InterruptSignal(); signal != 0) throw Interrupted(signal);
}

void ClearInterrupt() noexcept { g_signal.store(0, std::memory_order_relaxed); }

ScopedInterruptHandler::ScopedInterruptHandler() {
  ClearInterrupt();
  struct sigaction action {};
  action.sa_handler = HandleStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &previous_);
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
  sigaction(SIGINT, &previous_, nullptr);
  ClearInterrupt();
}

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = HandleStopSignal;
  sigemptyset(&action.sa_mask);
  // Restarted system calls: a signal during a write must not make the write fail. The handler
  // runs once: SA_RESETHAND puts back the default action, so a second Ctrl-C kills at once, for
  // a user who does not want to wait for the clean stop.
  action.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace uvms
