#include "noisevsl/experiment/cancel.h"

#include <csignal>

namespace noisevsl::experiment {
namespace {

struct sigaction g_old_int {};
struct sigaction g_old_term {};
bool g_installed = false;

extern "C" void OnCancelSignal(int sig) {
  g_cancel_signal.store(sig, std::memory_order_relaxed);
  g_cancel_signals.fetch_add(1, std::memory_order_relaxed);
  g_cancel_requested.store(true, std::memory_order_relaxed);
}

}  // namespace

void InstallCancelSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnCancelSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll/sleep return EINTR
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  if (!g_installed) {
    g_old_int = old_int;
    g_old_term = old_term;
    g_installed = true;
  }
}

void RestoreCancelSignalHandlers() {
  if (!g_installed) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_installed = false;
}

}  // namespace noisevsl::experiment
