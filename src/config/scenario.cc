// ParseScenario / LoadScenario: TOML → validated Scenario (docs/configuration.md).
#include "noisevsl/config/scenario.h"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "config/toml_reader.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/common/time_grid.h"
#include "noisevsl/control/target.h"
#include "noisevsl/demand/bast_header.h"
#include "noisevsl/demand/station_stats.h"

namespace noisevsl::config {
namespace {

// The sections' parameter types, owned by their layers.
using acoustics::AcousticsSpec;
using control::ControlSpec;
using control::PeriodSpec;
using control::StageSpec;
using control::TargetCalibration;
using control::TargetSpec;
using demand::DayGroup;
using demand::DemandSpec;
using demand::FlaggedPolicy;
using traffic::DriverProfile;
using traffic::FleetSpec;
using traffic::LimitGroup;
using traffic::VehicleClassSpec;

using internal::ErrorList;
using internal::KeyText;
using internal::Range;
using internal::TableReader;

// Ranges (docs/configuration.md gives each with its reason). Rule: every value accepted
// here runs (SUMO, the run loop, the live controller, the emission model), or it is
// rejected here naming the key and the range.
// Speed limits: the control layer's range (control/params.h: below 5 km/h a standstill).
const Range kSpeedRange = Range::Closed(control::kMinLimitKmh, control::kMaxLimitKmh);
// SUMO's smallest step is 1 ms and its clock counts whole milliseconds
// (sim/sumo_simulator.cc rounds the step to 1 ms): steps are multiples of 1 ms up to 1 s.
constexpr double kStepQuantumS = 0.001;
const Range kStepRange = Range::Closed(kStepQuantumS, 1);
// Control and estimator windows: at least 1 s (a live stream that jumps 7 days ahead
// decides every interval in between: ≤ 604800 decisions), at most a day.
const Range kControlSecondsRange = Range::Closed(1, 86400);
// The receiver: Eq. 5 levels are meaningful up to 10 km (beyond, double energies of a
// whole road underflow and every level is null).
constexpr double kMaxReceiverOffsetM = 10000;
const Range kReceiverHeightRange = Range::Closed(0, 1000);
const Range kSourceHeightRange = Range::Closed(0, 10);
// Samples at most one hour apart; the sliding Leq window at most one day.
const Range kSampleIntervalRange = Range::OpenClosed(0, 3600);
const Range kLeqWindowRange = Range::OpenClosed(0, 86400);
// Corridor sections longer than the longest vehicle (30 m), at most 100 km each.
const Range kSectionRange = Range::Closed(50, 100000);
// Period names that would collide with fixed keys next to them in run.json ("24h" is the
// whole-day column, "samples" the sample count).
constexpr std::array<std::string_view, 2> kReservedPeriodNames = {"24h", "samples"};
// A BASt hourly file of one station and year is about 3 MB.
constexpr std::uintmax_t kMaxBastFileBytes = std::uintmax_t{256} << 20;
constexpr std::array<std::string_view, 8> kBastClasses = {"Pkw", "Lfw", "PmA", "Mot",
                                                          "Bus", "LoA", "Lzg", "Son"};
constexpr std::array<std::string_view, 6> kClassTargets = {"1", "2", "3", "4a", "4b", "share"};
constexpr std::array<std::string_view, 18> kRoadVClasses = {
    "passenger", "private", "taxi",       "bus",   "coach",    "delivery",
    "truck",     "trailer", "motorcycle", "moped", "evehicle", "emergency",
    "authority", "army",    "vip",        "hov",   "custom1",  "custom2"};

std::vector<ScenarioSpec> PaperScenarios() {
  return {{"S1", "baseline, static 100/80 km/h", ScenarioKind::kStatic, {100, 80}},
          {"S2", "noise-aware VSL controller", ScenarioKind::kController, {}},
          {"S3", "static low, 60/60 km/h", ScenarioKind::kStatic, {60, 60}}};
}

// True if `k_value` is a whole multiple (≥ 1) of `unit` (common/time_grid.h: the run
// loop's rule and tolerance).
bool WholeMultiple(double k_value, double unit) { return WholeSteps(k_value, unit) > 0; }

// Adds an error if `name` is not a safe name (common/text.h): it becomes a folder name,
// an XML id or plot text.
void CheckName(TableReader& t, std::string_view key, const std::string& name) {
  if (!name.empty() && !IsSafeName(name)) t.Error(key, SafeNameProblem(name));
}

bool ValidSurface(std::string_view s) {
  if (s == "DEF") return true;
  if (s.size() != 4 || s.substr(0, 2) != "NL") return false;
  if (s[2] < '0' || s[2] > '9' || s[3] < '0' || s[3] > '9') return false;
  const int n = (s[2] - '0') * 10 + (s[3] - '0');
  return n >= 1 && n <= 14;
}

bool ValidDate(std::string_view d) {
  if (d.size() != 10 || d[4] != '-' || d[7] != '-') return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (d[i] < '0' || d[i] > '9') return false;
  }
  const int y = std::stoi(std::string(d.substr(0, 4)));
  const int m = std::stoi(std::string(d.substr(5, 2)));
  const int day = std::stoi(std::string(d.substr(8, 2)));
  if (m < 1 || m > 12 || day < 1) return false;
  static constexpr std::array<int, 12> kDays = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  const int max_day = kDays[m - 1] + (m == 2 && leap ? 1 : 0);
  return day <= max_day;
}

// A CNOSSOS category given as "1".."4b" (or the integers 1, 2, 3).
std::optional<acoustics::Category> ReadCategory(const toml::node& n) {
  if (auto s = n.as_string()) return acoustics::ParseCategory(s->get());
  if (auto i = n.as_integer()) {
    if (i->get() >= 1 && i->get() <= 3) return static_cast<acoustics::Category>(i->get() - 1);
  }
  return std::nullopt;
}

// Adds a layer's problems (keys relative to the section `r` reads) to the error list, with
// the line of the array element's table (Problem::element, `element_lines`) or of the key.
// A problem on a key in `reported` (or inside a reported element "stages[3]") is dropped:
// the reader already reported that key (wrong type, missing) and left a placeholder value.
void AddProblems(const TableReader& r, const Problems& problems,
                 const std::vector<int>& element_lines, const std::set<std::string>& reported) {
  for (const Problem& p : problems) {
    bool dropped = false;
    for (const std::string& k : reported) {
      if (p.key == k || (p.key.size() > k.size() && p.key.compare(0, k.size(), k) == 0 &&
                         p.key[k.size()] == '.')) {
        dropped = true;
      }
    }
    if (dropped) continue;
    const std::size_t element = static_cast<std::size_t>(p.element);
    if (p.element >= 0 && element < element_lines.size()) {
      r.errors()->Add(element_lines[element], r.path().empty() ? p.key : r.path() + "." + p.key,
                      p.message);
    } else {
      r.Error(p.key, p.message);
    }
  }
}

// The elements of an array of tables `key` that are not tables (the reader reported them:
// "expected a table"), as "key[i]", and their count; `lines` gets one line per element.
std::size_t ArrayElements(const TableReader& r, std::string_view key, std::vector<int>* lines,
                          std::set<std::string>* reported) {
  const toml::node* n = r.table() != nullptr ? r.table()->get(key) : nullptr;
  const toml::array* arr = n != nullptr ? n->as_array() : nullptr;
  if (arr == nullptr) {
    reported->insert(std::string(key));  // absent is handled by the caller; else a type error
    return 0;
  }
  lines->clear();
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& el = (*arr)[i];
    lines->push_back(internal::LineOf(&el));
    if (!el.is_table()) reported->insert(fmt::format("{}[{}]", key, i));
  }
  return arr->size();
}

