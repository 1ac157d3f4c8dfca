// Parsed contents of an experiment folder (docs/outputs.md): summary.json (statistics over
// seeds per scenario), every run's run.json (per-seed values), calibration.json and the
// time series CSVs the figures need. Levels in dB(A), speeds in km/h, stability in m/s and
// m/s², stage shares as fractions 0..1 of a period's control intervals. Missing numbers
// (JSON null or an absent optional key) are NaN and show as "n/a" in the report.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"

namespace noisevsl::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A statistic over seeds: mean and sample standard deviation (n − 1), n seeds.
struct MeanSd {
  double mean = kNaN;
  double sd = kNaN;
  int n = 0;
};

// Mean and sample sd (n − 1) of the finite values; sd is NaN for fewer than two values.
MeanSd ComputeMeanSd(const std::vector<double>& values);

// One (scenario, seed) as listed in summary.json, with its run.json when the run succeeded.
struct RunRecord {
  std::string scenario;
  std::uint32_t seed = 0;
  bool ok = false;
  std::string dir;    // relative to the experiment folder, e.g. "runs/S2_seed3"
  std::string error;  // why the run failed (summary.json), empty when ok
  bool has_run_json = false;
  std::map<std::string, double> leq_dba;                           // period → dB(A)
  std::map<std::string, std::map<std::string, double>> speed_kmh;  // class → period → km/h
  std::map<std::string, std::map<std::string, double>> stability;  // class → metric → value
  std::map<std::string, double> period_means_dba;                  // L̄_p used by this run
  std::map<std::string, std::vector<double>> stage_share;          // period → fractions
  std::map<std::string, double> stage_transitions;                 // period → count
  std::vector<std::pair<std::string, double>> anomalies;           // name → count, file order
  double vehicles_inserted = kNaN;
  double vehicles_arrived = kNaN;
  double wall_time_s = kNaN;
  std::string sumo_version;
  std::string noisevsl_version;
};

// summary.json's statistics of one scenario.
struct ScenarioResults {
  std::string name;     // "S1"
  bool failed = false;  // no run of the scenario succeeded: no statistics, shown as failed
  std::map<std::string, MeanSd> leq_dba;                           // period ("24h", ...) → stat
  std::map<std::string, std::map<std::string, MeanSd>> speed_kmh;  // class → period → stat
  std::map<std::string, std::map<std::string, MeanSd>> stability;  // class → metric → stat
  std::map<std::string, std::vector<MeanSd>> stage_share;          // period → per stage
  std::map<std::string, MeanSd> transitions;                       // period → stat
  bool has_stages = false;  // a controller scenario (summary.json has "stages")
  std::vector<RunRecord> runs;

  [[nodiscard]] int OkRuns() const;
  [[nodiscard]] const RunRecord* FindRun(std::uint32_t seed) const;  // ok runs with run.json
};

struct CalibrationPeriod {
  std::string name;
  double mean_level_dba = kNaN;
  double target_dba = kNaN;
  double paper_mean_level_dba = kNaN;
};

// calibration.json (present = false when the file does not exist).
struct Calibration {
  bool present = false;
  std::string method;
  std::vector<CalibrationPeriod> periods;
  std::vector<std::string> source_runs;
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
  std::string config_toml;            // DIR/config.toml verbatim, empty if absent
  std::vector<std::string> warnings;  // inconsistencies found while loading (not fatal)

  [[nodiscard]] const ScenarioResults* Find(std::string_view scenario) const;
};

// Reads DIR/summary.json (required: NotFound/InvalidInput naming the file and key path),
// each successful run's run.json (a missing one is a warning; a malformed one an error),
// DIR/calibration.json and DIR/config.toml (optional).
Result<ExperimentResults> LoadExperiment(const std::string& dir, Env* env);

// Parsers of the pieces, exposed for tests. `name` prefixes error messages.
Status ParseSummaryJson(std::string_view text, const std::string& name, ExperimentResults* out);
Status ParseRunJson(std::string_view text, const std::string& name, RunRecord* run);
Status ParseCalibrationJson(std::string_view text, const std::string& name, Calibration* out);

// One row per control interval of control_60s.csv (the columns the report uses).
struct ControlSeries {
  std::vector<double> clock_s, indicator_obs_dba, target_dba, active_stage, desired_stage, pass_kmh,
      hgv_kmh;
  std::vector<std::string> period;
};
// One row per receiver sample of receiver_10s.csv; lp_dba NaN = no vehicle (silence).
struct ReceiverSeries {
  std::vector<double> clock_s, lp_dba;
};
// One row per simulated hour of demand_hourly.csv.
struct DemandSeries {
  std::vector<double> clock_h, total_vph, hgv_share_pct;
};

// The seal of a run folder (docs/outputs.md, "run.json"): run.json lists every result
// file of the run with its size and FNV-1a 64 digest under "files", and ends with
// "digest", the FNV-1a 64 of its own compact JSON text without that key. A folder is
// taken as complete only if its seal verifies, so a deleted, truncated or replaced CSV,
// or a hand-edited run.json, makes the run incomplete (redone on resume, refused by the
// report). The digests guard against accidents, not against someone who can rewrite
// every file of the folder.
//
// `run_json` with "files" (of `files`: name → contents) and "digest" added.
Result<std::string> SealRunJson(std::string_view run_json,
                                const std::vector<std::pair<std::string, std::string>>& files);
// "" if DIR/run.json (`run_json`, its text) carries a seal that verifies against the
// files in `run_dir`, else what does not hold, naming the file.
std::string RunSealProblem(const std::string& run_dir, std::string_view run_json, Env* env);

Result<ControlSeries> ParseControlCsv(std::string_view text, const std::string& name);
Result<ReceiverSeries> ParseReceiverCsv(std::string_view text, const std::string& name);
Result<DemandSeries> ParseDemandCsv(std::string_view text, const std::string& name);

}  // namespace noisevsl::report
