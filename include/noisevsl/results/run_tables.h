// The time series tables of a run folder and of an experiment folder (docs/outputs.md),
// column by column, each with its one writer and reader (results/csv.h):
//   receiver_10s.csv  receiver level per sample interval (dB(A); NaN: no vehicle, silence),
//   control_60s.csv   per control interval: flows veh/h, indicators dB(A), target dB(A),
//                     stages, limits km/h, E2 speeds km/h,
//   stability_e1.csv  per vehicle crossing E1: speed sd m/s, max deceleration m/s², reversals,
//   limits.csv        every actuation of the limits (km/h), warm-up included,
//   demand_hourly.csv simulated demand per hour (veh/h per CNOSSOS category, HGV share %).
// Times: time_s since the simulation start, clock_s / clock_h local time since midnight of
// day 1. NaN is an empty field; stages are integers (NaN: no matching stage).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl::results {

// Columns a reader requires; the other columns of the table are read when present and
// left empty otherwise. Empty = every column of the table.
using Columns = std::vector<std::string_view>;

struct ReceiverSeries {
  std::vector<double> time_s, clock_s, lp_dba, leq60_dba, vehicles_e2;
};
std::string ReceiverCsv(const ReceiverSeries& series);
// A level as ReceiverCsv writes and ParseReceiverCsv reads it back (4 decimals); -inf
// (silence, an empty field) stays -inf. The indicators are computed from these values.
double WrittenLevel(double level_dba);
Result<ReceiverSeries> ParseReceiverCsv(std::string_view text, const std::string& name,
                                        const Columns& required = {});

inline constexpr int kFlowColumns = 5;  // CNOSSOS categories 1, 2, 3, 4a, 4b
struct ControlSeries {
  int num_stages = 0;  // indicator_stage{k}_dba columns
  std::vector<double> time_s, clock_s;
  std::vector<std::string> period;
  std::array<std::vector<double>, kFlowColumns> flow_vph;
  std::vector<double> indicator_obs_dba;
  std::vector<std::vector<double>> indicator_stage_dba;  // [stage][row]
  std::vector<double> target_dba, desired_stage, active_stage, persistence_count;
  std::vector<std::string> reason;
  std::vector<double> pass_kmh, hgv_kmh;
  std::array<std::vector<double>, 3> speed_e2_kmh;  // car, hgv, all
};
std::string ControlCsv(const ControlSeries& series);
Result<ControlSeries> ParseControlCsv(std::string_view text, const std::string& name,
                                      const Columns& required = {});

struct StabilitySeries {
  std::vector<std::string> vehicle, category, group;
  std::vector<double> entry_time_s, speed_sd_mps, max_decel_mps2, reversals;
};
std::string StabilityCsv(const StabilitySeries& series);
Result<StabilitySeries> ParseStabilityCsv(std::string_view text, const std::string& name,
                                          const Columns& required = {});

// limits.csv: one row per actuation; on a road of several gantries a first column
// `gantry` (its name; the rows by gantry in driving order, each in time order).
struct LimitsSeries {
  std::vector<std::string> gantry;  // empty: the corridor's one gantry (no column)
  std::vector<double> time_s, clock_s, stage, pass_kmh, hgv_kmh;
};
std::string LimitsCsv(const LimitsSeries& series);
Result<LimitsSeries> ParseLimitsCsv(std::string_view text, const std::string& name,
                                    const Columns& required = {});

// spacetime_60s.csv of a road (docs/outputs.md): per mainline edge every 60 s, the mean
// number of vehicles on it and their mean speed (empty: no vehicle), for the space–time
// diagram; start_m/end_m the edge's chainage.
struct SpaceTimeSeries {
  std::vector<double> time_s, clock_s, start_m, end_m, vehicles, speed_kmh;
};
std::string SpaceTimeCsv(const SpaceTimeSeries& series);
Result<SpaceTimeSeries> ParseSpaceTimeCsv(std::string_view text, const std::string& name,
                                          const Columns& required = {});

struct DemandSeries {
  std::vector<double> hour, clock_h;
  std::array<std::vector<double>, kFlowColumns> flow_vph;
  std::vector<double> total_vph, hgv_share_pct;
};
std::string DemandHourlyCsv(const DemandSeries& series);
Result<DemandSeries> ParseDemandCsv(std::string_view text, const std::string& name,
                                    const Columns& required = {});

}  // namespace noisevsl::results
