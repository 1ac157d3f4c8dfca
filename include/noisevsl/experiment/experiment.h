// The experiment (paper §III): every (scenario, seed) of a Scenario, each run in its own
// child process (libsumo allows one simulation per process; experiment/pool.h), `jobs`
// at a time, resumable. Folder layout and file formats: docs/outputs.md; usage,
// resuming and cluster workflows: docs/running.md.
//
// Order: when control.target.calibrate is "baseline", the controller scenarios (S2) need
// L̄_p calibrated from ALL runs of experiment.calibration_scenario (S1) of the selected
// seeds (summary.h CalibrateFromRuns); those runs are scheduled first, the other static
// scenarios (S3) fill free slots, and S2 starts once DIR/calibration.json is written.
// Resume: DIR/config_hash.txt must match (else refused unless force); a run folder whose
// run.json is complete (IsCompleteRun) is skipped, any other content is deleted and redone.
// Interrupt (SIGINT/SIGTERM): forwarded to the children, which stop (cancel.h); partial
// run folders are deleted; a second signal, or cancel_grace_s, kills the children.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/experiment/run.h"
#include "noisevsl/experiment/summary.h"

namespace noisevsl::experiment {

// What runs one (scenario, seed), in the child process: RunOne, or a fake in tests.
using RunFn = std::function<Status(const RunRequest&)>;

struct ExperimentOptions {
  std::string out_dir;                 // DIR
  int seeds = 0;                       // the first N of experiment.seeds; 0 = all
  std::vector<std::string> scenarios;  // subset to run; empty = all. A controller scenario
                                       // under "baseline" pulls in the calibration scenario.
  int jobs = 0;                        // parallel processes; 0 = hardware_concurrency
  bool force = false;                  // discard a DIR holding another configuration
  // Progress display: a '\r'-refreshed line when `progress` is a terminal, otherwise a
  // line every progress_interval_s. nullptr = silent.
  std::FILE* progress = stderr;
  double progress_interval_s = 30;
  std::string resume_command;  // printed after an interrupt
  // After an interrupt, children still running this long after the signal are killed
  // (SIGKILL); their partial folders are deleted either way.
  double cancel_grace_s = 10;
  // A run still going after this many seconds is killed and counted as failed (kExternal);
  // 0 = no limit. The CLI sets it from experiment.run_timeout_s.
  double run_timeout_s = 0;
  // Called in the parent after each run ended (tests; e.g. to send a signal).
  std::function<void(const RunRecord&)> on_run_finished;
  // Called once the folder exists, after the options are checked and before anything in it
  // is read or changed; an error ends the experiment. The CLI takes the folder lock here
  // (common/folder_lock.h) and keeps it until the report is written. Empty = nothing.
  std::function<Status(const std::string& dir)> lock_folder;
  // Called once after the folder is checked (same configuration) and before any run, to
  // write experiment-level inputs (demand_hourly.csv, sumo/). Empty = nothing.
  std::function<Status(const std::string& dir)> prepare;
};

struct ExperimentResult {
  std::vector<RunRecord> runs;  // configuration order (scenario, then seed)
  int skipped = 0;              // complete before this invocation
  int completed = 0;            // completed now
  int failed = 0;
  bool cancelled = false;  // interrupted; summary not written
};

// The configuration guard of an experiment folder, used by `experiment` and `run` alike.
// The folder belongs to the configuration whose hash is in DIR/config_hash.txt; when that
// file is missing (a folder filled by `run` on a cluster, or by an older noisevsl), to the
// configuration of its runs (the "config_hash" of every runs/*/run.json). A folder of
// another configuration is refused (kInvalidInput naming the file and both hashes) unless
// `force`, which deletes its runs, logs, calibration and summary. An empty or new folder,
// or one of the same configuration, is claimed: config.toml and config_hash.txt are
// (re)written.
Status ClaimFolder(const std::string& dir, const config::Scenario& scenario,
                   std::string_view config_text, bool force);

// Runs the experiment into options.out_dir, writing config.toml (= config_text),
// config_hash.txt, calibration.json, runs/*, logs/<run>.log (each child's stdout/stderr),
// summary.json and summary_runs.csv. Errors (non-OK Result): bad options or a config
// hash mismatch (kInvalidInput), I/O errors. Failed runs are NOT errors: they are listed
// in the result and in summary.json (the caller exits non-zero).
Result<ExperimentResult> RunExperiment(const config::Scenario& scenario,
                                       std::string_view config_text,
                                       const ExperimentOptions& options, const RunFn& run_fn);

}  // namespace noisevsl::experiment
