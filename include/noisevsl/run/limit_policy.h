// LimitPolicy: what limits one gantry shows, decided once per control interval from the
// estimated traffic state and the clock (units: km/h, s since start, s since midnight).
// One policy per scenario kind (config::ScenarioKind): the noise-aware controller (paper
// §II-C), a static stage, a time-of-day schedule and the traffic VSL comparators
// (docs/comparators.md). The run loop (run_loop.h) asks the policy and actuates when the
// shown aspect changes; it never asks which kind it runs. docs/simulation.md §Phases.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string_view>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/params.h"
#include "noisevsl/control/target.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::run {

// The aspect a gantry shows: its limits and, when they are a row of the stage table, that
// row (-1: limits off the table, e.g. a comparator's 120 km/h).
struct Aspect {
  control::StageSpec limits;
  int stage = -1;
};
// Whether two aspects differ (another stage, or other limits). Limits are compared as the
// values the policy took from the configuration, never recomputed, so equality is exact.
bool AspectChanged(const Aspect& a, const Aspect& b);

// One decision: the aspect to show and what control_60s.csv records of it.
struct PolicyDecision {
  Aspect aspect;
  int desired_stage = -1;  // -1: no matching stage
  int persistence_count = 0;
  std::array<double, control::kMaxStages> indicator_dba{};  // per stage of the table
  std::string_view reason;  // a static string, or a name owned by the configuration
};

class LimitPolicy {
 public:
  virtual ~LimitPolicy() = default;
  // The aspect at t = 0 (clock0_s: the clock then).
  [[nodiscard]] virtual Aspect Initial(double clock0_s) const = 0;
  // One decision per control interval, in non-decreasing time.
  virtual PolicyDecision Decide(const traffic::TrafficState& state, double time_s,
                                double clock_s) = 0;
};

// The policy of `run`'s kind. `target` is required for controller scenarios (the loop
// checks); lanes: of the cross-section (the traffic VSL's per-lane thresholds). The model,
// control and run outlive the policy and every decision's reason (it may point into run).
// Errors: the controller's and the traffic VSL's.
Result<std::unique_ptr<LimitPolicy>> MakeLimitPolicy(
    const config::ScenarioSpec& run, const control::ControlSpec& control,
    const acoustics::EmissionModel& model, const std::optional<control::TargetProfile>& target,
    int lanes);

}  // namespace noisevsl::run