// [acoustics.propagation]: the receiver model and its site (acoustics/params.h). The
// barrier's position against the receiver is checked with [evaluation] (CrossChecks).
void ReadPropagation(TableReader r, acoustics::PropagationSiteSpec* p) {
  static constexpr std::array<std::string_view, 2> kModels = {"paper", "cnossos"};
  std::string model;
  if (r.Choice("model", &model, kModels)) {
    p->model =
        model == "cnossos" ? acoustics::ReceiverModel::kCnossos : acoustics::ReceiverModel::kPaper;
  }
  r.Number("road_g", &p->road_g, Range::Closed(0, 1));
  r.Number("verge_g", &p->verge_g, Range::Closed(0, 1));
  r.Number("p_favourable", &p->p_favourable, Range::Closed(0, 1));
  const bool has_offset = r.Has("barrier_from_road_edge_m");
  const bool has_height = r.Has("barrier_height_m");
  double offset = 0;
  if (r.Number("barrier_from_road_edge_m", &offset,
               Range::OpenClosed(0, acoustics::kMaxBarrierFromRoadEdgeM))) {
    p->barrier_from_road_edge_m = offset;
  }
  r.Number("barrier_height_m", &p->barrier_height_m,
           Range::OpenClosed(0, acoustics::kMaxBarrierHeightM));
  if (has_offset != has_height) {
    r.Error(has_offset ? "barrier_height_m" : "barrier_from_road_edge_m",
            "a barrier needs both barrier_from_road_edge_m and barrier_height_m");
  }
  TableReader at = r.Sub("atmosphere");
  at.Number("temperature_c", &p->atmosphere.temperature_c,
            Range::Closed(acoustics::kMinAtmTemperatureC, acoustics::kMaxAtmTemperatureC));
  at.Number("humidity_pct", &p->atmosphere.humidity_pct,
            Range::Closed(acoustics::kMinHumidityPct, acoustics::kMaxHumidityPct));
  at.Number("pressure_pa", &p->atmosphere.pressure_pa,
            Range::Closed(acoustics::kMinPressurePa, acoustics::kMaxPressurePa));
  at.Finish();
  r.Finish();
}

void ReadAcoustics(TableReader r, AcousticsSpec* a) {
  static constexpr std::array<std::string_view, 2> kSets = {"2015", "2021"};
  std::string set;
  if (r.Choice("coefficients", &set, kSets)) a->coefficients = *acoustics::ParseCoefficientSet(set);
  std::string surface;
  if (r.String("surface", &surface)) {
    if (ValidSurface(surface)) {
      a->road.surface = surface;
    } else {
      r.Error("surface",
              fmt::format("expected \"DEF\" or \"NL01\"..\"NL14\", got {}", QuoteInput(surface)));
    }
  }
  // The emission model's own ranges (acoustics/cnossos.h), shared with the emission JSON.
  r.Number("temperature_c", &a->road.temperature_c,
           Range::Closed(acoustics::kMinTemperatureC, acoustics::kMaxTemperatureC));
  r.Number("slope_percent", &a->road.slope_percent,
           Range::Closed(acoustics::kMinSlopePercent, acoustics::kMaxSlopePercent));
  bool two_way = a->road.slope_direction == acoustics::SlopeDirection::kTwoWay;
  if (r.Bool("two_way", &two_way)) {
    a->road.slope_direction =
        two_way ? acoustics::SlopeDirection::kTwoWay : acoustics::SlopeDirection::kOneWay;
  }
  static constexpr std::array<std::string_view, 3> kJunctions = {"none", "crossing", "roundabout"};
  std::string junction;
  if (r.Choice("junction", &junction, kJunctions)) {
    a->road.junction = junction == "none"       ? acoustics::JunctionType::kNone
                       : junction == "crossing" ? acoustics::JunctionType::kCrossing
                                                : acoustics::JunctionType::kRoundabout;
  }
  r.Number("junction_distance_m", &a->road.junction_distance_m,
           Range::Closed(0, acoustics::kMaxJunctionDistanceM));
  TableReader st = r.Sub("studded_tyres");
  st.Number("months", &a->road.studded_months, Range::Closed(0, acoustics::kMaxStuddedMonths));
  st.Number("fraction", &a->road.studded_fraction,
            Range::Closed(0, acoustics::kMaxStuddedFraction));
  st.Finish();
  ReadPropagation(r.Sub("propagation"), &a->propagation);
  r.Finish();
}

void ReadStages(TableReader& r, std::vector<StageSpec>* stages) {
  if (!r.Has("stages")) {
    *stages = control::PaperStages();
    return;
  }
  std::vector<int> lines;
  std::set<std::string> reported;
  // -1: not read (reported), out of the layer's range, so not compared with neighbours.
  stages->assign(ArrayElements(r, "stages", &lines, &reported), StageSpec{-1, -1});
  r.Tables("stages", [&](TableReader& s, int i) {
    StageSpec& st = (*stages)[static_cast<std::size_t>(i)];
    if (!s.RequiredNumber("pass_kmh", &st.pass_kmh, kSpeedRange)) {
      reported.insert(fmt::format("stages[{}].pass_kmh", i));
    }
    if (!s.RequiredNumber("hgv_kmh", &st.hgv_kmh, kSpeedRange)) {
      reported.insert(fmt::format("stages[{}].hgv_kmh", i));
    }
    lines[static_cast<std::size_t>(i)] = s.Line();
  });
  AddProblems(r, control::ValidateStages(*stages), lines, reported);
}

