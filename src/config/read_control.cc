// [control] (stages, target, periods) and [[scenarios]] (config/readers.h).
#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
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

namespace noisevsl::config::readers {

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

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

}  // namespace noisevsl::config::readers
