#include "noisevsl/report/results.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "report/csv.h"

namespace noisevsl::report {
namespace {

using Json = nlohmann::ordered_json;

std::string Quote(const Json& j) {
  return EscapeInput(j.dump(-1, ' ', false, Json::error_handler_t::replace), 40);
}

std::string K(std::string_view key) { return KeyInPath(key); }

// Reads obj[key] as a number; null or absent → NaN (absent is an error when required).
Status Number(const Json& obj, const char* key, const std::string& path, double* out,
              bool required = false) {
  *out = kNaN;
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required)
      return Status::InvalidInput(fmt::format("{}.{}: missing (expected a number)", path, key));
    return Status::Ok();
  }
  if (it->is_null()) return Status::Ok();
  if (!it->is_number()) {
    return Status::InvalidInput(
        fmt::format("{}.{}: expected a number, got {}", path, key, Quote(*it)));
  }
  *out = it->get<double>();
  return Status::Ok();
}

Status String(const Json& obj, const char* key, const std::string& path, std::string* out) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return Status::Ok();
  if (!it->is_string()) {
    return Status::InvalidInput(
        fmt::format("{}.{}: expected a string, got {}", path, key, Quote(*it)));
  }
  *out = it->get<std::string>();
  return Status::Ok();
}

// obj[key] must be an object if present; returns nullptr when absent or null.
Result<const Json*> Object(const Json& obj, const char* key, const std::string& path) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return static_cast<const Json*>(nullptr);
  if (!it->is_object()) {
    return Status::InvalidInput(
        fmt::format("{}.{}: expected an object, got {}", path, key, Quote(*it)));
  }
  return &*it;
}

Status ParseMeanSd(const Json& j, const std::string& path, MeanSd* out) {
  if (j.is_null()) return Status::Ok();
  if (!j.is_object()) {
    return Status::InvalidInput(
        fmt::format("{}: expected {{\"mean\": x, \"sd\": x}}, got {}", path, Quote(j)));
  }
  NOISEVSL_RETURN_IF_ERROR(Number(j, "mean", path, &out->mean, true));
  NOISEVSL_RETURN_IF_ERROR(Number(j, "sd", path, &out->sd));
  return Status::Ok();
}

// {"24h": {"mean","sd"}, "day": ...} → map.
Status ParsePeriodStats(const Json& j, const std::string& path, int n,
                        std::map<std::string, MeanSd>* out) {
  if (!j.is_object())
    return Status::InvalidInput(fmt::format("{}: expected an object, got {}", path, Quote(j)));
  for (const auto& [key, value] : j.items()) {
    if (value.is_number()) continue;  // extra scalars next to the statistics (e.g. "samples")
    MeanSd stat;
    NOISEVSL_RETURN_IF_ERROR(ParseMeanSd(value, path + "." + K(key), &stat));
    stat.n = n;
    (*out)[key] = stat;
  }
  return Status::Ok();
}

// {"car": {...}, "hgv": {...}} of ParsePeriodStats.
Status ParseNestedStats(const Json& j, const std::string& path, int n,
                        std::map<std::string, std::map<std::string, MeanSd>>* out) {
  if (!j.is_object())
    return Status::InvalidInput(fmt::format("{}: expected an object, got {}", path, Quote(j)));
  for (const auto& [key, value] : j.items()) {
    NOISEVSL_RETURN_IF_ERROR(ParsePeriodStats(value, path + "." + K(key), n, &(*out)[key]));
  }
  return Status::Ok();
}

Status ParseNumberMap(const Json& j, const std::string& path, std::map<std::string, double>* out) {
  if (!j.is_object())
    return Status::InvalidInput(fmt::format("{}: expected an object, got {}", path, Quote(j)));
  for (const auto& [key, value] : j.items()) {
    if (value.is_null()) {
      (*out)[key] = kNaN;
    } else if (value.is_number()) {
      (*out)[key] = value.get<double>();
    } else {
      return Status::InvalidInput(
          fmt::format("{}.{}: expected a number, got {}", path, key, Quote(value)));
    }
  }
  return Status::Ok();
}

