// The calibration of the control target: DIR/calibration.json (docs/outputs.md; paper
// §III-C). Per assessment period the baseline emission indicator L̄_p (dB(A), line-source
// sound power per metre), the target L̄_p − ΔL and the paper's L̄_p; for method "baseline"
// also the per-run means it was computed from and their sample sd (dB).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::results {

struct CalibrationPeriod {
  std::string name;
  double mean_level_dba = kNaN;        // L̄_p
  double target_dba = kNaN;            // L̄_p − ΔL
  double paper_mean_level_dba = kNaN;  // NaN: the paper has no such period (null)
  // "baseline" only: "baseline", or "config" for a period the simulated window never
  // reaches; the sample sd over runs and the per-run means.
  std::string source;
  double sd_over_runs_dba = kNaN;
  std::vector<double> per_run_dba;
};

struct Calibration {
  bool present = false;  // read from a file (false: the file does not exist)
  std::string method;    // "baseline" or "config"
  std::string config_hash;
  double delta_l_db = kNaN;                // ΔL
  std::vector<CalibrationPeriod> periods;  // order of control.target.periods
  std::vector<std::string> source_runs;    // "runs/S1_seed1", ...
};

// calibration.json text, deterministic; the "baseline" fields only for method "baseline".
std::string CalibrationJson(const Calibration& calibration);
// Reads calibration.json text; errors name `name` and the key path.
Result<Calibration> ParseCalibration(std::string_view text, const std::string& name);

}  // namespace noisevsl::results
