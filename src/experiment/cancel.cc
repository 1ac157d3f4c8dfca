#include "noisevsl/experiment/cancel.h"

#include <unistd.h>

#include <chrono>
#include <utility>

#include <fmt/core.h>

namespace noisevsl::experiment {

RunWatchdog::RunWatchdog(double time_limit_s, double grace_s, std::string message_prefix)
    : time_limit_s_(time_limit_s), grace_s_(grace_s), prefix_(std::move(message_prefix)) {
  thread_ = std::thread([this] { Loop(); });
}

RunWatchdog::~RunWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void RunWatchdog::Loop() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  Clock::time_point cancel_at{};
  bool cancel_seen = false;
  std::unique_lock<std::mutex> lock(mu_);
  while (!cv_.wait_for(lock, std::chrono::milliseconds(100), [this] { return stop_; })) {
    const Clock::time_point now = Clock::now();
    const double elapsed_s = std::chrono::duration<double>(now - start).count();
    if (time_limit_s_ > 0 && elapsed_s > time_limit_s_ && !timed_out_.load() &&
        !CancelRequested()) {
      timed_out_.store(true);
      RequestCancel();
    }
    if (!CancelRequested()) continue;
    if (!cancel_seen) {
      cancel_seen = true;
      cancel_at = now;
    }
    const bool second_signal = g_cancel_signals.load() >= 2;
    if (second_signal || std::chrono::duration<double>(now - cancel_at).count() > grace_s_) {
      const bool by_timeout = timed_out_.load() && g_cancel_signals.load() == 0;
      const std::string line =
          by_timeout
              ? fmt::format(
                    "{}: external tool failed: the run exceeded its time limit of {:g} s "
                    "(experiment.run_timeout_s) and did not "
                    "stop within {:g} s; ended\n",
                    prefix_, time_limit_s_, grace_s_)
              : fmt::format("{}: interrupted: {}; ended without cleaning up the run folder\n",
                            prefix_,
                            second_signal ? "signalled again"
                                          : fmt::format("did not stop within {:g} s", grace_s_));
      (void)!::write(STDERR_FILENO, line.data(), line.size());
      ::_exit(by_timeout ? 4 : 130);
    }
  }
}

}  // namespace noisevsl::experiment
