// Run-folder files (docs/outputs.md): receiver_10s.csv, control_60s.csv, stability_e1.csv,
// limits.csv and run.json, built in memory and written atomically, run.json last.
#include <fmt/core.h>

#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "noisevsl/experiment/run_loop.h"
#include "noisevsl/report/results.h"

namespace noisevsl::experiment {

namespace {

using Json = nlohmann::ordered_json;

// Fixed decimals; -inf / NaN as an empty field.
void AppendLevel(std::string* out, double v, int decimals = 4) {
  if (std::isfinite(v)) fmt::format_to(std::back_inserter(*out), "{:.{}f}", v, decimals);
}

Json NumberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string_view GroupName(traffic::LimitGroup g) {
  return g == traffic::LimitGroup::kHgv ? "hgv" : "car";
}

Json StabilityJson(const ClassStability& s) {
  Json j;
  j["speed_sd_mps"] = s.vehicles > 0 ? Json(s.speed_sd_mps) : Json(nullptr);
  j["max_decel_mps2"] = s.vehicles > 0 ? Json(s.max_decel_mps2) : Json(nullptr);
  j["reversals"] = s.vehicles > 0 ? Json(s.reversals) : Json(nullptr);
  j["vehicles"] = s.vehicles;
  return j;
}

}  // namespace

std::string ReceiverCsv(const RunResult& r) {
  std::string out = "time_s,clock_s,lp_dba,leq60_dba,vehicles_e2\n";
  out.reserve(out.size() + r.receiver.size() * 48);
  auto it = std::back_inserter(out);
  for (const ReceiverRow& row : r.receiver) {
    fmt::format_to(it, "{:.1f},{:.1f},", row.time_s, row.clock_s);
    AppendLevel(&out, row.lp_dba);
    out += ',';
    AppendLevel(&out, row.leq_dba);
    fmt::format_to(it, ",{}\n", row.vehicles);
  }
  return out;
}

std::string ControlCsv(const RunResult& r) {
  std::string out =
      "time_s,clock_s,period,flow_1_vph,flow_2_vph,flow_3_vph,flow_4a_vph,flow_4b_vph,indicator_"
      "obs_dba";
  for (int k = 0; k < r.num_stages; ++k)
    fmt::format_to(std::back_inserter(out), ",indicator_stage{}_dba", k);
  out +=
      ",target_dba,desired_stage,active_stage,persistence_count,reason,pass_kmh,hgv_kmh,"
      "speed_car_e2_kmh,speed_hgv_e2_kmh,speed_all_e2_kmh\n";
  auto it = std::back_inserter(out);
  auto stage = [&](int s) {
    if (s >= 0) fmt::format_to(it, "{}", s);
  };
  for (const ControlRow& row : r.control) {
    fmt::format_to(it, "{:.1f},{:.1f},{}", row.time_s, row.clock_s,
                   r.period_names[static_cast<std::size_t>(row.period)]);
    for (double f : row.flow_vph) fmt::format_to(it, ",{:.3f}", f);
    out += ',';
    AppendLevel(&out, row.indicator_obs_dba);
    for (int k = 0; k < r.num_stages; ++k) {
      out += ',';
      AppendLevel(&out, row.indicator_dba[static_cast<std::size_t>(k)]);
    }
    out += ',';
    AppendLevel(&out, row.target_dba);
    out += ',';
    stage(row.desired_stage);
    out += ',';
    stage(row.active_stage);
    fmt::format_to(it, ",{},{},{:.1f},{:.1f}", row.persistence_count, row.reason, row.pass_kmh,
                   row.hgv_kmh);
    for (double v : row.speed_e2_kmh) {
      out += ',';
      AppendLevel(&out, v, 3);
    }
    out += '\n';
  }
  return out;
}

std::string StabilityCsv(const RunResult& r) {
  std::string out = "vehicle,category,group,entry_time_s,speed_sd_mps,max_decel_mps2,reversals\n";
  out.reserve(out.size() + r.stability.size() * 56);
  auto it = std::back_inserter(out);
  for (std::size_t i = 0; i < r.stability.size(); ++i) {
    const VehicleStability& v = r.stability[i];
    fmt::format_to(it, "{},{},{},{:.1f},{:.4f},{:.4f},{}\n", r.stability_names[i],
                   acoustics::CategoryName(v.category), GroupName(v.group), v.entry_time_s,
                   v.speed_sd_mps, v.max_decel_mps2, v.reversals);
  }
  return out;
}

std::string LimitsCsv(const RunResult& r) {
  std::string out = "time_s,clock_s,stage,pass_kmh,hgv_kmh\n";
  auto it = std::back_inserter(out);
  for (const LimitChange& c : r.limit_changes) {
    fmt::format_to(it, "{:.1f},{:.1f},", c.time_s, c.clock_s);
    if (c.stage >= 0) fmt::format_to(it, "{}", c.stage);
    fmt::format_to(it, ",{:.1f},{:.1f}\n", c.pass_kmh, c.hgv_kmh);
  }
  return out;
}

std::string RunJson(const RunResult& r, const RunMeta& meta) {
  const std::size_t P = r.period_names.size();
  Json j;
  j["ok"] = true;
  j["scenario"] = r.scenario_name;
  j["seed"] = meta.seed;
  j["config_hash"] = meta.config_hash;
  j["sumo_version"] = meta.sumo_version;
  j["noisevsl_version"] = meta.noisevsl_version;
  j["wall_time_s"] = meta.wall_time_s;
  j["sim_time_s"] = r.sim_time_s;
  Json leq;
  leq["24h"] = NumberOrNull(r.leq[P].LeqDb());
  for (std::size_t p = 0; p < P; ++p) leq[r.period_names[p]] = NumberOrNull(r.leq[p].LeqDb());
  j["leq_dba"] = leq;
  Json speed;
  const char* kClass[3] = {"car", "hgv", "all"};
  for (int g = 0; g < 3; ++g) {
    Json c;
    c["24h"] = NumberOrNull(r.speed_kmh[P][static_cast<std::size_t>(g)].Mean());
    for (std::size_t p = 0; p < P; ++p)
      c[r.period_names[p]] = NumberOrNull(r.speed_kmh[p][static_cast<std::size_t>(g)].Mean());
    c["samples"] = r.speed_kmh[P][static_cast<std::size_t>(g)].n;
    speed[kClass[g]] = c;
  }
  j["speed_kmh"] = speed;
  Json stages;
  for (std::size_t p = 0; p < P; ++p) {
    std::int64_t total = 0;
    for (std::int64_t c : r.stage_intervals[p]) total += c;
    Json share = Json::array();
    for (std::int64_t c : r.stage_intervals[p]) {
      share.push_back(total > 0 ? static_cast<double>(c) / static_cast<double>(total) : 0.0);
    }
    stages[r.period_names[p]] = {
        {"share", share}, {"transitions", r.transitions[p]}, {"intervals", total}};
  }
  j["stages"] = stages;
  j["stability"] = {{"car", StabilityJson(r.stability_car)},
                    {"hgv", StabilityJson(r.stability_hgv)}};
  if (r.period_means_dba) {
    Json m;
    for (std::size_t p = 0; p < P; ++p) m[r.period_names[p]] = (*r.period_means_dba)[p];
    j["period_means_dba"] = m;
  } else {
    j["period_means_dba"] = nullptr;
  }
  Json an;
  an["teleports"] = r.counters.teleports;
  an["collisions"] = r.counters.collisions;
  an["emergency_brakes"] = r.counters.emergency_brakes;
  an["clamped_speeds"] = r.clamped_speeds;
  an["unmapped_classes"] = r.counters.unmapped_classes;
  an["demand_gaps"] = meta.demand_gaps;
  for (const auto& [k, v] : meta.extra_anomalies) an[k] = v;
  j["anomalies"] = an;
  j["vehicles"] = {{"inserted", r.counters.inserted}, {"arrived", r.counters.arrived}};
  return j.dump(2) + "\n";
}

std::string FailedRunJson(const std::string& scenario, std::uint32_t seed,
                          const std::string& config_hash, const Status& error) {
  Json j;
  j["ok"] = false;
  j["scenario"] = scenario;
  j["seed"] = seed;
  j["config_hash"] = config_hash;
  j["error"] = error.ToString();
  j["exit_code"] = error.ExitCode();
  return j.dump(2) + "\n";
}

Status WriteRunOutputs(const RunResult& record, const RunMeta& meta, const std::string& dir,
                       Env* env) {
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  const std::vector<std::pair<std::string, std::string>> files = {
      {"receiver_10s.csv", ReceiverCsv(record)},
      {"control_60s.csv", ControlCsv(record)},
      {"stability_e1.csv", StabilityCsv(record)},
      {"limits.csv", LimitsCsv(record)}};
  for (const auto& [name, text] : files)
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/" + name, text));
  // run.json last, sealed with the files' sizes and digests (report/results.h).
  auto sealed = report::SealRunJson(RunJson(record, meta), files);
  if (!sealed.ok()) return sealed.status();
  return env->WriteFileAtomic(dir + "/run.json", *sealed);
}

}  // namespace noisevsl::experiment