Status ParseCounts(const Json& j, const std::string& path,
                   std::vector<std::pair<std::string, double>>* out) {
  if (!j.is_object())
    return Status::InvalidInput(fmt::format("{}: expected an object, got {}", path, Quote(j)));
  for (const auto& [key, value] : j.items()) {
    if (!value.is_number()) {
      return Status::InvalidInput(
          fmt::format("{}.{}: expected a count, got {}", path, K(key), Quote(value)));
    }
    out->emplace_back(key, value.get<double>());
  }
  return Status::Ok();
}

Status ParseShare(const Json& j, const std::string& path, bool stats, std::vector<MeanSd>* stat_out,
                  std::vector<double>* value_out) {
  if (!j.is_array())
    return Status::InvalidInput(fmt::format("{}: expected an array, got {}", path, Quote(j)));
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string p = fmt::format("{}[{}]", path, k);
    double share = kNaN;
    if (stats) {
      MeanSd s;
      NOISEVSL_RETURN_IF_ERROR(ParseMeanSd(j[k], p, &s));
      stat_out->push_back(s);
      share = s.mean;
    } else {
      if (!j[k].is_number())
        return Status::InvalidInput(fmt::format("{}: expected a number, got {}", p, Quote(j[k])));
      share = j[k].get<double>();
      value_out->push_back(share);
    }
    if (std::isfinite(share) && (share < -1e-9 || share > 1 + 1e-9)) {
      return Status::InvalidInput(
          fmt::format("{}: expected a share of control intervals in [0, 1], got {}", p, share));
    }
  }
  return Status::Ok();
}

Result<Json> ParseJsonText(std::string_view text, const std::string& name) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.what(): "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    std::string what = e.what();
    const auto pos = what.find("parse error");
    return Status::InvalidInput(fmt::format("{}: not valid JSON: {}", name,
                                            pos == std::string::npos ? what : what.substr(pos)));
  }
}

}  // namespace

MeanSd ComputeMeanSd(const std::vector<double>& values) {
  MeanSd out;
  double sum = 0;
  int n = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  out.n = n;
  if (n == 0) return out;
  out.mean = sum / n;
  if (n < 2) return out;
  double ss = 0;
  for (double v : values) {
    if (std::isfinite(v)) ss += (v - out.mean) * (v - out.mean);
  }
  out.sd = std::sqrt(ss / (n - 1));
  return out;
}

int ScenarioResults::OkRuns() const {
  int n = 0;
  for (const auto& r : runs) n += r.ok ? 1 : 0;
  return n;
}

const RunRecord* ScenarioResults::FindRun(std::uint32_t seed) const {
  for (const auto& r : runs) {
    if (r.seed == seed && r.ok && r.has_run_json) return &r;
  }
  return nullptr;
}

const ScenarioResults* ExperimentResults::Find(std::string_view scenario) const {
  for (const auto& s : scenarios) {
    if (s.name == scenario) return &s;
  }
  return nullptr;
}

