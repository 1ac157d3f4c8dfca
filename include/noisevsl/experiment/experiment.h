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

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/experiment/pool.h"
#include "noisevsl/experiment/summary.h"
#include "noisevsl/results/manifest.h"
#include "noisevsl/run/run.h"

namespace noisevsl::experiment {

// What runs one (scenario, seed), in the child process: RunOne, or a fake in tests.
using RunFn = std::function<Status(const run::RunRequest&)>;

class ExperimentObserver;

struct ExperimentOptions {
  std::string out_dir;                 // DIR
  int seeds = 0;                       // the first N of experiment.seeds; 0 = all
  std::vector<std::string> scenarios;  // subset to run; empty = all. A controller scenario
                                       // under "baseline" pulls in the calibration scenario.
  int jobs = 0;                        // parallel processes; 0 = hardware_concurrency
  bool force = false;                  // discard a DIR holding another configuration
  Env* env = nullptr;                  // required: every file of the experiment goes through it
  // The simulator of the runs (sim/sumo_backend.h in the CLI). Its input files are built
  // once, into DIR/sumo/ with DIR/demand_hourly.csv, before any run; the runs use them.
  // nullptr = no inputs (a fake run_fn that needs none).
  sim::SimulatorBackend* backend = nullptr;
  // Progress display (NewStreamObserver): a '\r'-refreshed line when `progress` is a
  // terminal, otherwise a line every progress_interval_s. nullptr = silent.
  std::FILE* progress = stderr;
  double progress_interval_s = 30;
  std::string resume_command;              // printed after an interrupt
  ExperimentObserver* observer = nullptr;  // another observer (tests); may be nullptr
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
  // DIR/manifest.tsv's config_base (campaign/cluster.h): the absolute folder the
  // configuration's relative paths resolve against; "" for the embedded configuration.
  std::string config_base;
};

struct ExperimentResult {
  std::vector<RunRecord> runs;  // configuration order (scenario, then seed)
  int skipped = 0;              // complete before this invocation
  int completed = 0;            // completed now
  int failed = 0;
  bool cancelled = false;  // interrupted; summary not written
};

// ---- The plan (pure: no files written, no process started) ---------------------------

// One run of the plan. A plain data structure (a later manifest / cluster plan reuses it).
struct PlannedRun {
  std::string scenario;
  std::uint32_t seed = 0;
  std::string dir;                  // relative to the experiment folder: "runs/S1_seed1"
  bool complete = false;            // sealed run.json of this configuration: not run again
  bool calibration_source = false;  // the calibration (summary.h) reads its results
  // Waits for DIR/calibration.json, written once every calibration_source run of the plan
  // is complete (a controller scenario under control.target.calibrate = "baseline").
  bool needs_calibration = false;
};

struct Plan {
  std::vector<std::uint32_t> seeds;    // the selected seeds
  std::vector<std::string> scenarios;  // scenarios with runs in the plan, configuration order
  std::vector<PlannedRun> runs;        // configuration order (scenario, then seed)
  // Indices into runs, in the order the scheduler starts them when they may start:
  // calibration sources, then the runs waiting for the calibration, then the rest.
  std::vector<std::size_t> start_order;
  bool calibrate_from_runs = false;  // "baseline" and some run needs the calibration
  bool any_controller = false;       // some run of the plan is a controller scenario
  std::string calibration_scenario;  // experiment.calibration_scenario
};

// Whether a run of the plan is complete already (the resume rule).
using CompleteFn = std::function<bool(const PlannedRun& run)>;
// The resume rule in DIR: IsCompleteRun (run.json ok, this configuration, seal verifies).
CompleteFn CompleteRunsIn(const std::string& dir, const config::Scenario& scenario, Env* env);

// The runs of a plan whose seeds and calibration_scenario are set: for every scenario (in
// configuration order) and seed that `wanted` names, the planned run (dir, calibration
// roles, `complete`), kept when `keep` says so; then scenarios, any_controller,
// calibrate_from_runs and start_order. The one place a plan's runs are made, for
// PlanExperiment and for a manifest's rows (campaign::PlanFromRows).
using WantedFn = std::function<bool(const config::ScenarioSpec& s, std::uint32_t seed)>;
using KeepFn = std::function<bool(const config::ScenarioSpec& s, const PlannedRun& run)>;
void FillPlan(const config::Scenario& scenario, const CompleteFn& complete, const WantedFn& wanted,
              const KeepFn& keep, Plan* plan);
// kInvalidInput unless experiment.calibration_scenario names a static scenario.
Status CheckCalibrationScenario(const config::Scenario& scenario);
// Which runs (options.seeds, options.scenarios; a controller scenario under "baseline"
// pulls in the calibration scenario), which are complete (`complete`; runs of scenarios
// not selected are kept only when complete, so the summary still describes them), in which
// order they start and what each waits for. Errors (kInvalidInput): bad seeds, unknown
// scenarios, an unusable calibration scenario, unsafe scenario names.
Result<Plan> PlanExperiment(const config::Scenario& scenario, const ExperimentOptions& options,
                            const CompleteFn& complete);

// ---- The manifest (campaign/cluster.h runs its rows) -----------------------------------
// Appends one row per run of `plan` to `manifest` (indices continue), calibration sources
// first (plan.start_order), each waiting run listing the calibration sources' rows.
// `folder` is the plan's experiment folder relative to DIR ("" or "points/p03/"),
// `sweep_point` its name ("" for a plain experiment). Errors: kInvalidInput (an unsafe
// sweep point or folder).
Status AppendPlanRows(const Plan& plan, const config::Scenario& scenario,
                      std::string_view sweep_point, std::string_view folder,
                      results::Manifest* manifest);
// options.out_dir/manifest.tsv of `plan` (config_base = options.config_base, which must be
// absolute or empty). RunExperiment writes it too: an experiment's folder can be continued
// by a scheduler's tasks.
Result<results::Manifest> WriteManifest(const Plan& plan, const config::Scenario& scenario,
                                        const ExperimentOptions& options);

// ---- Progress ------------------------------------------------------------------------

struct ProgressSnapshot {
  double done_h = 0, total_h = 0;  // simulated hours over the runs to do
  int done = 0, failed = 0, running = 0, waiting = 0, skipped = 0;
  double elapsed_s = 0;
  double eta_s = -1;  // estimated time left; < 0 = unknown
};

// Receives the experiment's progress (in the parent process). Every method has an empty
// default. The CLI's progress lines on stderr are one observer (NewStreamObserver).
class ExperimentObserver {
 public:
  virtual ~ExperimentObserver() = default;
  virtual void RunStarted(const PlannedRun& /*run*/) {}
  virtual void RunDone(const PlannedRun& /*run*/, double /*wall_s*/) {}
  // A run that failed; wall_s < 0 for one never started (its calibration failed).
  virtual void RunFailed(const PlannedRun& /*run*/, const std::string& /*error*/, double /*wall_s*/,
                         const std::string& /*log_path*/) {}
  virtual void RunEnded(const RunRecord& /*record*/) {}  // done, failed or cancelled
  // calibration.json written at `path` from `sources` runs of `scenario`.
  virtual void Calibrated(const Calibration& /*calibration*/, const std::string& /*scenario*/,
                          std::size_t /*sources*/, const std::string& /*path*/) {}
  // `force`: the first and last snapshot; otherwise called about every 0.25 s.
  virtual void Progress(const ProgressSnapshot& /*snapshot*/, bool /*force*/) {}
  virtual void Interrupting(int /*running*/, double /*grace_s*/) {}
  // The end: interrupted (complete runs listed), or summarised.
  virtual void Interrupted(const std::vector<std::string>& /*complete_runs*/,
                           std::size_t /*planned*/) {}
  virtual void Summarised(const ExperimentResult& /*result*/, std::size_t /*planned*/,
                          const std::string& /*dir*/) {}
};

// Progress on a stream: a '\r'-refreshed line on a terminal, else a line every
// interval_s; event lines (a run ended, the calibration) in full; the resume command
// after an interrupt.
std::unique_ptr<ExperimentObserver> NewStreamObserver(std::FILE* out, double interval_s,
                                                      std::string resume_command);

// The configuration guard of an experiment folder, used by `experiment` and `run` alike.
// The folder belongs to the configuration whose hash is in DIR/config_hash.txt; when that
// file is missing (a folder filled by `run` on a cluster, or by an older noisevsl), to the
// configuration of its runs (the "config_hash" of every runs/*/run.json). A folder of
// another configuration is refused (kInvalidInput naming the file and both hashes) unless
// `force`, which deletes its runs, logs, calibration and summary. An empty or new folder,
// or one of the same configuration, is claimed: config.toml and config_hash.txt are
// (re)written.
Status ClaimFolder(const std::string& dir, const config::Scenario& scenario,
                   std::string_view config_text, bool force, Env* env);

// ---- The steps of RunExperiment ----------------------------------------------------------

// The folder: created, locked (options.lock_folder), claimed (ClaimFolder), runs/ and
// logs/, and the runs' inputs built once (WriteExperimentInputs with options.backend;
// nullopt without a backend).
Result<std::optional<run::RunInputs>> PrepareFolder(const config::Scenario& scenario,
                                                    std::string_view config_text,
                                                    const ExperimentOptions& options);

// DIR/config_hash.txt: the hash of the configuration whose results DIR holds (the file's
// text without its line end).
Result<std::string> ReadFolderHash(const std::string& path, Env* env);
// Plan::start_order of `runs`: calibration sources, then the runs waiting for the
// calibration, then the rest (each group in the order of `runs`).
std::vector<std::size_t> StartOrder(const std::vector<PlannedRun>& runs);

// calibrate = "config": the configured means, written to DIR/calibration.json before any
// run; nullopt when the plan calibrates from runs, or when the means are missing and no
// controller run needs them (then an error).
Result<std::optional<Calibration>> CalibrationBeforeRuns(const config::Scenario& scenario,
                                                         const Plan& plan, const std::string& dir,
                                                         Env* env);

enum class RunState { kPending, kSkipped, kRunning, kDone, kFailed, kCancelled };

struct ScheduleResult {
  std::vector<RunState> states;    // per plan.runs
  std::vector<RunRecord> records;  // per plan.runs
  std::optional<Calibration> calibration;
  bool cancelled = false;
  Status error;  // the I/O or fork error that stopped the schedule (the runs were cancelled)
};

// Everything the scheduler needs besides the plan.
struct ScheduleContext {
  const config::Scenario* scenario = nullptr;
  const ExperimentOptions* options = nullptr;
  const RunFn* run_fn = nullptr;
  const run::RunInputs* inputs = nullptr;  // passed to every run (may be nullptr)
  // Known before any run (calibrate = "config"); else calibrated from the runs.
  std::optional<Calibration> calibration;
};

// Starts the plan's pending runs in `pool`, options.jobs at a time, in plan.start_order;
// calibrates (DIR/calibration.json) when the calibration sources are complete and only
// then starts the runs waiting for it (a failed source fails them); forwards SIGINT /
// SIGTERM to the children and kills them after options.cancel_grace_s. Reports to
// `observer`. An I/O (calibration.json) or fork error cancels the runs and is returned in
// ScheduleResult::error; failed runs are no error.
Result<ScheduleResult> Schedule(const Plan& plan, ProcessPool& pool, ExperimentObserver& observer,
                                const ScheduleContext& context);

// The end: after an interrupt (or a schedule error, then returned), deletes the partial
// run folders; otherwise writes
// summary.json and summary_runs.csv (removed again if either cannot be written, so no
// summary claims a state it does not describe).
Result<ExperimentResult> Finish(const config::Scenario& scenario, const Plan& plan,
                                const ScheduleResult& schedule, const ExperimentOptions& options,
                                ExperimentObserver& observer);

// ---- The prologue every experiment folder goes through ---------------------------------
// The options checked (PlanExperiment with nothing complete, so a usage error writes
// nothing; an empty out_dir or no env is one too).
Status CheckExperimentOptions(const config::Scenario& scenario, const ExperimentOptions& options);
// The folder prepared (PrepareFolder) and planned again with the resume rule in it
// (CompleteRunsIn). RunSweep calls it per point.
struct OpenedFolder {
  Plan plan;
  std::optional<run::RunInputs> inputs;
};
Result<OpenedFolder> OpenFolder(const config::Scenario& scenario, std::string_view config_text,
                                const ExperimentOptions& options);
// What RunExperiment and `noisevsl plan` (WritePlan) do before the first run:
// CheckExperimentOptions → OpenFolder → (kDelete: the partial folders of runs to redo
// deleted) → CalibrationBeforeRuns → WriteManifest.
enum class PartialRuns { kKeep, kDelete };
struct Prologue {
  Plan plan;
  std::optional<run::RunInputs> inputs;
  std::optional<Calibration> calibration;  // calibrate = "config": known before any run
  results::Manifest manifest;
};
Result<Prologue> RunPrologue(const config::Scenario& scenario, std::string_view config_text,
                             const ExperimentOptions& options, PartialRuns partial);
// `noisevsl plan`: RunPrologue keeping partial runs (a scheduler's tasks may be running
// them): RunExperiment up to its first run. Writes the folder's fixed inputs (lock,
// configuration guard, config.toml, config_hash.txt, runs/, logs/ and, with a backend,
// demand_hourly.csv and sumo/), calibration.json when control.target.calibrate = "config",
// and DIR/manifest.tsv.
Result<results::Manifest> WritePlan(const config::Scenario& scenario, std::string_view config_text,
                                    const ExperimentOptions& options);

// Runs the experiment into options.out_dir, writing config.toml (= config_text),
// config_hash.txt, manifest.tsv (the plan, as `noisevsl plan` writes it),
// calibration.json, runs/*, logs/<run>.log (each child's stdout/stderr),
// summary.json and summary_runs.csv. Errors (non-OK Result): bad options or a config
// hash mismatch (kInvalidInput), I/O errors. Failed runs are NOT errors: they are listed
// in the result and in summary.json (the caller exits non-zero).
Result<ExperimentResult> RunExperiment(const config::Scenario& scenario,
                                       std::string_view config_text,
                                       const ExperimentOptions& options, const RunFn& run_fn);

}  // namespace noisevsl::experiment
