// Comparators of the noise-aware controller: what a road operator would run instead
// (docs/comparators.md). Both decide from the clock and the estimated traffic state
// (traffic/cross_section.h) only; they know nothing of a simulator.
//  - ScheduleSpec: time-of-day static limits (e.g. the A 66 night limit at Frankfurt,
//    100 km/h 22–06; a Bavarian-style night limit, cars 80 / HGV 60 km/h 22–06).
//  - TrafficVsl: a rule-based traffic-oriented VSL in the structure of the German MARZ 2018
//    line-control programmes (harmonisation and congestion programmes switched on and off by
//    thresholds on flow q, speed v and density k per lane, with hysteresis and a minimum
//    switch-on time). Threshold values are configuration (the defaults are assumptions,
//    docs/comparators.md). Units: km/h, veh/h per lane, veh/km per lane, s, local hours.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/problems.h"
#include "noisevsl/common/status.h"
#include "noisevsl/control/params.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::control {

// One entry of a schedule: limits from start_h (local hour in [0, 24)) to the next entry's
// start, cyclically (the last entry runs past midnight to the first).
struct ScheduleEntry {
  double start_h = 0;
  double pass_kmh = 0;
  double hgv_kmh = 0;
};
// Invariant (ValidateSchedule): 1..24 entries, start_h strictly increasing in [0, 24),
// limits in [kMinLimitKmh, kMaxLimitKmh].
struct ScheduleSpec {
  std::vector<ScheduleEntry> entries;
};
// The entry in force at clock_s (s since midnight of day 0; any day); -1: no entries.
int ScheduleEntryAt(const ScheduleSpec& schedule, double clock_s);
// The limits of that entry ({0, 0} without entries).
StageSpec ScheduleLimitsAt(const ScheduleSpec& schedule, double clock_s);
// Keys relative to the scenario table ("schedule[1].start_h"), element = schedule[] index.
Problems ValidateSchedule(const ScheduleSpec& schedule);

// One programme of the traffic VSL. It switches on when ANY of its on-criteria holds and
// switches off when it has been on for at least min_on_s and EVERY criterion it uses is back
// on the off side. A threshold of 0 is unused. Flow and density are per lane.
struct TrafficLevelSpec {
  std::string name;  // "harmonisation", "congestion"
  double pass_kmh = 0, hgv_kmh = 0;
  double on_flow_vph_lane = 0, off_flow_vph_lane = 0;              // on: q >= on; off: q < off
  double on_density_veh_km_lane = 0, off_density_veh_km_lane = 0;  // on: k >= on; off: k < off
  double on_speed_kmh = 0, off_speed_kmh = 0;                      // on: v <= on; off: v > off
  double min_on_s = 0;
};
// Levels from least to most restrictive; the most restrictive level that is on is shown,
// the baseline when none is.
struct TrafficVslSpec {
  StageSpec baseline{100, 80};
  std::vector<TrafficLevelSpec> levels;
  int min_vehicles = 1;  // a speed criterion needs this many passages in the window
};
// Keys relative to the traffic table ("levels[0].off_flow_vph_lane"); element = levels[]
// index. Checks: 1..kMaxStages levels, names non-empty and unique, limits in range and
// non-increasing from the baseline through the levels, each level with at least one
// on-criterion, off-thresholds on the hysteresis side (off_flow <= on_flow, off_density <=
// on_density, off_speed >= on_speed) and given exactly when the on-threshold is.
Problems ValidateTrafficVsl(const TrafficVslSpec& spec);

struct TrafficDecision {
  StageSpec limits;
  int level = -1;  // index of the shown level; -1: baseline
  double flow_vph_lane = 0, density_veh_km_lane = 0, speed_kmh = 0;
};

class TrafficVsl {
 public:
  // lanes: lanes of the cross-section (> 0). Errors: ValidateTrafficVsl's, as InvalidInput.
  static Result<TrafficVsl> Create(const TrafficVslSpec& spec, int lanes);
  // One decision per control interval, in non-decreasing time.
  TrafficDecision Decide(const traffic::TrafficState& state, double time_s);
  [[nodiscard]] const TrafficVslSpec& spec() const { return spec_; }

 private:
  TrafficVsl(TrafficVslSpec spec, int lanes)
      : spec_(std::move(spec)), lanes_(lanes), on_since_s_(spec_.levels.size(), -1) {}
  TrafficVslSpec spec_;
  int lanes_;
  std::vector<double> on_since_s_;  // -1: off
};

}  // namespace noisevsl::control
