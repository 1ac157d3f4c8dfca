// noisevsl plan [--config FILE] --out DIR [--seeds N] [--scenarios S1,S3] [--force]
//               [--emit slurm|parallel]... [--noisevsl PATH] [--slurm-cpus N] [--slurm-mem M]
//               [--slurm-time T] [--slurm-partition P] [--slurm-account A] [--parallel-jobs J]
// The folder's fixed inputs and DIR/manifest.tsv, one row per run, for a scheduler that maps
// an index to a task (docs/cluster.md); --emit writes the job scripts of Slurm or GNU
// parallel. Exit: 0 ok, 2 user error, 3 I/O, 4 netconvert/SUMO.
#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.h"
#include "cli/emit_scripts.h"
#include "noisevsl/campaign/cluster.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/experiment/experiment.h"

namespace noisevsl::cli {
namespace {

namespace fs = std::filesystem;

struct PlanArgs : RunSelection {
  EmitArgs emit;
};

constexpr std::string_view kCommand = "plan";

int Run(const PlanArgs& a) {
  sim::SimulatorBackend* backend = SumoBackendOrNull();
  if (backend == nullptr)
    return Fail(kCommand, Status::InvalidInput("this noisevsl was built without SUMO"));
  Env* env = Env::Default();  // the one place that picks the process's Env
  const std::string dir = AbsolutePath(a.out);
  Result<campaign::EmitOptions> eo = EmitOptionsFor(a.emit, dir, "");  // before any write
  if (!eo.ok()) return Fail(kCommand, eo.status());
  Result<config::LoadedConfig> loaded = config::LoadConfig(a.config, env);
  if (!loaded.ok()) return Fail(kCommand, loaded.status());
  const config::Scenario* scenario = &loaded->scenario;
  const std::string& text = loaded->text;
  const std::string base = a.config.empty() ? std::string() : loaded->base_dir;
  SetToolTimeout(scenario->experiment.tool_timeout_s, "experiment.tool_timeout_s");

  experiment::ExperimentOptions o;
  o.out_dir = dir;
  o.seeds = a.seeds;
  o.scenarios = a.scenarios;
  o.force = a.force;
  o.env = env;
  o.backend = backend;
  o.config_base = base;
  std::optional<FolderLock> lock;
  o.lock_folder = [&lock](const std::string& d) -> Status {
    Result<FolderLock> l = FolderLock::Acquire(d, FolderLock::Mode::kExclusive, "plan");
    if (!l.ok()) return l.status();
    lock.emplace(std::move(*l));
    return Status::Ok();
  };
  Result<results::Manifest> manifest = experiment::WritePlan(*scenario, text, o);
  if (!manifest.ok()) return Fail(kCommand, manifest.status());

  fmt::print("{}/manifest.tsv: {} runs\n", dir, manifest->rows.size());
  if (Status st = WriteEmittedScripts(a.emit, *eo, *manifest, env); !st.ok())
    return Fail(kCommand, st);
  return exit_code::kOk;
}

}  // namespace

Action AddPlanCommand(CLI::App& root) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = root.add_subcommand(
      "plan",
      "Write an experiment folder's inputs and DIR/manifest.tsv (one row per run) for a "
      "cluster; --emit writes Slurm or GNU parallel job scripts (docs/cluster.md)");
  AddRunSelectionOptions(cmd, a.get(), "Experiment folder DIR (shared by the nodes)", true);
  AddEmitOptions(cmd, &a->emit);
  return [a] { return Run(*a); };
}

}  // namespace noisevsl::cli
