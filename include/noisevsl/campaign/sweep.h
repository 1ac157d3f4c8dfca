// A sweep (docs/sweeps.md): the points of a sweep file (config/sweep.h), each an experiment
// folder DIR/points/<point>/ planned, scheduled and summarised by the experiment's own steps
// (experiment.h: PlanExperiment, PrepareFolder, Schedule, Finish), one point after the other,
// options.jobs runs at a time within a point.
//
// Shared static runs: points with the same config::CalibrationKey form a group; its first
// point (the owner) runs every scenario; the other points of the group run only the
// controller scenarios (S2): their static scenarios (S1, the calibration scenario, and S3)
// are the owner's, and under calibrate = "baseline" their calibration.json is computed from
// the owner's S1 runs (L̄_p from them, target L̄_p − ΔL of the point). In sweep.csv their
// S1 and S3 rows are the owner's.
//
// DIR/sweep.toml (the sweep file; another sweep file in DIR is refused unless force),
// DIR/manifest.tsv (every run of every point, results/manifest.h: a controller row of a point
// that does not run S1 waits for its owner's S1 rows), DIR/points/<point>/ (an experiment folder
// each), DIR/sweep.csv (results/sweep_table.h) once every point is summarised. Resume: complete
// runs are skipped (the experiment's rule, per point). Interrupt: the current point stops as an
// experiment does (partial runs deleted), later points are not started.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/sweep.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/results/sweep_table.h"

namespace noisevsl::campaign {

struct SweepOptions {
  std::string out_dir;     // DIR
  int jobs = 0;            // runs at a time within a point; 0 = hardware_concurrency
  bool force = false;      // DIR holds another sweep: delete its points and start anew
  bool plan_only = false;  // folders, manifest and the calibrations computable now; no run
  Env* env = nullptr;
  sim::SimulatorBackend* backend = nullptr;  // as ExperimentOptions::backend
  std::FILE* progress = stderr;
  double progress_interval_s = 30;
  std::string resume_command;
  experiment::ExperimentObserver* observer = nullptr;  // tests
  double cancel_grace_s = 10;
  std::function<void(const experiment::RunRecord&)>
      on_run_finished;                                        // tests (e.g. to send a signal)
  std::function<Status(const std::string& dir)> lock_folder;  // DIR, held by the caller
  std::string config_base;  // manifest.tsv's config_base (the base configuration's folder)
};

struct SweepPointOutcome {
  std::string name;   // "p03"
  std::string owner;  // the point whose S1 runs this one uses (itself for an owner)
  experiment::ExperimentResult result;
};

struct SweepResult {
  std::vector<SweepPointOutcome> points;  // points run (all, unless cancelled)
  std::size_t planned_runs = 0;
  int completed = 0, skipped = 0, failed = 0;
  bool cancelled = false;
};

// Which point owns the S1 runs of each point (index into points): the first with its key.
std::vector<std::size_t> CalibrationOwners(const std::vector<config::SweepPoint>& points);

// Runs the sweep. Errors: bad options, another sweep in DIR, a point folder of another
// configuration (kInvalidInput), I/O. Failed runs are no error (counted; sweep.csv leaves
// their statistics out, as summary.json does).
Result<SweepResult> RunSweep(const config::SweepSpec& spec, std::string_view sweep_text,
                             const std::vector<config::SweepPoint>& points,
                             const SweepOptions& options, const experiment::RunFn& run_fn);

// sweep.csv's table from the points' summary.json files (each point's scenarios in
// configuration order; a point's static scenarios from its owner's summary).
Result<results::SweepTable> SweepTableFromPoints(const config::SweepSpec& spec,
                                                 const std::vector<config::SweepPoint>& points,
                                                 const std::string& dir, Env* env);

}  // namespace noisevsl::campaign