void ReadTarget(TableReader r, TargetSpec* t) {
  r.Number("delta_l_db", &t->delta_l_db, Range::Closed(0, 30));
  r.Number("smooth_half_width_s", &t->smooth_half_width_s, Range::Closed(0, 43200));
  r.String("night_period", &t->night_period, true);
  r.Bool("enforce_core_night", &t->enforce_core_night);
  static constexpr std::array<std::string_view, 2> kCal = {"config", "baseline"};
  std::string cal;
  if (r.Choice("calibrate", &cal, kCal)) {
    t->calibrate = cal == "config" ? TargetCalibration::kConfig : TargetCalibration::kBaseline;
  }
  std::vector<int> lines;
  std::set<std::string> reported;
  if (r.Has("periods")) {
    // Placeholders for what the reader rejects: no name, start_h -1 (not compared).
    t->periods.assign(ArrayElements(r, "periods", &lines, &reported), PeriodSpec{"", -1, {}});
    r.Tables("periods", [&](TableReader& p, int i) {
      PeriodSpec& ps = t->periods[static_cast<std::size_t>(i)];
      if (p.RequiredString("name", &ps.name)) {
        CheckName(p, "name", ps.name);
        if (std::find(kReservedPeriodNames.begin(), kReservedPeriodNames.end(), ps.name) !=
            kReservedPeriodNames.end()) {
          p.Error("name",
                  fmt::format("\"{}\" is reserved (a fixed key of run.json): choose another name",
                              ps.name));
        }
      }
      if (!p.RequiredNumber("start_h", &ps.start_h, Range::ClosedOpen(0, 24))) {
        reported.insert(fmt::format("periods[{}].start_h", i));
      }
      double mean = 0;
      if (p.Number("mean_level_dba", &mean, Range::Closed(0, 200))) ps.mean_level_dba = mean;
      lines[static_cast<std::size_t>(i)] = p.Line();
    });
  } else {
    t->periods = control::PaperPeriods();
    lines.assign(t->periods.size(), r.Line());
  }
  AddProblems(r, control::ValidateTarget(*t), lines, reported);
  r.Finish();
}

void ReadControl(TableReader r, ControlSpec* c) {
  r.Number("window_s", &c->window_s, kControlSecondsRange);
  r.Number("interval_s", &c->interval_s,
           kControlSecondsRange);  // a multiple of the step: CheckTimeGrid
  r.Int("persist_intervals", &c->persist_intervals, 1, 10000);
  ReadStages(r, &c->stages);
  {
    TableReader g = r.Sub("groups");
    static constexpr std::array<std::string_view, 2> kGroups = {"pass", "hgv"};
    for (acoustics::Category cat : acoustics::kAllCategories) {
      std::string v;
      if (g.Choice(acoustics::CategoryName(cat), &v, kGroups)) {
        c->groups[acoustics::Index(cat)] = v == "pass" ? LimitGroup::kPassenger : LimitGroup::kHgv;
      }
    }
    g.Finish();
  }
  ReadTarget(r.Sub("target"), &c->target);
  {
    TableReader o = r.Sub("outage");
    o.Number("timeout_s", &c->outage.timeout_s, Range::Positive());
    const int max_stage = std::max<int>(0, static_cast<int>(c->stages.size()) - 1);
    o.Int("failsafe_stage", &c->outage.failsafe_stage, 0, max_stage);
    if (!o.Has("failsafe_stage") && c->outage.failsafe_stage > max_stage) {
      o.Error("failsafe_stage",
              fmt::format("default {} is out of range for {} stages: set it in [0, {}]",
                          c->outage.failsafe_stage, c->stages.size(), max_stage));
    }
    o.Finish();
  }
  {
    TableReader a = r.Sub("actuation");
    static constexpr std::array<std::string_view, 2> kModes = {"lane", "gantry"};
    static constexpr std::array<std::string_view, 2> kHgv = {"factor", "cap"};
    std::string v;
    if (a.Choice("mode", &v, kModes)) {
      c->actuation.mode =
          v == "lane" ? control::ActuationMode::kLane : control::ActuationMode::kGantry;
    }
    if (a.Choice("hgv_limit", &v, kHgv)) {
      c->actuation.hgv_limit =
          v == "factor" ? control::HgvLimitMode::kFactor : control::HgvLimitMode::kCap;
    }
    a.Finish();
  }
  r.Finish();
}

void ReadCorridor(TableReader r, CorridorSpec* c) {
  r.Number("warmup_m", &c->warmup_m, kSectionRange);
  r.Number("e1_m", &c->e1_m, kSectionRange);
  r.Number("e2_m", &c->e2_m, kSectionRange);
  r.Int("lanes", &c->lanes, 1, 8);
  r.Number("lane_width_m", &c->lane_width_m,
           Range::Closed(2, 10));  // a vehicle is up to 2.55 m wide
  r.Number("entry_speed_kmh", &c->entry_speed_kmh, kSpeedRange);
  r.Finish();
}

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

void ReadStation(TableReader t, demand::StationSpec* st, const std::string& direction,
                 const std::string& base_dir, Env* env) {
  std::string file = std::string(embedded::kStationsA66Name);
  t.String("file", &file, true);
  st->number = demand::kDefaultStationNumber;
  const bool have_number = !t.Has("number") || t.Integer("number", &st->number, 1, 999999999);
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
  if (source == "station") {
    ReadStation(r.Sub("station"), &d->station, d->direction, base_dir, env);
  } else if (r.Has("station")) {
    r.Error("station",
            "given, but demand.source = \"hourly\" uses the hourly file alone "
            "(remove [demand.station], or set source = \"station\")");
  }
  r.Finish();

  ReadBastFile(r, d, base_dir, env);
}

// One [[fleet.classes]] table (`seen`: the categories so far).
VehicleClassSpec ReadVehicleClass(TableReader& t, std::set<acoustics::Category>& seen) {
  VehicleClassSpec v;
  const toml::node* cn = t.Get("category");
  if (cn == nullptr) {
    t.Error("category",
            "required key missing: expected a CNOSSOS category \"1\", \"2\", \"3\", "
            "\"4a\" or \"4b\"");
  } else if (auto cat = ReadCategory(*cn)) {
    v.category = *cat;
    if (!seen.insert(*cat).second) {
      t.Error("category", fmt::format("duplicate vehicle class for category \"{}\"",
                                      acoustics::CategoryName(*cat)));
    }
  } else {
    t.Error("category",
            fmt::format("expected a CNOSSOS category \"1\", \"2\", \"3\", \"4a\" or \"4b\", got {}",
                        internal::DescribeNode(*cn)));
  }
  std::string vc;
  if (t.String("vclass", &vc)) {
    if (std::find(kRoadVClasses.begin(), kRoadVClasses.end(), vc) == kRoadVClasses.end()) {
      t.Error("vclass",
              fmt::format("expected a SUMO road vehicle class (passenger, truck, trailer, "
                          "bus, coach, delivery, motorcycle, moped, ...), got {}",
                          QuoteInput(vc)));
    } else {
      v.vclass = vc;
    }
  }
  t.Number("length_m", &v.length_m, Range::Closed(0.5, 30));
  t.Number("max_speed_kmh", &v.max_speed_kmh, Range::Closed(control::kMinLimitKmh, 300));
  t.Number("accel_scale", &v.accel_scale, Range::Closed(0.1, 10));
  t.Number("decel_scale", &v.decel_scale, Range::Closed(0.1, 10));
  std::string em;
  if (t.String("emission_class", &em)) {
    if (!traffic::IsKnownEmissionClass(em)) {
      t.Error("emission_class", fmt::format("expected a SUMO HBEFA3 emission class such as "
                                            "\"HBEFA3/PC_G_EU4\" or \"HBEFA3/HDV\", got {}",
                                            QuoteInput(em)));
    } else {
      v.emission_class = em;
    }
  }
  return v;
}