Status ParseSummaryJson(std::string_view text, const std::string& name, ExperimentResults* out) {
  auto parsed = ParseJsonText(text, name);
  if (!parsed.ok()) return parsed.status();
  const Json& root = *parsed;
  if (!root.is_object())
    return Status::InvalidInput(name + ": expected a JSON object at the top level");
  NOISEVSL_RETURN_IF_ERROR(String(root, "config_hash", name, &out->config_hash));
  NOISEVSL_RETURN_IF_ERROR(String(root, "noisevsl_version", name, &out->noisevsl_version));
  NOISEVSL_RETURN_IF_ERROR(String(root, "sumo_version", name, &out->sumo_version));
  if (auto it = root.find("seeds"); it != root.end()) {
    if (!it->is_array())
      return Status::InvalidInput(name + ": seeds: expected an array of integers");
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_number_unsigned()) {
        return Status::InvalidInput(fmt::format(
            "{}: seeds[{}]: expected a non-negative integer, got {}", name, i, Quote((*it)[i])));
      }
      out->seeds.push_back((*it)[i].get<std::uint32_t>());
    }
  }
  auto scen = root.find("scenarios");
  if (scen == root.end() || !scen->is_object() || scen->empty()) {
    return Status::InvalidInput(name +
                                ": scenarios: expected a non-empty object {\"S1\": {...}, ...}");
  }
  for (const auto& [sname, sj] : scen->items()) {
    if (!IsSafeName(sname))
      return Status::InvalidInput(name + ": scenarios: " + SafeNameProblem(sname));
    const std::string path = name + ": scenarios." + sname;
    if (!sj.is_object())
      return Status::InvalidInput(path + ": expected an object, got " + Quote(sj));
    ScenarioResults s;
    s.name = sname;
    auto runs = sj.find("runs");
    if (runs == sj.end() || !runs->is_array()) {
      return Status::InvalidInput(path + ".runs: expected an array of {\"seed\", \"ok\", \"dir\"}");
    }
    for (std::size_t i = 0; i < runs->size(); ++i) {
      const Json& rj = (*runs)[i];
      const std::string rp = fmt::format("{}.runs[{}]", path, i);
      if (!rj.is_object()) return Status::InvalidInput(rp + ": expected an object");
      RunRecord r;
      r.scenario = sname;
      auto seed = rj.find("seed");
      if (seed == rj.end() || !seed->is_number_unsigned()) {
        return Status::InvalidInput(rp + ".seed: expected a non-negative integer");
      }
      r.seed = seed->get<std::uint32_t>();
      auto ok = rj.find("ok");
      if (ok == rj.end() || !ok->is_boolean())
        return Status::InvalidInput(rp + ".ok: expected true or false");
      r.ok = ok->get<bool>();
      NOISEVSL_RETURN_IF_ERROR(String(rj, "dir", rp, &r.dir));
      NOISEVSL_RETURN_IF_ERROR(String(rj, "error", rp, &r.error));
      // The run folder is always runs/<scenario>_seed<seed>: a "dir" naming anything else
      // (another folder, "../..") is refused, so the report reads only inside DIR.
      const std::string expected_dir = fmt::format("runs/{}_seed{}", sname, r.seed);
      if (!r.dir.empty() && r.dir != expected_dir) {
        return Status::InvalidInput(
            fmt::format("{}.dir: expected \"{}\", got {}", rp, expected_dir, QuoteInput(r.dir)));
      }
      r.dir = expected_dir;
      s.runs.push_back(std::move(r));
    }
    const int n = s.OkRuns();
    if (n == 0 &&
        !s.runs.empty()) {  // every run failed: the statistics are empty (or null, older files)
      s.failed = true;
      out->scenarios.push_back(std::move(s));
      continue;
    }
    auto leq = sj.find("leq_dba");
    if (leq == sj.end()) return Status::InvalidInput(path + ".leq_dba: missing");
    NOISEVSL_RETURN_IF_ERROR(ParsePeriodStats(*leq, path + ".leq_dba", n, &s.leq_dba));
    if (auto it = sj.find("speed_kmh"); it != sj.end()) {
      NOISEVSL_RETURN_IF_ERROR(ParseNestedStats(*it, path + ".speed_kmh", n, &s.speed_kmh));
    } else {
      out->warnings.push_back(path + ".speed_kmh: missing");
    }
    if (auto it = sj.find("stability"); it != sj.end()) {
      NOISEVSL_RETURN_IF_ERROR(ParseNestedStats(*it, path + ".stability", n, &s.stability));
    } else {
      out->warnings.push_back(path + ".stability: missing");
    }
    if (auto it = sj.find("stages"); it != sj.end() && !it->is_null()) {
      if (!it->is_object()) return Status::InvalidInput(path + ".stages: expected an object");
      s.has_stages = true;
      for (const auto& [period, pj] : it->items()) {
        const std::string pp = path + ".stages." + K(period);
        if (!pj.is_object()) return Status::InvalidInput(pp + ": expected an object");
        if (auto sh = pj.find("share"); sh != pj.end()) {
          NOISEVSL_RETURN_IF_ERROR(
              ParseShare(*sh, pp + ".share", true, &s.stage_share[period], nullptr));
          for (auto& st : s.stage_share[period]) st.n = n;
        }
        if (auto tr = pj.find("transitions"); tr != pj.end()) {
          MeanSd t;
          NOISEVSL_RETURN_IF_ERROR(ParseMeanSd(*tr, pp + ".transitions", &t));
          t.n = n;
          s.transitions[period] = t;
        }
      }
    }
    for (const auto& [period, stat] : s.leq_dba) {
      (void)stat;
      if (period == "24h") continue;
      bool known = false;
      for (const auto& p : out->periods) known = known || p == period;
      if (!known) out->periods.push_back(period);
    }
    out->scenarios.push_back(std::move(s));
  }
  if (auto it = root.find("calibration"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(
        ParseNumberMap(*it, name + ": calibration", &out->summary_calibration));
  }
  if (auto it = root.find("anomalies"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseCounts(*it, name + ": anomalies", &out->anomalies));
  }
  if (auto it = root.find("failed_runs"); it != root.end() && !it->is_null()) {
    if (!it->is_array())
      return Status::InvalidInput(name + ": failed_runs: expected an array of run names");
    for (const auto& f : *it) {
      if (!f.is_string())
        return Status::InvalidInput(name + ": failed_runs: expected strings, got " + Quote(f));
      out->failed_runs.push_back(f.get<std::string>());
    }
  }
  return Status::Ok();
}

