// The calibration of a road's demand against its counting stations (issue #25,
// docs/networks.md §Calibration): per station, clock hour and group (car, hgv, all) the
// observed flow (the station's statistics, network::CountPointSpec::observed_vph) against
// the simulated one (the vehicles its count section saw in the calibration scenario's
// runs, run.json "counts", mean over the runs; only whole simulated hours after discard_h;
// a clock hour simulated more than once is their mean), and the GEH statistic
//   GEH = sqrt(2 (M − C)² / (M + C))   (M simulated, C observed, veh/h; 0 when both are 0)
// the UK DMRB calibration criterion asks below 5 on at least 85 % of the counts.
// calibration_stations.csv: station,hour,group,observed_vph,simulated_vph,geh.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/network/params.h"
#include "noisevsl/results/run_summary.h"

namespace noisevsl::results {

inline constexpr double kGehAcceptable = 5.0;
inline constexpr std::size_t kMaxCalibrationRows = 100000;

struct StationCalibrationRow {
  std::int64_t station = 0;
  int hour = 0;       // clock hour 0..23
  std::string group;  // "car", "hgv", "all"
  double observed_vph = 0, simulated_vph = 0, geh = 0;
};

struct StationCalibration {
  std::string scenario;                     // whose runs (experiment.calibration_scenario)
  int runs = 0;                             // ok runs with counts
  std::vector<StationCalibrationRow> rows;  // by station (driving order), hour, group
};

double Geh(double simulated_vph, double observed_vph);

// The share (0..1) of rows of `group` ("" = every row) with GEH < 5; NaN without rows.
double GehAcceptableShare(const StationCalibration& c, std::string_view group);

// The calibration from the runs' counts. The clock hour of simulated hour h is
// (start_h + h) mod 24 (start_h a whole hour, config checks it). Runs without "counts" are
// left out; no run: no rows.
StationCalibration CalibrateStations(const std::vector<network::CountPointSpec>& points,
                                     const std::vector<const RunSummary*>& runs,
                                     const std::string& scenario, double start_h, double discard_h,
                                     double duration_h);

// calibration_stations.csv (flows and GEH with 3 decimals) and its parser (the report's
// figure; errors name the file and line).
std::string CalibrationStationsCsv(const StationCalibration& c);
Result<StationCalibration> ParseCalibrationStationsCsv(std::string_view text,
                                                       const std::string& name);

}  // namespace noisevsl::results