// One [[fleet.profiles]] table (`names`: the profile names so far).
DriverProfile ReadDriverProfile(TableReader& t, std::set<std::string>& names) {
  DriverProfile p;
  if (t.RequiredString("name", &p.name)) {
    // Part of SUMO vType ids (sim/sumo_files.cc): no '.' there.
    if (!IsSafeName(p.name) || p.name.find('.') != std::string::npos) {
      t.Error("name",
              fmt::format("expected a name of letters, digits, '_' or '-' (not leading '-'), "
                          "1 to {} characters, got {}",
                          kMaxNameLength, QuoteInput(p.name)));
    } else if (!names.insert(p.name).second) {
      t.Error("name", fmt::format("duplicate profile name {}", QuoteInput(p.name)));
    }
  }
  t.RequiredNumber("probability", &p.probability, Range::Closed(0, 1));
  // speedFactor is written as normc(mean, dev, 0.2, 2): the mean inside the clip.
  t.Number("speed_factor_mean", &p.speed_factor_mean, Range::Closed(0.2, 2));
  t.Number("speed_factor_dev", &p.speed_factor_dev, Range::Closed(0, 1));
  t.Number("tau_s", &p.tau_s, Range::Closed(0.05, 10));
  t.Number("min_gap_m", &p.min_gap_m, Range::Closed(0, 20));
  t.Number("accel_mps2", &p.accel_mps2, Range::Closed(0.1, 10));
  t.Number("decel_mps2", &p.decel_mps2, Range::Closed(0.5, 15));
  t.Number("sigma", &p.sigma, Range::Closed(0, 1));
  t.Number("lc_speed_gain", &p.lc_speed_gain, Range::Closed(0, 100));
  t.Number("lc_keep_right", &p.lc_keep_right, Range::Closed(0, 100));
  t.Number("lc_cooperative", &p.lc_cooperative, Range::Closed(0, 1));
  t.Number("lc_assertive", &p.lc_assertive, Range::OpenClosed(0, 100));
  return p;
}

void ReadFleet(TableReader r, FleetSpec* f) {
  if (r.Has("classes")) {
    f->classes.clear();
    std::size_t count = 0;
    std::set<acoustics::Category> seen;
    const auto one = [&](TableReader& t, int) { f->classes.push_back(ReadVehicleClass(t, seen)); };
    if (r.Tables("classes", one, &count) && count == 0)
      r.Error("classes", "expected at least one [[fleet.classes]] table");
  } else {
    f->classes = traffic::PaperClasses();
  }
  if (r.Has("profiles")) {
    f->profiles.clear();
    std::size_t count = 0;
    std::set<std::string> names;
    double sum = 0;
    const auto one = [&](TableReader& t, int) {
      f->profiles.push_back(ReadDriverProfile(t, names));
      sum += f->profiles.back().probability;
    };
    if (r.Tables("profiles", one, &count)) {
      if (count == 0) {
        r.Error("profiles", "expected at least one [[fleet.profiles]] table");
      } else if (std::fabs(sum - 1.0) > 1e-9) {
        r.Error("profiles",
                fmt::format("probabilities must sum to 1 (within 1e-9), got {:.12g}", sum));
      }
    }
  } else {
    f->profiles = traffic::PaperProfiles();
  }
  // docs/simulation.md §Driver compliance.
  TableReader c = r.Sub("compliance");
  c.Number("share_pct", &f->compliance.share_pct, Range::Closed(0, 100));
  c.Number("excess_pct", &f->compliance.excess_pct, Range::Closed(0, 100));
  c.Finish();
  if (!f->compliance.is_default()) {
    for (std::size_t i = 0; i < f->profiles.size(); ++i) {
      if (f->profiles[i].name.size() + 3 > kMaxNameLength) {
        c.Error("share_pct", fmt::format("fleet.profiles[{}].name: at most {} characters with "
                                         "compliance (its non-compliant twin is <name>_nc)",
                                         i, kMaxNameLength - 3));
      }
    }
  }
  r.Finish();
}

// One receiver's position checks (its key path in `r`).
void CheckReceiver(TableReader& r, const ReceiverSpec& rs, const EvaluationSpec& e,
                   const CorridorSpec& corridor, bool offset_given) {
  const double half_width = corridor.lanes * corridor.lane_width_m / 2;
  if (offset_given && rs.offset_m <= half_width) {
    r.Error("offset_m",
            fmt::format("receiver inside the road: expected a number > {} (lanes x lane_width_m "
                        "/ 2), got {}",
                        half_width, rs.offset_m));
  }
  if (rs.height_m == e.source_height_m) {
    r.Error("height_m", fmt::format("must differ from evaluation.source_height_m ({}): a receiver "
                                    "at the source height on its line has zero distance",
                                    e.source_height_m));
  }
  if (rs.along_m && *rs.along_m > corridor.e2_m) {
    r.Error("along_m", fmt::format("expected a position on E2, in [0, corridor.e2_m = {}], got {}",
                                   corridor.e2_m, *rs.along_m));
  }
}

// [[evaluation.receivers]] or receivers_preset (docs/indicators.md §Receivers).
void ReadReceivers(TableReader& r, EvaluationSpec* e, const CorridorSpec& corridor) {
  static constexpr std::array<std::string_view, 1> kPresets = {"line"};
  std::string preset;
  const bool has_preset = r.Choice("receivers_preset", &preset, kPresets);
  if (has_preset && r.Has("receivers")) {
    r.Error("receivers_preset",
            "give either receivers_preset or [[evaluation.receivers]], not both");
    return;
  }
  if (has_preset) {
    for (double d : kLinePresetOffsetsM) {
      ReceiverSpec rs;
      rs.name = fmt::format("r{}m", static_cast<int>(d));
      rs.offset_m = d;
      rs.height_m = e->receiver_height_m;
      e->receivers.push_back(rs);
    }
    return;
  }
  std::size_t count = 0;
  r.Tables(
      "receivers",
      [&](TableReader& t, int) {
        ReceiverSpec rs;
        rs.offset_m = e->receiver_offset_m;
        rs.height_m = e->receiver_height_m;
        if (t.RequiredString("name", &rs.name)) {
          CheckName(t, "name", rs.name);
          if (rs.name == "10s") {  // receiver_10s.csv is the first receiver's series
            t.Error("name", "\"10s\" is reserved (receiver_10s.csv): choose another name");
          }
          for (const ReceiverSpec& other : e->receivers) {
            if (other.name == rs.name) {
              t.Error("name", fmt::format("duplicate receiver name \"{}\"", rs.name));
            }
          }
        }
        double along = 0;
        if (t.Number("along_m", &along, Range::NonNegative())) rs.along_m = along;
        const bool offset_given =
            t.Number("offset_m", &rs.offset_m, Range::OpenClosed(0, kMaxReceiverOffsetM));
        t.Number("height_m", &rs.height_m, kReceiverHeightRange);
        static constexpr std::array<std::string_view, 2> kSides = {"right", "left"};
        std::string side;
        if (t.Choice("side", &side, kSides)) rs.left = side == "left";
        CheckReceiver(t, rs, *e, corridor, offset_given);
        t.Finish();
        e->receivers.push_back(rs);
      },
      &count);
  if (r.Has("receivers") && count == 0) {
    r.Error("receivers", "expected at least one [[evaluation.receivers]] table");
  } else if (count > kMaxReceivers) {
    r.Error("receivers", fmt::format("at most {} receivers, got {}", kMaxReceivers, count));
  }
}