Status ParseRunJson(std::string_view text, const std::string& name, RunRecord* run) {
  auto parsed = ParseJsonText(text, name);
  if (!parsed.ok()) return parsed.status();
  const Json& root = *parsed;
  if (!root.is_object())
    return Status::InvalidInput(name + ": expected a JSON object at the top level");
  std::string scenario;
  NOISEVSL_RETURN_IF_ERROR(String(root, "scenario", name, &scenario));
  if (!scenario.empty() && !run->scenario.empty() && scenario != run->scenario) {
    return Status::InvalidInput(fmt::format(
        "{}: scenario: expected \"{}\" (summary.json), got \"{}\"", name, run->scenario, scenario));
  }
  if (auto it = root.find("seed");
      it != root.end() && it->is_number_unsigned() && it->get<std::uint32_t>() != run->seed) {
    return Status::InvalidInput(fmt::format("{}: seed: expected {} (summary.json), got {}", name,
                                            run->seed, it->get<std::uint32_t>()));
  }
  NOISEVSL_RETURN_IF_ERROR(String(root, "sumo_version", name, &run->sumo_version));
  NOISEVSL_RETURN_IF_ERROR(String(root, "noisevsl_version", name, &run->noisevsl_version));
  NOISEVSL_RETURN_IF_ERROR(Number(root, "wall_time_s", name, &run->wall_time_s));
  auto leq = root.find("leq_dba");
  if (leq == root.end()) return Status::InvalidInput(name + ": leq_dba: missing");
  NOISEVSL_RETURN_IF_ERROR(ParseNumberMap(*leq, name + ": leq_dba", &run->leq_dba));
  if (auto it = root.find("speed_kmh"); it != root.end()) {
    if (!it->is_object()) return Status::InvalidInput(name + ": speed_kmh: expected an object");
    for (const auto& [cls, cj] : it->items()) {
      NOISEVSL_RETURN_IF_ERROR(
          ParseNumberMap(cj, name + ": speed_kmh." + K(cls), &run->speed_kmh[cls]));
    }
  }
  if (auto it = root.find("stability"); it != root.end()) {
    if (!it->is_object()) return Status::InvalidInput(name + ": stability: expected an object");
    for (const auto& [cls, cj] : it->items()) {
      NOISEVSL_RETURN_IF_ERROR(
          ParseNumberMap(cj, name + ": stability." + K(cls), &run->stability[cls]));
    }
  }
  if (auto it = root.find("period_means_dba"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(
        ParseNumberMap(*it, name + ": period_means_dba", &run->period_means_dba));
  }
  if (auto it = root.find("stages"); it != root.end() && !it->is_null()) {
    if (!it->is_object()) return Status::InvalidInput(name + ": stages: expected an object");
    for (const auto& [period, pj] : it->items()) {
      const std::string pp = name + ": stages." + K(period);
      if (!pj.is_object()) return Status::InvalidInput(pp + ": expected an object");
      if (auto sh = pj.find("share"); sh != pj.end()) {
        NOISEVSL_RETURN_IF_ERROR(
            ParseShare(*sh, pp + ".share", false, nullptr, &run->stage_share[period]));
      }
      double tr = kNaN;
      NOISEVSL_RETURN_IF_ERROR(Number(pj, "transitions", pp, &tr));
      run->stage_transitions[period] = tr;
    }
  }
  if (auto it = root.find("anomalies"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseCounts(*it, name + ": anomalies", &run->anomalies));
  }
  if (auto vj = Object(root, "vehicles", name); !vj.ok()) {
    return vj.status();
  } else if (*vj != nullptr) {
    NOISEVSL_RETURN_IF_ERROR(
        Number(**vj, "inserted", name + ": vehicles", &run->vehicles_inserted));
    NOISEVSL_RETURN_IF_ERROR(Number(**vj, "arrived", name + ": vehicles", &run->vehicles_arrived));
  }
  run->has_run_json = true;
  return Status::Ok();
}

Status ParseCalibrationJson(std::string_view text, const std::string& name, Calibration* out) {
  auto parsed = ParseJsonText(text, name);
  if (!parsed.ok()) return parsed.status();
  const Json& root = *parsed;
  if (!root.is_object())
    return Status::InvalidInput(name + ": expected a JSON object at the top level");
  NOISEVSL_RETURN_IF_ERROR(String(root, "method", name, &out->method));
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
    NOISEVSL_RETURN_IF_ERROR(String(pj, "name", pp, &p.name));
    if (p.name.empty()) return Status::InvalidInput(pp + ".name: expected a period name");
    NOISEVSL_RETURN_IF_ERROR(Number(pj, "mean_level_dba", pp, &p.mean_level_dba, true));
    NOISEVSL_RETURN_IF_ERROR(Number(pj, "target_dba", pp, &p.target_dba));
    NOISEVSL_RETURN_IF_ERROR(Number(pj, "paper_mean_level_dba", pp, &p.paper_mean_level_dba));
    out->periods.push_back(std::move(p));
  }
  if (auto it = root.find("source_runs"); it != root.end() && it->is_array()) {
    for (const auto& s : *it) {
      if (s.is_string()) out->source_runs.push_back(s.get<std::string>());
    }
  }
  out->present = true;
  return Status::Ok();
}

