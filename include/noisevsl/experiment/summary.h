// Experiment-level results, SUMO-free (docs/outputs.md "Experiment folder"):
//  * the resume rule: is a run folder complete? (results/run_summary.h)
//  * calibration of the S2 period means L̄_p from the S1 runs (paper §III-C) and
//    DIR/calibration.json,
//  * aggregation over seeds: DIR/summary.json (mean and sample standard deviation, n − 1,
//    over the successful seeds, of every number of run.json's leq_dba, speed_kmh,
//    stability and stages; paper §III-A "averaged across all replications") and
//    DIR/summary_runs.csv (one row per run), written by results/experiment_summary.h.
// Levels are averaged arithmetically in dB over seeds, as the paper's tables do.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/params.h"
#include "noisevsl/results/calibration.h"
#include "noisevsl/results/experiment_summary.h"

namespace noisevsl::experiment {

// L̄_p published in the paper §III-C (for calibration.json's comparison column); nullopt
// for a period name the paper does not have. Defined once, with the paper's periods.
using control::PaperMeanLevelDba;

// The resume rule: run_dir/run.json exists, parses, has "ok": true and the given
// config_hash, scenario and seed, and its seal verifies (results::IncompleteRunReason says
// why not).
bool IsCompleteRun(const std::string& run_dir, const std::string& config_hash,
                   const std::string& scenario, std::uint32_t seed, Env* env);

// The period means L̄_p the controller scenarios use, and where they came from.
struct Calibration {
  std::string method;                     // "baseline" or "config"
  std::vector<std::string> period_names;  // order of control.target.periods
  std::vector<double> mean_level_dba;     // L̄_p
  double delta_l_db = 0;                  // ΔL (target = L̄_p − ΔL)
  // "baseline" only: [period][run] the per-run period means, and their sample sd.
  std::vector<std::vector<double>> per_run_dba;
  std::vector<double> sd_over_runs_dba;
  std::vector<std::string> source_runs;  // "runs/S1_seed1", ...
  // Per period: "baseline", or "config" for a period the simulated window never reaches
  // (short studies), which keeps its configured mean_level_dba.
  std::vector<std::string> period_source;
};

// "baseline": for every source run, control::CalibratePeriodMeans over its whole
// indicator_obs_dba series (arithmetic mean of the dB samples per period); L̄_p is the
// mean over runs of these per-run means (each seed weighs equally). A period without a
// finite sample in a run (a simulated window shorter than 24 h) keeps its configured
// mean_level_dba (period_source "config"); without one it is an error. `dir` is the
// experiment folder, `source_runs` are relative to it.
Result<Calibration> CalibrateFromRuns(const control::TargetSpec& spec, const std::string& dir,
                                      const std::vector<std::string>& source_runs, Env* env);
// "config": the periods' configured mean_level_dba (all must be given).
Result<Calibration> CalibrationFromConfig(const control::TargetSpec& spec);

// The calibration as calibration.json holds it (results/calibration.h).
results::Calibration CalibrationFile(const Calibration& calibration,
                                     const std::string& config_hash);
// calibration.json text (docs/outputs.md), deterministic.
std::string CalibrationJson(const Calibration& calibration, const std::string& config_hash);
// Reads DIR/calibration.json: L̄_p in the order of spec.periods. Errors: missing file
// (kNotFound), other config hash or period names (kInvalidInput). For `noisevsl run` of a
// controller scenario in a cluster workflow.
Result<std::vector<double>> LoadCalibration(const std::string& dir, const control::TargetSpec& spec,
                                            const std::string& config_hash, Env* env);

// One planned run of the experiment and its outcome (summary.json "runs").
using RunRecord = results::RunEntry;

struct SummaryInput {
  std::string config_hash;
  std::vector<std::uint32_t> seeds;
  std::vector<std::string> scenarios;  // in configuration order
  std::vector<RunRecord> runs;
  std::optional<Calibration> calibration;
  bool receivers = false;                         // results::SummaryInput::receivers
  std::optional<results::ExperimentSetup> setup;  // results::SummaryInput::setup
  // A road with [demand.stations]: its count points, the scenario whose runs are compared
  // with them (experiment.calibration_scenario) and what the ramp split could not do
  // (calibration_stations.csv, summary.json "calibration_stations"; needs `setup`).
  std::vector<network::CountPointSpec> count_points;
  std::string calibration_scenario;
  network::SplitCounts station_split;
};

// summary.json text (results::SummaryJson): reads run.json of every ok run below `dir`. Holds no
// wall times, so the same runs give the same bytes however they were scheduled or resumed.
Result<std::string> SummaryJson(const std::string& dir, const SummaryInput& input, Env* env);
// summary_runs.csv text: scenario,seed,ok,leq_{24h,day,evening,night}_dba,
// speed_{car,hgv,all}_24h_kmh,teleports,dir,error (levels/speeds with 3 decimals).
Result<std::string> SummaryRunsCsv(const std::string& dir, const SummaryInput& input, Env* env);
// Writes calibration_stations.csv (with count points), then both, atomically.
Status WriteSummary(const std::string& dir, const SummaryInput& input, Env* env);

}  // namespace noisevsl::experiment
