// CanonicalText: the normalised serialisation Scenario::hash is computed from.
// Changing the order or the format of these lines changes every hash: bump
// kCanonicalVersion and say so in docs/configuration.md.
#include <fmt/core.h>

#include "noisevsl/config/scenario.h"

namespace noisevsl::config {
namespace {

// The sections' parameter types, owned by their layers.
using control::TargetCalibration;
using demand::DayGroup;
using demand::DemandSpec;
using demand::FlaggedPolicy;
using traffic::LimitGroup;

constexpr int kCanonicalVersion = 1;

class Writer {
 public:
  void Num(std::string_view key, double v) { out_ += fmt::format("{}={:.17g}\n", key, v); }
  void Int(std::string_view key, long long v) { out_ += fmt::format("{}={}\n", key, v); }
  void Str(std::string_view key, std::string_view v) {
    // Quote and escape so that no value can forge a line.
    std::string esc;
    for (char c : v) {
      if (c == '\\' || c == '"') esc += '\\';
      if (c == '\n') {
        esc += "\\n";
        continue;
      }
      esc += c;
    }
    out_ += fmt::format("{}=\"{}\"\n", key, esc);
  }
  void Bool(std::string_view key, bool v) {
    out_ += fmt::format("{}={}\n", key, v ? "true" : "false");
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

std::string_view JunctionName(acoustics::JunctionType j) {
  switch (j) {
    case acoustics::JunctionType::kNone:
      return "none";
    case acoustics::JunctionType::kCrossing:
      return "crossing";
    case acoustics::JunctionType::kRoundabout:
      return "roundabout";
  }
  return "?";
}

std::string_view DayName(const DemandSpec& d) {
  switch (d.day_group) {
    case DayGroup::kDate:
      return d.date;
    case DayGroup::kAllDays:
      return "all";
    case DayGroup::kTueThu:
      return "tue-thu";
    case DayGroup::kSaturday:
      return "saturday";
    case DayGroup::kSundayHoliday:
      return "sunday-holiday";
  }
  return "?";
}

std::string_view FlaggedName(FlaggedPolicy f) {
  switch (f) {
    case FlaggedPolicy::kUse:
      return "use";
    case FlaggedPolicy::kSkip:
      return "skip";
    case FlaggedPolicy::kFail:
      return "fail";
  }
  return "?";
}

}  // namespace

namespace {

// One writer per section, in the order of the canonical text.
void WriteAcoustics(Writer& w, const acoustics::AcousticsSpec& a) {
  w.Str("acoustics.coefficients", acoustics::CoefficientSetName(a.coefficients));
  w.Str("acoustics.surface", a.road.surface);
  w.Num("acoustics.temperature_c", a.road.temperature_c);
  w.Num("acoustics.slope_percent", a.road.slope_percent);
  w.Bool("acoustics.two_way", a.road.slope_direction == acoustics::SlopeDirection::kTwoWay);
  w.Str("acoustics.junction", JunctionName(a.road.junction));
  w.Num("acoustics.junction_distance_m", a.road.junction_distance_m);
  w.Num("acoustics.studded_tyres.months", a.road.studded_months);
  w.Num("acoustics.studded_tyres.fraction", a.road.studded_fraction);
  // The paper's receiver (the default) writes nothing here, so configurations written
  // before the propagation model keep their hash.
  if (a.propagation.model != acoustics::ReceiverModel::kPaper) {
    const auto& p = a.propagation;
    w.Str("acoustics.propagation.model", acoustics::ReceiverModelName(p.model));
    w.Num("acoustics.propagation.road_g", p.road_g);
    w.Num("acoustics.propagation.verge_g", p.verge_g);
    w.Num("acoustics.propagation.p_favourable", p.p_favourable);
    if (p.barrier_from_road_edge_m) {
      w.Num("acoustics.propagation.barrier_from_road_edge_m", *p.barrier_from_road_edge_m);
      w.Num("acoustics.propagation.barrier_height_m", p.barrier_height_m);
    }
    w.Num("acoustics.propagation.atmosphere.temperature_c", p.atmosphere.temperature_c);
    w.Num("acoustics.propagation.atmosphere.humidity_pct", p.atmosphere.humidity_pct);
    w.Num("acoustics.propagation.atmosphere.pressure_pa", p.atmosphere.pressure_pa);
  }
}

void WriteControl(Writer& w, const control::ControlSpec& c) {
  w.Num("control.window_s", c.window_s);
  w.Num("control.interval_s", c.interval_s);
  w.Int("control.persist_intervals", c.persist_intervals);
  for (std::size_t k = 0; k < c.stages.size(); ++k) {
    w.Num(fmt::format("control.stages[{}].pass_kmh", k), c.stages[k].pass_kmh);
    w.Num(fmt::format("control.stages[{}].hgv_kmh", k), c.stages[k].hgv_kmh);
  }
  for (acoustics::Category cat : acoustics::kAllCategories) {
    w.Str(fmt::format("control.groups.{}", acoustics::CategoryName(cat)),
          c.groups[acoustics::Index(cat)] == LimitGroup::kPassenger ? "pass" : "hgv");
  }
  const auto& t = c.target;
  w.Num("control.target.delta_l_db", t.delta_l_db);
  w.Num("control.target.smooth_half_width_s", t.smooth_half_width_s);
  w.Str("control.target.night_period", t.night_period);
  w.Bool("control.target.enforce_core_night", t.enforce_core_night);
  w.Str("control.target.calibrate",
        t.calibrate == TargetCalibration::kConfig ? "config" : "baseline");
  for (std::size_t i = 0; i < t.periods.size(); ++i) {
    const auto& p = t.periods[i];
    w.Str(fmt::format("control.target.periods[{}].name", i), p.name);
    w.Num(fmt::format("control.target.periods[{}].start_h", i), p.start_h);
    if (p.mean_level_dba)
      w.Num(fmt::format("control.target.periods[{}].mean_level_dba", i), *p.mean_level_dba);
  }
  w.Num("control.outage.timeout_s", c.outage.timeout_s);
  w.Int("control.outage.failsafe_stage", c.outage.failsafe_stage);

  if (!c.actuation.is_legacy()) {  // absent before issue #13 (those hashes unchanged)
    w.Str("control.actuation.mode",
          c.actuation.mode == control::ActuationMode::kLane ? "lane" : "gantry");
    w.Str("control.actuation.hgv_limit",
          c.actuation.hgv_limit == control::HgvLimitMode::kFactor ? "factor" : "cap");
  }
}

void WriteCorridor(Writer& w, const CorridorSpec& co) {
  w.Num("corridor.warmup_m", co.warmup_m);
  w.Num("corridor.e1_m", co.e1_m);
  w.Num("corridor.e2_m", co.e2_m);
  w.Int("corridor.lanes", co.lanes);
  w.Num("corridor.lane_width_m", co.lane_width_m);
  w.Num("corridor.entry_speed_kmh", co.entry_speed_kmh);
}

// [network]: nothing for the corridor (its hash stays what it was before [network]).
void WriteNetwork(Writer& w, const network::NetworkSpec& n) {
  if (n.kind == network::NetworkKind::kCorridor) return;
  w.Str("network.kind", network::NetworkKindName(n.kind));
  w.Num("network.lane_width_m", n.lane_width_m);
  w.Num("network.speed_kmh", n.speed_kmh);
  w.Str("network.net_file", n.net_file);
  for (std::size_t i = 0; i < n.route.size(); ++i)
    w.Str(fmt::format("network.route[{}]", i), n.route[i]);
  for (std::size_t i = 0; i < n.sections.size(); ++i) {
    const std::string k = fmt::format("network.sections[{}].", i);
    w.Num(k + "length_m", n.sections[i].length_m);
    w.Int(k + "lanes", n.sections[i].lanes);
    w.Num(k + "gradient_pct", n.sections[i].gradient_pct);
  }
  for (std::size_t i = 0; i < n.ramps.size(); ++i) {
    const network::RampSpec& r = n.ramps[i];
    const std::string k = fmt::format("network.ramps[{}].", i);
    w.Str(k + "name", r.name);
    w.Num(k + "at_m", r.at_m);
    w.Str(k + "kind", r.kind == network::RampKind::kOn ? "on" : "off");
    w.Int(k + "lanes", r.lanes);
    w.Num(k + "accel_lane_m", r.accel_lane_m);
    if (r.decel_lane_m > 0) w.Num(k + "decel_lane_m", r.decel_lane_m);
    w.Num(k + "speed_kmh", r.speed_kmh);
    w.Str(k + "edge", r.edge);
    if (!r.share) continue;
    for (std::size_t h = 0; h < 24; ++h) {
      w.Num(fmt::format("{}share_pct.car[{}]", k, h), r.share->car_pct[h]);
      w.Num(fmt::format("{}share_pct.hgv[{}]", k, h), r.share->hgv_pct[h]);
    }
  }
  for (std::size_t i = 0; i < n.gantries.size(); ++i) {
    const network::GantrySpec& g = n.gantries[i];
    const std::string k = fmt::format("network.gantries[{}].", i);
    w.Str(k + "name", g.name);
    w.Num(k + "at_m", g.at_m);
    w.Num(k + "perception_m", g.perception_m);
    w.Num(k + "evaluation_m", g.evaluation_m);
  }
  for (std::size_t i = 0; i < n.count_points.size(); ++i) {  // [demand.stations] resolved
    const std::string k = fmt::format("network.count_points[{}].", i);
    w.Str(k + "name", n.count_points[i].name);
    w.Num(k + "at_m", n.count_points[i].at_m);
  }
}

void WriteDemand(Writer& w, const demand::DemandSpec& d) {
  w.Str("demand.bast_file_fnv1a64", fmt::format("{:016x}", d.bast_file_fnv));
  w.Str("demand.direction", d.direction);
  w.Str("demand.day", DayName(d));
  w.Str("demand.flagged", FlaggedName(d.flagged));
  w.Num("demand.scale", d.scale);
  if (d.heavy_share_pct >= 0) {  // off (the default) writes nothing: earlier hashes hold
    w.Num("demand.heavy_share_pct", d.heavy_share_pct);
    w.Str("demand.heavy_share_keep",
          d.heavy_share_keep == demand::HeavyShareKeep::kLight ? "light" : "total");
  }
  for (const auto& [k, v] : d.class_map) w.Str("demand.class_map." + k, v);
  for (const auto& [k, v] : d.calibrate_to_dba) w.Num("demand.calibrate_to_dba." + k, v);
  if (d.arrivals != demand::Arrivals::kRegular) {
    w.Str("demand.arrivals", "poisson");  // absent when regular (the default hash unchanged)
  }
  if (d.station.enabled()) {  // absent from the default configuration (its hash unchanged)
    w.Str("demand.station.file_fnv1a64", fmt::format("{:016x}", d.station.file_fnv));
    w.Int("demand.station.number", d.station.number);
    w.Int("demand.station.day_start_h", d.station.day_start_h);
    w.Int("demand.station.evening_start_h", d.station.evening_start_h);
    w.Int("demand.station.night_start_h", d.station.night_start_h);
    // Only when not the default, so the hash of an hourly-shaped configuration is unchanged.
    if (d.station.flat_shape) w.Str("demand.station.shape", "flat");
    for (const auto& [k, v] : d.station.class_map) w.Str("demand.station.class_map." + k, v);
  }
  if (d.stations.enabled()) w.Num("demand.stations.exchange_pct", d.stations.exchange_pct);
}

void WriteFleet(Writer& w, const traffic::FleetSpec& fleet) {
  for (std::size_t i = 0; i < fleet.classes.size(); ++i) {
    const auto& v = fleet.classes[i];
    const std::string p = fmt::format("fleet.classes[{}].", i);
    w.Str(p + "category", acoustics::CategoryName(v.category));
    w.Str(p + "vclass", v.vclass);
    w.Num(p + "length_m", v.length_m);
    w.Num(p + "max_speed_kmh", v.max_speed_kmh);
    w.Num(p + "accel_scale", v.accel_scale);
    w.Num(p + "decel_scale", v.decel_scale);
    // Only when set: configurations without it keep their hash.
    if (!v.emission_class.empty()) w.Str(p + "emission_class", v.emission_class);
  }
  for (std::size_t i = 0; i < fleet.profiles.size(); ++i) {
    const auto& v = fleet.profiles[i];
    const std::string p = fmt::format("fleet.profiles[{}].", i);
    w.Str(p + "name", v.name);
    w.Num(p + "probability", v.probability);
    w.Num(p + "speed_factor_mean", v.speed_factor_mean);
    w.Num(p + "speed_factor_dev", v.speed_factor_dev);
    w.Num(p + "tau_s", v.tau_s);
    w.Num(p + "min_gap_m", v.min_gap_m);
    w.Num(p + "accel_mps2", v.accel_mps2);
    w.Num(p + "decel_mps2", v.decel_mps2);
    w.Num(p + "sigma", v.sigma);
    w.Num(p + "lc_speed_gain", v.lc_speed_gain);
    w.Num(p + "lc_keep_right", v.lc_keep_right);
    w.Num(p + "lc_cooperative", v.lc_cooperative);
    w.Num(p + "lc_assertive", v.lc_assertive);
  }
  if (!fleet.compliance.is_default()) {  // off (the default) writes nothing
    w.Num("fleet.compliance.share_pct", fleet.compliance.share_pct);
    w.Num("fleet.compliance.excess_pct", fleet.compliance.excess_pct);
  }
}

void WriteEvaluation(Writer& w, const EvaluationSpec& e) {
  w.Num("evaluation.receiver_offset_m", e.receiver_offset_m);
  w.Num("evaluation.receiver_height_m", e.receiver_height_m);
  w.Num("evaluation.source_height_m", e.source_height_m);
  w.Num("evaluation.sample_interval_s", e.sample_interval_s);
  w.Num("evaluation.leq_window_s", e.leq_window_s);
  w.Num("evaluation.start_h", e.start_h);
  w.Num("evaluation.duration_h", e.duration_h);
  w.Num("evaluation.discard_h", e.discard_h);
  w.Num("evaluation.step_length_s", e.step_length_s);
  // The paper's receiver alone and the default indicators write nothing here, so
  // configurations written before the receivers and indicators keep their hash.
  for (std::size_t i = 0; i < e.receivers.size(); ++i) {
    const auto& r = e.receivers[i];
    const std::string p = fmt::format("evaluation.receivers[{}].", i);
    w.Str(p + "name", r.name);
    if (r.along_m) w.Num(p + "along_m", *r.along_m);
    w.Num(p + "offset_m", r.offset_m);
    w.Str(p + "side", r.left ? "left" : "right");
    w.Num(p + "height_m", r.height_m);
  }
  const acoustics::IndicatorSpec kDefaultIndicators;
  const auto& ind = e.indicators;
  if (ind.day_start_h != kDefaultIndicators.day_start_h ||
      ind.evening_start_h != kDefaultIndicators.evening_start_h ||
      ind.night_start_h != kDefaultIndicators.night_start_h ||
      ind.event_threshold_dba != kDefaultIndicators.event_threshold_dba ||
      ind.event_separation_s != kDefaultIndicators.event_separation_s ||
      ind.ir_k_db != kDefaultIndicators.ir_k_db) {
    w.Int("evaluation.indicators.day_start_h", ind.day_start_h);
    w.Int("evaluation.indicators.evening_start_h", ind.evening_start_h);
    w.Int("evaluation.indicators.night_start_h", ind.night_start_h);
    w.Num("evaluation.indicators.event_threshold_dba", ind.event_threshold_dba);
    w.Num("evaluation.indicators.event_separation_s", ind.event_separation_s);
    w.Num("evaluation.indicators.ir_k_db", ind.ir_k_db);
  }
}

void WriteScenarios(Writer& w, const std::vector<ScenarioSpec>& scenarios) {
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const auto& sc = scenarios[i];
    const std::string p = fmt::format("scenarios[{}].", i);
    w.Str(p + "name", sc.name);
    // description is cosmetic: not part of the hash.
    w.Str(p + "kind", std::string(ScenarioKindName(sc.kind)));
    if (sc.kind == ScenarioKind::kStatic) {
      w.Num(p + "pass_kmh", sc.limits.pass_kmh);
      w.Num(p + "hgv_kmh", sc.limits.hgv_kmh);
    }
    if (sc.kind == ScenarioKind::kSchedule) {
      for (std::size_t j = 0; j < sc.schedule.entries.size(); ++j) {
        const auto& e = sc.schedule.entries[j];
        const std::string q = fmt::format("{}schedule[{}].", p, j);
        w.Num(q + "start_h", e.start_h);
        w.Num(q + "pass_kmh", e.pass_kmh);
        w.Num(q + "hgv_kmh", e.hgv_kmh);
      }
    }
    if (sc.kind == ScenarioKind::kTraffic) {
      const auto& t = sc.traffic;
      w.Num(p + "traffic.baseline.pass_kmh", t.baseline.pass_kmh);
      w.Num(p + "traffic.baseline.hgv_kmh", t.baseline.hgv_kmh);
      w.Int(p + "traffic.min_vehicles", t.min_vehicles);
      for (std::size_t j = 0; j < t.levels.size(); ++j) {
        const auto& l = t.levels[j];
        const std::string q = fmt::format("{}traffic.levels[{}].", p, j);
        w.Str(q + "name", l.name);
        w.Num(q + "pass_kmh", l.pass_kmh);
        w.Num(q + "hgv_kmh", l.hgv_kmh);
        w.Num(q + "on_flow_vph_lane", l.on_flow_vph_lane);
        w.Num(q + "off_flow_vph_lane", l.off_flow_vph_lane);
        w.Num(q + "on_density_veh_km_lane", l.on_density_veh_km_lane);
        w.Num(q + "off_density_veh_km_lane", l.off_density_veh_km_lane);
        w.Num(q + "on_speed_kmh", l.on_speed_kmh);
        w.Num(q + "off_speed_kmh", l.off_speed_kmh);
        w.Num(q + "min_on_s", l.min_on_s);
      }
    }
  }
}

void WriteExperiment(Writer& w, const ExperimentSpec& x) {
  for (std::size_t i = 0; i < x.seeds.size(); ++i) {
    w.Int(fmt::format("experiment.seeds[{}]", i), x.seeds[i]);
  }
  w.Str("experiment.calibration_scenario", x.calibration_scenario);
  w.Int("experiment.max_teleports", x.max_teleports);
}

}  // namespace

std::string CanonicalText(const Scenario& s) {
  Writer w;
  w.Int("canonical_version", kCanonicalVersion);
  WriteAcoustics(w, s.acoustics);
  WriteControl(w, s.control);
  WriteCorridor(w, s.corridor);
  WriteNetwork(w, s.network);
  WriteDemand(w, s.demand);
  WriteFleet(w, s.fleet);
  WriteEvaluation(w, s.evaluation);
  WriteScenarios(w, s.scenarios);
  WriteExperiment(w, s.experiment);
  return w.Take();
}

}  // namespace noisevsl::config
