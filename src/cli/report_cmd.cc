// `noisevsl report DIR`: (re)builds the results report of an experiment folder.
#include <fmt/core.h>

#include <memory>
#include <string>

#include "cli/commands.h"
#include "noisevsl/common/cancel.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/report/report.h"

namespace noisevsl::cli {

Action AddReportCommand(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand(
      "report", "Write tables, gnuplot figures, report.md and report.html of an experiment folder");
  struct Args {
    std::string dir;
    bool no_figures = false;
    bool require_figures = false;
    std::string gnuplot = "gnuplot";
    double tool_timeout_s = kDefaultToolTimeout_s;
    report::Tolerances tol;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("DIR", args->dir, "Experiment folder (with summary.json)")->required();
  cmd->add_flag("--no-figures", args->no_figures,
                "Write figure data and gnuplot scripts but do not run gnuplot");
  cmd->add_flag("--require-figures", args->require_figures,
                "Fail (exit 4) when a figure cannot be drawn");
  cmd->add_option("--gnuplot", args->gnuplot, "gnuplot program (name on PATH or path)")
      ->capture_default_str();
  cmd->add_option("--tool-timeout", args->tool_timeout_s,
                  "Seconds one gnuplot call may take before it is stopped (0 = no limit)")
      ->check(CLI::Range(0.0, 604800.0))
      ->capture_default_str();
  cmd->add_option("--tol-level-db", args->tol.level_db, "Tolerance for ΔLeq (dB)")
      ->capture_default_str();
  cmd->add_option("--tol-speed-kmh", args->tol.speed_kmh, "Tolerance for mean speeds (km/h)")
      ->capture_default_str();
  cmd->add_option("--tol-share-pp", args->tol.share_pp,
                  "Tolerance for stage shares (percentage points)")
      ->capture_default_str();
  return [args] {
    // One writer per folder: not while an experiment or a run writes into it, nor a second
    // report (common/folder_lock.h).
    Result<FolderLock> lock =
        FolderLock::Acquire(args->dir, FolderLock::Mode::kExclusive, "report");
    if (!lock.ok()) {
      fmt::print(stderr, "noisevsl report: {}\n", TerminalSafe(lock.status().message()));
      return lock.status().ExitCode();
    }
    SetToolTimeout(args->tool_timeout_s, "--tool-timeout");
    InstallCancelSignalHandlers();  // a signal ends gnuplot and the report exits 130
    report::ReportOptions options;
    options.env = Env::Default();  // the one place that picks the process's Env
    options.figures = !args->no_figures;
    options.require_figures = args->require_figures;
    options.gnuplot = args->gnuplot;
    options.tolerances = args->tol;
    auto outcome = report::BuildReport(args->dir, options);
    RestoreCancelSignalHandlers();
    if (CancelRequested() ||
        (outcome.ok() && outcome->figures_status.code() == StatusCode::kCancelled)) {
      const Status& why = !outcome.ok() ? outcome.status() : outcome->figures_status;
      fmt::print(stderr, "noisevsl report: interrupted{}\n",
                 why.ok() ? "" : ": " + TerminalSafe(why.message()));
      return exit_code::kCancelled;
    }
    if (!outcome.ok()) {
      fmt::print(stderr, "noisevsl report: {}\n", TerminalSafe(outcome.status().ToString()));
      return outcome.status().ExitCode();
    }
    for (const auto& w : outcome->warnings)
      fmt::print(stderr, "noisevsl report: warning: {}\n", TerminalSafe(w));
    int rendered = 0;
    for (const auto& f : outcome->figures.figures) rendered += f.rendered ? 1 : 0;
    fmt::print("wrote {}/report.html, {}/report.md, {} tables, {} of {} figures\n", args->dir,
               args->dir, outcome->tables.tables.size() + 1, rendered,
               outcome->figures.figures.size());
    // A figure asked for but missing: the report says so at its top, the exit status too.
    if (const auto missing = outcome->figures.Missing(); !missing.empty()) {
      fmt::print(stderr, "noisevsl report: {} of {} figures missing; the report is incomplete\n",
                 missing.size(), outcome->figures.figures.size());
      return exit_code::kExternal;
    }
    return exit_code::kOk;
  };
}

}  // namespace noisevsl::cli