// [evaluation.indicators] (acoustics/indicators.h).
void ReadIndicators(TableReader r, acoustics::IndicatorSpec* spec) {
  const bool d = r.Int("day_start_h", &spec->day_start_h, 0, 23);
  const bool ev = r.Int("evening_start_h", &spec->evening_start_h, 0, 23);
  const bool n = r.Int("night_start_h", &spec->night_start_h, 0, 23);
  const int ld = (spec->evening_start_h - spec->day_start_h + 24) % 24;
  const int le = (spec->night_start_h - spec->evening_start_h + 24) % 24;
  if ((d || ev || n) && (ld == 0 || le == 0 || ld + le >= 24)) {
    r.Error(ev ? "evening_start_h" : (n ? "night_start_h" : "day_start_h"),
            fmt::format("expected day_start_h, evening_start_h and night_start_h in that cyclic "
                        "order with every period at least 1 h long, got {}, {}, {}",
                        spec->day_start_h, spec->evening_start_h, spec->night_start_h));
  }
  r.Number("event_threshold_dba", &spec->event_threshold_dba, Range::OpenClosed(0, 200));
  r.Number("event_separation_s", &spec->event_separation_s, Range::Closed(0, 3600));
  r.Number("ir_k_db", &spec->ir_k_db, Range::Closed(0, 30));
  r.Finish();
}

void ReadEvaluation(TableReader r, EvaluationSpec* e, const CorridorSpec& corridor) {
  const bool offset_given = r.Number("receiver_offset_m", &e->receiver_offset_m,
                                     Range::OpenClosed(0, kMaxReceiverOffsetM));
  const bool height_ok = !r.Has("receiver_height_m") ||
                         r.Number("receiver_height_m", &e->receiver_height_m, kReceiverHeightRange);
  const bool source_ok = !r.Has("source_height_m") ||
                         r.Number("source_height_m", &e->source_height_m, kSourceHeightRange);
  r.Number("sample_interval_s", &e->sample_interval_s, kSampleIntervalRange);
  r.Number("leq_window_s", &e->leq_window_s, kLeqWindowRange);
  r.Number("start_h", &e->start_h, Range::ClosedOpen(0, 24));
  r.Number("duration_h", &e->duration_h, Range::OpenClosed(0, 24 * 14));
  r.Number("discard_h", &e->discard_h, Range::NonNegative());
  r.Number("step_length_s", &e->step_length_s, kStepRange);
  const double half_width = corridor.lanes * corridor.lane_width_m / 2;
  if (e->receiver_offset_m <= half_width) {
    r.Error(
        "receiver_offset_m",
        fmt::format(
            "receiver inside the road: expected a number > {} (lanes x lane_width_m / 2), got {}{}",
            half_width, e->receiver_offset_m, offset_given ? "" : " (default)"));
  }
  if (height_ok && source_ok && e->receiver_height_m == e->source_height_m) {
    r.Error("receiver_height_m",
            fmt::format("must differ from source_height_m ({}): a receiver at the source "
                        "height on its line has zero distance",
                        e->source_height_m));
  }
  if (e->discard_h >= e->duration_h) {
    r.Error("discard_h",
            fmt::format("must be < duration_h ({}), got {}", e->duration_h, e->discard_h));
  }
  ReadReceivers(r, e, corridor);
  ReadIndicators(r.Sub("indicators"), &e->indicators);
  r.Finish();
}

// The time grid the run loop (run/run_loop.cc) and SUMO need, checked once every
// key is valid on its own: SUMO counts whole milliseconds, the loop whole steps, samples
// and control intervals fall on steps, the Leq window on samples, and the evaluated span
// holds at least one control interval and one Leq window.
void CheckTimeGrid(const Scenario& s, const toml::table& root, ErrorList* errors) {
  const EvaluationSpec& e = s.evaluation;
  auto line = [&](std::string_view section, std::string_view key) {
    const toml::node* n = root.at_path(fmt::format("{}.{}", section, key)).node();
    if (n == nullptr) n = root.get(section);
    return internal::LineOf(n);
  };
  const double dt = e.step_length_s;
  if (!WholeMultiple(dt, kStepQuantumS)) {
    errors->Add(
        line("evaluation", "step_length_s"), "evaluation.step_length_s",
        fmt::format("expected a whole multiple of 0.001 s (SUMO counts milliseconds), got {}", dt));
    return;  // the checks below are relative to the step
  }
  if (!WholeMultiple(e.sample_interval_s, dt)) {
    errors->Add(line("evaluation", "sample_interval_s"), "evaluation.sample_interval_s",
                fmt::format("expected a whole multiple of evaluation.step_length_s ({} s), got {}",
                            dt, e.sample_interval_s));
  } else if (!WholeMultiple(e.leq_window_s, e.sample_interval_s)) {
    errors->Add(
        line("evaluation", "leq_window_s"), "evaluation.leq_window_s",
        fmt::format("expected a whole multiple of evaluation.sample_interval_s ({} s), got {}",
                    e.sample_interval_s, e.leq_window_s));
  }
  if (!WholeMultiple(s.control.interval_s, dt)) {
    errors->Add(line("control", "interval_s"), "control.interval_s",
                fmt::format("expected a whole multiple of evaluation.step_length_s ({} s), got {}",
                            dt, s.control.interval_s));
  }
  const double duration_s = e.duration_h * 3600.0;
  const double evaluated_s = (e.duration_h - e.discard_h) * 3600.0;
  const double needed_s = std::max(s.control.interval_s, e.leq_window_s);
  // The evaluated time first (with the loop's relative tolerance): 1/60 h holds 60 s.
  if (evaluated_s < needed_s * (1 - 1e-9)) {
    errors->Add(
        line("evaluation", "duration_h"), "evaluation.duration_h",
        fmt::format(
            "the evaluated time (duration_h - discard_h = {:.6g} s) must hold at least one control "
            "interval and one Leq window ({} s)",
            evaluated_s, needed_s));
  } else if (!WholeMultiple(duration_s, dt)) {
    errors->Add(
        line("evaluation", "duration_h"), "evaluation.duration_h",
        fmt::format("duration_h x 3600 ({:.9g} s) must be a whole multiple of step_length_s ({} s)",
                    duration_s, dt));
  }
}

