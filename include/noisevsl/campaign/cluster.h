// Scale-out: an experiment as a plan of independent tasks (docs/cluster.md). `noisevsl plan`
// writes the folder's fixed inputs and DIR/manifest.tsv (results/manifest.h), one row per run;
// any scheduler that maps an integer index to a task runs row N with `noisevsl run --manifest
// DIR/manifest.tsv --index N`; `noisevsl collect DIR --calibration` writes calibration.json
// between the calibration scenario's rows and the rows that wait for them; `noisevsl collect
// DIR` writes the summary (and the CLI the report). The same PlanExperiment and Finish as
// RunExperiment, so a folder filled by a cluster gives the bytes of `noisevsl experiment`.
// Emitters write the job scripts of Slurm (job arrays chained with afterok) and GNU parallel;
// nothing from the configuration or the manifest becomes shell code in them.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/results/manifest.h"

namespace noisevsl::campaign {

// Exit code of `run --manifest` and `collect --calibration` when a row or step it waits for
// is not complete yet (EX_TEMPFAIL: retry once they are).
inline constexpr int kExitNotReady = 75;

// The plan of one folder's rows, as PlanExperiment gives it: runs in configuration order,
// seeds those of experiment.seeds with a row, `complete` per run. Errors (kInvalidInput,
// naming `name`): a row of a scenario or seed the configuration lacks, a duplicate row.
Result<experiment::Plan> PlanFromRows(const config::Scenario& scenario,
                                      const std::vector<results::ManifestRow>& rows,
                                      const experiment::CompleteFn& complete,
                                      const std::string& name);

// Reads and parses `path` (bounded: results::kMaxManifestBytes before reading).
Result<results::Manifest> ReadManifest(const std::string& path, Env* env);

// The configuration of a row's folder: DIR/<folder>/config.toml parsed with relative paths
// against manifest.config_base. Refused (kInvalidInput, naming the files and hashes) when
// its hash is not the row's config_hash or the one in DIR/<folder>/config_hash.txt (the
// folder holds another configuration), or when the row's scenario or seed is not one of it.
Result<config::Scenario> LoadRowScenario(const std::string& dir, const results::Manifest& manifest,
                                         const results::ManifestRow& row, Env* env);

// What row `row` still waits for: "" when it may start, else why not ("runs/S1_seed2 is
// not complete (run.json: missing)", "calibration.json is missing"). A controller row under
// calibrate = "baseline" needs DIR/<folder>/calibration.json of this configuration computed
// from exactly the rows it waits for.
std::string RowNotReady(const std::string& dir, const results::Manifest& manifest,
                        const results::ManifestRow& row, const config::Scenario& scenario,
                        Env* env);

// The period means a row's run gets, as the experiment's scheduler passes them: L̄_p of
// DIR/<folder>/calibration.json for a controller row under "baseline", else none.
Result<std::vector<double>> RowPeriodMeans(const std::string& dir, const results::ManifestRow& row,
                                           const config::Scenario& scenario, Env* env);

struct CollectOutcome {
  bool ready = true;      // false: calibration_only and a calibration source is incomplete
  std::string not_ready;  // why (names the runs)
  int runs = 0, complete = 0, incomplete = 0;
  std::vector<std::string> summaries;  // folders (relative to DIR) whose summary was written
};

// `noisevsl collect DIR`: for every folder of the manifest, the calibration as the
// experiment computes it (calibration.json; from the complete calibration sources, or the
// configured means) and, unless calibration_only, summary.json and summary_runs.csv over
// its rows (an incomplete row is listed as failed, with why). The caller holds DIR's lock.
Result<CollectOutcome> Collect(const std::string& dir, const results::Manifest& manifest,
                               bool calibration_only, Env* env);

// ---- Emitters --------------------------------------------------------------------------

struct EmitOptions {
  std::string noisevsl;  // absolute path of the noisevsl program on the compute nodes
  std::string dir;       // absolute path of DIR (shared between the nodes)
  // Slurm resources per task: --cpus-per-task, --mem ("2G"), --time ("2:00:00"), and
  // optionally --partition and --account; checked by CheckEmitOptions.
  int cpus = 1;
  std::string mem = "2G";
  std::string time = "04:00:00";
  std::string partition, account;
  int parallel_jobs = 0;  // GNU parallel -j; 0 = one per core
  // A sweep folder (docs/sweeps.md): the absolute path of its sweep file, readable on the
  // nodes. The calibration step is then `noisevsl sweep --config SWEEP --out DIR
  // --plan-only` (every calibration computable from the finished rows) and the last step
  // `noisevsl sweep --config SWEEP --out DIR --jobs 1` (summaries, sweep.csv, the report)
  // instead of `collect`, which does not know the sweep's sharing rule. Empty: an experiment.
  std::string sweep_file;
};

// kInvalidInput naming the option when a value could not go verbatim into a job script
// (a path not absolute or with a quote, control character or newline; a memory or time
// not in Slurm's syntax; a partition or account not a safe name).
Status CheckEmitOptions(const EmitOptions& options);

struct EmittedFile {
  std::string name;  // relative to DIR: "slurm/submit.sh"
  std::string text;  // a POSIX sh script: run it with `sh FILE`
};

// Slurm: slurm/runs-1.sbatch (array of the rows others wait for), slurm/calibrate.sbatch,
// slurm/runs-2.sbatch (array of the other rows), slurm/collect.sbatch and slurm/submit.sh,
// which submits them chained with --dependency=afterok and prints the job ids. Without
// waiting rows: one array and the collect job. Every task is --requeue-safe (a requeued or
// repeated task skips a complete run and redoes a partial one).
std::vector<EmittedFile> EmitSlurm(const results::Manifest& manifest, const EmitOptions& options);
// GNU parallel: parallel.sh, the same four steps with `parallel -q`. With sweep_file set,
// both emit a sweep's steps (see EmitOptions::sweep_file).
std::vector<EmittedFile> EmitParallel(const results::Manifest& manifest,
                                      const EmitOptions& options);

// `s` in single quotes for a POSIX shell ('\'' for a quote).
std::string ShellSingleQuote(std::string_view s);

}  // namespace noisevsl::campaign
