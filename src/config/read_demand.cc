// [demand] and [demand.station], and the data files they name (config/readers.h).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <tuple>

#include "config/readers.h"
#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"
#include "noisevsl/network/params.h"

namespace noisevsl::config::readers {

namespace {

// [demand.station] (demand/station_stats.h): the annual statistics file, the station and its
// options. The file is read and the station's values are checked here, at `config check`.
// Every key is optional: without the table the station is the default's (the built-in
// A 66 statistics, demand::kDefaultStationNumber).
// A data file a configuration names (the one rule "built-in copy or file" for data files):
// the built-in copy when the name is `builtin_name`, else the file resolved against
// base_dir, checked with stat before it is opened (a FIFO would block, a device never end),
// at most max_bytes, and read through env. An error is reported at `key` of `r`; nullopt.
struct DataFileRule {
  std::string_view what;  // "the demand file"
  std::string_view builtin_name;
  std::string_view builtin_contents;
  std::uintmax_t max_bytes = 0;
  std::string_view too_large_note;  // appended to the size message ("" = none)
};

struct DataFile {
  std::string path;  // the resolved path, or builtin_name
  std::string contents;
};

std::optional<DataFile> ReadDataFile(TableReader& r, std::string_view key, const std::string& name,
                                     const DataFileRule& rule, const std::string& base_dir,
                                     Env* env) {
  if (name == rule.builtin_name) return DataFile{name, std::string(rule.builtin_contents)};
  std::filesystem::path p(name);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  p = p.lexically_normal();
  const std::string shown =
      fmt::format("{} (resolved against {})", QuoteInput(p.string(), internal::kMaxPathChars),
                  QuoteInput(base_dir, internal::kMaxPathChars));
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(p, ec);
  if (ec || !std::filesystem::exists(st)) {
    r.Error(key, fmt::format("cannot read {} {}: no such file", rule.what, shown));
    return std::nullopt;
  }
  if (!std::filesystem::is_regular_file(st)) {
    const char* what = std::filesystem::is_directory(st) ? "a folder"
                       : std::filesystem::is_fifo(st)    ? "a FIFO (named pipe)"
                       : std::filesystem::is_socket(st)  ? "a socket"
                                                         : "a device";
    r.Error(key,
            fmt::format("cannot read {} {}: it is {}, not a regular file", rule.what, shown, what));
    return std::nullopt;
  }
  const std::uintmax_t size = std::filesystem::file_size(p, ec);
  if (!ec && size > rule.max_bytes) {
    r.Error(key, fmt::format("{} {} has {} bytes, more than {} MB{}", rule.what, shown, size,
                             rule.max_bytes >> 20, rule.too_large_note));
    return std::nullopt;
  }
  auto contents = env->ReadFile(p.string());
  if (!contents.ok()) {
    r.Error(key,
            fmt::format("cannot read {} {}: {}", rule.what, shown,
                        EscapeInput(contents.status().message(), 2 * internal::kMaxPathChars)));
    return std::nullopt;
  }
  return DataFile{p.string(), std::move(contents).value()};
}

// [demand.stations] numbers = [...]: 2..kMaxStations unique station numbers; at_m the
// same count of chainages (or none); origin_km not with at_m.
void ReadStationNumbers(TableReader& t, demand::StationsSpec* s) {
  const toml::array* a = t.Array("numbers");
  if (a == nullptr) {
    if (!t.Has("numbers"))
      t.Error("numbers", "required: the BASt stations (DZ_Nr) along the road, in driving order");
    return;
  }
  if (a->size() < 2 || a->size() > demand::kMaxStations) {
    t.Error("numbers",
            fmt::format("expected 2 to {} stations, got {}", demand::kMaxStations, a->size()));
    return;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto v = (*a)[i].value<std::int64_t>();
    const std::string key = fmt::format("{}[{}]", t.KeyPath("numbers"), i);
    if (!v || *v < 1 || *v > 999999999 || !(*a)[i].is_integer()) {
      t.errors()->Add(&(*a)[i], key,
                      fmt::format("expected a station number (DZ_Nr, integer >= 1), got {}",
                                  internal::DescribeNode((*a)[i])));
    } else if (std::find(s->numbers.begin(), s->numbers.end(), *v) != s->numbers.end()) {
      t.errors()->Add(&(*a)[i], key, fmt::format("station {} given twice", *v));
    } else {
      s->numbers.push_back(*v);
    }
  }
}

void ReadStationChainages(TableReader& t, demand::StationsSpec* s) {
  const toml::array* a = t.Array("at_m");
  if (a != nullptr) {
    s->at_m_given = true;
    if (a->size() != s->numbers.size()) {
      t.Error("at_m", fmt::format("expected one chainage per station ({}), got {}",
                                  s->numbers.size(), a->size()));
    }
    for (std::size_t i = 0; i < a->size() && i < s->numbers.size(); ++i) {
      auto v = (*a)[i].value<double>();
      if (!v || !(*v >= 0 && *v <= network::kMaxRoadM)) {
        t.errors()->Add(&(*a)[i], fmt::format("{}[{}]", t.KeyPath("at_m"), i),
                        fmt::format("expected a chainage in [0, {:g}] m, got {}",
                                    network::kMaxRoadM, internal::DescribeNode((*a)[i])));
        continue;
      }
      s->at_m.push_back(*v);
    }
  }
  if (t.Number("origin_km", &s->origin_km, Range::Closed(0, 10000)) && a != nullptr)
    t.Error("origin_km", "not with at_m (origin_km places the stations by their Betriebs_km)");
}

void ReadStations(TableReader t, demand::StationsSpec* s) {
  ReadStationNumbers(t, s);
  ReadStationChainages(t, s);
  t.Number("exchange_pct", &s->exchange_pct, Range::Closed(0, 50));
  t.Finish();
}

// [demand.station]; `entry` (the first of [demand.stations]) instead of its number.
void ReadStation(TableReader t, demand::StationSpec* st, const std::string& direction,
                 const std::string& base_dir, Env* env, std::optional<std::int64_t> entry) {
  std::string file = std::string(embedded::kStationsA66Name);
  t.String("file", &file, true);
  st->number = demand::kDefaultStationNumber;
  const bool have_number = !t.Has("number") || t.Integer("number", &st->number, 1, 999999999);
  if (entry) {
    if (t.Has("number"))
      t.Error("number", "not with [demand.stations]: its first station is the road's entry");
    st->number = *entry;
  }
  t.Int("day_start_h", &st->day_start_h, 0, 23);
  t.Int("evening_start_h", &st->evening_start_h, 0, 23);
  t.Int("night_start_h", &st->night_start_h, 0, 23);
  const int d_len = ((st->evening_start_h - st->day_start_h) % 24 + 24) % 24;
  const int e_len = ((st->night_start_h - st->evening_start_h) % 24 + 24) % 24;
  if (d_len != 12 || e_len != 4) {
    t.Error(
        "evening_start_h",
        fmt::format("D, E and N last 12, 4 and 8 h (the statistics' definition: "
                    "12·ΣQ_D + 4·ΣQ_E + 8·ΣQ_N = DTV): evening_start_h must be day_start_h + 12 "
                    "and night_start_h evening_start_h + 4 (mod 24), got {}/{}/{}",
                    st->day_start_h, st->evening_start_h, st->night_start_h));
  }
  std::string shape = "hourly";
  static constexpr std::array<std::string_view, 2> kShapes = {"hourly", "flat"};
  if (t.Choice("shape", &shape, kShapes)) st->flat_shape = shape == "flat";
  st->class_map = demand::DefaultStationClassMap();
  if (t.Has("class_map")) {
    TableReader m = t.Sub("class_map");
    static constexpr std::array<std::string_view, 6> kTargets = {"1", "2", "3", "4a", "4b", "none"};
    for (std::string_view g : demand::kStationGroupNames) {
      std::string target;
      if (m.Choice(g, &target, kTargets)) st->class_map[std::string(g)] = target;
    }
    m.Finish();  // any other key is an unknown group
  }
  t.Finish();

  const DataFileRule rule{"the station statistics file", embedded::kStationsA66Name,
                          embedded::StationsA66Csv(), demand::kMaxStationFileBytes, ""};
  std::optional<DataFile> data = ReadDataFile(t, "file", file, rule, base_dir, env);
  if (!data) return;
  st->file = data->path;
  const std::string& contents = data->contents;
  st->file_fnv = Fnv1a64(contents);
  auto table = demand::ParseStationStatsCsv(
      contents, st->file == embedded::kStationsA66Name
                    ? std::string(embedded::kStationsA66Name.substr(8))  // as LoadStationStats
                    : st->file);
  if (!table.ok()) {
    t.Error("file", table.status().message());
    return;
  }
  if (!have_number) return;
  auto row = demand::FindStation(*table, st->number);
  if (!row.ok()) {
    t.Error("number", row.status().message());
    return;
  }
  st->name = (*row)->name;
  auto in = demand::StationInputs(*table, **row, direction);
  if (!in.ok()) t.Error("number", in.status().message());
}

void ReadDemandDay(TableReader& r, DemandSpec* d) {
  std::string day;
  if (r.String("day", &day)) {
    if (day == "tue-thu") {
      d->day_group = DayGroup::kTueThu;
    } else if (day == "all") {
      d->day_group = DayGroup::kAllDays;
    } else if (day == "saturday") {
      d->day_group = DayGroup::kSaturday;
    } else if (day == "sunday-holiday") {
      d->day_group = DayGroup::kSundayHoliday;
    } else if (ValidDate(day)) {
      d->day_group = DayGroup::kDate;
      d->date = day;
    } else if (day.size() == 10 && day[4] == '-' && day[7] == '-') {
      r.Error("day",
              fmt::format("expected a calendar date \"YYYY-MM-DD\", got {}", QuoteInput(day)));
    } else {
      r.Error("day",
              fmt::format("expected \"tue-thu\", \"all\", \"saturday\", \"sunday-holiday\" or a "
                          "date \"YYYY-MM-DD\", got {}",
                          QuoteInput(day)));
    }
  }
}

// Heavy share (docs/demand.md §Heavy-vehicle share): 0..95 % (under "light" a share of 100 %
// would need infinitely many heavy vehicles).
void ReadHeavyShare(TableReader& r, DemandSpec* d) {
  if (r.Has("heavy_share_pct")) {
    double pct = 0;
    if (r.Number("heavy_share_pct", &pct, Range::Closed(0, 95))) d->heavy_share_pct = pct;
  }
  static constexpr std::array<std::string_view, 2> kKeep = {"total", "light"};
  std::string keep;
  if (r.Choice("heavy_share_keep", &keep, kKeep)) {
    d->heavy_share_keep =
        keep == "light" ? demand::HeavyShareKeep::kLight : demand::HeavyShareKeep::kTotal;
    if (!r.Has("heavy_share_pct"))
      r.Error("heavy_share_keep", "only with heavy_share_pct (what the share keeps constant)");
  }
}

void ReadClassMap(TableReader& r, DemandSpec* d) {
  d->class_map = demand::DefaultClassMap();
  if (r.Has("class_map")) {
    TableReader m = r.Sub("class_map");
    if (m.table() != nullptr) {
      d->class_map.clear();
      for (const auto& [k, v] : *m.table()) {
        const std::string key(k.str());
        if (std::find(kBastClasses.begin(), kBastClasses.end(), key) == kBastClasses.end()) {
          m.Get(key);
          m.ErrorAt(&v, key,
                    "unknown BASt class: expected one of Pkw, Lfw, PmA, Mot, Bus, LoA, Lzg, Son");
          continue;
        }
        std::string target;
        if (m.Choice(key, &target, kClassTargets)) d->class_map[key] = target;
      }
      for (std::string_view cls : kBastClasses) {
        if (!m.Has(cls)) {
          m.Error(
              "",
              fmt::format(
                  "missing BASt class \"{}\": map all of Pkw, Lfw, PmA, Mot, Bus, LoA, Lzg, Son "
                  "(to 1, 2, 3, 4a, 4b or \"share\")",
                  cls));
        }
      }
    }
    m.Finish();
  }
}

// The hourly demand file: the built-in copy or a BASt hourly file (its header checked now,
// at `config check` time); its digest enters the hash.
void ReadBastFile(TableReader& r, DemandSpec* d, const std::string& base_dir, Env* env) {
  const DataFileRule rule{"the demand file", embedded::kBastDefaultName, embedded::BastDefaultCsv(),
                          kMaxBastFileBytes, ": not a BASt hourly file of one station"};
  std::optional<DataFile> data = ReadDataFile(r, "bast_file", d->bast_file, rule, base_dir, env);
  if (!data) return;
  d->bast_file = data->path;
  if (d->bast_file != embedded::kBastDefaultName) {
    const std::string file_name = std::filesystem::path(d->bast_file).filename().string();
    if (std::string problem = demand::BastHeaderProblem(data->contents, file_name);
        !problem.empty()) {
      r.Error("bast_file", fmt::format("not a BASt hourly file: {}", problem));
      return;
    }
  }
  d->bast_file_fnv = Fnv1a64(data->contents);
}

}  // namespace

void ReadDemand(TableReader r, DemandSpec* d, const std::string& base_dir, Env* env) {
  d->bast_file = std::string(embedded::kBastDefaultName);
  std::string file;
  if (r.String("bast_file", &file, true)) d->bast_file = file;
  static constexpr std::array<std::string_view, 2> kDirs = {"R1", "R2"};
  r.Choice("direction", &d->direction, kDirs);
  ReadDemandDay(r, d);
  static constexpr std::array<std::string_view, 3> kFlagged = {"use", "skip", "fail"};
  std::string flagged;
  if (r.Choice("flagged", &flagged, kFlagged)) {
    d->flagged = flagged == "use"    ? FlaggedPolicy::kUse
                 : flagged == "skip" ? FlaggedPolicy::kSkip
                                     : FlaggedPolicy::kFail;
  }
  // ≥ 0.01: a smaller scale empties the road (every level null); ≤ 10: ten times the
  // measured demand already exceeds any corridor's capacity (8 lanes) many times over.
  r.Number("scale", &d->scale, Range::Closed(0.01, 10));
  ReadHeavyShare(r, d);
  ReadClassMap(r, d);
  {
    TableReader c = r.Sub("calibrate_to_dba");
    if (c.table() != nullptr) {
      for (const auto& [k, v] : *c.table()) {
        double level = 0;
        if (c.Number(k.str(), &level, Range::Closed(0, 200)))
          d->calibrate_to_dba[std::string(k.str())] = level;
        // Checked against the periods in CrossChecks (period names are safe names).
      }
    }
    c.Finish();
  }
  {
    static constexpr std::array<std::string_view, 2> kArrivals = {"regular", "poisson"};
    std::string arrivals;
    if (r.Choice("arrivals", &arrivals, kArrivals)) {
      d->arrivals = arrivals == "regular" ? demand::Arrivals::kRegular : demand::Arrivals::kPoisson;
    }
  }
  // Where the volumes come from (docs/demand.md): one station's annual statistics shaped by
  // the hourly file (the default, the paper's A 66), or the hourly file alone.
  static constexpr std::array<std::string_view, 2> kSources = {"station", "hourly"};
  std::string source = "station";
  r.Choice("source", &source, kSources);
  if (r.Has("stations")) {
    ReadStations(r.Sub("stations"), &d->stations);
    if (source != "station")
      r.Error("stations", "needs demand.source = \"station\" (station statistics)");
    for (std::string_view key : {"heavy_share_pct", "calibrate_to_dba"}) {
      if (r.Has(key))
        r.Error(key, "not with [demand.stations]: the stations' own volumes are the demand");
    }
  }
  if (source == "station") {
    std::optional<std::int64_t> entry;
    if (!d->stations.numbers.empty()) entry = d->stations.numbers.front();
    ReadStation(r.Sub("station"), &d->station, d->direction, base_dir, env, entry);
  } else if (r.Has("station")) {
    r.Error("station",
            "given, but demand.source = \"hourly\" uses the hourly file alone "
            "(remove [demand.station], or set source = \"station\")");
  }
  r.Finish();

  ReadBastFile(r, d, base_dir, env);
}

}  // namespace noisevsl::config::readers
