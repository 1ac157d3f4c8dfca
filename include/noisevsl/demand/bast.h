// BASt hourly counts ("Stundenwerte" of the permanent automatic counting stations of the
// German Federal Highway Research Institute, BASt) and the demand derived from them
// (paper §III-A): a 24-hour profile of flows per CNOSSOS-EU category (veh/h), hour 0 =
// 00:00–01:00 local time. Format, flags, day groups and class mapping: docs/demand.md.
//
// Units: counts are vehicles per hour and direction; flows are veh/h; levels dB(A).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"

namespace noisevsl::demand {

// BASt columns read per direction: the eight TLS classes used for the mapping, Sat
// (a part of Lzg, informational) and the aggregates PLZ, Lkw, KFZ (identity checks).
enum class BastColumn : std::uint8_t {
  kPkw, kLfw, kPmA, kMot, kBus, kLoA, kLzg, kSon,  // classes (mapped)
  kSat,                                            // semi-trailers, included in Lzg
  kPlz, kLkw, kKfz,                                // aggregates
};
inline constexpr int kBastColumns = 12;
inline constexpr int kBastClasses = 8;  // kPkw..kSon
// "Pkw", ..., "KFZ" (as in the file's header, without the _R1/_R2 suffix).
std::string_view BastColumnName(BastColumn c);
std::optional<BastColumn> ParseBastClass(std::string_view name);  // the 8 classes only

struct BastValue {
  std::int32_t count = 0;
  char flag = '-';  // K_* quality flag; '-' original
};

// One hour of one day (one data line of the file).
struct BastRow {
  int year = 0, month = 0, day = 0;  // from Datum YYMMDD (year 2000 + YY)
  int weekday = 0;                   // Wotag: 1 Monday .. 7 Sunday
  char day_type = 'w';               // Fahrtzw: 'w' working day, 'u' school holiday, 's' Sunday/holiday
  int hour = 0;                      // Stunde 1..24; hour 1 = 00:00–01:00
  int line = 0;                      // 1-based line number in the file (header = 1)
  std::array<std::array<BastValue, kBastColumns>, 2> dir{};  // [0] R1, [1] R2
};

struct BastTable {
  std::string source_name;  // file name used in messages
  std::vector<BastRow> rows;
  // Which optional columns (Sat and aggregates) the file has; the 8 classes are required.
  std::array<bool, kBastColumns> present{};
  int identity_failures = 0;  // rows where KFZ != PLZ+Lkw+PmA+Son, PLZ != Pkw+Lfw+Mot or Lkw != Bus+LoA+Lzg
};

// Parses the text of a BASt hourly file: Latin-1, ';'-separated, fields padded with
// spaces (stripped), CRLF or LF. Columns are located by header name. Errors name file,
// line and column: "zst5651_2021.csv:1234: column Lzg_R1: expected an integer count, got \"x1\"".
Result<BastTable> ParseBastCsv(std::string_view contents, const std::string& source_name);
// Reads a file, or the embedded station 5651 file for embedded::kBastDefaultName.
Result<BastTable> LoadBast(const std::string& path_or_builtin, Env* env);

// The default BASt class → CNOSSOS mapping (Pkw, Lfw, PmA → "1"; LoA, Bus → "2";
// Lzg → "3"; Mot → "4b"; Son → "share"). Used when DemandSpec::class_map is empty.
std::map<std::string, std::string> DefaultClassMap();

// 24 hourly flows (veh/h) per CNOSSOS category, hour 0 = 00:00–01:00 local.
struct DailyProfile {
  std::array<std::array<double, acoustics::kCategories>, 24> flow_vph{};
  int days_used = 0;
  std::string description;  // "BASt zst5651_2021.csv R1, Tue–Thu working days (147 days)"
};

// Counted, not logged (docs/conventions.md). Over the selected rows of the chosen direction.
struct DemandAnomalies {
  int flagged_values = 0;      // used class values with a flag other than '-', 's', 'u'
  int skipped_hours = 0;       // rows left out under FlaggedPolicy::kSkip
  int unmapped_classes = 0;    // classes with vehicles but no class_map entry (vehicles dropped)
  int clock_change_hours = 0;  // rows with a 'z' flag (daylight-saving change)
  int identity_failures = 0;   // selected rows failing an aggregate identity
  double dropped_vehicles = 0; // vehicles of unmapped classes (or mapped to "none")
};

// Mean 24-hour profile of the selected days (DemandSpec::day_group/date) and direction,
// mapped to CNOSSOS categories and multiplied by DemandSpec::scale.
Result<DailyProfile> SelectProfile(const BastTable& table, const config::DemandSpec& spec,
                                   DemandAnomalies* anomalies);

// Per-simulated-hour flows from start_h over duration_h (wrapping over midnight; 25 h =
// 24 + first hour again). Element i is the profile hour floor(start_h + i) mod 24; the
// count is ceil(duration_h).
std::vector<std::array<double, acoustics::kCategories>> HourlyFlows(const DailyProfile& profile,
                                                                    double start_h,
                                                                    double duration_h);

// The indicator of paper Eq. 2–3 for one hour of the profile: LineLwATotal over the
// categories with flow Q_m and the stage's limit of the category's group as speed.
double HourIndicatorDba(const std::array<double, acoustics::kCategories>& flow_vph,
                        const acoustics::EmissionModel& model, const config::StageSpec& stage,
                        const std::array<config::LimitGroup, acoustics::kCategories>& groups);

// Which period (index into periods.periods) hour h (h..h+1, judged at its midpoint) belongs to.
int PeriodOfHour(const config::TargetSpec& periods, int hour);

// Optional calibration (DemandSpec::calibrate_to_dba), NOT data: per period, scale all
// volumes of its hours by one factor s so that the arithmetic mean over the period's
// hours of HourIndicatorDba with the baseline stage equals the target. Exact because a
// uniform scale shifts every hour's indicator by 10 lg s. Periods without a target are
// unchanged; a target naming no period, or a period whose hours carry no traffic, is an error.
Result<DailyProfile> CalibrateProfile(const DailyProfile& profile, const config::TargetSpec& periods,
                                      const std::map<std::string, double>& targets_dba,
                                      const acoustics::EmissionModel& model,
                                      const config::StageSpec& baseline,
                                      const std::array<config::LimitGroup, acoustics::kCategories>& groups);

// The same with any per-hour indicator (for tests and other models); `indicator` must
// satisfy indicator(s·Q) = indicator(Q) + 10 lg s.
using HourIndicator = std::function<double(const std::array<double, acoustics::kCategories>&)>;
Result<DailyProfile> CalibrateProfileWith(const DailyProfile& profile,
                                          const config::TargetSpec& periods,
                                          const std::map<std::string, double>& targets_dba,
                                          const HourIndicator& indicator);

}  // namespace noisevsl::demand
