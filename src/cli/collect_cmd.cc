// noisevsl collect DIR [--calibration] [--no-report]
// After the runs of DIR/manifest.tsv (docs/cluster.md): calibration.json, then summary.json,
// summary_runs.csv and the report, as `noisevsl experiment` writes them. --calibration: only
// calibration.json (between the calibration scenario's runs and the runs that wait for it).
// Exit: 0 ok, 2 user error, 3 I/O, 4 a run is not complete, 75 (--calibration) a calibration
// run is not complete yet.
#include <fmt/core.h>

#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "noisevsl/campaign/cluster.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/report/report.h"

namespace noisevsl::cli {
namespace {

struct CollectArgs {
  std::string dir;
  bool calibration = false;
  bool no_report = false;
};

constexpr std::string_view kCommand = "collect";

int Run(const CollectArgs& a) {
  Env* env = Env::Default();  // the one place that picks the process's Env
  // One writer of the experiment-level files: not while a run, an experiment or a report
  // works in DIR (common/folder_lock.h).
  Result<FolderLock> lock = FolderLock::Acquire(a.dir, FolderLock::Mode::kExclusive, "collect");
  if (!lock.ok()) return Fail(kCommand, lock.status());
  Result<results::Manifest> manifest = campaign::ReadManifest(a.dir + "/manifest.tsv", env);
  if (!manifest.ok()) return Fail(kCommand, manifest.status());
  Result<campaign::CollectOutcome> out = campaign::Collect(a.dir, *manifest, a.calibration, env);
  if (!out.ok()) return Fail(kCommand, out.status());
  if (a.calibration) {
    if (!out->ready) {
      std::fflush(stdout);
      fmt::print(stderr, "noisevsl collect: cannot calibrate yet: {}\n",
                 TerminalSafe(out->not_ready));
      return campaign::kExitNotReady;
    }
    fmt::print("{}: calibration written\n", a.dir);
    return exit_code::kOk;
  }
  fmt::print("{}: {} runs, {} complete, {} not complete; summary.json written\n", a.dir, out->runs,
             out->complete, out->incomplete);
  int rc = 0;
  if (!a.no_report) {
    for (const std::string& folder : out->summaries) {
      Result<std::string> path =
          folder.empty() ? Result<std::string>(a.dir)
                         : JoinInside(a.dir, std::string_view(folder).substr(0, folder.size() - 1));
      if (!path.ok()) return Fail(kCommand, path.status());
      report::ReportOptions ro;
      ro.env = env;
      if (Status rs = report::WriteReport(*path, ro); !rs.ok()) {
        fmt::print(stderr, "noisevsl collect: report: {}\n", TerminalSafe(rs.message()));
        if (rc == 0) rc = rs.ExitCode();
      }
    }
  }
  if (out->incomplete > 0) {
    fmt::print(stderr, "noisevsl collect: {} run(s) not complete (see {}/summary.json)\n",
               out->incomplete, a.dir);
    return exit_code::kExternal;
  }
  return rc;
}

}  // namespace

Action AddCollectCommand(CLI::App& root) {
  auto a = std::make_shared<CollectArgs>();
  CLI::App* cmd = root.add_subcommand(
      "collect",
      "After the runs of DIR/manifest.tsv: calibration.json, summary.json and the report");
  cmd->add_option("DIR", a->dir, "Experiment folder with manifest.tsv")->required();
  cmd->add_flag("--calibration", a->calibration,
                "Only calibration.json (exit 75 while a calibration run is not complete)");
  cmd->add_flag("--no-report", a->no_report, "Do not write the report after the summary");
  return [a] { return Run(*a); };
}

}  // namespace noisevsl::cli