// [[scenarios.schedule]] of a kind = "schedule" scenario (control/comparators.h).
void ReadSchedule(TableReader& t, control::ScheduleSpec* schedule) {
  if (!t.Has("schedule")) {
    t.Error("schedule", "required for kind = \"schedule\": [[scenarios.schedule]] tables");
    return;
  }
  std::vector<int> lines;
  std::set<std::string> reported;
  schedule->entries.assign(ArrayElements(t, "schedule", &lines, &reported),
                           control::ScheduleEntry{0, -1, -1});
  t.Tables("schedule", [&](TableReader& e, int i) {
    control::ScheduleEntry& en = schedule->entries[static_cast<std::size_t>(i)];
    for (const auto& [key, out, range] :
         {std::tuple{"start_h", &en.start_h, Range::ClosedOpen(0, 24)},
          std::tuple{"pass_kmh", &en.pass_kmh, kSpeedRange},
          std::tuple{"hgv_kmh", &en.hgv_kmh, kSpeedRange}}) {
      if (!e.RequiredNumber(key, out, range))
        reported.insert(fmt::format("schedule[{}].{}", i, key));
    }
    lines[static_cast<std::size_t>(i)] = e.Line();
  });
  AddProblems(t, control::ValidateSchedule(*schedule), lines, reported);
}

// [scenarios.traffic] of a kind = "traffic" scenario (control/comparators.h).
void ReadTrafficVsl(TableReader r, control::TrafficVslSpec* spec) {
  if (r.table() == nullptr) {
    r.Error("", "required for kind = \"traffic\": a [scenarios.traffic] table with levels");
    return;
  }
  std::set<std::string> reported;
  TableReader b = r.Sub("baseline");
  if (!b.Number("pass_kmh", &spec->baseline.pass_kmh, kSpeedRange) && b.Has("pass_kmh"))
    reported.insert("baseline.pass_kmh");
  if (!b.Number("hgv_kmh", &spec->baseline.hgv_kmh, kSpeedRange) && b.Has("hgv_kmh"))
    reported.insert("baseline.hgv_kmh");
  b.Finish();
  r.Int("min_vehicles", &spec->min_vehicles, 1, 100000);
  std::vector<int> lines;
  spec->levels.assign(ArrayElements(r, "levels", &lines, &reported), control::TrafficLevelSpec{});
  r.Tables("levels", [&](TableReader& l, int i) {
    control::TrafficLevelSpec& lv = spec->levels[static_cast<std::size_t>(i)];
    auto mark = [&](const char* key) { reported.insert(fmt::format("levels[{}].{}", i, key)); };
    if (!l.RequiredString("name", &lv.name)) mark("name");
    if (!l.RequiredNumber("pass_kmh", &lv.pass_kmh, kSpeedRange)) mark("pass_kmh");
    if (!l.RequiredNumber("hgv_kmh", &lv.hgv_kmh, kSpeedRange)) mark("hgv_kmh");
    for (const auto& [key, out, range] :
         {std::tuple{"on_flow_vph_lane", &lv.on_flow_vph_lane, Range::Closed(0, 10000)},
          std::tuple{"off_flow_vph_lane", &lv.off_flow_vph_lane, Range::Closed(0, 10000)},
          std::tuple{"on_density_veh_km_lane", &lv.on_density_veh_km_lane, Range::Closed(0, 200)},
          std::tuple{"off_density_veh_km_lane", &lv.off_density_veh_km_lane, Range::Closed(0, 200)},
          std::tuple{"on_speed_kmh", &lv.on_speed_kmh, Range::Closed(0, 200)},
          std::tuple{"off_speed_kmh", &lv.off_speed_kmh, Range::Closed(0, 200)},
          std::tuple{"min_on_s", &lv.min_on_s, Range::Closed(0, 86400)}}) {
      if (!l.Number(key, out, range) && l.Has(key)) mark(key);
    }
    lines[static_cast<std::size_t>(i)] = l.Line();
  });
  if (!r.Has("levels")) {
    r.Error("levels", "required: at least one [[scenarios.traffic.levels]] table");
    reported.insert("levels");
  }
  AddProblems(r, control::ValidateTrafficVsl(*spec), lines, reported);
  r.Finish();
}

void ReadScenarios(TableReader& r, std::vector<ScenarioSpec>* out) {
  if (!r.Has("scenarios")) {
    *out = PaperScenarios();
    return;
  }
  out->clear();
  std::size_t count = 0;
  std::set<std::string> names;
  if (r.Tables(
          "scenarios",
          [&](TableReader& t, int) {
            ScenarioSpec s;
            // Scenario names become folder names (runs/<name>_seed<n>), log file names
            // and plot text: a safe name, so "../x" or a gnuplot backquote never get there.
            if (t.RequiredString("name", &s.name)) {
              if (!IsSafeName(s.name)) {
                t.Error("name", SafeNameProblem(s.name));
              } else if (!names.insert(s.name).second) {
                t.Error("name", fmt::format("duplicate scenario name {}", QuoteInput(s.name)));
              }
            }
            t.String("description", &s.description);
            static constexpr std::array<std::string_view, 4> kKinds = {"static", "controller",
                                                                       "schedule", "traffic"};
            std::string kind = "static";
            t.Choice("kind", &kind, kKinds);
            s.kind = kind == "static"       ? ScenarioKind::kStatic
                     : kind == "controller" ? ScenarioKind::kController
                     : kind == "schedule"   ? ScenarioKind::kSchedule
                                            : ScenarioKind::kTraffic;
            if (s.kind == ScenarioKind::kStatic) {
              t.RequiredNumber("pass_kmh", &s.limits.pass_kmh, kSpeedRange);
              t.RequiredNumber("hgv_kmh", &s.limits.hgv_kmh, kSpeedRange);
            } else {
              for (std::string_view k : {"pass_kmh", "hgv_kmh"}) {
                if (t.Get(k) != nullptr) t.Error(k, "only allowed for kind = \"static\"");
              }
            }
            if (s.kind == ScenarioKind::kSchedule) {
              ReadSchedule(t, &s.schedule);
            } else if (t.Get("schedule") != nullptr) {
              t.Error("schedule", "only allowed for kind = \"schedule\"");
            }
            if (s.kind == ScenarioKind::kTraffic) {
              ReadTrafficVsl(t.Sub("traffic"), &s.traffic);
            } else if (t.Get("traffic") != nullptr) {
              t.Error("traffic", "only allowed for kind = \"traffic\"");
            }
            out->push_back(s);
          },
          &count) &&
      count == 0) {
    r.Error("scenarios", "expected at least one [[scenarios]] table");
  }
}

