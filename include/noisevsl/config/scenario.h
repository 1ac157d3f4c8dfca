// Scenario: the validated, immutable description of one noisevsl study, parsed once
// from a TOML file (configs/paper.toml is the paper's). Every section below maps to a
// TOML table of the same name; units are in the field names. After LoadScenario
// succeeds every invariant documented here holds, so the rest of noisevsl never
// re-validates. Run state (SUMO, controller counters) lives elsewhere.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "noisevsl/acoustics/indicators.h"
#include "noisevsl/acoustics/params.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/hash.h"
#include "noisevsl/common/status.h"
#include "noisevsl/control/comparators.h"
#include "noisevsl/control/params.h"
#include "noisevsl/demand/params.h"
#include "noisevsl/network/layout.h"
#include "noisevsl/network/params.h"
#include "noisevsl/network/station_split.h"
#include "noisevsl/traffic/params.h"

namespace noisevsl::config {

// The layers own their sections' parameter structs, defaults and the checks between
// their own keys: acoustics/params.h ([acoustics]), traffic/params.h (limit groups,
// [fleet]), control/params.h ([control]), demand/params.h ([demand]). This file composes
// them with the study-level sections (corridor, evaluation, scenarios, experiment), read
// and cross-checked here. Aliases, only to avoid churn in files other changes own
// (experiment/stability, sim/simulator and sumo_simulator, experiment.cc, bench/): new
// code uses the owning layer's name.
using control::ControlSpec;
using control::TargetCalibration;
using traffic::LimitGroup;

// [corridor]: a straight one-direction motorway: warm-up, E1, E2.
struct CorridorSpec {
  double warmup_m = 1000;
  double e1_m = 1000;
  double e2_m = 1000;
  int lanes = 3;
  double lane_width_m = 3.5;
  double entry_speed_kmh = 100;  // limit on the warm-up section (= S1 car limit)
};

// [[evaluation.receivers]]: one receiver beside E2 (docs/indicators.md §Receivers).
struct ReceiverSpec {
  std::string name;               // a safe name; its series is receiver_<name>.csv
  std::optional<double> along_m;  // from the start of E2 in the driving direction; none = midpoint
  double offset_m = 25;           // lateral distance from the road centreline
  bool left = false;              // left of the driving direction (the paper's is right)
  double height_m = 4;
};
inline constexpr std::size_t kMaxReceivers = 64;
// receivers_preset = "line": the paper's receiver and three farther out on its line.
inline constexpr std::array<double, 4> kLinePresetOffsetsM = {25, 50, 100, 200};

// [evaluation]: the receiver and the time frame (paper §III-E).
struct EvaluationSpec {
  double receiver_offset_m = 25;  // lateral distance from the road centreline
  double receiver_height_m = 4;
  double source_height_m = 0.05;
  double sample_interval_s = 10;
  double leq_window_s = 60;
  double start_h = 6;  // simulation starts at 06:00
  double duration_h = 25;
  double discard_h = 1;  // first hour not evaluated
  double step_length_s = 1;
  // Every receiver (receivers_preset resolved into it); empty = the paper's receiver alone
  // (receiver_offset_m, receiver_height_m at the E2 midpoint). EvaluationReceivers resolves.
  std::vector<ReceiverSpec> receivers;
  acoustics::IndicatorSpec indicators;  // [evaluation.indicators]
};

// The receivers of a run in order: `receivers`, or the paper's receiver named "paper".
std::vector<ReceiverSpec> EvaluationReceivers(const EvaluationSpec& evaluation);

// kSchedule and kTraffic: the operators' comparators (control/comparators.h,
// docs/comparators.md).
enum class ScenarioKind : std::uint8_t { kStatic, kController, kSchedule, kTraffic };
// "static", "controller", "schedule", "traffic".
std::string_view ScenarioKindName(ScenarioKind kind);

// [[scenarios]]: S1 static at a stage, S2 the controller, S3 static 60/60; comparators:
// a time-of-day schedule ([[scenarios.schedule]]) or the traffic VSL ([scenarios.traffic]).
struct ScenarioSpec {
  std::string name;  // "S1"
  std::string description;
  ScenarioKind kind = ScenarioKind::kStatic;
  control::StageSpec limits;             // for kStatic
  control::ScheduleSpec schedule = {};   // for kSchedule
  control::TrafficVslSpec traffic = {};  // for kTraffic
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
  acoustics::AcousticsSpec acoustics;
  control::ControlSpec control;
  CorridorSpec corridor;
  network::NetworkSpec network;        // [network]; kind corridor: the [corridor] road
  network::Layout layout;              // the network resolved (kind corridor: from [corridor])
  network::SplitCounts station_split;  // [demand.stations]: what the ramp split could not do
  demand::DemandSpec demand;
  traffic::FleetSpec fleet;
  EvaluationSpec evaluation;
  std::vector<ScenarioSpec> scenarios;
  ExperimentSpec experiment;
  std::string source_name;  // file name or "builtin:paper.toml"
  std::string hash;         // hex digest of the normalised configuration (resume key)
};

// The network resolved (Scenario::layout): a road description's layout, or the corridor's
// three edges from [corridor]. ParseScenario sets it; code that builds or edits a Scenario
// by hand calls it again.
network::Layout LayoutOf(const Scenario& scenario);

// The scenario named `name` of `scenario`, nullptr when it has none; and whether it is one
// of kind `kind` (the one lookup of a scenario by name).
const ScenarioSpec* FindScenario(const Scenario& scenario, std::string_view name);
bool IsScenarioOfKind(const Scenario& scenario, std::string_view name, ScenarioKind kind);

// Parses and validates TOML text. All errors are collected and reported in one
// InvalidInput status, one per line, each naming its key path and what was expected:
//   "paper.toml: control.stages[2].hgv_kmh: must be <= stages[1].hgv_kmh (80), got 90"
// Unknown keys are errors. `source_name` prefixes messages; relative file paths in the
// configuration are resolved against `base_dir`.
// The demand file (demand.bast_file) is read through `env`.
Result<Scenario> ParseScenario(std::string_view toml_text, const std::string& source_name,
                               const std::string& base_dir, Env* env);
// A configuration as loaded: the parsed scenario, the exact text it was parsed from and the
// folder its relative paths resolve against. The one place that decides "built-in copy or
// file": an empty path is the embedded configs/paper.toml (resolved against the working
// directory), anything else a file read once through `env` (so the text written into an
// experiment folder is the text that was parsed).
struct LoadedConfig {
  Scenario scenario;
  std::string text;
  std::string base_dir;
};
Result<LoadedConfig> LoadConfig(const std::string& path, Env* env);
// LoadConfig's scenario.
Result<Scenario> LoadScenario(const std::string& path, Env* env);

// The canonical serialisation Scenario::hash is computed from: one "key.path=value"
// line per parsed value in a fixed order, numbers as {:.17g}, the demand file as the
// FNV-1a 64 digest of its bytes (not its path). See docs/configuration.md.
std::string CanonicalText(const Scenario& scenario);

}  // namespace noisevsl::config
