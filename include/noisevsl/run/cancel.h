// Cooperative cancellation of runs and experiments (SIGINT / SIGTERM), and the watchdog
// that ends a `noisevsl run` whose simulation does not stop by itself.
//
// The flag lives in common/cancel.h (external tools waited for in common/subprocess.h
// poll it too); this header re-exports it under noisevsl::experiment.
#pragma once

#include <signal.h>

#include <atomic>
#include <string>

#include "noisevsl/common/cancel.h"

namespace noisevsl::run {

using noisevsl::CancelRequested;
using noisevsl::CancelSignalHandlersInstalled;
using noisevsl::g_cancel_requested;
using noisevsl::g_cancel_signal;
using noisevsl::g_cancel_signals;
using noisevsl::InstallCancelSignalHandlers;
using noisevsl::RequestCancel;
using noisevsl::ResetCancel;
using noisevsl::RestoreCancelSignalHandlers;

// Watches one in-process run (`noisevsl run`; libsumo steps in this process, so a hung
// step cannot be interrupted cooperatively). A SIGALRM timer (every 250 ms, SA_RESTART;
// no thread, so the process stays single-threaded and keeps glibc's single-thread fast
// paths — a watchdog thread cost 1.5–3 % of a 25 h run, bench/ab.sh):
//  - past time_limit_s (> 0): sets timed_out() and requests cancellation, so the run loop
//    stops at its next step and the caller reports a time-out (kExternal);
//  - after a cancellation (signal or time-out), if the run has not returned within
//    grace_s, or at a second SIGINT/SIGTERM: writes `message_prefix` and why to stderr and
//    ends the process with _exit (130 after a signal, 4 after a time-out).
// The destructor stops the timer and restores SIGALRM. One at a time per process. A pool
// child does not use it: the experiment parent enforces the run limit and the second
// signal itself (experiment/pool.h).
class RunWatchdog {
 public:
  RunWatchdog(double time_limit_s, double grace_s, std::string message_prefix);
  RunWatchdog(const RunWatchdog&) = delete;
  RunWatchdog& operator=(const RunWatchdog&) = delete;
  ~RunWatchdog();
  [[nodiscard]] bool timed_out() const;

 private:
  struct sigaction old_action_ {};
};

}  // namespace noisevsl::run
