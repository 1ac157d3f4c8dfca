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
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/experiment/cluster.h"
#include "noisevsl/experiment/experiment.h"

namespace noisevsl::cli {
namespace {

namespace fs = std::filesystem;

struct PlanArgs {
  std::string config, out;
  int seeds = 0;
  std::vector<std::string> scenarios;
  bool force = false;
  std::vector<std::string> emit;
  std::string noisevsl;
  experiment::EmitOptions emit_options;
};

int Fail(const Status& s) {
  std::fflush(stdout);
  fmt::print(stderr, "noisevsl plan: {}\n", TerminalSafe(s.message()));
  return s.ExitCode();
}

std::string Absolute(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

// This program's absolute path (the default for the scripts' NOISEVSL).
std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

int Run(const PlanArgs& a) {
  sim::SimulatorBackend* backend = SumoBackendOrNull();
  if (backend == nullptr) return Fail(Status::InvalidInput("this noisevsl was built without SUMO"));
  Env* env = Env::Default();  // the one place that picks the process's Env
  experiment::EmitOptions eo = a.emit_options;
  eo.noisevsl = a.noisevsl.empty() ? SelfPath() : a.noisevsl;
  std::string dir = Absolute(a.out);
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  eo.dir = dir;
  if (!a.emit.empty()) {  // before anything is written
    if (Status st = experiment::CheckEmitOptions(eo); !st.ok()) return Fail(st);
  }
  Result<config::Scenario> scenario = config::LoadScenario(a.config, env);
  if (!scenario.ok()) return Fail(scenario.status());
  std::string text, base;
  if (a.config.empty()) {
    text = std::string(embedded::PaperConfigToml());
  } else {
    Result<std::string> r = env->ReadFile(a.config);
    if (!r.ok()) return Fail(r.status());
    text = std::move(*r);
    base = fs::path(Absolute(a.config)).parent_path().string();
  }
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
  if (!manifest.ok()) return Fail(manifest.status());

  std::vector<experiment::EmittedFile> files;
  for (const std::string& kind : a.emit) {
    const auto more = kind == "slurm" ? experiment::EmitSlurm(*manifest, eo)
                                      : experiment::EmitParallel(*manifest, eo);
    files.insert(files.end(), more.begin(), more.end());
  }
  for (const experiment::EmittedFile& f : files) {
    const fs::path rel(f.name);
    if (rel.has_parent_path()) {
      if (Status st = CreateDirsInside(dir, rel.parent_path().string()); !st.ok()) return Fail(st);
    }
    Result<std::string> path = JoinInside(dir, f.name);
    if (!path.ok()) return Fail(path.status());
    if (Status st = env->WriteFileAtomic(*path, f.text); !st.ok()) return Fail(st);
  }
  fmt::print("{}/manifest.tsv: {} runs\n", dir, manifest->rows.size());
  for (const experiment::EmittedFile& f : files) fmt::print("{}/{}\n", dir, f.name);
  for (const std::string& kind : a.emit) {
    if (kind == "slurm") fmt::print("submit: sh {}/slurm/submit.sh\n", dir);
    if (kind == "parallel") fmt::print("run: sh {}/parallel.sh\n", dir);
  }
  return 0;
}

}  // namespace

Action AddPlanCommand(CLI::App& root) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = root.add_subcommand(
      "plan",
      "Write an experiment folder's inputs and DIR/manifest.tsv (one row per run) for a "
      "cluster; --emit writes Slurm or GNU parallel job scripts (docs/cluster.md)");
  cmd->add_option("--config", a->config,
                  "Configuration TOML (default: the embedded configs/paper.toml)");
  cmd->add_option("--out", a->out, "Experiment folder DIR (shared by the nodes)")->required();
  cmd->add_option("--seeds", a->seeds, "Use only the first N seeds of experiment.seeds")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--scenarios", a->scenarios,
                  "Only these scenarios (comma-separated; a controller scenario pulls in the "
                  "calibration scenario)")
      ->delimiter(',');
  cmd->add_flag("--force", a->force,
                "If DIR holds another configuration's results, delete its runs and start anew");
  cmd->add_option("--emit", a->emit, "Also write job scripts: slurm, parallel (repeatable)")
      ->check(CLI::IsMember({"slurm", "parallel"}));
  cmd->add_option("--noisevsl", a->noisevsl,
                  "The noisevsl program the scripts run (default: this one's absolute path)");
  cmd->add_option("--slurm-cpus", a->emit_options.cpus, "--cpus-per-task of a run")
      ->capture_default_str();
  cmd->add_option("--slurm-mem", a->emit_options.mem, "--mem of a job")->capture_default_str();
  cmd->add_option("--slurm-time", a->emit_options.time, "--time of a job")->capture_default_str();
  cmd->add_option("--slurm-partition", a->emit_options.partition, "--partition of every job");
  cmd->add_option("--slurm-account", a->emit_options.account, "--account of every job");
  cmd->add_option("--parallel-jobs", a->emit_options.parallel_jobs,
                  "GNU parallel -j (default: one run per core)");
  return [a] { return Run(*a); };
}

}  // namespace noisevsl::cli
