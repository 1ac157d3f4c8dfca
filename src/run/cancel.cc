#include "noisevsl/run/cancel.h"

#include <fmt/core.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <utility>

namespace noisevsl::run {

namespace {

// The watchdog's state, read by the SIGALRM handler: only atomics, a monotonic clock and
// messages formatted before the timer starts (async-signal-safe).
struct WatchdogState {
  double start_s = 0, time_limit_s = 0, grace_s = 0;
  std::atomic<bool> timed_out{false};
  std::atomic<bool> cancel_seen{false};
  std::atomic<double> cancel_at_s{0};
  std::string timeout_line, signal_again_line, grace_line;
};
WatchdogState g_watchdog;

double MonotonicS() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void OnAlarm(int /*sig*/) {
  const int saved_errno = errno;
  WatchdogState& w = g_watchdog;
  const double now = MonotonicS();
  if (w.time_limit_s > 0 && now - w.start_s > w.time_limit_s && !w.timed_out.load() &&
      !CancelRequested()) {
    w.timed_out.store(true);
    RequestCancel();
  }
  if (CancelRequested()) {
    if (!w.cancel_seen.load()) {
      w.cancel_seen.store(true);
      w.cancel_at_s.store(now);
    }
    const bool second_signal = g_cancel_signals.load() >= 2;
    if (second_signal || now - w.cancel_at_s.load() > w.grace_s) {
      const bool by_timeout = w.timed_out.load() && g_cancel_signals.load() == 0;
      const std::string& line = by_timeout      ? w.timeout_line
                                : second_signal ? w.signal_again_line
                                                : w.grace_line;
      (void)!::write(STDERR_FILENO, line.data(), line.size());
      ::_exit(by_timeout ? 4 : 130);
    }
  }
  errno = saved_errno;
}

void SetTimer(long usec) {
  itimerval t{};
  t.it_interval.tv_usec = usec;
  t.it_value.tv_usec = usec;
  (void)::setitimer(ITIMER_REAL, &t, nullptr);
}

}  // namespace

RunWatchdog::RunWatchdog(double time_limit_s, double grace_s, std::string message_prefix) {
  WatchdogState& w = g_watchdog;
  w.start_s = MonotonicS();
  w.time_limit_s = time_limit_s;
  w.grace_s = grace_s;
  w.timed_out.store(false);
  w.cancel_seen.store(false);
  w.timeout_line = fmt::format(
      "{}: external tool failed: the run exceeded its time limit of {:g} s "
      "(experiment.run_timeout_s) and did not "
      "stop within {:g} s; ended\n",
      message_prefix, time_limit_s, grace_s);
  w.signal_again_line =
      fmt::format("{}: interrupted: signalled again; ended without cleaning up the run folder\n",
                  message_prefix);
  w.grace_line = fmt::format(
      "{}: interrupted: did not stop within {:g} s; ended without cleaning up the run folder\n",
      message_prefix, grace_s);
  struct sigaction sa {};
  sa.sa_handler = &OnAlarm;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGALRM, &sa, &old_action_);
  SetTimer(250000);
}

RunWatchdog::~RunWatchdog() {
  SetTimer(0);
  ::sigaction(SIGALRM, &old_action_, nullptr);
}

bool RunWatchdog::timed_out() const { return g_watchdog.timed_out.load(); }

}  // namespace noisevsl::run
