// An experiment folder as the report sees it (docs/outputs.md, docs/results-layer.md):
// summary.json (statistics over seeds per scenario), every successful run's run.json
// (per-seed values, its seal verified), calibration.json and config.toml, all read with
// the results layer. Levels in dB(A), speeds in km/h, stability in m/s and m/s², stage
// shares as fractions 0..1 of a period's control intervals. Missing numbers (JSON null or
// an absent optional key) are NaN and show as "n/a" in the report.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/results/calibration.h"
#include "noisevsl/results/experiment_summary.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/results/run_tables.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::report {

using results::ComputeMeanSd;
using results::kNaN;
using results::MeanSd;
using Calibration = results::Calibration;
using CalibrationPeriod = results::CalibrationPeriod;

// One (scenario, seed) as listed in summary.json, with its run.json when the run succeeded.
struct RunRecord : results::RunEntry {
  bool has_run_json = false;
  std::map<std::string, double> leq_dba;        // period → dB(A)
  std::string receiver_model;                   // "" (the paper's Eq. 5) or "cnossos" (run.json)
  std::map<std::string, double> leq_paper_dba;  // with "cnossos": the same samples by Eq. 5
  std::map<std::string, std::map<std::string, double>> speed_kmh;  // class → period → km/h
  std::map<std::string, std::map<std::string, double>> stability;  // class → metric → value
  std::map<std::string, double> period_means_dba;                  // L̄_p used by this run
  std::map<std::string, std::vector<double>> stage_share;          // period → fractions
  std::map<std::string, double> stage_transitions;                 // period → count
  std::vector<std::pair<std::string, double>> anomalies;           // name → count, file order
  std::vector<results::ReceiverSummary> receivers;  // run.json "receivers" (docs/indicators.md)
  double vehicles_inserted = kNaN;
  double vehicles_arrived = kNaN;
  double wall_time_s = kNaN;
  std::string sumo_version;
  std::string noisevsl_version;
};

// summary.json's statistics of one scenario and its runs.
struct ScenarioResults : results::ScenarioStatistics {
  std::vector<RunRecord> runs;

  [[nodiscard]] int OkRuns() const;
  [[nodiscard]] const RunRecord* FindRun(std::uint32_t seed) const;  // ok runs with run.json
};

struct ExperimentResults {
  std::string dir;
  std::string config_hash, noisevsl_version, sumo_version;
  std::vector<std::uint32_t> seeds;
  std::vector<ScenarioResults> scenarios;  // summary.json order
  std::vector<std::string> periods;        // assessment periods, e.g. day, evening, night
  std::map<std::string, double> summary_calibration;      // summary.json "calibration"
  std::vector<std::pair<std::string, double>> anomalies;  // totals, summary.json order
  std::vector<std::string> failed_runs;
  Calibration calibration;
  std::string config_toml;  // DIR/config.toml verbatim (shown), empty if absent
  std::optional<results::ExperimentSetup> setup;  // summary.json "setup"
  std::vector<std::string> warnings;              // inconsistencies found while loading (not fatal)

  [[nodiscard]] const ScenarioResults* Find(std::string_view scenario) const;
  // The scenarios' roles (summary.json setup.roles; S1, S2, S3 by name without a setup):
  // the report compares with the paper by role.
  [[nodiscard]] results::ScenarioRoles roles() const {
    return setup ? setup->roles : results::PaperNamedRoles();
  }
};

// Reads DIR/summary.json (required: NotFound/InvalidInput naming the file and key path),
// each successful run's run.json (a missing one is a warning; a malformed one, one of
// another scenario or seed, or one whose seal does not verify, an error),
// DIR/calibration.json and DIR/config.toml (optional).
Result<ExperimentResults> LoadExperiment(const std::string& dir, Env* env);

// The report's view of a parsed run.json (`name` prefixes error messages): checks that it
// is the run summary.json lists (scenario, seed) and that it has leq_dba.
Status ApplyRunSummary(const results::RunSummary& summary, const std::string& name, RunRecord* run);

}  // namespace noisevsl::report
