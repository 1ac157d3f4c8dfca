// The checks across sections, after every section is read (config/readers.h).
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

namespace {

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
        s.evaluation.receiver_offset_m - ReceiverRoad(s).lanes * ReceiverRoad(s).lane_width_m / 2;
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
    const double from_edge = rs.offset_m - ReceiverRoad(s).lanes * ReceiverRoad(s).lane_width_m / 2;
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

}  // namespace

void CrossChecks(const Scenario& s, TableReader& root, ErrorList* errors) {
  CheckPropagationSite(s, root, errors);
  CheckClassCoverage(s, root, errors);
  CheckCalibratePeriods(s, root, errors);
  CheckCalibrationScenario(s, root, errors);
  CheckCalibrationReachable(s, root, errors);
}

}  // namespace noisevsl::config::readers
