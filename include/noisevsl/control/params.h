// [control]: the controller's parameters (paper §II-D, §III-C, Tables I–II), owned by the
// control layer: the stage table, the per-period targets and the outage rules, their
// defaults (the paper's values) and their validation. config reads the TOML section into
// ControlSpec and reports these problems with the "control." prefix and the TOML line.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/problems.h"
#include "noisevsl/traffic/params.h"

namespace noisevsl::control {

// Most stages a configuration may define.
inline constexpr int kMaxStages = 16;
// A speed limit (stage, static scenario) in km/h: below 5 km/h a motorway limit is a
// standstill (every vehicle waits, then teleports); above 200 km/h no motorway limit.
inline constexpr double kMinLimitKmh = 5;
inline constexpr double kMaxLimitKmh = 200;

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
  std::vector<PeriodSpec> periods;     // ordered by start_h
  double delta_l_db = 1.5;             // ΔL
  double smooth_half_width_s = 3600;   // T_smooth
  std::string night_period = "night";  // the period whose core enforces the last stage
  bool enforce_core_night = true;
  TargetCalibration calibrate = TargetCalibration::kBaseline;
};

// [control.outage]: behaviour of the live controller when detector data stops.
struct OutageSpec {
  double timeout_s = 600;  // after this long without data, go to failsafe_stage
  int failsafe_stage = 2;
};

// [control.actuation]: how a stage's limits reach the simulated vehicles (paper Fig. 6;
// docs/simulation.md §Actuation).
enum class ActuationMode : std::uint8_t {
  kLane,    // "lane": the passenger limit is the lane limit of E1 and E2, changed at once for
            // every vehicle there; drivers see it ahead and slow down before E1
  kGantry,  // "gantry": E1/E2 keep the entry limit; each vehicle takes the limit shown when it
            // passes the sign at the start of E1 and keeps it
};
enum class HgvLimitMode : std::uint8_t {
  kFactor,  // "factor": an HGV drives its speed factor × the HGV limit
  kCap,     // "cap": an HGV drives min(speed factor × passenger limit, HGV limit)
};
// Default gantry (issue #24): drivers take the limit at the sign, as on a real gantry and as
// the paper's Fig. 6 behaves (docs/results.md §Actuation).
struct ActuationSpec {
  ActuationMode mode = ActuationMode::kGantry;
  HgvLimitMode hgv_limit = HgvLimitMode::kFactor;
  // Lane mode with factor HGVs: the behaviour before issue #13, which writes no actuation
  // keys into the configuration hash (so configurations of that time keep their hash).
  [[nodiscard]] bool is_legacy() const {
    return mode == ActuationMode::kLane && hgv_limit == HgvLimitMode::kFactor;
  }
};

// [control]
struct ControlSpec {
  double window_s = 60;           // T_win
  double interval_s = 60;         // T_ctrl
  int persist_intervals = 5;      // N_persist
  std::vector<StageSpec> stages;  // default: paper Table II
  // Per CNOSSOS category (index acoustics::Index): which limit it follows.
  traffic::LimitGroups groups = traffic::kPaperLimitGroups;
  TargetSpec target;
  OutageSpec outage;
  ActuationSpec actuation;
};

// The paper's values: the one place they are written in code (configs/paper.toml and
// data/paper/paper_results.json repeat them as data; tests hold them to these).
std::vector<StageSpec> PaperStages();    // Table II: 100/80, 90/80, 80/80, 70/70, 60/60
std::vector<PeriodSpec> PaperPeriods();  // §III-C: day 7 89.54, evening 19 88.10, night 23 80.01
// L̄_p of the paper's period `name` (PaperPeriods), if it is one of them.
std::optional<double> PaperMeanLevelDba(std::string_view name);

// Validation. Keys are relative to [control] ("stages[2].hgv_kmh") or to [control.target]
// ("periods[1].start_h"); Problem::element is the stages[] / periods[] index.
//
// The stage table: 1..kMaxStages stages, each limit in [kMinLimitKmh, kMaxLimitKmh], both
// limits non-increasing in k (a limit out of range is not compared with its neighbours).
Problems ValidateStages(std::span<const StageSpec> stages);
// The periods: unique names, start_h in [0, 24) strictly increasing, with calibrate =
// kConfig a mean_level_dba for each; night_period names a period; 2·T_smooth within
// every period. A period with start_h outside [0, 24) is not compared (reported there).
Problems ValidateTarget(const TargetSpec& target);

}  // namespace noisevsl::control
