#include "noisevsl/experiment/summary.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string_view>

#include "noisevsl/common/env.h"
#include "noisevsl/control/target.h"
#include "noisevsl/report/results.h"

namespace noisevsl::experiment {
namespace {

using Json = nlohmann::ordered_json;

Result<Json> ReadJson(const std::string& path) {
  Result<std::string> text = Env::Default()->ReadFile(path);
  if (!text.ok()) return text.status();
  try {
    return Json::parse(*text);
  } catch (const std::exception& e) {
    return Status::InvalidInput(path + ": not valid JSON: " + e.what());
  }
}

// {"mean": x, "sd": s} over the numbers among `values` (nulls and missing skipped); mean
// null without values, sd null with fewer than two (sample sd, n − 1).
Json Stats(const std::vector<double>& xs) {
  Json out = Json::object();
  if (xs.empty()) {
    out["mean"] = nullptr;
    out["sd"] = nullptr;
    return out;
  }
  double sum = 0;
  for (double x : xs) sum += x;
  const double mean = sum / static_cast<double>(xs.size());
  out["mean"] = mean;
  if (xs.size() < 2) {
    out["sd"] = nullptr;
  } else {
    double ss = 0;
    for (double x : xs) ss += (x - mean) * (x - mean);
    out["sd"] = std::sqrt(ss / static_cast<double>(xs.size() - 1));
  }
  return out;
}

// Aggregates the same sub-tree of several run.json files: numbers → Stats, objects →
// per key (union of keys, first-seen order), arrays → per element.
Json Aggregate(const std::vector<const Json*>& nodes) {
  bool any_object = false, any_array = false;
  for (const Json* n : nodes) {
    any_object |= n->is_object();
    any_array |= n->is_array();
  }
  if (any_object) {
    std::vector<std::string> keys;
    for (const Json* n : nodes) {
      if (!n->is_object()) continue;
      for (const auto& [k, v] : n->items()) {
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
      }
    }
    Json out = Json::object();
    for (const std::string& k : keys) {
      std::vector<const Json*> sub;
      for (const Json* n : nodes) {
        if (n->is_object() && n->contains(k)) sub.push_back(&(*n)[k]);
      }
      out[k] = Aggregate(sub);
    }
    return out;
  }
  if (any_array) {
    size_t size = 0;
    for (const Json* n : nodes) {
      if (n->is_array()) size = std::max(size, n->size());
    }
    Json out = Json::array();
    for (size_t i = 0; i < size; ++i) {
      std::vector<const Json*> sub;
      for (const Json* n : nodes) {
        if (n->is_array() && i < n->size()) sub.push_back(&(*n)[i]);
      }
      out.push_back(Aggregate(sub));
    }
    return out;
  }
  std::vector<double> xs;
  for (const Json* n : nodes) {
    if (n->is_number()) xs.push_back(n->get<double>());
  }
  return Stats(xs);
}

std::string Fixed3(const Json& run, std::initializer_list<const char*> path) {
  const Json* n = &run;
  for (const char* key : path) {
    if (!n->is_object() || !n->contains(key)) return "";
    n = &(*n)[key];
  }
  if (!n->is_number()) return "";
  return fmt::format("{:.3f}", n->get<double>());
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

bool ParseDouble(std::string_view s, double* out) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.remove_suffix(1);
  if (s.empty()) {
    *out = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == "-inf") {
    *out = -std::numeric_limits<double>::infinity();
    return true;
  }
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::vector<std::string_view> SplitCsv(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

// Index of the period containing clock_s (mod 24 h): the last period whose start is <=
// the hour, cyclically (the same rule as control::TargetProfile::PeriodIndex).
size_t PeriodOfClock(const control::TargetSpec& spec, double clock_s) {
  double h = std::fmod(clock_s / 3600.0, 24.0);
  if (h < 0) h += 24.0;
  size_t best = spec.periods.size() - 1;  // before the first start: the last period
  for (size_t p = 0; p < spec.periods.size(); ++p) {
    if (spec.periods[p].start_h <= h) best = p;
  }
  return best;
}

}  // namespace

bool IsCompleteRun(const std::string& run_dir, const std::string& config_hash,
                   const std::string& scenario, std::uint32_t seed) {
  return IncompleteRunReason(run_dir, config_hash, scenario, seed).empty();
}

std::string RunConfigHash(const std::string& run_dir) {
  Result<Json> run = ReadJson(run_dir + "/run.json");
  if (!run.ok() || !run->is_object()) return {};
  auto it = run->find("config_hash");
  return it != run->end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string IncompleteRunReason(const std::string& run_dir, const std::string& config_hash,
                                const std::string& scenario, std::uint32_t seed) {
  Env* env = Env::Default();
  Result<std::string> text = env->ReadFile(run_dir + "/run.json");
  if (!text.ok()) return text.status().message();
  Json j;
  try {
    j = Json::parse(*text);
  } catch (const std::exception&) {
    return run_dir + "/run.json: not valid JSON";
  }
  if (!j.is_object()) return run_dir + "/run.json: not a JSON object";
  auto str_is = [&](const char* key, const std::string& want) {
    return j.contains(key) && j[key].is_string() && j[key].get<std::string>() == want;
  };
  if (!(j.contains("ok") && j["ok"].is_boolean() && j["ok"].get<bool>()))
    return run_dir + "/run.json: not ok";
  if (!str_is("config_hash", config_hash)) return run_dir + "/run.json: of another configuration";
  if (!str_is("scenario", scenario) || !j.contains("seed") || !j["seed"].is_number_unsigned() ||
      j["seed"].get<std::uint64_t>() != seed) {
    return run_dir + "/run.json: of another scenario or seed";
  }
  return report::RunSealProblem(run_dir, *text, env);
}

Status ReadIndicatorSeries(const std::string& run_dir, std::vector<double>* clock_s,
                           std::vector<double>* indicator_dba) {
  const std::string path = run_dir + "/control_60s.csv";
  Result<std::string> text = Env::Default()->ReadFile(path);
  if (!text.ok()) return text.status();
  std::string_view rest = *text;
  int line_no = 0;
  int clock_col = -1, ind_col = -1;
  clock_s->clear();
  indicator_dba->clear();
  while (!rest.empty()) {
    const size_t nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = SplitCsv(line);
    if (line_no == 1) {
      for (size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "clock_s") clock_col = static_cast<int>(i);
        if (fields[i] == "indicator_obs_dba") ind_col = static_cast<int>(i);
      }
      if (clock_col < 0 || ind_col < 0) {
        return Status::InvalidInput(path + ":1: expected columns clock_s and indicator_obs_dba");
      }
      continue;
    }
    const int need = std::max(clock_col, ind_col);
    if (static_cast<int>(fields.size()) <= need) {
      return Status::InvalidInput(fmt::format("{}:{}: expected at least {} fields, got {}", path,
                                              line_no, need + 1, fields.size()));
    }
    double c = 0, v = 0;
    if (!ParseDouble(fields[static_cast<size_t>(clock_col)], &c) || !std::isfinite(c)) {
      return Status::InvalidInput(
          fmt::format("{}:{}: column clock_s: expected a number, got \"{}\"", path, line_no,
                      fields[static_cast<size_t>(clock_col)]));
    }
    if (!ParseDouble(fields[static_cast<size_t>(ind_col)], &v)) {
      return Status::InvalidInput(
          fmt::format("{}:{}: column indicator_obs_dba: expected a number or empty, got \"{}\"",
                      path, line_no, fields[static_cast<size_t>(ind_col)]));
    }
    clock_s->push_back(c);
    indicator_dba->push_back(v);
  }
  if (clock_col < 0) return Status::InvalidInput(path + ": empty file, expected a header line");
  return Status::Ok();
}

Result<Calibration> CalibrateFromRuns(const control::TargetSpec& spec, const std::string& dir,
                                      const std::vector<std::string>& source_runs) {
  if (source_runs.empty()) return Status::InvalidInput("calibration: no source runs");
  Calibration cal;
  cal.method = "baseline";
  cal.delta_l_db = spec.delta_l_db;
  cal.source_runs = source_runs;
  const size_t np = spec.periods.size();
  for (const control::PeriodSpec& p : spec.periods) cal.period_names.push_back(p.name);
  cal.per_run_dba.assign(np, {});
  cal.period_source.assign(np, "baseline");
  std::vector<double> clock, ind;
  for (const std::string& run : source_runs) {
    NOISEVSL_RETURN_IF_ERROR(ReadIndicatorSeries(dir + "/" + run, &clock, &ind));
    // Periods the series never reaches keep their configured mean: one placeholder sample
    // at the period start makes CalibratePeriodMeans accept the series, and that period's
    // result is replaced by the configured value below.
    std::vector<bool> seen(np, false);
    for (size_t i = 0; i < clock.size(); ++i) {
      if (std::isfinite(ind[i])) seen[PeriodOfClock(spec, clock[i])] = true;
    }
    for (size_t p = 0; p < np; ++p) {
      if (seen[p]) continue;
      if (!spec.periods[p].mean_level_dba) {
        return Status::InvalidInput(fmt::format(
            "calibration: {}/control_60s.csv has no indicator sample in period \"{}\" and "
            "control.target.periods[{}].mean_level_dba is not set",
            run, spec.periods[p].name, p));
      }
      clock.push_back(spec.periods[p].start_h * 3600.0);
      ind.push_back(*spec.periods[p].mean_level_dba);
      cal.period_source[p] = "config";
    }
    Result<std::vector<double>> means = control::CalibratePeriodMeans(spec, clock, ind);
    if (!means.ok()) return means.status().WithContext(run + "/control_60s.csv");
    if (means->size() != np) return Status::Internal("CalibratePeriodMeans: wrong period count");
    for (size_t p = 0; p < np; ++p) {
      cal.per_run_dba[p].push_back(seen[p] ? (*means)[p] : *spec.periods[p].mean_level_dba);
    }
  }
  for (size_t p = 0; p < np; ++p) {
    const std::vector<double>& xs = cal.per_run_dba[p];
    double sum = 0;
    for (double x : xs) sum += x;
    const double mean = sum / static_cast<double>(xs.size());
    double ss = 0;
    for (double x : xs) ss += (x - mean) * (x - mean);
    cal.mean_level_dba.push_back(mean);
    cal.sd_over_runs_dba.push_back(
        xs.size() > 1 ? std::sqrt(ss / static_cast<double>(xs.size() - 1)) : 0.0);
  }
  return cal;
}

Result<Calibration> CalibrationFromConfig(const control::TargetSpec& spec) {
  Calibration cal;
  cal.method = "config";
  cal.delta_l_db = spec.delta_l_db;
  for (size_t p = 0; p < spec.periods.size(); ++p) {
    const control::PeriodSpec& period = spec.periods[p];
    if (!period.mean_level_dba) {
      return Status::InvalidInput(fmt::format(
          "control.target.periods[{}].mean_level_dba: required when control.target.calibrate = "
          "\"config\"",
          p));
    }
    cal.period_names.push_back(period.name);
    cal.mean_level_dba.push_back(*period.mean_level_dba);
  }
  return cal;
}

std::string CalibrationJson(const Calibration& cal, const std::string& config_hash) {
  Json j = Json::object();
  j["method"] = cal.method;
  j["description"] =
      cal.method == "baseline"
          ? "L̄_p = mean over the source runs of each run's arithmetic mean of indicator_obs_dba "
            "(control_60s.csv) over the period's samples (paper §III-C)"
          : "L̄_p = control.target.periods[].mean_level_dba of the configuration";
  j["config_hash"] = config_hash;
  j["delta_l_db"] = cal.delta_l_db;
  Json periods = Json::array();
  for (size_t p = 0; p < cal.period_names.size(); ++p) {
    Json e = Json::object();
    e["name"] = cal.period_names[p];
    e["mean_level_dba"] = cal.mean_level_dba[p];
    e["target_dba"] = cal.mean_level_dba[p] - cal.delta_l_db;
    const std::optional<double> paper = PaperMeanLevelDba(cal.period_names[p]);
    e["paper_mean_level_dba"] = paper ? Json(*paper) : Json(nullptr);
    if (cal.method == "baseline") {
      e["source"] = cal.period_source[p];
      e["sd_over_runs_dba"] = cal.sd_over_runs_dba[p];
      e["per_run_dba"] = cal.per_run_dba[p];
    }
    periods.push_back(std::move(e));
  }
  j["periods"] = std::move(periods);
  j["source_runs"] = cal.source_runs;
  return j.dump(2) + "\n";
}

Result<std::vector<double>> LoadCalibration(const std::string& dir, const control::TargetSpec& spec,
                                            const std::string& config_hash) {
  const std::string path = dir + "/calibration.json";
  Result<Json> j = ReadJson(path);
  if (!j.ok()) return j.status();
  try {
    if (j->at("config_hash").get<std::string>() != config_hash) {
      return Status::InvalidInput(path + ": config_hash " +
                                  j->at("config_hash").get<std::string>() +
                                  " is not this configuration's (" + config_hash + ")");
    }
    const Json& periods = j->at("periods");
    if (periods.size() != spec.periods.size()) {
      return Status::InvalidInput(fmt::format("{}: periods: expected {} entries, got {}", path,
                                              spec.periods.size(), periods.size()));
    }
    std::vector<double> means;
    for (size_t p = 0; p < spec.periods.size(); ++p) {
      const std::string name = periods[p].at("name").get<std::string>();
      if (name != spec.periods[p].name) {
        return Status::InvalidInput(fmt::format("{}: periods[{}].name: expected \"{}\", got \"{}\"",
                                                path, p, spec.periods[p].name, name));
      }
      means.push_back(periods[p].at("mean_level_dba").get<double>());
    }
    return means;
  } catch (const std::exception& e) {
    return Status::InvalidInput(path + ": " + e.what());
  }
}

Result<std::string> SummaryJson(const std::string& dir, const SummaryInput& input) {
  // run.json of every ok run, in input order.
  std::vector<Json> docs(input.runs.size());
  for (size_t i = 0; i < input.runs.size(); ++i) {
    if (!input.runs[i].ok) continue;
    Result<Json> j = ReadJson(dir + "/" + input.runs[i].dir + "/run.json");
    if (!j.ok()) return j.status();
    docs[i] = std::move(*j);
  }
  auto versions = [&](const char* key) {
    std::vector<std::string> seen;
    for (const Json& d : docs) {
      if (d.is_object() && d.contains(key) && d[key].is_string()) {
        const std::string v = d[key].get<std::string>();
        if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
      }
    }
    std::string out;
    for (const std::string& v : seen) out += (out.empty() ? "" : ", ") + v;
    return out;
  };

  Json s = Json::object();
  s["config_hash"] = input.config_hash;
  s["noisevsl_version"] = versions("noisevsl_version");
  s["sumo_version"] = versions("sumo_version");
  s["seeds"] = input.seeds;
  s["averaging"] =
      "mean and sample sd (n-1) over the successful seeds; levels averaged arithmetically in dB";
  Json scenarios = Json::object();
  Json anomalies = Json::object();
  std::vector<std::string> failed;
  for (const std::string& name : input.scenarios) {
    Json sc = Json::object();
    std::vector<const Json*> ok_docs;
    Json runs = Json::array();
    for (size_t i = 0; i < input.runs.size(); ++i) {
      const RunRecord& r = input.runs[i];
      if (r.scenario != name) continue;
      Json e = Json::object();
      e["seed"] = r.seed;
      e["ok"] = r.ok;
      e["dir"] = r.dir;
      if (r.ok) {
        ok_docs.push_back(&docs[i]);
      } else {
        e["error"] = r.error;
      }
      runs.push_back(std::move(e));
    }
    sc["seeds_ok"] = ok_docs.size();
    for (const char* key : {"leq_dba", "speed_kmh", "stability", "stages"}) {
      std::vector<const Json*> sub;
      for (const Json* d : ok_docs) {
        if (d->contains(key)) sub.push_back(&(*d)[key]);
      }
      // No successful run: an empty object (the scenario failed; docs/outputs.md).
      if (!sub.empty()) {
        sc[key] = Aggregate(sub);
      } else if (std::string_view(key) != "stages") {
        sc[key] = Json::object();
      }
    }
    sc["runs"] = std::move(runs);
    scenarios[name] = std::move(sc);
  }
  for (size_t i = 0; i < input.runs.size(); ++i) {
    const RunRecord& r = input.runs[i];
    if (!r.ok) {
      failed.push_back(r.dir.substr(r.dir.rfind('/') + 1));
      continue;
    }
    if (!docs[i].contains("anomalies") || !docs[i]["anomalies"].is_object()) continue;
    for (const auto& [k, v] : docs[i]["anomalies"].items()) {
      if (!v.is_number()) continue;
      if (!anomalies.contains(k)) anomalies[k] = 0;
      if (v.is_number_integer()) {
        anomalies[k] = anomalies[k].get<std::int64_t>() + v.get<std::int64_t>();
      } else {
        anomalies[k] = anomalies[k].get<double>() + v.get<double>();
      }
    }
  }
  s["scenarios"] = std::move(scenarios);
  if (input.calibration) {
    Json cal = Json::object();
    for (size_t p = 0; p < input.calibration->period_names.size(); ++p) {
      cal[input.calibration->period_names[p]] = input.calibration->mean_level_dba[p];
    }
    s["calibration"] = std::move(cal);
    s["calibration_method"] = input.calibration->method;
  } else {
    s["calibration"] = nullptr;
  }
  s["anomalies"] = std::move(anomalies);
  s["failed_runs"] = failed;
  return s.dump(2) + "\n";
}

Result<std::string> SummaryRunsCsv(const std::string& dir, const SummaryInput& input) {
  std::string out =
      "scenario,seed,ok,leq_24h_dba,leq_day_dba,leq_evening_dba,leq_night_dba,"
      "speed_car_24h_kmh,speed_hgv_24h_kmh,speed_all_24h_kmh,teleports,dir,error\n";
  for (const RunRecord& r : input.runs) {
    Json run = Json::object();
    if (r.ok) {
      Result<Json> j = ReadJson(dir + "/" + r.dir + "/run.json");
      if (!j.ok()) return j.status();
      run = std::move(*j);
    }
    std::string teleports;
    if (run.contains("anomalies") && run["anomalies"].contains("teleports")) {
      teleports = run["anomalies"]["teleports"].dump();
    }
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.scenario, r.seed, r.ok ? "true" : "false",
        Fixed3(run, {"leq_dba", "24h"}), Fixed3(run, {"leq_dba", "day"}),
        Fixed3(run, {"leq_dba", "evening"}), Fixed3(run, {"leq_dba", "night"}),
        Fixed3(run, {"speed_kmh", "car", "24h"}), Fixed3(run, {"speed_kmh", "hgv", "24h"}),
        Fixed3(run, {"speed_kmh", "all", "24h"}), teleports, r.dir, CsvField(r.error));
  }
  return out;
}

Status WriteSummary(const std::string& dir, const SummaryInput& input) {
  Result<std::string> json = SummaryJson(dir, input);
  if (!json.ok()) return json.status();
  Result<std::string> csv = SummaryRunsCsv(dir, input);
  if (!csv.ok()) return csv.status();
  NOISEVSL_RETURN_IF_ERROR(Env::Default()->WriteFileAtomic(dir + "/summary.json", *json));
  return Env::Default()->WriteFileAtomic(dir + "/summary_runs.csv", *csv);
}

}  // namespace noisevsl::experiment
