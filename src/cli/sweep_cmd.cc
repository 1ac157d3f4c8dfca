// noisevsl sweep --config SWEEP.toml --out DIR [--jobs J] [--force] [--plan-only] [--check]
//                [--no-report] [--emit slurm|parallel]... [--noisevsl PATH] [--slurm-* ...]
// The grid of a sweep file's axis values × scenarios × seeds, each point an experiment folder
// DIR/points/<point>/, S1 shared by points with the same calibration inputs; resumable;
// DIR/manifest.tsv of every run, DIR/sweep.csv and DIR/sweep_report.{md,html} (docs/sweeps.md);
// with --plan-only, --emit writes the job scripts of a cluster run (docs/cluster.md).
// Exit: 0 all runs ok, 2 user error, 3 I/O, 4 a run failed, 130 interrupted.
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "cli/commands.h"
#include "cli/emit_scripts.h"
#include "noisevsl/campaign/cluster.h"
#include "noisevsl/campaign/sweep.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/sweep.h"
#include "noisevsl/report/sweep_report.h"
#include "noisevsl/run/run.h"

namespace noisevsl::cli {
namespace {

struct SweepArgs {
  std::string config, out;
  int jobs = 0;
  bool force = false;
  bool plan_only = false;
  bool check = false;
  bool no_report = false;
  EmitArgs emit;
};

constexpr std::string_view kCommand = "sweep";

int Run(const SweepArgs& a) {
  if (!a.emit.emit.empty() && !a.plan_only)
    return Fail(kCommand,
                Status::InvalidInput("--emit: needs --plan-only (the scripts run the sweep)"));
  Env* env = Env::Default();  // the one place that picks the process's Env
  std::error_code ec;
  if (std::filesystem::file_size(a.config, ec) > config::kMaxSweepBytes && !ec) {
    return Fail(kCommand, Status::InvalidInput(
                              fmt::format("{}: longer than {} bytes: not a sweep file",
                                          QuoteInput(a.config, 200), config::kMaxSweepBytes)));
  }
  Result<std::string> text = env->ReadFile(a.config);
  if (!text.ok()) return Fail(kCommand, Status::InvalidInput(text.status().message()));
  Result<config::SweepSpec> spec = config::ParseSweep(*text, a.config);
  if (!spec.ok()) return Fail(kCommand, spec.status());
  Result<config::SweepBase> base = config::LoadSweepBase(*spec, a.config, env);
  if (!base.ok()) return Fail(kCommand, base.status());
  Result<std::vector<config::SweepPoint>> points = config::ExpandSweep(*spec, *base, env);
  if (!points.ok()) return Fail(kCommand, points.status());
  const std::vector<std::size_t> owners = campaign::CalibrationOwners(*points);
  std::size_t groups = 0;
  for (std::size_t i = 0; i < owners.size(); ++i) groups += owners[i] == i ? 1 : 0;
  fmt::print("{}: {} points, {} calibration group(s)\n", TerminalSafe(a.config), points->size(),
             groups);
  if (a.check) {
    for (std::size_t i = 0; i < points->size(); ++i) {
      const config::SweepPoint& p = (*points)[i];
      std::string labels;
      for (std::size_t k = 0; k < p.labels.size(); ++k)
        labels += fmt::format("{}{} = {}", k ? ", " : "", spec->axes[k].key, p.labels[k]);
      fmt::print("  {}  {}  S1 from {}\n", p.name, TerminalSafe(labels), (*points)[owners[i]].name);
    }
    return exit_code::kOk;
  }
  if (a.out.empty())
    return Fail(kCommand, Status::InvalidInput("--out: an output folder is required"));
  Result<campaign::EmitOptions> eo =  // before anything is written
      EmitOptionsFor(a.emit, AbsolutePath(a.out), AbsolutePath(a.config));
  if (!eo.ok()) return Fail(kCommand, eo.status());
  sim::SimulatorBackend* backend = SumoBackendOrNull();
  if (backend == nullptr)
    return Fail(kCommand, Status::InvalidInput("this noisevsl was built without SUMO"));
  SetToolTimeout((*points)[0].scenario.experiment.tool_timeout_s, "experiment.tool_timeout_s");

  campaign::SweepOptions o;
  o.out_dir = a.out;
  o.jobs = a.jobs;
  o.force = a.force;
  o.plan_only = a.plan_only;
  o.env = env;
  o.backend = backend;
  std::string resume =
      "noisevsl sweep --config " + ShellQuote(a.config) + " --out " + ShellQuote(a.out);
  if (a.jobs > 0) resume += fmt::format(" --jobs {}", a.jobs);
  o.resume_command = resume;
  if (spec->base != config::kBuiltinPaper) o.config_base = base->dir;
  std::optional<FolderLock> lock;
  o.lock_folder = [&lock](const std::string& dir) -> Status {
    Result<FolderLock> l = FolderLock::Acquire(dir, FolderLock::Mode::kExclusive, "sweep");
    if (!l.ok()) return l.status();
    lock.emplace(std::move(*l));
    return Status::Ok();
  };
  Result<campaign::SweepResult> r = campaign::RunSweep(*spec, *text, *points, o, &run::RunOne);
  if (!r.ok()) return Fail(kCommand, r.status());
  if (a.plan_only) {
    fmt::print("{}/manifest.tsv: {} runs\n", a.out, r->planned_runs);
    if (a.emit.emit.empty()) return exit_code::kOk;
    Result<results::Manifest> manifest = campaign::ReadManifest(eo->dir + "/manifest.tsv", env);
    if (!manifest.ok()) return Fail(kCommand, manifest.status());
    if (Status st = WriteEmittedScripts(a.emit, *eo, *manifest, env); !st.ok())
      return Fail(kCommand, st);
    return exit_code::kOk;
  }
  if (r->cancelled) return exit_code::kCancelled;
  if (!a.no_report) {
    report::SweepReportOptions ro;
    ro.env = env;
    if (!points->empty()) {  // the base's grid: does the initial descent reach the window?
      const config::Scenario& base_sc = points->front().scenario;
      ro.control_interval_s = base_sc.control.interval_s;
      ro.num_stages = static_cast<int>(base_sc.control.stages.size());
      ro.discard_s = base_sc.evaluation.discard_h * 3600.0;
    }
    if (Status rs = report::WriteSweepReport(a.out, ro); !rs.ok()) {
      fmt::print(stderr, "noisevsl sweep: report: {}\n", TerminalSafe(rs.message()));
      if (r->failed == 0) return rs.ExitCode();
    }
  }
  fmt::print("sweep: {} runs: {} done now, {} already complete, {} failed; {}/sweep.csv\n",
             r->planned_runs, r->completed, r->skipped, r->failed, a.out);
  return r->failed > 0 ? exit_code::kExternal : exit_code::kOk;
}

}  // namespace

Action AddSweepCommand(CLI::App& root) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = root.add_subcommand(
      "sweep", "Run a sweep file's grid of configurations x scenarios x seeds (resumable)");
  cmd->add_option("--config", args->config, "Sweep file TOML (docs/sweeps.md)")->required();
  cmd->add_option("--out", args->out, "Sweep folder DIR");
  cmd->add_option("--jobs,-j", args->jobs, "Runs at a time (default: number of cores)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--force", args->force,
                "If DIR holds another sweep or configuration, delete its runs and start anew");
  cmd->add_flag("--plan-only", args->plan_only,
                "Write the folders, DIR/manifest.tsv and the calibrations computable now; run "
                "nothing (for `noisevsl run --manifest`)");
  cmd->add_flag("--no-report", args->no_report,
                "Do not write DIR/sweep_report.md and .html after sweep.csv");
  cmd->add_flag("--check", args->check, "Validate the sweep file and list its points; run nothing");
  AddEmitOptions(cmd, &args->emit);
  return [args] { return Run(*args); };
}

}  // namespace noisevsl::cli
