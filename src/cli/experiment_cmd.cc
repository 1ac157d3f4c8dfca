// noisevsl experiment [--config FILE] [--out DIR] [--seeds N] [--jobs J] [--scenarios S1,S3]
//                     [--force] [--no-report]
// Every (scenario, seed) of the configuration, each in its own process, resumable
// (docs/running.md). Exit: 0 all runs ok, 2 user error, 3 I/O, 4 a run failed, 130 interrupted.
// Built without SUMO (NOISEVSL_WITH_SUMO off): exit 2, "this noisevsl was built without SUMO".
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/report/report.h"
#include "noisevsl/run/run.h"

namespace noisevsl::cli {
namespace {

struct ExperimentArgs : RunSelection {
  ExperimentArgs() { out = "results"; }
  int jobs = 0;
  bool no_report = false;
};

constexpr std::string_view kCommand = "experiment";

int Run(const ExperimentArgs& a) {
  sim::SimulatorBackend* backend = SumoBackendOrNull();
  if (backend == nullptr)
    return Fail(kCommand, Status::InvalidInput("this noisevsl was built without SUMO"));
  Env* env = Env::Default();  // the one place that picks the process's Env
  Result<config::LoadedConfig> loaded = config::LoadConfig(a.config, env);
  if (!loaded.ok()) return Fail(kCommand, loaded.status());
  const config::Scenario* scenario = &loaded->scenario;
  const std::string& text = loaded->text;

  SetToolTimeout(scenario->experiment.tool_timeout_s, "experiment.tool_timeout_s");

  experiment::ExperimentOptions o;
  o.out_dir = a.out;
  o.run_timeout_s = scenario->experiment.run_timeout_s;
  o.seeds = a.seeds;
  o.jobs = a.jobs;
  o.scenarios = a.scenarios;
  o.force = a.force;
  std::string resume = "noisevsl experiment";
  if (!a.config.empty()) resume += " --config " + ShellQuote(a.config);
  resume += " --out " + ShellQuote(a.out);
  if (a.seeds > 0) resume += fmt::format(" --seeds {}", a.seeds);
  if (a.jobs > 0) resume += fmt::format(" --jobs {}", a.jobs);
  if (!a.scenarios.empty()) {
    std::string list;
    for (const std::string& s : a.scenarios) list += (list.empty() ? "" : ",") + s;
    resume += " --scenarios " + list;
  }
  o.resume_command = resume;
  o.env = env;
  o.backend = backend;
  if (!a.config.empty()) o.config_base = loaded->base_dir;  // manifest.tsv: where paths resolve
  // One experiment per folder (common/folder_lock.h): a second one, a `run` or a `report`
  // on the same --out is refused until this process (and its run children) ends. Taken
  // once the options are valid (a usage error writes nothing), held through the report.
  std::optional<FolderLock> lock;
  o.lock_folder = [&lock](const std::string& dir) -> Status {
    Result<FolderLock> l = FolderLock::Acquire(dir, FolderLock::Mode::kExclusive, "experiment");
    if (!l.ok()) return l.status();
    lock.emplace(std::move(*l));
    return Status::Ok();
  };

  Result<experiment::ExperimentResult> r =
      experiment::RunExperiment(*scenario, text, o, &run::RunOne);
  if (!r.ok()) return Fail(kCommand, r.status());
  if (r->cancelled) return exit_code::kCancelled;

  if (!a.no_report) {
    report::ReportOptions ro;
    ro.env = env;
    Status rs = report::WriteReport(a.out, ro);
    if (!rs.ok()) {
      fmt::print(stderr, "noisevsl experiment: report: {}\n", TerminalSafe(rs.message()));
      if (r->failed == 0) return rs.ExitCode();
    }
  }
  if (r->failed > 0) {
    fmt::print(stderr, "noisevsl experiment: {} run(s) failed (see {}/summary.json)\n", r->failed,
               a.out);
    return exit_code::kExternal;
  }
  return exit_code::kOk;
}

}  // namespace

Action AddExperimentCommand(CLI::App& root) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = root.add_subcommand(
      "experiment",
      "Run every (scenario, seed) of a configuration in parallel processes (resumable)");
  AddRunSelectionOptions(cmd, args.get(), "Experiment folder (default: results)", false);
  cmd->add_option("--jobs,-j", args->jobs, "Runs at a time (default: number of cores)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--no-report", args->no_report, "Do not write the report after the summary");
  return [args] { return Run(*args); };
}

}  // namespace noisevsl::cli
