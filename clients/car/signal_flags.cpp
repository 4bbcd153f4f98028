#include "clients/car/signal_flags.hpp"

#include <poll.h>
#include <pthread.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace pitwall::car {
namespace {

// A handler may only touch lock-free atomics (or volatile sig_atomic_t).
std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_reload{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "signal flags must be lock-free");

extern "C" void onStopSignal(int sig) {
  g_stop_signal.store(sig, std::memory_order_relaxed);
}

extern "C" void onReloadSignal(int) {
  g_reload.store(true, std::memory_order_relaxed);
}

sigset_t handledSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

void install(int sig, void (*handler)(int), int flags) {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = flags;
  sigaction(sig, &sa, nullptr);
}

bool signalCaught() {
  return g_stop_signal.load(std::memory_order_relaxed) != 0 ||
         g_reload.load(std::memory_order_relaxed);
}

}  // namespace

void installSignalHandlers() {
  install(SIGINT, onStopSignal, 0);
  install(SIGTERM, onStopSignal, 0);
  install(SIGHUP, onReloadSignal, SA_RESTART);
  // A parent may hand over a blocked mask; these must reach their handlers.
  const sigset_t handled = handledSignals();
  pthread_sigmask(SIG_UNBLOCK, &handled, nullptr);
  // A closed stdout is a write error the loop reports, not a reason to die.
  std::signal(SIGPIPE, SIG_IGN);
}

int stopSignal() {
  return g_stop_signal.load(std::memory_order_relaxed);
}

bool takeReloadRequest() {
  return g_reload.exchange(false, std::memory_order_relaxed);
}

bool waitForInputOrWake(int fd, int wake_fd) {
  const sigset_t handled = handledSignals();
  sigset_t before;
  pthread_sigmask(SIG_BLOCK, &handled, &before);
  bool readable = false;
  if (!signalCaught()) {
    pollfd p[2] = {{fd, POLLIN, 0}, {wake_fd, POLLIN, 0}};
    // `before` does not block them (installSignalHandlers() unblocked them): a signal pending
    // now or coming during the wait interrupts it. A negative wake_fd is ignored by ppoll.
    const int rc = ppoll(p, 2, nullptr, &before);
    const bool woken = rc > 0 && (p[1].revents & POLLIN) != 0;
    readable = !woken && (rc > 0 || (rc < 0 && errno != EINTR));
  }
  pthread_sigmask(SIG_SETMASK, &before, nullptr);
  return readable;
}

}  // namespace pitwall::car
