// [demand]: the demand layer's parameters (which BASt file, direction, days, class mapping,
// scale, optional calibration) and the one default BASt class → CNOSSOS mapping.
// config reads the TOML section into DemandSpec (and resolves bast_file); demand builds
// the profile from it (demand/profile.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace noisevsl::demand {

enum class DayGroup : std::uint8_t { kDate, kAllDays, kTueThu, kSaturday, kSundayHoliday };
enum class FlaggedPolicy : std::uint8_t { kUse, kSkip, kFail };
// How a flow's vehicles are spread over its hour in the SUMO files: evenly spaced (the hour's
// exact count, the default) or at random (approximately a Poisson process with the hour's count
// as its expectation: k flows of SUMO's per-second `probability` p/k ≤ 0.1, drawn from the run's
// seed; docs/demand.md §SUMO files).
enum class Arrivals : std::uint8_t { kRegular, kPoisson };

// [demand] heavy_share_keep: what a heavy-vehicle share (heavy_share_pct) keeps constant in
// each hour (docs/demand.md §Heavy-vehicle share).
enum class HeavyShareKeep : std::uint8_t {
  kTotal,  // "total": the hour's total volume; light classes make room for the heavy ones
  kLight,  // "light": the light classes' volume; heavy ones are added (the total grows)
};

// [demand.station]: the demand from BASt's annual statistics of one counting station
// (Jawe<year>.csv, demand/station_stats.h): the station's mean hourly volumes per period and
// class group, shaped within each period by the hourly file bast_file. Off when `file` is
// empty (the hourly file alone is the demand). docs/demand.md §Station statistics.
// The default station (demand.source = "station" without a number): 6912 F-Miquelallee,
// BASt 2023, an inference from the paper's published numbers (configs/paper.toml says how).
inline constexpr std::int64_t kDefaultStationNumber = 6912;

struct StationSpec {
  std::string file;            // resolved (absolute) path or embedded::kStationsA66Name; "" = off
  std::uint64_t file_fnv = 0;  // FNV-1a 64 of the file's bytes (set by the loader)
  std::int64_t number = 0;     // DZ_Nr
  std::string name;            // the station's name in the file (set by the loader)
  // Clock hours at which the periods D (12 h), E (4 h), N (8 h) of the Q_* columns start.
  // ASSUMPTION: the file does not state them; default the German Lden split 06/18/22.
  int day_start_h = 6;
  int evening_start_h = 18;
  int night_start_h = 22;
  // Within-period hourly shape: false = the shape of bast_file (default); true = flat, every
  // hour of a period carries the period mean (a counterfactual, docs/demand.md).
  bool flat_shape = false;
  // Q group ("P", "L1", "L2", "K") → CNOSSOS category ("1", "2", "3", "4a", "4b") or
  // "none". Empty = DefaultStationClassMap().
  std::map<std::string, std::string> class_map;
  bool enabled() const { return !file.empty(); }
};

// [demand.stations]: the demand of a road (network.kind "road") from BASt stations along it,
// in driving order (docs/networks.md §Demand from stations): the first station's demand
// ([demand.station] with its number) enters at the start of the road; between consecutive
// stations the change of flow goes to the ramps between them (network/station_split.h).
inline constexpr std::size_t kMaxStations = 100;
struct StationsSpec {
  std::vector<std::int64_t> numbers;  // DZ_Nr, in driving order; empty = off
  // Chainage of each station (m from the start of the road): given (at_m), or
  // |Betriebs_km − origin_km| × 1000 (origin_km default: the first station's Betriebs_km).
  std::vector<double> at_m;
  bool at_m_given = false;
  double origin_km = -1;  // < 0 = the first station's
  // Where both on- and off-ramps lie between two stations: the share of the upstream flow
  // that leaves by the off-ramps and is replaced by the on-ramps, on top of the net change.
  double exchange_pct = 0;
  bool enabled() const { return !numbers.empty(); }
};

struct DemandSpec {
  std::string bast_file;            // resolved (absolute) path, or embedded::kBastDefaultName
  std::uint64_t bast_file_fnv = 0;  // FNV-1a 64 of the file's bytes (set by the loader)
  std::string direction = "R1";     // "R1" or "R2"
  DayGroup day_group = DayGroup::kAllDays;
  std::string date;  // "2021-06-15" when day_group == kDate
  // BASt class ("Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son") → CNOSSOS category
  // name, or "share" (distributed over 1..3 in proportion). Empty = DefaultClassMap().
  std::map<std::string, std::string> class_map;
  FlaggedPolicy flagged = FlaggedPolicy::kUse;  // for K_* flags other than '-'
  double scale = 1.0;                           // multiplies every hourly volume
  // Optional: every hour's heavy share (CNOSSOS categories 2 and 3 over all categories, %)
  // set to this value, the 2 : 3 ratio and the light classes' ratios of the hour kept (an
  // hour without heavy vehicles takes the day's 2 : 3 ratio, or category 3). < 0 = off
  // (today's behaviour: the measured shares). docs/demand.md §Heavy-vehicle share.
  double heavy_share_pct = -1;
  HeavyShareKeep heavy_share_keep = HeavyShareKeep::kTotal;
  // Optional calibration: rescale volumes per period so the S1 indicator means equal
  // these values (dB(A)); empty = off.
  std::map<std::string, double> calibrate_to_dba;
  // demand.source = "station" (the default): the station below; "hourly": off.
  StationSpec station;
  StationsSpec stations;  // [demand.stations] (roads)
  Arrivals arrivals = Arrivals::kRegular;
};

// The days an hourly profile averages: "Tue-Thu working days", "all days", ...
std::string_view DayGroupText(DayGroup g);

// One line on where the demand comes from, for reports and figure titles: the station's
// annual statistics and the hourly file that shapes them, or the hourly file alone; the
// days, the direction and any scaling. File names only (no directories).
std::string DescribeDemandSource(const DemandSpec& spec);
// The same in a few words, for figure titles: "BASt station 6912 F - Miquelallee, R1 (2023
// annual statistics)", "BASt station 5651 (A 4, 2021), R1".
std::string DemandSourceTitle(const DemandSpec& spec);

// The default BASt class → CNOSSOS mapping (paper §III-A, docs/demand.md): Pkw, Lfw, PmA →
// "1"; LoA, Bus → "2"; Lzg → "3"; Mot → "4b"; Son → "share".
std::map<std::string, std::string> DefaultClassMap();
// The default Q group → CNOSSOS mapping of [demand.station]: P → "1", L1 → "2", L2 → "3",
// K → "4b".
std::map<std::string, std::string> DefaultStationClassMap();

}  // namespace noisevsl::demand
