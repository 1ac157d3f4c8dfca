#include "noisevsl/results/calibration.h"

#include <fmt/core.h>

#include <cmath>
#include <utility>

#include "results/json_read.h"

namespace noisevsl::results {

using json_read::Json;

std::string CalibrationJson(const Calibration& cal) {
  const bool baseline = cal.method == "baseline";
  Json j = Json::object();
  j["method"] = cal.method;
  j["description"] =
      baseline
          ? "L̄_p = mean over the source runs of each run's arithmetic mean of indicator_obs_dba "
            "(control_60s.csv) over the period's samples (paper §III-C)"
          : "L̄_p = control.target.periods[].mean_level_dba of the configuration";
  j["config_hash"] = cal.config_hash;
  j["delta_l_db"] = cal.delta_l_db;
  Json periods = Json::array();
  for (const CalibrationPeriod& p : cal.periods) {
    Json e = Json::object();
    e["name"] = p.name;
    e["mean_level_dba"] = p.mean_level_dba;
    e["target_dba"] = p.target_dba;
    e["paper_mean_level_dba"] =
        std::isnan(p.paper_mean_level_dba) ? Json(nullptr) : Json(p.paper_mean_level_dba);
    if (baseline) {
      e["source"] = p.source;
      e["sd_over_runs_dba"] = p.sd_over_runs_dba;
      e["per_run_dba"] = p.per_run_dba;
    }
    periods.push_back(std::move(e));
  }
  j["periods"] = std::move(periods);
  j["source_runs"] = cal.source_runs;
  return j.dump(2) + "\n";
}

Result<Calibration> ParseCalibration(std::string_view text, const std::string& name) {
  auto parsed = json_read::Parse(text, name);
  if (!parsed.ok()) return parsed.status();
  const Json& root = *parsed;
  if (!root.is_object()) {
    return Status::InvalidInput(name + ": expected a JSON object at the top level");
  }
  Calibration out;
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "method", name, &out.method));
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "config_hash", name, &out.config_hash));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(root, "delta_l_db", name, &out.delta_l_db));
  auto periods = root.find("periods");
  if (periods == root.end() || !periods->is_array()) {
    return Status::InvalidInput(
        name + ": periods: expected an array of {\"name\", \"mean_level_dba\", \"target_dba\"}");
  }
  for (std::size_t i = 0; i < periods->size(); ++i) {
    const Json& pj = (*periods)[i];
    const std::string pp = fmt::format("{}: periods[{}]", name, i);
    if (!pj.is_object()) return Status::InvalidInput(pp + ": expected an object");
    CalibrationPeriod p;
    NOISEVSL_RETURN_IF_ERROR(json_read::String(pj, "name", pp, &p.name));
    if (p.name.empty()) return Status::InvalidInput(pp + ".name: expected a period name");
    NOISEVSL_RETURN_IF_ERROR(json_read::Number(pj, "mean_level_dba", pp, &p.mean_level_dba, true));
    NOISEVSL_RETURN_IF_ERROR(json_read::Number(pj, "target_dba", pp, &p.target_dba));
    NOISEVSL_RETURN_IF_ERROR(
        json_read::Number(pj, "paper_mean_level_dba", pp, &p.paper_mean_level_dba));
    NOISEVSL_RETURN_IF_ERROR(json_read::String(pj, "source", pp, &p.source));
    NOISEVSL_RETURN_IF_ERROR(json_read::Number(pj, "sd_over_runs_dba", pp, &p.sd_over_runs_dba));
    if (auto it = pj.find("per_run_dba"); it != pj.end() && it->is_array()) {
      for (const Json& v : *it) {
        if (!v.is_number()) {
          return Status::InvalidInput(pp + ".per_run_dba: expected numbers, got " +
                                      json_read::Quote(v));
        }
        p.per_run_dba.push_back(v.get<double>());
      }
    }
    out.periods.push_back(std::move(p));
  }
  if (auto it = root.find("source_runs"); it != root.end() && it->is_array()) {
    for (const Json& s : *it) {
      if (s.is_string()) out.source_runs.push_back(s.get<std::string>());
    }
  }
  out.present = true;
  return out;
}

}  // namespace noisevsl::results
