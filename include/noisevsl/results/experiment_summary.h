// The experiment summary: DIR/summary.json (docs/outputs.md "summary.json") — per scenario
// the mean and sample sd (n − 1, results/stats.h) over the successful seeds of every number
// of the runs' run.json leq_dba (dB(A)), speed_kmh (km/h), stability (m/s, m/s², counts)
// and stages (fractions 0..1, counts); levels are averaged arithmetically in dB, as the
// paper's tables do (paper §III-A). Also DIR/summary_runs.csv, one row per run.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/results/calibration.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/results/station_calibration.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::results {

// How the experiment was set up, as the report states it (summary.json "setup"): typed facts
// of the configuration, so no reader parses config.toml again. The demand source is
// "station" (annual statistics shaped by an hourly file) or "hourly" (the hourly file alone).
// The roles of the paper's three scenarios in a configuration, by scenario name (paper
// §III-B: S1 the static baseline the controller is calibrated from, S2 the controller, S3
// the static low limit); empty where the configuration has none. The report compares with
// the paper by role, so scenarios are data with kinds, not names it tests.
struct ScenarioRoles {
  std::string baseline, controller, low;
  // The paper's name of `scenario`'s role ("S1", "S2", "S3"), else `scenario` itself.
  [[nodiscard]] std::string PaperName(std::string_view scenario) const;
};
// A configuration's roles: the baseline is experiment.calibration_scenario when it is
// static (else the first static scenario), the controller the first controller scenario,
// the low limit the first other static scenario.
ScenarioRoles RolesOf(const config::Scenario& scenario);
// What a folder written before the roles were recorded gets: S1, S2 and S3 by name.
ScenarioRoles PaperNamedRoles();

struct ExperimentSetup {
  std::string demand_source;
  std::string demand_description;                     // demand::DescribeDemandSource
  std::string demand_title;                           // demand::DemandSourceTitle
  double start_h = 0, duration_h = 0, discard_h = 0;  // [evaluation]
  ScenarioRoles roles;  // "roles"; PaperNamedRoles() when a summary has none
  // A road's gantries in driving order ("gantries"; absent for the corridor, issue #25).
  std::vector<std::string> gantries;
};
// The setup of a configuration.
ExperimentSetup SetupOf(const config::Scenario& scenario);

// One planned (scenario, seed) and its outcome: an entry of summary.json "runs".
struct RunEntry {
  std::string scenario;
  std::uint32_t seed = 0;
  bool ok = false;
  std::string dir;    // relative to the experiment folder: "runs/S1_seed1"
  std::string error;  // why the run failed, empty when ok
};

// summary.json "receivers" of one scenario: a receiver's position (as run.json) and the
// statistics over seeds of its run.json numbers (docs/outputs.md, docs/indicators.md).
struct ReceiverStatistics {
  std::string name, side;
  double along_m = kNaN, offset_m = kNaN, height_m = kNaN;
  std::map<std::string, MeanSd> leq_dba;  // period ("24h", ...)
  std::map<std::string, MeanSd> levels;   // "lden_dba", ..., "ir_pct", "night_events"
  std::map<std::string, std::map<std::string, MeanSd>> hourly;  // "leq_dba" → "00".. → stats
};

// summary.json's statistics of one scenario, by name (each MeanSd's n = ok runs).
struct ScenarioStatistics {
  std::string name;                       // "S1"
  bool failed = false;                    // no run of the scenario succeeded: no statistics
  std::map<std::string, MeanSd> leq_dba;  // period ("24h", ...)
  std::map<std::string, std::map<std::string, MeanSd>> speed_kmh;  // class → period
  std::map<std::string, std::map<std::string, MeanSd>> stability;  // class → metric
  std::map<std::string, std::vector<MeanSd>> stage_share;          // period → per stage
  std::map<std::string, MeanSd> transitions;                       // period
  bool has_stages = false;                                         // summary.json has "stages"
  // Operator metrics (issue #15; absent in older summaries): period → class → metric, and
  // period → metric (docs/outputs.md "mobility", "air").
  std::map<std::string, std::map<std::string, std::map<std::string, MeanSd>>> mobility;
  std::map<std::string, std::map<std::string, MeanSd>> air;
  std::map<std::string, std::map<std::string, MeanSd>> road;  // a road's mainline: period → metric
  std::vector<ReceiverStatistics> receivers;  // empty without "receivers" (the default)
};

struct ScenarioSummary : ScenarioStatistics {
  std::vector<RunEntry> runs;
  [[nodiscard]] int OkRuns() const;
};

struct ExperimentSummary {
  std::string config_hash, noisevsl_version, sumo_version;
  std::vector<std::uint32_t> seeds;
  std::vector<ScenarioSummary> scenarios;     // file order
  std::vector<std::string> periods;           // assessment periods (leq_dba keys but "24h")
  std::map<std::string, double> calibration;  // "calibration": period → L̄_p
  std::vector<std::pair<std::string, double>> anomalies;  // totals, file order
  std::vector<std::string> failed_runs;
  std::vector<std::string> warnings;     // missing optional sections (not fatal)
  std::optional<ExperimentSetup> setup;  // absent in folders written before issue #24
};

// Reads summary.json text: errors name `name` and the key path. A run's "dir" must be
// runs/<scenario>_seed<seed> (anything else, e.g. "../..", is refused).
Result<ExperimentSummary> ParseSummaryJson(std::string_view text, const std::string& name);

// What summary.json is written from.
struct SummaryInput {
  std::string config_hash;
  std::vector<std::uint32_t> seeds;
  std::vector<std::string> scenarios;  // configuration order
  std::vector<RunEntry> runs;
  std::optional<Calibration> calibration;
  // Write "receivers" per scenario (the configuration lists receivers: [[evaluation.receivers]]
  // or receivers_preset). Off for the paper's receiver alone, so the default summary.json
  // keeps its bytes; its indicators are in every run.json.
  bool receivers = false;
  std::optional<ExperimentSetup> setup;  // written as "setup" when present
  // A road's station calibration (written as "calibration_stations" when present) and the
  // ramp split's counted anomalies.
  std::optional<StationCalibration> stations;
  network::SplitCounts station_split;
};

// summary.json text; `run_summaries` is parallel to input.runs (the run.json of every ok
// run; ignored for the others). Holds no wall times, so the same runs give the same bytes
// however they were scheduled or resumed.
std::string SummaryJson(const SummaryInput& input, const std::vector<RunSummary>& run_summaries);
// summary_runs.csv text: scenario,seed,ok,leq_{24h,day,evening,night}_dba,
// speed_{car,hgv,all}_24h_kmh,teleports,dir,error (levels/speeds with 3 decimals).
std::string SummaryRunsCsv(const SummaryInput& input, const std::vector<RunSummary>& run_summaries);

}  // namespace noisevsl::results