void ReadExperiment(TableReader r, ExperimentSpec* e) {
  if (const toml::array* seeds = r.Array("seeds")) {
    e->seeds.clear();
    std::set<std::int64_t> seen;
    if (seeds->empty()) r.Error("seeds", "expected a non-empty array of integers");
    for (std::size_t i = 0; i < seeds->size(); ++i) {
      const toml::node& n = (*seeds)[i];
      const std::string path = fmt::format("{}[{}]", r.KeyPath("seeds"), i);
      auto v = n.as_integer();
      if (v == nullptr || v->get() < 0 || v->get() > 2147483647) {
        r.errors()->Add(&n, path,
                        fmt::format("expected an integer in [0, 2147483647], got {}",
                                    internal::DescribeNode(n)));
        continue;
      }
      if (!seen.insert(v->get()).second) {
        r.errors()->Add(&n, path, fmt::format("duplicate seed {}", v->get()));
        continue;
      }
      e->seeds.push_back(static_cast<std::uint32_t>(v->get()));
    }
  }
  if (r.String("calibration_scenario", &e->calibration_scenario, true)) {
    CheckName(r, "calibration_scenario", e->calibration_scenario);
  }
  r.Int("max_teleports", &e->max_teleports, 0, 1000000000);
  r.Number("tool_timeout_s", &e->tool_timeout_s, Range::Closed(0, 604800));
  r.Number("run_timeout_s", &e->run_timeout_s, Range::Closed(0, 31536000));
  r.Finish();
}

// Checks that need several sections.
// A barrier stands between the road edge and the receivers; the CNOSSOS path needs the
// sources and the receivers above the ground (acoustics/propagation.h).
void CheckPropagationSite(const Scenario& s, TableReader& root, ErrorList* errors) {
  const auto& prop = s.acoustics.propagation;
  if (prop.model == acoustics::ReceiverModel::kCnossos) {
    for (const auto& [key, value] :
         {std::pair{"source_height_m", s.evaluation.source_height_m},
          std::pair{"receiver_height_m", s.evaluation.receiver_height_m}}) {
      if (value < acoustics::kMinHeightAboveGroundM) {
        errors->Add(root.LineOfKey("evaluation"), std::string("evaluation.") + key,
                    fmt::format("must be at least {} m with acoustics.propagation.model = "
                                "\"cnossos\" (a source or receiver on the ground), got {}",
                                acoustics::kMinHeightAboveGroundM, value));
      }
    }
  }
  if (prop.barrier_from_road_edge_m) {
    const double receiver_from_edge =
        s.evaluation.receiver_offset_m - s.corridor.lanes * s.corridor.lane_width_m / 2;
    if (!(*prop.barrier_from_road_edge_m < receiver_from_edge)) {
      errors->Add(root.LineOfKey("acoustics"), "acoustics.propagation.barrier_from_road_edge_m",
                  fmt::format("must be less than the receiver's distance from the road edge "
                              "(evaluation.receiver_offset_m − lanes × lane_width_m / 2 = {} m), "
                              "got {}",
                              receiver_from_edge, *prop.barrier_from_road_edge_m));
    }
  }
  // Every receiver as the paper's receiver above (cnossos heights, the barrier before it).
  for (std::size_t i = 0; i < s.evaluation.receivers.size(); ++i) {
    const ReceiverSpec& rs = s.evaluation.receivers[i];
    const std::string key = fmt::format("evaluation.receivers[{}]", i);
    if (prop.model == acoustics::ReceiverModel::kCnossos &&
        rs.height_m < acoustics::kMinHeightAboveGroundM) {
      errors->Add(root.LineOfKey("evaluation"), key + ".height_m",
                  fmt::format("must be at least {} m with acoustics.propagation.model = "
                              "\"cnossos\", got {}",
                              acoustics::kMinHeightAboveGroundM, rs.height_m));
    }
    const double from_edge = rs.offset_m - s.corridor.lanes * s.corridor.lane_width_m / 2;
    if (prop.barrier_from_road_edge_m && !(*prop.barrier_from_road_edge_m < from_edge)) {
      errors->Add(root.LineOfKey("evaluation"), key + ".offset_m",
                  fmt::format("the receiver must stand behind the barrier "
                              "(acoustics.propagation.barrier_from_road_edge_m = {} m from the "
                              "road edge), got {} m from the edge",
                              *prop.barrier_from_road_edge_m, from_edge));
    }
  }
}

// Every category the class maps produce needs a vehicle class.
void CheckClassCoverage(const Scenario& s, TableReader& root, ErrorList* errors) {
  std::set<acoustics::Category> have;
  for (const auto& c : s.fleet.classes) have.insert(c.category);
  for (const auto& [bast, target] : s.demand.class_map) {
    std::vector<std::string> cats;
    if (target == "share") {
      cats = {"1", "2", "3"};
    } else {
      cats = {target};
    }
    for (const auto& name : cats) {
      auto cat = acoustics::ParseCategory(name);
      if (cat && have.find(*cat) == have.end()) {
        errors->Add(
            root.LineOfKey("fleet"), "fleet.classes",
            fmt::format("no vehicle class for category \"{}\" (demand.class_map.{} = \"{}\")", name,
                        bast, target));  // BASt classes and targets are fixed names
      }
    }
  }
  if (s.demand.station.enabled()) {
    for (const auto& [group, target] : s.demand.station.class_map) {
      auto cat = acoustics::ParseCategory(target);
      if (cat && have.find(*cat) == have.end()) {
        errors->Add(root.LineOfKey("fleet"), "fleet.classes",
                    fmt::format("no vehicle class for category \"{}\" (demand.station.class_map.{} "
                                "= \"{}\")",
                                target, group, target));  // fixed names
      }
    }
  }
}

// demand.calibrate_to_dba names periods.
void CheckCalibratePeriods(const Scenario& s, TableReader& root, ErrorList* errors) {
  std::set<std::string> periods;
  for (const auto& p : s.control.target.periods) periods.insert(p.name);
  for (const auto& [name, level] : s.demand.calibrate_to_dba) {
    if (periods.find(name) == periods.end()) {
      errors->Add(root.LineOfKey("demand"), "demand.calibrate_to_dba." + KeyText(name),
                  "unknown period: expected the name of one of control.target.periods");
    }
  }
}

// Some controller scenario calibrates its targets from the calibration scenario's runs.
bool CalibratesFromRuns(const Scenario& s) {
  return s.control.target.calibrate == TargetCalibration::kBaseline &&
         std::any_of(s.scenarios.begin(), s.scenarios.end(),
                     [](const ScenarioSpec& x) { return x.kind == ScenarioKind::kController; });
}

// The calibration scenario must exist (and be static) when a controller needs it.
void CheckCalibrationScenario(const Scenario& s, TableReader& root, ErrorList* errors) {
  if (CalibratesFromRuns(s)) {
    auto it = std::find_if(s.scenarios.begin(), s.scenarios.end(), [&](const ScenarioSpec& x) {
      return x.name == s.experiment.calibration_scenario;
    });
    if (it == s.scenarios.end() || it->kind != ScenarioKind::kStatic) {
      errors->Add(
          root.LineOfKey("experiment"), "experiment.calibration_scenario",
          fmt::format(
              "expected the name of a static scenario (control.target.calibrate = \"baseline\"), "
              "got {}",
              QuoteInput(s.experiment.calibration_scenario)));
    }
  }
}

