// BASt annual statistics of the permanent counting stations ("Jahresauswertung",
// `Jawe<year>.csv`, one row per station) and the hourly demand built from them: the
// within-period hourly shape of an hourly BASt file (demand/bast.h) scaled per class group
// to the station's mean hourly volumes per period (Q_<P|L1|L2|K>_<D|E|N>) and to the
// direction's share (DTV_*_Ri1/Ri2). Format and every step: docs/demand.md §Station
// statistics. Units: DTV vehicles/day, Q and flows vehicles/hour, shares 0..1.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/params.h"
#include "noisevsl/demand/profile.h"

namespace noisevsl::demand {

// The RLS-19 class groups of the Q_* columns: P cars (incl. vans, cars with trailer),
// L1 heavy without trailer and buses, L2 heavy with trailer and semi-trailers, K motorcycles.
inline constexpr int kStationGroups = 4;
inline constexpr std::array<std::string_view, kStationGroups> kStationGroupNames = {"P", "L1", "L2",
                                                                                    "K"};
// Periods of the Q_* columns: D (12 h), E (4 h), N (8 h).
inline constexpr int kStationPeriods = 3;
inline constexpr std::array<std::string_view, kStationPeriods> kStationPeriodNames = {"D", "E",
                                                                                      "N"};
inline constexpr std::array<int, kStationPeriods> kStationPeriodHours = {12, 4, 8};

// A numeric value of the file: absent (empty field) or a number.
using StationValue = std::optional<double>;

// One station (one data line). Values that are empty in the file (stations with data
// problems) are nullopt; StationDemandInputs names them when the station is used.
struct StationRow {
  int line = 0;                          // 1-based line in the file (header = 1)
  std::int64_t number = 0;               // DZ_Nr
  std::string name;                      // DZ_Name (UTF-8 as in the file; escape before printing)
  std::string road;                      // Str_Kl + Str_Nr, e.g. "A66" ("" if absent)
  std::string towards_ri1, towards_ri2;  // Fernziel_Ri1/Ri2 (may be empty)
  StationValue lanes;                    // Anz_Fs_Q: lanes of the cross-section, both directions
  StationValue km;                       // Betriebs_km (optional column): the road's chainage, km
  StationValue dtv_kfz_q, dtv_kfz_ri1, dtv_kfz_ri2;  // DTV_Kfz_MobisSo_*: all vehicles
  StationValue dtv_sv_q, dtv_sv_ri1, dtv_sv_ri2;     // DTV_SV_MobisSo_*: heavy vehicles
  StationValue psv_q;                                // pSV_MobisSo_Q: heavy share, %
  // q[period][group]: Q_<group>_<period>, veh/h, both directions together.
  std::array<std::array<StationValue, kStationGroups>, kStationPeriods> q{};
};

struct StationTable {
  std::string source_name;  // file name used in messages (escaped)
  std::vector<StationRow> rows;
};

// Bounds of the reader (a file beyond them is refused, naming the bound).
inline constexpr std::size_t kMaxStationFileBytes = std::size_t{64} << 20;  // full Germany ≈ 6 MB
inline constexpr std::size_t kMaxStationLineBytes = std::size_t{1} << 16;
inline constexpr std::size_t kMaxStationFields = 4096;
inline constexpr std::size_t kMaxStationRows = 100000;

// Parses the text of a Jawe<year>.csv: ';'-separated, no quoting, fields stripped of blanks,
// CRLF or LF, a UTF-8 byte-order mark tolerated; numbers with decimal comma and '.' as
// thousands separator ("1.899" = 1899, "3,3" = 3.3, "1.101,5"). Columns are found by header
// name; required: DZ_Nr, DZ_Name, Anz_Fs_Q, DTV_Kfz_MobisSo_{Q,Ri1,Ri2},
// DTV_SV_MobisSo_{Q,Ri1,Ri2}, pSV_MobisSo_Q, Q_{P,L1,L2,K}_{D,E,N}. A malformed non-empty
// value is an error "Jawe2023_A66.csv:7: column Q_P_D: expected a number (decimal comma,
// '.' thousands), got \"1,2,3\""; an empty one is stored as absent.
Result<StationTable> ParseStationStatsCsv(std::string_view contents,
                                          const std::string& source_name);
// Reads a file (at most kMaxStationFileBytes) or the embedded A 66 file for
// embedded::kStationsA66Name.
Result<StationTable> LoadStationStats(const std::string& path_or_builtin, Env* env);

// The row of station `number`, or an error naming the file and the station.
Result<const StationRow*> FindStation(const StationTable& table, std::int64_t number);

// What a station's demand needs, all present (else an error naming the station, its line
// and the empty columns): the period means and the direction shares.
struct StationDemandInputs {
  std::int64_t number = 0;
  std::string label;  // "6833 Hofheim (BASt Jahresauswertung, Jawe2023_A66.csv)"
  std::array<std::array<double, kStationGroups>, kStationPeriods> q_vph{};  // both directions
  double light_share = 0.5;  // of P and K in the chosen direction: (Kfz−SV)_Ri / (Kfz−SV)_Q
  double heavy_share = 0.5;  // of L1 and L2: SV_Ri / SV_Q
  double dtv_q = 0;          // DTV_Kfz_MobisSo_Q
  // The file's identity 12·ΣQ_D + 4·ΣQ_E + 8·ΣQ_N vs DTV_Kfz_MobisSo_Q: (sum − DTV) / DTV.
  double identity_rel = 0;
};
// `direction` "R1" (Ri1) or "R2" (Ri2).
Result<StationDemandInputs> StationInputs(const StationTable& table, const StationRow& row,
                                          std::string_view direction);

// 12·ΣQ_D + 4·ΣQ_E + 8·ΣQ_N (veh/day, both directions).
double StationDailyFromPeriods(
    const std::array<std::array<double, kStationGroups>, kStationPeriods>& q_vph);

// The period (0 D, 1 E, 2 N) of clock hour h (h..h+1) for D/E/N starting at the given hours
// (StationSpec::day_start_h etc., whole hours, D < E < N cyclically).
int StationPeriodOfHour(const StationSpec& spec, int hour);

// The hourly BASt class map that groups an hourly file into the four Q groups (P: Pkw, Lfw,
// PmA, Son shared; L1: Bus, LoA; L2: Lzg; K: Mot), as CNOSSOS slots 1, 2, 3, 4b.
std::map<std::string, std::string> StationShapeClassMap();

// The demand of one direction: for every hour h of period p and group g,
//   flow_g(h) = Q_g,p · share_g · shape_g(h),  shape_g(h) = s_g(h) / mean_{h' in p} s_g(h'),
// s_g the hourly file's profile (days and direction of `spec`, grouped by
// StationShapeClassMap); a group with Q > 0 but no vehicles in the shape's period gets a
// flat shape (counted in `flat_periods`). Groups then go to CNOSSOS categories by
// spec.station.class_map (default P→1, L1→2, L2→3, K→4b), multiplied by spec.scale.
struct StationProfileInfo {
  int flat_periods = 0;  // (group, period) pairs with a flat shape
};
Result<DailyProfile> StationProfile(const StationDemandInputs& inputs, const BastTable& shape,
                                    const DemandSpec& spec, DemandAnomalies* anomalies,
                                    StationProfileInfo* info);

// One line of `noisevsl demand stations`: a station and, if its values are complete, the
// demand StationProfile builds for it and the indicator of paper Eq. 2–3 per period.
struct StationSummary {
  std::int64_t number = 0;
  std::string name;                           // escaped
  std::optional<double> lanes, dtv_q, psv_q;  // as in the file (lanes both directions)
  std::string problem;                        // why no demand ("" = complete)
  double identity_rel = 0;                    // see StationDemandInputs
  double direction_dtv = 0;             // veh/day of the built demand (24 h, chosen direction)
  double hgv_share = 0;                 // categories 2+3 of the built demand, share of vehicles
  double hgv_density_share = 0;         // the same weighted by 1/speed (share of vehicles present)
  std::vector<double> period_mean_dba;  // per control.target.periods: mean of the hours' Eq. 2–3
};
// For every station of `table`: the demand of `spec` (direction, days of the shape, class
// maps, D/E/N hours) and, per period of `periods` (an hour belongs to the period of its
// midpoint), the arithmetic mean over its hours of HourIndicatorDba at `speeds` (the
// passenger and HGV speeds; the S1 limits or measured speeds).
Result<std::vector<StationSummary>> SummariseStations(
    const StationTable& table, const BastTable& shape, const DemandSpec& spec,
    const control::TargetSpec& periods, const acoustics::EmissionModel& model,
    const control::StageSpec& speeds, const traffic::LimitGroups& groups);

// Parses a number of the file ("1.234,5"): nullopt if malformed. For tests and the fuzzer.
std::optional<double> ParseGermanNumber(std::string_view s);

}  // namespace noisevsl::demand
