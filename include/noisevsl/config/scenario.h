// Scenario: the validated, immutable description of one noisevsl study, parsed once
// from a TOML file (configs/paper.toml is the paper's). Every section below maps to a
// TOML table of the same name; units are in the field names. After LoadScenario
// succeeds every invariant documented here holds, so the rest of noisevsl never
// re-validates. Run state (SUMO, controller counters) lives elsewhere.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/traffic/vehicle.h"

namespace noisevsl::config {

// [acoustics]: the emission model used by the controller and the receiver.
struct AcousticsSpec {
  acoustics::CoefficientSet coefficients = acoustics::CoefficientSet::k2015;
  acoustics::RoadConditions road;  // surface, temperature_c, slope_percent, ...
};

// Which speed limit a CNOSSOS category follows: owned by the traffic layer.
using traffic::LimitGroup;

// Most stages a configuration may define.
inline constexpr int kMaxStages = 16;

// One VSL stage (paper Table II). Invariant: stages non-increasing in both limits.
struct StageSpec {
  double pass_kmh = 0;
  double hgv_kmh = 0;
};

// One assessment period (paper §III-C): starts at start_h (local hour, 0..24) and runs
// to the next period's start, cyclically. Invariant: starts strictly increasing mod 24.
struct PeriodSpec {
  std::string name;                      // "day", "evening", "night"
  double start_h = 0;                    // 7, 19, 23
  std::optional<double> mean_level_dba;  // L̄_p if given; else calibrated from S1
};

// Where the period means L̄_p of the control target come from (paper §III-C).
enum class TargetCalibration : std::uint8_t {
  kConfig,    // "config": the periods' mean_level_dba as given (all required)
  kBaseline,  // "baseline": computed from the calibration scenario's runs (the paper)
};

// [control.target]
struct TargetSpec {
  std::vector<PeriodSpec> periods;       // ordered by start_h
  double delta_l_db = 1.5;               // ΔL
  double smooth_half_width_s = 3600;     // T_smooth
  std::string night_period = "night";    // the period whose core enforces the last stage
  bool enforce_core_night = true;
  TargetCalibration calibrate = TargetCalibration::kBaseline;
};

// [control.outage]: behaviour of the live controller when detector data stops.
struct OutageSpec {
  double timeout_s = 600;     // after this long without data, go to failsafe_stage
  int failsafe_stage = 2;
};

// [control]
struct ControlSpec {
  double window_s = 60;       // T_win
  double interval_s = 60;     // T_ctrl
  int persist_intervals = 5;  // N_persist
  std::vector<StageSpec> stages;  // default: paper Table II
  // Per CNOSSOS category (index acoustics::Index): which limit it follows.
  std::array<LimitGroup, acoustics::kCategories> groups = {
      LimitGroup::kPassenger, LimitGroup::kHgv, LimitGroup::kHgv, LimitGroup::kPassenger,
      LimitGroup::kPassenger};
  TargetSpec target;
  OutageSpec outage;
};

// [corridor]: a straight one-direction motorway: warm-up, E1, E2.
struct CorridorSpec {
  double warmup_m = 1000;
  double e1_m = 1000;
  double e2_m = 1000;
  int lanes = 3;
  double lane_width_m = 3.5;
  double entry_speed_kmh = 100;  // limit on the warm-up section (= S1 car limit)
};

enum class DayGroup : std::uint8_t { kDate, kAllDays, kTueThu, kSaturday, kSundayHoliday };
enum class FlaggedPolicy : std::uint8_t { kUse, kSkip, kFail };

// [demand]: hourly volumes per CNOSSOS category from a BASt file.
struct DemandSpec {
  std::string bast_file;            // resolved (absolute) path, or embedded::kBastDefaultName
  std::uint64_t bast_file_fnv = 0;  // FNV-1a 64 of the file's bytes (set by the loader)
  std::string direction = "R1";     // "R1" or "R2"
  DayGroup day_group = DayGroup::kTueThu;
  std::string date;                 // "2021-06-15" when day_group == kDate
  // BASt class ("Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son") → CNOSSOS category
  // name, or "share" (distributed over 1..3 in proportion).
  std::map<std::string, std::string> class_map;
  FlaggedPolicy flagged = FlaggedPolicy::kUse;  // for K_* flags other than '-'
  double scale = 1.0;               // multiplies every hourly volume
  // Optional calibration: rescale volumes per period so the S1 indicator means equal
  // these values (dB(A)); empty = off.
  std::map<std::string, double> calibrate_to_dba;
};

// One driver profile of the vTypeDistribution (paper §III-A; values are assumptions).
struct DriverProfile {
  std::string name;          // "conservative", "normal", "aggressive"
  double probability = 0;
  double speed_factor_mean = 1, speed_factor_dev = 0.1;
  double tau_s = 1, min_gap_m = 2.5, accel_mps2 = 2.6, decel_mps2 = 4.5, sigma = 0.5;
  double lc_speed_gain = 1, lc_keep_right = 1, lc_cooperative = 1, lc_assertive = 1;
};

// Vehicle type per CNOSSOS category present in the simulation.
struct VehicleClassSpec {
  acoustics::Category category = acoustics::Category::k1;
  std::string vclass = "passenger";  // SUMO vClass
  double length_m = 4.5;
  double max_speed_kmh = 200;        // vehicle's own cap (HGVs: 80)
  double accel_scale = 1, decel_scale = 1;  // multiplies the profile's accel/decel
};

// [fleet]
struct FleetSpec {
  std::vector<VehicleClassSpec> classes;  // categories 1, 2, 3, 4b by default
  std::vector<DriverProfile> profiles;    // probabilities sum to 1
};

// [evaluation]: the receiver and the time frame (paper §III-E).
struct EvaluationSpec {
  double receiver_offset_m = 25;     // lateral distance from the road centreline
  double receiver_height_m = 4;
  double source_height_m = 0.05;
  double sample_interval_s = 10;
  double leq_window_s = 60;
  double start_h = 6;                // simulation starts at 06:00
  double duration_h = 25;
  double discard_h = 1;              // first hour not evaluated
  double step_length_s = 1;
};

enum class ScenarioKind : std::uint8_t { kStatic, kController };

// [[scenarios]]: S1 static at a stage, S2 the controller, S3 static 60/60.
struct ScenarioSpec {
  std::string name;  // "S1"
  std::string description;
  ScenarioKind kind = ScenarioKind::kStatic;
  StageSpec limits;  // for kStatic
};

// [experiment]
struct ExperimentSpec {
  std::vector<std::uint32_t> seeds = {1, 2, 3, 4, 5};
  std::string calibration_scenario = "S1";  // S2 targets calibrated from its runs
  int max_teleports = 100;                  // more than this fails the run ("teleport storm")
  // Wall-clock limits (0 = none). Not hashed: they change how long noisevsl waits, never a
  // result. tool_timeout_s: each netconvert/gnuplot call; run_timeout_s: one whole run.
  double tool_timeout_s = 600;
  double run_timeout_s = 21600;
};

struct Scenario {
  AcousticsSpec acoustics;
  ControlSpec control;
  CorridorSpec corridor;
  DemandSpec demand;
  FleetSpec fleet;
  EvaluationSpec evaluation;
  std::vector<ScenarioSpec> scenarios;
  ExperimentSpec experiment;
  std::string source_name;  // file name or "builtin:paper.toml"
  std::string hash;         // hex digest of the normalised configuration (resume key)
};

// Parses and validates TOML text. All errors are collected and reported in one
// InvalidInput status, one per line, each naming its key path and what was expected:
//   "paper.toml: control.stages[2].hgv_kmh: must be <= stages[1].hgv_kmh (80), got 90"
// Unknown keys are errors. `source_name` prefixes messages; relative file paths in the
// configuration are resolved against `base_dir`.
// The demand file (demand.bast_file) is read through `env`.
Result<Scenario> ParseScenario(std::string_view toml_text, const std::string& source_name,
                               const std::string& base_dir, Env* env);
// Reads a file (or, for an empty path, the embedded configs/paper.toml) through `env` and
// parses it.
Result<Scenario> LoadScenario(const std::string& path, Env* env);

// The canonical serialisation Scenario::hash is computed from: one "key.path=value"
// line per parsed value in a fixed order, numbers as {:.17g}, the demand file as the
// FNV-1a 64 digest of its bytes (not its path). See docs/configuration.md.
std::string CanonicalText(const Scenario& scenario);
// FNV-1a 64 of `bytes`.
std::uint64_t Fnv1a64(std::string_view bytes);

}  // namespace noisevsl::config