Result<ExperimentResults> LoadExperiment(const std::string& dir, Env* env) {
  ExperimentResults out;
  out.dir = dir;
  const std::string summary_path = dir + "/summary.json";
  auto summary = env->ReadFile(summary_path);
  if (!summary.ok()) {
    if (summary.status().code() == StatusCode::kNotFound) {
      return Status::NotFound(summary_path + ": no such file (is " + dir +
                              " an experiment folder?)");
    }
    return summary.status();
  }
  NOISEVSL_RETURN_IF_ERROR(ParseSummaryJson(*summary, summary_path, &out));
  for (auto& s : out.scenarios) {
    for (auto& r : s.runs) {
      if (!r.ok) continue;
      const std::string path = dir + "/" + r.dir + "/run.json";
      auto text = env->ReadFile(path);
      if (!text.ok()) {
        out.warnings.push_back(fmt::format(
            "{}: summary.json lists {} seed {} as ok but its run.json is unreadable ({})", path,
            s.name, r.seed, text.status().message()));
        continue;
      }
      NOISEVSL_RETURN_IF_ERROR(ParseRunJson(*text, path, &r));
      // The files the report reads are the files the run wrote: refuse a changed folder
      // before anything is written (docs/errors.md, resume and report verification).
      const std::string problem = RunSealProblem(dir + "/" + r.dir, *text, env);
      if (!problem.empty()) {
        return Status::InvalidInput(
            problem +
            "; the run folder changed after the run: run noisevsl experiment "
            "on this folder to redo the run, then the report");
      }
    }
  }
  const std::string cal_path = dir + "/calibration.json";
  if (env->FileExists(cal_path)) {
    auto text = env->ReadFile(cal_path);
    if (!text.ok()) return text.status();
    NOISEVSL_RETURN_IF_ERROR(ParseCalibrationJson(*text, cal_path, &out.calibration));
  }
  const std::string config_path = dir + "/config.toml";
  if (env->FileExists(config_path)) {
    auto text = env->ReadFile(config_path);
    if (!text.ok()) return text.status();
    out.config_toml = std::move(*text);
  } else {
    out.warnings.push_back(config_path + ": missing; the report cannot show the configuration");
  }
  return out;
}

