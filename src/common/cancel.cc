#include "noisevsl/common/cancel.h"

#include <csignal>

namespace noisevsl {
namespace {

struct sigaction g_old_int {};
struct sigaction g_old_term {};
std::atomic<bool> g_installed{false};

extern "C" void OnCancelSignal(int sig) {
  g_cancel_signal.store(sig, std::memory_order_relaxed);
  g_cancel_signals.fetch_add(1, std::memory_order_relaxed);
  g_cancel_requested.store(true, std::memory_order_relaxed);
}

void InstallOne(int sig, struct sigaction* old) {
  struct sigaction sa {};
  sa.sa_handler = OnCancelSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll/sleep return EINTR
  sigaction(sig, &sa, old);
}

}  // namespace

void InstallCancelSignalHandlers() {
  if (g_installed.load()) {  // again: keep the first previous handlers
    InstallOne(SIGINT, nullptr);
    InstallOne(SIGTERM, nullptr);
    return;
  }
  InstallOne(SIGINT, &g_old_int);
  InstallOne(SIGTERM, &g_old_term);
  g_installed.store(true);
}

void RestoreCancelSignalHandlers() {
  if (!g_installed.load()) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_installed.store(false);
}

bool CancelSignalHandlersInstalled() { return g_installed.load(); }

}  // namespace noisevsl
