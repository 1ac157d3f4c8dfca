// The simulation run loop of one (scenario, seed), independent of SUMO: it drives any
// sim::Simulator step by step with explicit phases per step
//   step → sense (E1 passages into each gantry's estimator) → account (stability and
//   mobility on E1 every step; every receiver and the E2 speeds every sample_interval_s;
//   air every step) → estimate (WindowEstimator, every control.interval_s) → decide (each
//   gantry's LimitPolicy, limit_policy.h: one per scenario kind) → actuate
//   (Simulator::SetLimits when a gantry's aspect changes),
// and collects everything docs/outputs.md asks of a run folder. Clock: clock_s =
// start_h·3600 + time_s. Only time after discard_h is evaluated. docs/simulation.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/levels.h"
#include "noisevsl/acoustics/receiver.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/controller.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/sim/simulator.h"
#include "noisevsl/traffic/stability.h"

namespace noisevsl::run {

// One receiver of the run: its configuration (along_m resolved) and where the loop samples
// it. A receiver left of the driving direction is evaluated as its mirror image on the
// right with every source reflected about y = mirror_y_m (the lanes are symmetric about the
// centreline), so the CNOSSOS road site, whose near edge faces y < centreline, serves both.
struct LoopReceiver {
  config::ReceiverSpec spec;
  acoustics::ReceiverPosition position;  // right-side equivalent
  bool mirror = false;
  double mirror_y_m = 0;
};

struct LoopSpec {
  const config::Scenario* scenario = nullptr;
  const config::ScenarioSpec* run = nullptr;  // the scenario being run
  const acoustics::EmissionModel* model = nullptr;
  // L̄_p per period; overrides the configuration's mean_level_dba when not empty. Required
  // (here or in the configuration) for controller scenarios; optional for static ones
  // (without it their target_dba column stays empty).
  std::vector<double> period_means_dba;
  acoustics::ReceiverPosition receiver;
  // Every receiver in order (ReceiversOf); empty = `receiver` alone, named "paper". The
  // first is the one of receiver_10s.csv and of run.json's leq_dba.
  std::vector<LoopReceiver> receivers;
  // The road as the CNOSSOS receiver sees it (used when acoustics.propagation.model is
  // cnossos; RoadSiteOf fills it from the corridor).
  acoustics::RoadSite road;
  std::function<void(double sim_hours_done)> progress;  // every 10 simulated minutes
};

// The paper's receiver: at the midpoint of E2, offset_m to the right of the driving
// direction (+x), i.e. at y = centreline − offset_m, height_m above the road.
acoustics::ReceiverPosition ReceiverAtE2Midpoint(const sim::CorridorGeometry& geometry,
                                                 double offset_m, double height_m);

// Every receiver of the configuration (config::EvaluationReceivers) on the corridor: along_m
// from the start of E2 (default: its midpoint), offset_m from the centreline on its side.
std::vector<LoopReceiver> ReceiversOf(const config::Scenario& sc,
                                      const sim::CorridorGeometry& geometry);

// The corridor as a straight road for the CNOSSOS receiver: lanes of [corridor] around the
// centreline, the near edge towards the receiver (y < centreline), sources tabulated over
// E2 ± kRoadSiteMarginM.
inline constexpr double kRoadSiteMarginM = 50;
acoustics::RoadSite RoadSiteOf(const config::Scenario& sc, const sim::CorridorGeometry& geometry);

inline constexpr int kGroupCar = 0, kGroupHgv = 1, kGroupAll = 2;  // speed classes

struct ReceiverRow {
  double time_s, clock_s, lp_dba, leq_dba;  // -inf: silence
  int vehicles;
};

struct ControlRow {
  double time_s, clock_s;
  int period;
  std::array<double, acoustics::kCategories> flow_vph;
  double indicator_obs_dba;
  std::array<double, control::kMaxStages> indicator_dba;
  double target_dba;                                   // NaN: no target
  int desired_stage, active_stage, persistence_count;  // -1: no matching stage (static)
  std::string_view reason;  // static string, or a level name of the run's configuration
  double pass_kmh, hgv_kmh;
  std::array<double, 3> speed_e2_kmh;  // car, hgv, all; NaN: no vehicle sample
};

// One actuation: the limits set at time_s (t = 0: the initial limits), warm-up included.
// SUMO applies them from the step that starts at time_s (docs/outputs.md, limits.csv).
struct LimitChange {
  double time_s, clock_s;
  int stage;  // -1: no matching stage (static limits off the stage table)
  double pass_kmh, hgv_kmh;
};

// Mean of samples, count.
struct MeanAcc {
  double sum = 0;
  std::int64_t n = 0;
  void Add(double v) {
    sum += v;
    ++n;
  }
  [[nodiscard]] double Mean() const;  // NaN if empty
};

// A stop: a vehicle's speed falls below this (or is first seen below it) on E1 (checked every
// step) or E2 (checked at the receiver samples, every evaluation.sample_interval_s).
inline constexpr double kStopSpeedKmh = 10;

// Mobility through E1 + E2 of one period and class (docs/outputs.md "mobility").
struct MobilityAcc {
  std::int64_t passages = 0;  // vehicles that entered E1 after discard_h and left E2
  double travel_time_sum_s = 0, delay_sum_s = 0;
  std::vector<double> travel_times_s;  // of the passages, for the 95th percentile
  std::int64_t stops = 0;              // stops of those passages
  std::int64_t exits = 0;              // vehicles leaving E2 in the evaluated time (throughput)
};

// Emissions and distance on E1 + E2 in one period (sim::ZoneTotals differences).
struct AirAcc {
  double co2_mg = 0, nox_mg = 0, pm10_mg = 0, vehicle_m = 0;
};

// The samples of one receiver: its rows (evaluated time) and its energy sums per period p
// (0..P-1) and, at index P, the 24 h evaluated; with a CNOSSOS receiver model also the same
// samples under the paper's Eq. 5 (leq_paper; empty otherwise).
struct ReceiverTrack {
  std::vector<ReceiverRow> rows;
  std::vector<acoustics::EnergyAccumulator> leq, leq_paper;
};

// What one gantry's zone (its E1 + E2) accounted, per period p (0..P-1) and, at index P,
// the 24 h evaluated: E2 speeds by class (kGroupCar, kGroupHgv, kGroupAll), mobility (a
// passage counts in the period of its exit), air; the free-flow times (car, HGV: zone
// length / stage-0 limit) and the stability of its E1's evaluated vehicles.
struct ZoneAccounts {
  std::vector<std::array<MeanAcc, 3>> speed_kmh;
  std::vector<std::array<MobilityAcc, 3>> mobility;
  std::vector<AirAcc> air;
  std::array<double, 2> free_flow_s{};
  traffic::ClassStability stability_car, stability_hgv;
};

// What one gantry did: its control rows (evaluated time), every actuation from t = 0
// (warm-up included), the control intervals per period and stage, the transitions per
// period, and its zone's accounts.
struct GantryTrack {
  std::string name;
  ZoneAccounts zone;
  std::vector<ControlRow> control;
  std::vector<LimitChange> limit_changes;
  std::vector<std::vector<std::int64_t>> stage_intervals;  // [period][stage]
  std::vector<std::int64_t> transitions;                   // [period]
};

// A road's mainline, sampled with the receivers (every evaluation.sample_interval_s): the
// space–time diagram's rows, one per edge every kSpaceTimeIntervalS (or sample interval, if
// longer; warm-up included), with the mean number of vehicles on the edge over the
// interval's samples and their vehicle-weighted mean speed (NaN: no vehicle); and the
// road-wide totals over the evaluated time: vehicle-metres, vehicle-seconds, CO2 (mg).
inline constexpr double kSpaceTimeIntervalS = 60;
struct SpaceTimeRow {
  double time_s, clock_s;  // end of the interval
  double start_m, end_m;   // the edge's chainage
  double vehicles, speed_kmh;
};
struct RoadAcc {
  double vehicle_m = 0, vehicle_s = 0, co2_mg = 0;
};

struct RunResult {
  std::string scenario_name;
  bool controller = false;
  int num_stages = 0;
  std::vector<std::string> period_names;
  std::optional<std::vector<double>> period_means_dba;  // as used (resolved)
  // Every receiver in order (index 0: the one of receiver_10s.csv and run.json's leq_dba),
  // its configuration and its samples.
  std::vector<config::ReceiverSpec> receiver_specs;
  std::vector<ReceiverTrack> receivers;
  acoustics::ReceiverModel receiver_model = acoustics::ReceiverModel::kPaper;
  // Every gantry in driving order (the corridor: one). The run-level metrics below are the
  // first gantry's; a road's run.json adds every gantry's zone ("gantries").
  std::vector<GantryTrack> gantries;
  bool per_gantry = false;  // write the gantries' zones (a road; the corridor: no)
  std::vector<traffic::VehicleStability> stability;  // evaluated vehicles
  std::vector<std::string> stability_names;          // vehicle names, parallel to `stability`
  double sample_interval_s = 0;
  acoustics::IndicatorSpec indicators;
  std::vector<std::array<MeanAcc, 3>> speed_kmh;  // [period][car, hgv, all]
  traffic::ClassStability stability_car, stability_hgv;
  // Mobility and air per period p (0..P-1) and, at index P, the 24 h evaluated; mobility
  // by class kGroupCar, kGroupHgv, kGroupAll. A passage counts in the period of its exit.
  std::vector<std::array<MobilityAcc, 3>> mobility;
  std::vector<AirAcc> air;
  std::vector<double> evaluated_s;      // evaluated simulated time per period (and 24 h)
  std::array<double, 2> free_flow_s{};  // car, HGV: (E1 + E2 length) / stage-0 limit
  // Every count section (Layout::counts) in order: vehicles crossing it per simulated hour
  // and limit group, warm-up included.
  std::vector<results::SectionCount> counts;
  std::vector<SpaceTimeRow> spacetime;  // roads only
  std::vector<RoadAcc> road;            // per period and 24 h; roads only (else empty)
  sim::Counters counters;
  std::int64_t clamped_speeds = 0;  // E2 vehicle samples below 20 km/h (receiver clamp)
  double sim_time_s = 0;
};

// Runs the loop to scenario.evaluation.duration_h. Errors: kInvalidInput (missing period
// means), kInternal (a time grid LoadScenario did not check: intervals are whole multiples
// of the step there), kExternal (simulator step failed; teleport storm: more than
// experiment.max_teleports teleports).
Result<RunResult> RunLoop(sim::Simulator& simulator, const LoopSpec& spec);

// What run.json records besides the RunResult.
struct RunMeta {
  std::uint32_t seed = 0;
  std::string config_hash, sumo_version, noisevsl_version;
  double wall_time_s = 0;
  std::int64_t demand_gaps = 0;
  std::vector<std::pair<std::string, std::int64_t>> extra_anomalies;  // demand anomalies
};

// File contents (docs/outputs.md), deterministic.
std::string ReceiverCsv(const RunResult& record);
std::string ControlCsv(const RunResult& record);
std::string StabilityCsv(const RunResult& record);
std::string LimitsCsv(const RunResult& record);
std::string RunJson(const RunResult& record, const RunMeta& meta);
// run.json of a failed run: {"ok": false, "error": ...}.
std::string FailedRunJson(const std::string& scenario, std::uint32_t seed,
                          const std::string& config_hash, const Status& error);

// The receivers' files and run.json entries (receiver_outputs.cc, docs/indicators.md).
// The series file of receiver i: receiver_10s.csv for the first, receiver_<name>.csv after.
std::string ReceiverSeriesName(const RunResult& record, std::size_t i);
std::string ReceiverSeriesCsv(const RunResult& record, std::size_t i);
// Every receiver's position, Leq per period and indicators, computed from its series as
// written (results::WrittenLevel), so they recompute from the file.
std::vector<results::ReceiverSummary> ReceiverSummaries(const RunResult& record);
results::NamedValues IndicatorSettings(const RunResult& record);

// Writes the four CSV files, then run.json last, each atomically.
Status WriteRunOutputs(const RunResult& record, const RunMeta& meta, const std::string& dir,
                       Env* env);

}  // namespace noisevsl::run
