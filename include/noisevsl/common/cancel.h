// Process-wide cooperative cancellation (SIGINT / SIGTERM).
//
// One flag for the whole process. The handlers installed by InstallCancelSignalHandlers()
// set it; long operations (RunOne's simulation loop, the experiment's scheduler, a
// child tool waited for by RunTool, common/subprocess.h) poll CancelRequested() and stop,
// returning Status::Cancelled (exit code 130). The flag and counters are lock-free
// std::atomic, so setting them from a signal handler is safe.
#pragma once

#include <atomic>

namespace noisevsl {

// True once SIGINT/SIGTERM arrived (or RequestCancel was called).
inline std::atomic<bool> g_cancel_requested{false};
// Number of SIGINT/SIGTERM received since the handlers were installed (a second one makes
// the experiment kill its children instead of waiting for them, and ends a hung `run`).
inline std::atomic<int> g_cancel_signals{0};
// The last signal number received (0 = none).
inline std::atomic<int> g_cancel_signal{0};

inline bool CancelRequested() { return g_cancel_requested.load(std::memory_order_relaxed); }
inline void RequestCancel() { g_cancel_requested.store(true, std::memory_order_relaxed); }
// Clears the flag and the counters (tests; a new experiment in the same process).
inline void ResetCancel() {
  g_cancel_requested.store(false);
  g_cancel_signals.store(0);
  g_cancel_signal.store(0);
}

// Installs handlers for SIGINT and SIGTERM that set the flag (no SA_RESTART, so blocking
// calls return EINTR). Keeps the previous handlers for RestoreCancelSignalHandlers().
void InstallCancelSignalHandlers();
void RestoreCancelSignalHandlers();
// True between InstallCancelSignalHandlers() and RestoreCancelSignalHandlers().
bool CancelSignalHandlersInstalled();

}  // namespace noisevsl