// ---- CSV series ----

Result<ControlSeries> ParseControlCsv(std::string_view text, const std::string& name) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ControlSeries s;
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("clock_s", &s.clock_s, false));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("indicator_obs_dba", &s.indicator_obs_dba, true));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("target_dba", &s.target_dba, true));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("active_stage", &s.active_stage, false));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("desired_stage", &s.desired_stage, true));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("pass_kmh", &s.pass_kmh, true));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("hgv_kmh", &s.hgv_kmh, true));
  NOISEVSL_RETURN_IF_ERROR(table->StringColumn("period", &s.period));
  return s;
}

Result<ReceiverSeries> ParseReceiverCsv(std::string_view text, const std::string& name) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  ReceiverSeries s;
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("clock_s", &s.clock_s, false));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("lp_dba", &s.lp_dba, true));
  return s;
}

Result<DemandSeries> ParseDemandCsv(std::string_view text, const std::string& name) {
  auto table = CsvTable::Parse(text, name);
  if (!table.ok()) return table.status();
  DemandSeries s;
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("clock_h", &s.clock_h, false));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("total_vph", &s.total_vph, false));
  NOISEVSL_RETURN_IF_ERROR(table->NumberColumn("hgv_share_pct", &s.hgv_share_pct, true));
  return s;
}

namespace {

std::string Hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

using OrderedJson = Json;

}  // namespace

Result<std::string> SealRunJson(std::string_view run_json,
                                const std::vector<std::pair<std::string, std::string>>& files) {
  OrderedJson j;
  try {
    j = OrderedJson::parse(run_json);
  } catch (const std::exception& e) {
    return Status::Internal(std::string("SealRunJson: not JSON: ") + e.what());
  }
  if (!j.is_object()) return Status::Internal("SealRunJson: not a JSON object");
  j.erase("digest");
  OrderedJson f = OrderedJson::object();
  for (const auto& [name, text] : files) {
    f[name] = {{"bytes", text.size()}, {"fnv1a64", Hex64(config::Fnv1a64(text))}};
  }
  j["files"] = std::move(f);
  j["digest"] = Hex64(config::Fnv1a64(j.dump()));
  return j.dump(2) + "\n";
}

std::string RunSealProblem(const std::string& run_dir, std::string_view run_json, Env* env) {
  const std::string json_path = run_dir + "/run.json";
  OrderedJson j;
  try {
    j = OrderedJson::parse(run_json);
  } catch (const std::exception&) {
    return json_path + ": not valid JSON";
  }
  if (!j.is_object()) return json_path + ": not a JSON object";
  auto d = j.find("digest");
  if (d == j.end() || !d->is_string())
    return json_path + ": no \"digest\" (written by an older noisevsl, or edited)";
  const std::string digest = d->get<std::string>();
  j.erase("digest");
  if (Hex64(config::Fnv1a64(j.dump())) != digest)
    return json_path + ": digest does not match its contents (edited)";
  auto f = j.find("files");
  if (f == j.end() || !f->is_object()) return json_path + ": no \"files\"";
  for (const auto& [name, meta] : f->items()) {
    if (!IsSafeName(name)) return json_path + ": files: " + SafeNameProblem(name);
    const std::string path = run_dir + "/" + name;
    if (!meta.is_object() || !meta.contains("bytes") || !meta["bytes"].is_number_unsigned() ||
        !meta.contains("fnv1a64") || !meta["fnv1a64"].is_string()) {
      return json_path + ": files." + name + ": expected {\"bytes\", \"fnv1a64\"}";
    }
    auto text = env->ReadFile(path);
    if (!text.ok())
      return path + ": " +
             (text.status().code() == StatusCode::kNotFound ? "missing" : text.status().message());
    const auto bytes = meta["bytes"].get<std::uint64_t>();
    if (text->size() != bytes) {
      return fmt::format("{}: {} bytes, run.json records {} (truncated or replaced after the run)",
                         path, text->size(), bytes);
    }
    if (Hex64(config::Fnv1a64(*text)) != meta["fnv1a64"].get<std::string>()) {
      return path + ": contents differ from the digest in run.json (changed after the run)";
    }
  }
  return {};
}

}  // namespace noisevsl::report