// Calibration from the baseline runs: a period without mean_level_dba needs an evaluated
// control interval in it, or every calibration run is made for nothing (the calibration
// fails once they are done). Control rows fall at t = m · interval_s in (discard, end].
void CheckCalibrationReachable(const Scenario& s, TableReader& root, ErrorList* errors) {
  if (CalibratesFromRuns(s)) {
    const control::TargetSpec& target = s.control.target;
    const EvaluationSpec& e = s.evaluation;
    std::vector<bool> reached(target.periods.size(), false);
    std::size_t missing = 0;
    for (const auto& p : target.periods) missing += p.mean_level_dba ? 0 : 1;
    // The run loop's instants (run/run_loop.cc): steps n = k · control_steps up to
    // end_steps, t = n · dt, evaluated when t > discard + 1e-9 s.
    const double dt = e.step_length_s;
    const double discard_s = e.discard_h * 3600.0;
    const std::int64_t end_steps = std::llround(e.duration_h * 3600.0 / dt);
    const std::int64_t control_steps = WholeSteps(s.control.interval_s, dt);
    for (std::int64_t n = control_steps; control_steps > 0 && missing > 0 && n <= end_steps;
         n += control_steps) {
      const double t = static_cast<double>(n) * dt;
      if (t <= discard_s + 1e-9) continue;
      const auto p = static_cast<std::size_t>(control::PeriodIndex(target, e.start_h * 3600.0 + t));
      if (!reached[p] && !target.periods[p].mean_level_dba) --missing;
      reached[p] = true;
    }
    for (std::size_t p = 0; p < target.periods.size(); ++p) {
      if (reached[p] || target.periods[p].mean_level_dba) continue;
      const toml::node* n =
          root.table()->at_path(fmt::format("control.target.periods[{}]", p)).node();
      errors->Add(
          n != nullptr ? internal::LineOf(n) : root.LineOfKey("control"),
          fmt::format("control.target.periods[{}].mean_level_dba", p),
          fmt::format("required: no evaluated control interval falls in period {} "
                      "(evaluation.start_h = {}, discard_h = {}, duration_h = {}), so the "
                      "calibration runs (control.target.calibrate = \"baseline\") cannot "
                      "give its mean level",
                      QuoteInput(target.periods[p].name), e.start_h, e.discard_h, e.duration_h));
    }
  }
}

void CrossChecks(const Scenario& s, TableReader& root, ErrorList* errors) {
  CheckPropagationSite(s, root, errors);
  CheckClassCoverage(s, root, errors);
  CheckCalibratePeriods(s, root, errors);
  CheckCalibrationScenario(s, root, errors);
  CheckCalibrationReachable(s, root, errors);
}

// `st`'s code with another message.
Status WithMessage(const Status& st, std::string message) {
  switch (st.code()) {
    case StatusCode::kNotFound:
      return Status::NotFound(std::move(message));
    case StatusCode::kIoError:
      return Status::IoError(std::move(message));
    case StatusCode::kInvalidInput:
      return Status::InvalidInput(std::move(message));
    default:
      return Status::Internal(std::move(message));
  }
}

}  // namespace

std::string_view ScenarioKindName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kStatic:
      return "static";
    case ScenarioKind::kController:
      return "controller";
    case ScenarioKind::kSchedule:
      return "schedule";
    case ScenarioKind::kTraffic:
      return "traffic";
  }
  return "static";
}

const ScenarioSpec* FindScenario(const Scenario& scenario, std::string_view name) {
  for (const ScenarioSpec& s : scenario.scenarios) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool IsScenarioOfKind(const Scenario& scenario, std::string_view name, ScenarioKind kind) {
  const ScenarioSpec* s = FindScenario(scenario, name);
  return s != nullptr && s->kind == kind;
}

std::vector<ReceiverSpec> EvaluationReceivers(const EvaluationSpec& e) {
  if (!e.receivers.empty()) return e.receivers;
  ReceiverSpec paper;
  paper.name = "paper";
  paper.offset_m = e.receiver_offset_m;
  paper.height_m = e.receiver_height_m;
  return {paper};
}

Result<Scenario> ParseScenario(std::string_view toml_text, const std::string& source_name,
                               const std::string& base_dir, Env* env) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    // toml++'s description may quote the input (a key, a bad byte): escape and bound it.
    return Status::InvalidInput(fmt::format(
        "{}:{}:{}: TOML syntax error: {}", EscapeInput(source_name, internal::kMaxPathChars),
        e.source().begin.line, e.source().begin.column, EscapeInput(e.description(), 200)));
  }
  ErrorList errors(source_name);
  TableReader r(&root, "", &errors);
  Scenario s;
  s.source_name = source_name;
  ReadAcoustics(r.Sub("acoustics"), &s.acoustics);
  ReadControl(r.Sub("control"), &s.control);
  ReadCorridor(r.Sub("corridor"), &s.corridor);
  ReadDemand(r.Sub("demand"), &s.demand, base_dir, env);
  ReadFleet(r.Sub("fleet"), &s.fleet);
  ReadEvaluation(r.Sub("evaluation"), &s.evaluation, s.corridor);
  ReadScenarios(r, &s.scenarios);
  ReadExperiment(r.Sub("experiment"), &s.experiment);
  r.Finish();
  if (errors.empty()) CheckTimeGrid(s, root, &errors);
  if (errors.empty()) CrossChecks(s, r, &errors);
  if (!errors.empty()) return Status::InvalidInput(errors.Join());
  s.hash = Fnv1a64Hex(CanonicalText(s));
  return s;
}

Result<LoadedConfig> LoadConfig(const std::string& path, Env* env) {
  LoadedConfig out;
  std::error_code ec;
  if (path.empty()) {
    out.text = std::string(embedded::PaperConfigToml());
    out.base_dir = std::filesystem::current_path(ec).string();
    auto s = ParseScenario(out.text, "builtin:paper.toml", out.base_dir, env);
    if (!s.ok()) return s.status();
    out.scenario = std::move(s).value();
    return out;
  }
  {  // Bounded: a configuration is a few kB; a huge file is refused unread.
    constexpr std::uintmax_t kMaxConfigBytes = 16 << 20;
    if (std::filesystem::is_regular_file(path, ec) &&
        std::filesystem::file_size(path, ec) > kMaxConfigBytes) {
      return Status::InvalidInput(
          fmt::format("{}: longer than {} bytes: not a noisevsl configuration",
                      EscapeInput(path, internal::kMaxPathChars), kMaxConfigBytes));
    }
  }
  auto text = env->ReadFile(path);
  if (!text.ok()) {  // the message repeats the path as given: escape it
    return WithMessage(text.status(),
                       EscapeInput(text.status().message(), internal::kMaxPathChars + 100));
  }
  out.text = std::move(text).value();
  out.base_dir = std::filesystem::absolute(std::filesystem::path(path), ec)
                     .lexically_normal()
                     .parent_path()
                     .string();
  auto s = ParseScenario(out.text, path, out.base_dir, env);
  if (!s.ok()) return s.status();
  out.scenario = std::move(s).value();
  return out;
}

Result<Scenario> LoadScenario(const std::string& path, Env* env) {
  auto c = LoadConfig(path, env);
  if (!c.ok()) return c.status();
  return std::move(c->scenario);
}

}  // namespace noisevsl::config
