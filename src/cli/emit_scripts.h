// The job-script options shared by `noisevsl plan` and `noisevsl sweep --plan-only`
// (--emit slurm|parallel, --noisevsl, --slurm-*, --parallel-jobs; docs/cluster.md) and the
// writing of the emitted scripts into DIR.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "noisevsl/campaign/cluster.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/results/manifest.h"

namespace noisevsl::cli {

struct EmitArgs {
  std::vector<std::string> emit;  // "slurm", "parallel"
  std::string noisevsl;           // --noisevsl; empty: this program's absolute path
  campaign::EmitOptions options;
};

// Registers --emit, --noisevsl, --slurm-cpus/-mem/-time/-partition/-account and
// --parallel-jobs on `cmd`.
void AddEmitOptions(CLI::App* cmd, EmitArgs* args);

// `path` made absolute and normalised, without a trailing '/'.
std::string AbsolutePath(const std::string& path);

// args.options with noisevsl (the default filled in), dir (absolute) and sweep_file set,
// checked by campaign::CheckEmitOptions: call before anything is written.
Result<campaign::EmitOptions> EmitOptionsFor(const EmitArgs& args, const std::string& dir,
                                             const std::string& sweep_file);

// Writes the scripts of every kind in args.emit for `manifest` into options.dir (atomically,
// inside DIR) and prints their paths and the command that starts them.
Status WriteEmittedScripts(const EmitArgs& args, const campaign::EmitOptions& options,
                           const results::Manifest& manifest, Env* env);

}  // namespace noisevsl::cli
