// Run-folder files (docs/outputs.md): receiver_10s.csv, control_60s.csv, stability_e1.csv,
// limits.csv and run.json, built in memory from a RunResult with the writers of the
// results layer (results/run_tables.h, results/run_summary.h) and written atomically,
// run.json last.
#include <fmt/core.h>

#include <cmath>
#include <string>

#include "noisevsl/results/run_summary.h"
#include "noisevsl/results/run_tables.h"
#include "noisevsl/run/operator_metrics.h"
#include "noisevsl/run/run_loop.h"

namespace noisevsl::run {

namespace {

std::string_view GroupName(traffic::LimitGroup g) {
  return g == traffic::LimitGroup::kHgv ? "hgv" : "car";
}

double StageOrNaN(int stage) { return stage >= 0 ? stage : results::kNaN; }

results::ClassStability StabilitySummary(const char* name, const traffic::ClassStability& s) {
  const bool any = s.vehicles > 0;
  return {name, any ? s.speed_sd_mps : results::kNaN, any ? s.max_decel_mps2 : results::kNaN,
          any ? s.reversals : results::kNaN, s.vehicles};
}

// E2 speeds by class ("24h" first, then each period) as run.json holds them.
std::vector<results::ClassSpeed> SpeedsOf(const RunResult& r,
                                          const std::vector<std::array<MeanAcc, 3>>& speed_kmh) {
  const std::size_t P = r.period_names.size();
  const char* kClass[3] = {"car", "hgv", "all"};
  std::vector<results::ClassSpeed> out;
  for (std::size_t g = 0; g < 3; ++g) {
    results::ClassSpeed c;
    c.name = kClass[g];
    c.period_kmh.emplace_back("24h", speed_kmh[P][g].Mean());
    for (std::size_t p = 0; p < P; ++p)
      c.period_kmh.emplace_back(r.period_names[p], speed_kmh[p][g].Mean());
    c.samples = speed_kmh[P][g].n;
    out.push_back(std::move(c));
  }
  return out;
}

// A gantry's stage shares and transitions per period.
std::vector<results::PeriodStages> StagesOf(const RunResult& r, const GantryTrack& track) {
  std::vector<results::PeriodStages> out;
  for (std::size_t p = 0; p < r.period_names.size(); ++p) {
    std::int64_t total = 0;
    for (std::int64_t c : track.stage_intervals[p]) total += c;
    results::PeriodStages st;
    st.period = r.period_names[p];
    for (std::int64_t c : track.stage_intervals[p]) {
      st.share.push_back(total > 0 ? static_cast<double>(c) / static_cast<double>(total) : 0.0);
    }
    st.transitions = track.transitions[p];
    st.intervals = total;
    out.push_back(std::move(st));
  }
  return out;
}

// Every gantry's zone (a road's run.json "gantries").
std::vector<results::GantrySummary> GantriesOf(const RunResult& r) {
  std::vector<results::GantrySummary> out;
  for (const GantryTrack& t : r.gantries) {
    results::GantrySummary g;
    g.name = t.name;
    g.speed_kmh = SpeedsOf(r, t.zone.speed_kmh);
    g.stages = StagesOf(r, t);
    g.stability = {StabilitySummary("car", t.zone.stability_car),
                   StabilitySummary("hgv", t.zone.stability_hgv)};
    ZoneOperatorMetrics(r, t.zone.mobility, t.zone.air, &g.mobility, &g.air);
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace

std::string ReceiverCsv(const RunResult& r) { return ReceiverSeriesCsv(r, 0); }

std::string ControlCsv(const RunResult& r) {
  results::ControlSeries s;
  s.num_stages = r.num_stages;
  s.indicator_stage_dba.resize(static_cast<std::size_t>(r.num_stages));
  for (const ControlRow& row : r.gantries.front().control) {
    s.time_s.push_back(row.time_s);
    s.clock_s.push_back(row.clock_s);
    s.period.push_back(r.period_names[static_cast<std::size_t>(row.period)]);
    for (int f = 0; f < results::kFlowColumns; ++f) {
      s.flow_vph[f].push_back(row.flow_vph[static_cast<std::size_t>(f)]);
    }
    s.indicator_obs_dba.push_back(row.indicator_obs_dba);
    for (int k = 0; k < r.num_stages; ++k) {
      s.indicator_stage_dba[static_cast<std::size_t>(k)].push_back(
          row.indicator_dba[static_cast<std::size_t>(k)]);
    }
    s.target_dba.push_back(row.target_dba);
    s.desired_stage.push_back(StageOrNaN(row.desired_stage));
    s.active_stage.push_back(StageOrNaN(row.active_stage));
    s.persistence_count.push_back(row.persistence_count);
    s.reason.emplace_back(row.reason);
    s.pass_kmh.push_back(row.pass_kmh);
    s.hgv_kmh.push_back(row.hgv_kmh);
    for (std::size_t g = 0; g < 3; ++g) s.speed_e2_kmh[g].push_back(row.speed_e2_kmh[g]);
  }
  return results::ControlCsv(s);
}

std::string StabilityCsv(const RunResult& r) {
  results::StabilitySeries s;
  for (std::size_t i = 0; i < r.stability.size(); ++i) {
    const traffic::VehicleStability& v = r.stability[i];
    s.vehicle.push_back(r.stability_names[i]);
    s.category.emplace_back(acoustics::CategoryName(v.category));
    s.group.emplace_back(GroupName(v.group));
    s.entry_time_s.push_back(v.entry_time_s);
    s.speed_sd_mps.push_back(v.speed_sd_mps);
    s.max_decel_mps2.push_back(v.max_decel_mps2);
    s.reversals.push_back(static_cast<double>(v.reversals));
  }
  return results::StabilityCsv(s);
}

std::string LimitsCsv(const RunResult& r) {
  results::LimitsSeries s;
  for (const GantryTrack& t : r.gantries) {
    for (const LimitChange& c : t.limit_changes) {
      if (r.per_gantry) s.gantry.push_back(t.name);
      s.time_s.push_back(c.time_s);
      s.clock_s.push_back(c.clock_s);
      s.stage.push_back(StageOrNaN(c.stage));
      s.pass_kmh.push_back(c.pass_kmh);
      s.hgv_kmh.push_back(c.hgv_kmh);
    }
    if (!r.per_gantry) break;  // the corridor: its one gantry, no column
  }
  return results::LimitsCsv(s);
}

std::string RunJson(const RunResult& r, const RunMeta& meta) {
  const std::size_t P = r.period_names.size();
  results::RunSummary s;
  s.ok = true;
  s.scenario = r.scenario_name;
  s.seed = meta.seed;
  s.config_hash = meta.config_hash;
  s.sumo_version = meta.sumo_version;
  s.noisevsl_version = meta.noisevsl_version;
  s.wall_time_s = meta.wall_time_s;
  s.sim_time_s = r.sim_time_s;
  s.leq_dba.emplace_back("24h", r.receivers.front().leq[P].LeqDb());
  for (std::size_t p = 0; p < P; ++p)
    s.leq_dba.emplace_back(r.period_names[p], r.receivers.front().leq[p].LeqDb());
  if (r.receiver_model != acoustics::ReceiverModel::kPaper) {
    s.receiver_model = acoustics::ReceiverModelName(r.receiver_model);
    s.leq_paper_dba.emplace();
    s.leq_paper_dba->emplace_back("24h", r.receivers.front().leq_paper[P].LeqDb());
    for (std::size_t p = 0; p < P; ++p)
      s.leq_paper_dba->emplace_back(r.period_names[p], r.receivers.front().leq_paper[p].LeqDb());
  }
  s.speed_kmh = SpeedsOf(r, r.speed_kmh);
  s.stages = StagesOf(r, r.gantries.front());
  s.stability = {StabilitySummary("car", r.stability_car),
                 StabilitySummary("hgv", r.stability_hgv)};
  if (r.period_means_dba) {
    s.period_means_dba.emplace();
    for (std::size_t p = 0; p < P; ++p)
      s.period_means_dba->emplace_back(r.period_names[p], (*r.period_means_dba)[p]);
  }
  s.anomalies = {{"teleports", r.counters.teleports},
                 {"collisions", r.counters.collisions},
                 {"emergency_brakes", r.counters.emergency_brakes},
                 {"clamped_speeds", r.clamped_speeds},
                 {"unmapped_classes", r.counters.unmapped_classes},
                 {"demand_gaps", meta.demand_gaps}};
  for (const auto& [k, v] : meta.extra_anomalies) s.anomalies.emplace_back(k, v);
  s.receivers = ReceiverSummaries(r);
  s.indicator_settings = IndicatorSettings(r);
  s.vehicles_inserted = r.counters.inserted;
  s.vehicles_arrived = r.counters.arrived;
  AddOperatorMetrics(r, &s);  // issue #15: "mobility", "air"
  if (r.per_gantry) s.gantries = GantriesOf(r);
  s.counts = r.counts;
  s.road = RoadMetrics(r);
  return results::RunSummaryJson(s);
}

std::string FailedRunJson(const std::string& scenario, std::uint32_t seed,
                          const std::string& config_hash, const Status& error) {
  return results::FailedRunJson(scenario, seed, config_hash, error);
}

// spacetime_60s.csv (results::SpaceTimeCsv): a road's mainline edges over time.
std::string SpaceTimeCsv(const RunResult& r) {
  results::SpaceTimeSeries s;
  for (const SpaceTimeRow& row : r.spacetime) {
    s.time_s.push_back(row.time_s);
    s.clock_s.push_back(row.clock_s);
    s.start_m.push_back(row.start_m);
    s.end_m.push_back(row.end_m);
    s.vehicles.push_back(row.vehicles);
    s.speed_kmh.push_back(row.speed_kmh);
  }
  return results::SpaceTimeCsv(s);
}

Status WriteRunOutputs(const RunResult& record, const RunMeta& meta, const std::string& dir,
                       Env* env) {
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  std::vector<std::pair<std::string, std::string>> files = {
      {"receiver_10s.csv", ReceiverCsv(record)},
      {"control_60s.csv", ControlCsv(record)},
      {"stability_e1.csv", StabilityCsv(record)},
      {"limits.csv", LimitsCsv(record)}};
  for (std::size_t i = 1; i < record.receiver_specs.size(); ++i)  // after the first receiver
    files.emplace_back(ReceiverSeriesName(record, i), ReceiverSeriesCsv(record, i));
  if (record.per_gantry) files.emplace_back("spacetime_60s.csv", SpaceTimeCsv(record));
  for (const auto& [name, text] : files)
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(fmt::format("{}/{}", dir, name), text));
  // run.json last, sealed with the files' sizes and digests (results/run_summary.h).
  auto sealed = results::SealRunJson(RunJson(record, meta), files);
  if (!sealed.ok()) return sealed.status();
  return env->WriteFileAtomic(dir + "/run.json", *sealed);
}

}  // namespace noisevsl::run
