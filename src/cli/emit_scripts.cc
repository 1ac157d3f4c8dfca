#include "cli/emit_scripts.h"

#include <fmt/core.h>

#include <filesystem>
#include <system_error>

#include "noisevsl/common/paths.h"

namespace noisevsl::cli {

namespace fs = std::filesystem;

namespace {

// This program's absolute path (the default for the scripts' NOISEVSL).
std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

}  // namespace

void AddEmitOptions(CLI::App* cmd, EmitArgs* a) {
  cmd->add_option("--emit", a->emit, "Also write job scripts: slurm, parallel (repeatable)")
      ->check(CLI::IsMember({"slurm", "parallel"}));
  cmd->add_option("--noisevsl", a->noisevsl,
                  "The noisevsl program the scripts run (default: this one's absolute path)");
  cmd->add_option("--slurm-cpus", a->options.cpus, "--cpus-per-task of a run")
      ->capture_default_str();
  cmd->add_option("--slurm-mem", a->options.mem, "--mem of a job")->capture_default_str();
  cmd->add_option("--slurm-time", a->options.time, "--time of a job")->capture_default_str();
  cmd->add_option("--slurm-partition", a->options.partition, "--partition of every job");
  cmd->add_option("--slurm-account", a->options.account, "--account of every job");
  cmd->add_option("--parallel-jobs", a->options.parallel_jobs,
                  "GNU parallel -j (default: one run per core)");
}

std::string AbsolutePath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  std::string out = (ec ? fs::path(path) : p).lexically_normal().string();
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

Result<campaign::EmitOptions> EmitOptionsFor(const EmitArgs& args, const std::string& dir,
                                             const std::string& sweep_file) {
  campaign::EmitOptions eo = args.options;
  eo.noisevsl = args.noisevsl.empty() ? SelfPath() : args.noisevsl;
  eo.dir = dir;
  eo.sweep_file = sweep_file;
  if (!args.emit.empty()) NOISEVSL_RETURN_IF_ERROR(campaign::CheckEmitOptions(eo));
  return eo;
}

Status WriteEmittedScripts(const EmitArgs& args, const campaign::EmitOptions& eo,
                           const results::Manifest& manifest, Env* env) {
  std::vector<campaign::EmittedFile> files;
  for (const std::string& kind : args.emit) {
    const auto more =
        kind == "slurm" ? campaign::EmitSlurm(manifest, eo) : campaign::EmitParallel(manifest, eo);
    files.insert(files.end(), more.begin(), more.end());
  }
  // The scripts' logs: DIR/logs/ (an experiment folder has it; a sweep folder gets it here).
  if (!files.empty()) NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(eo.dir, "logs"));
  for (const campaign::EmittedFile& f : files) {
    const fs::path rel(f.name);
    if (rel.has_parent_path()) {
      NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(eo.dir, rel.parent_path().string()));
    }
    Result<std::string> path = JoinInside(eo.dir, f.name);
    if (!path.ok()) return path.status();
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(*path, f.text));
  }
  for (const campaign::EmittedFile& f : files) fmt::print("{}/{}\n", eo.dir, f.name);
  for (const std::string& kind : args.emit) {
    if (kind == "slurm") fmt::print("submit: sh {}/slurm/submit.sh\n", eo.dir);
    if (kind == "parallel") fmt::print("run: sh {}/parallel.sh\n", eo.dir);
  }
  return Status::Ok();
}

}  // namespace noisevsl::cli
