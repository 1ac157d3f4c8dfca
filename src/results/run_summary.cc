#include "noisevsl/results/run_summary.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "noisevsl/common/hash.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "results/json_read.h"
#include "results/receiver_json.h"

namespace noisevsl::results {
namespace {

using json_read::Json;
using json_read::K;
using json_read::Quote;

using receiver_json::NumberOrNull;
using receiver_json::ParseValues;
using receiver_json::ValuesJson;

Status ParseSpeeds(const Json& j, const std::string& path, std::vector<ClassSpeed>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  for (const auto& [cls, cj] : j.items()) {
    const std::string cp = path + "." + K(cls);
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(cj, cp));
    ClassSpeed c;
    c.name = cls;
    for (const auto& [key, value] : cj.items()) {
      if (key == "samples") {
        NOISEVSL_RETURN_IF_ERROR(json_read::OptionalCount(cj, "samples", cp, &c.samples));
      } else if (value.is_null() || value.is_number()) {
        c.period_kmh.emplace_back(key, value.is_null() ? kNaN : value.get<double>());
      } else {
        return Status::InvalidInput(
            fmt::format("{}.{}: expected a number, got {}", cp, K(key), Quote(value)));
      }
    }
    out->push_back(std::move(c));
  }
  return Status::Ok();
}

Status ParseStability(const Json& j, const std::string& path, std::vector<ClassStability>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  for (const auto& [cls, cj] : j.items()) {
    const std::string cp = path + "." + K(cls);
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(cj, cp));
    ClassStability c;
    c.name = cls;
    NOISEVSL_RETURN_IF_ERROR(json_read::Number(cj, "speed_sd_mps", cp, &c.speed_sd_mps));
    NOISEVSL_RETURN_IF_ERROR(json_read::Number(cj, "max_decel_mps2", cp, &c.max_decel_mps2));
    NOISEVSL_RETURN_IF_ERROR(json_read::Number(cj, "reversals", cp, &c.reversals));
    std::optional<std::int64_t> vehicles;
    NOISEVSL_RETURN_IF_ERROR(json_read::OptionalCount(cj, "vehicles", cp, &vehicles));
    c.vehicles = vehicles.value_or(0);
    out->push_back(std::move(c));
  }
  return Status::Ok();
}

Status ParseStages(const Json& j, const std::string& path, std::vector<PeriodStages>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  for (const auto& [period, pj] : j.items()) {
    const std::string pp = path + "." + K(period);
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(pj, pp));
    PeriodStages s;
    s.period = period;
    if (auto sh = pj.find("share"); sh != pj.end() && !sh->is_null()) {
      if (!sh->is_array()) {
        return Status::InvalidInput(
            fmt::format("{}.share: expected an array, got {}", pp, Quote(*sh)));
      }
      for (std::size_t k = 0; k < sh->size(); ++k) {
        const Json& v = (*sh)[k];
        if (!v.is_number()) {
          return Status::InvalidInput(
              fmt::format("{}.share[{}]: expected a number, got {}", pp, k, Quote(v)));
        }
        const double share = v.get<double>();
        if (share < -1e-9 || share > 1 + 1e-9) {
          return Status::InvalidInput(
              fmt::format("{}.share[{}]: expected a share of control intervals in [0, 1], got {}",
                          pp, k, share));
        }
        s.share.push_back(share);
      }
    }
    NOISEVSL_RETURN_IF_ERROR(json_read::OptionalCount(pj, "transitions", pp, &s.transitions));
    NOISEVSL_RETURN_IF_ERROR(json_read::OptionalCount(pj, "intervals", pp, &s.intervals));
    out->push_back(std::move(s));
  }
  return Status::Ok();
}

// {"name": {"metric": number|null, ...}, ...} → a MetricTable in file order.
Status ParseMetricTable(const Json& j, const std::string& path, MetricTable* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  for (const auto& [key, value] : j.items()) {
    NamedValues v;
    NOISEVSL_RETURN_IF_ERROR(ParseValues(value, path + "." + K(key), &v));
    out->emplace_back(key, std::move(v));
  }
  return Status::Ok();
}

Json MetricTableJson(const MetricTable& t) {
  Json j = Json::object();
  for (const auto& [name, values] : t) j[name] = ValuesJson(values);
  return j;
}

// The seal's own shape; "" if it holds (the files are checked by RunSealProblem).
std::string ParseSeal(Json root, RunSummary* run) {
  auto d = root.find("digest");
  if (d == root.end() || !d->is_string())
    return "no \"digest\" (written by an older noisevsl, or edited)";
  run->digest = d->get<std::string>();
  root.erase("digest");
  run->digest_matches = Fnv1a64Hex(root.dump()) == run->digest;
  if (!run->digest_matches) return "digest does not match its contents (edited)";
  auto f = root.find("files");
  if (f == root.end() || !f->is_object()) return "no \"files\"";
  for (const auto& [name, meta] : f->items()) {
    if (!IsSafeName(name)) return "files: " + SafeNameProblem(name);
    if (!meta.is_object() || !meta.contains("bytes") || !meta["bytes"].is_number_unsigned() ||
        !meta.contains("fnv1a64") || !meta["fnv1a64"].is_string()) {
      return "files." + name + ": expected {\"bytes\", \"fnv1a64\"}";
    }
    run->files.push_back(
        {name, meta["bytes"].get<std::uint64_t>(), meta["fnv1a64"].get<std::string>()});
  }
  return {};
}

}  // namespace

double ValueOf(const NamedValues& values, std::string_view name) {
  for (const auto& [n, v] : values) {
    if (n == name) return v;
  }
  return kNaN;
}

Json SpeedsJson(const std::vector<ClassSpeed>& speeds) {
  Json speed = Json::object();
  for (const ClassSpeed& c : speeds) {
    Json cj = ValuesJson(c.period_kmh);
    if (c.samples) cj["samples"] = *c.samples;
    speed[c.name] = std::move(cj);
  }
  return speed;
}

Json StagesJson(const std::vector<PeriodStages>& periods) {
  Json stages;  // null without periods
  for (const PeriodStages& s : periods) {
    Json sj = Json::object();
    sj["share"] = s.share;
    if (s.transitions) sj["transitions"] = *s.transitions;
    if (s.intervals) sj["intervals"] = *s.intervals;
    stages[s.period] = std::move(sj);
  }
  return stages;
}

Json StabilityJson(const std::vector<ClassStability>& classes) {
  Json stability = Json::object();
  for (const ClassStability& c : classes) {
    stability[c.name] = {{"speed_sd_mps", NumberOrNull(c.speed_sd_mps)},
                         {"max_decel_mps2", NumberOrNull(c.max_decel_mps2)},
                         {"reversals", NumberOrNull(c.reversals)},
                         {"vehicles", c.vehicles}};
  }
  return stability;
}

Json MobilityJson(const std::vector<PeriodMobility>& mobility) {
  Json m = Json::object();
  for (const PeriodMobility& pm : mobility) m[pm.period] = MetricTableJson(pm.classes);
  return m;
}

Json GantriesJson(const std::vector<GantrySummary>& gantries) {
  Json out = Json::object();  // by name; "index" keeps the driving order (keys sort)
  for (std::size_t i = 0; i < gantries.size(); ++i) {
    const GantrySummary& g = gantries[i];
    Json gj = Json::object();
    gj["index"] = i;
    gj["speed_kmh"] = SpeedsJson(g.speed_kmh);
    gj["stages"] = StagesJson(g.stages);
    gj["stability"] = StabilityJson(g.stability);
    gj["mobility"] = MobilityJson(g.mobility);
    gj["air"] = MetricTableJson(g.air);
    out[g.name] = std::move(gj);
  }
  return out;
}

Json CountsJson(const std::vector<SectionCount>& counts) {
  Json out = Json::object();  // by name; "index" keeps the driving order
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const SectionCount& c = counts[i];
    out[c.name] = {{"index", i}, {"at_m", c.at_m}, {"car", c.car}, {"hgv", c.hgv}};
  }
  return out;
}

std::string RunSummaryJson(const RunSummary& r) {
  Json j;
  j["ok"] = true;
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["config_hash"] = r.config_hash;
  j["sumo_version"] = r.sumo_version;
  j["noisevsl_version"] = r.noisevsl_version;
  j["wall_time_s"] = NumberOrNull(r.wall_time_s);
  j["sim_time_s"] = NumberOrNull(r.sim_time_s);
  j["leq_dba"] = ValuesJson(r.leq_dba);
  if (!r.receiver_model.empty()) {  // absent for the paper's receiver (unchanged bytes)
    j["receiver_model"] = r.receiver_model;
    if (r.leq_paper_dba) j["leq_paper_dba"] = ValuesJson(*r.leq_paper_dba);
  }
  j["speed_kmh"] = SpeedsJson(r.speed_kmh);
  j["stages"] = StagesJson(r.stages);
  j["stability"] = StabilityJson(r.stability);
  j["period_means_dba"] = r.period_means_dba ? ValuesJson(*r.period_means_dba) : Json(nullptr);
  Json anomalies = Json::object();
  for (const auto& [name, count] : r.anomalies) anomalies[name] = count;
  j["anomalies"] = std::move(anomalies);
  j["vehicles"] = {{"inserted", r.vehicles_inserted.value_or(0)},
                   {"arrived", r.vehicles_arrived.value_or(0)}};
  if (!r.mobility.empty()) j["mobility"] = MobilityJson(r.mobility);
  if (!r.air.empty()) j["air"] = MetricTableJson(r.air);
  if (!r.gantries.empty()) j["gantries"] = GantriesJson(r.gantries);
  if (!r.counts.empty()) j["counts"] = CountsJson(r.counts);
  if (!r.road.empty()) j["road"] = MetricTableJson(r.road);
  if (!r.receivers.empty()) j["receivers"] = receiver_json::ReceiversJson(r.receivers);
  if (r.indicator_settings) j["indicators"] = ValuesJson(*r.indicator_settings);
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

Result<std::string> SealRunJson(std::string_view run_json,
                                const std::vector<std::pair<std::string, std::string>>& files) {
  Json j;
  try {
    j = Json::parse(run_json);
  } catch (const std::exception& e) {
    return Status::Internal(std::string("SealRunJson: not JSON: ") + e.what());
  }
  if (!j.is_object()) return Status::Internal("SealRunJson: not a JSON object");
  j.erase("digest");
  Json f = Json::object();
  for (const auto& [name, text] : files) {
    f[name] = {{"bytes", text.size()}, {"fnv1a64", Fnv1a64Hex(text)}};
  }
  j["files"] = std::move(f);
  j["digest"] = Fnv1a64Hex(j.dump());
  return j.dump(2) + "\n";
}

namespace {

// What a run.json says of its run: ok, scenario, seed, configuration, versions, times.
Status ParseRunIdentity(const Json& root, const std::string& name, RunSummary& run) {
  if (auto it = root.find("ok"); it != root.end()) {
    if (!it->is_boolean()) {
      return Status::InvalidInput(
          fmt::format("{}: ok: expected true or false, got {}", name, Quote(*it)));
    }
    run.ok = it->get<bool>();
  }
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "scenario", name, &run.scenario));
  if (auto it = root.find("seed"); it != root.end()) {
    if (!it->is_number_unsigned() || it->get<std::uint64_t>() > UINT32_MAX) {
      return Status::InvalidInput(
          fmt::format("{}: seed: expected a non-negative integer, got {}", name, Quote(*it)));
    }
    run.seed = it->get<std::uint32_t>();
  }
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "config_hash", name, &run.config_hash));
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "sumo_version", name, &run.sumo_version));
  NOISEVSL_RETURN_IF_ERROR(
      json_read::String(root, "noisevsl_version", name, &run.noisevsl_version));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(root, "wall_time_s", name, &run.wall_time_s));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(root, "sim_time_s", name, &run.sim_time_s));
  return Status::Ok();
}

// What a run.json holds of its results (every block optional; keys prefixed by `p`).
Status ParseMobility(const Json& j, const std::string& path, std::vector<PeriodMobility>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  for (const auto& [period, pj] : j.items()) {
    PeriodMobility pm;
    pm.period = period;
    NOISEVSL_RETURN_IF_ERROR(ParseMetricTable(pj, path + "." + K(period), &pm.classes));
    out->push_back(std::move(pm));
  }
  return Status::Ok();
}

// "gantries": name → the zone metrics (GantrySummary), every key required.
Status ParseGantries(const Json& j, const std::string& path, std::vector<GantrySummary>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  std::vector<std::pair<std::int64_t, std::size_t>> order;  // (index, position in *out)
  for (const auto& [name, gj] : j.items()) {
    const std::string p = path + "." + K(name);
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(gj, p));
    for (const char* key : {"index", "speed_kmh", "stages", "stability", "mobility", "air"}) {
      if (!gj.contains(key)) return Status::InvalidInput(fmt::format("{}: {} is missing", p, key));
    }
    const auto index = json_read::Count(gj["index"]);
    if (!index || *index >= static_cast<std::int64_t>(j.size()))
      return Status::InvalidInput(
          fmt::format("{}.index: expected 0 to {}, got {}", p, j.size() - 1, Quote(gj["index"])));
    GantrySummary g;
    g.name = name;
    order.emplace_back(*index, out->size());
    NOISEVSL_RETURN_IF_ERROR(ParseSpeeds(gj["speed_kmh"], p + ".speed_kmh", &g.speed_kmh));
    if (!gj["stages"].is_null())
      NOISEVSL_RETURN_IF_ERROR(ParseStages(gj["stages"], p + ".stages", &g.stages));
    NOISEVSL_RETURN_IF_ERROR(ParseStability(gj["stability"], p + ".stability", &g.stability));
    NOISEVSL_RETURN_IF_ERROR(ParseMobility(gj["mobility"], p + ".mobility", &g.mobility));
    NOISEVSL_RETURN_IF_ERROR(ParseMetricTable(gj["air"], p + ".air", &g.air));
    out->push_back(std::move(g));
  }
  std::sort(order.begin(), order.end());
  std::vector<GantrySummary> sorted;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (order[i].first != static_cast<std::int64_t>(i))
      return Status::InvalidInput(fmt::format("{}: the gantries' index must be 0 to {}, each once",
                                              path, order.size() - 1));
    sorted.push_back(std::move((*out)[order[i].second]));
  }
  *out = std::move(sorted);
  return Status::Ok();
}

// A list of hourly counts (at most kMaxCountHours).
constexpr std::size_t kMaxCountHours = std::size_t{24} * 400;
Status ParseHourCounts(const Json& j, const std::string& path, std::vector<std::int64_t>* out) {
  if (!j.is_array() || j.size() > kMaxCountHours)
    return Status::InvalidInput(
        fmt::format("{}: expected an array of at most {} hourly counts", path, kMaxCountHours));
  for (std::size_t h = 0; h < j.size(); ++h) {
    const auto n = json_read::Count(j[h]);
    if (!n)
      return Status::InvalidInput(
          fmt::format("{}[{}]: expected a count, got {}", path, h, Quote(j[h])));
    out->push_back(*n);
  }
  return Status::Ok();
}

// "counts": name → {index, at_m, car, hgv}, in the order of "index".
Status ParseCounts(const Json& j, const std::string& path, std::vector<SectionCount>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  std::vector<SectionCount> by_index(j.size());
  std::vector<bool> seen(j.size(), false);
  for (const auto& [name, cj] : j.items()) {
    const std::string p = path + "." + K(name);
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(cj, p));
    for (const char* key : {"index", "at_m", "car", "hgv"})
      if (!cj.contains(key)) return Status::InvalidInput(fmt::format("{}: {} is missing", p, key));
    const auto index = json_read::Count(cj["index"]);
    if (!index || *index >= static_cast<std::int64_t>(j.size()) ||
        seen[static_cast<std::size_t>(*index)])
      return Status::InvalidInput(fmt::format("{}.index: expected 0 to {}, each once, got {}", p,
                                              j.size() - 1, Quote(cj["index"])));
    if (!cj["at_m"].is_number())
      return Status::InvalidInput(
          fmt::format("{}.at_m: expected a chainage in m, got {}", p, Quote(cj["at_m"])));
    SectionCount& c = by_index[static_cast<std::size_t>(*index)];
    seen[static_cast<std::size_t>(*index)] = true;
    c.name = name;
    c.at_m = cj["at_m"].get<double>();
    NOISEVSL_RETURN_IF_ERROR(ParseHourCounts(cj["car"], p + ".car", &c.car));
    NOISEVSL_RETURN_IF_ERROR(ParseHourCounts(cj["hgv"], p + ".hgv", &c.hgv));
  }
  *out = std::move(by_index);
  return Status::Ok();
}

Status ParseRunResults(const Json& root, const std::string& p, RunSummary& run) {
  if (auto it = root.find("leq_dba"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseValues(*it, p + "leq_dba", &run.leq_dba));
  }
  if (auto it = root.find("receiver_model"); it != root.end()) {
    if (!it->is_string() || (*it != "paper" && *it != "cnossos")) {
      return Status::InvalidInput(fmt::format(
          "{}receiver_model: expected \"paper\" or \"cnossos\", got {}", p, Quote(*it)));
    }
    run.receiver_model = it->get<std::string>();
  }
  if (auto it = root.find("leq_paper_dba"); it != root.end() && !it->is_null()) {
    run.leq_paper_dba.emplace();
    NOISEVSL_RETURN_IF_ERROR(ParseValues(*it, p + "leq_paper_dba", &*run.leq_paper_dba));
  }
  if (auto it = root.find("speed_kmh"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseSpeeds(*it, p + "speed_kmh", &run.speed_kmh));
  }
  if (auto it = root.find("stages"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseStages(*it, p + "stages", &run.stages));
  }
  if (auto it = root.find("stability"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseStability(*it, p + "stability", &run.stability));
  }
  if (auto it = root.find("period_means_dba"); it != root.end() && !it->is_null()) {
    run.period_means_dba.emplace();
    NOISEVSL_RETURN_IF_ERROR(ParseValues(*it, p + "period_means_dba", &*run.period_means_dba));
  }
  if (auto it = root.find("anomalies"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(*it, p + "anomalies"));
    for (const auto& [key, value] : it->items()) {
      const auto count = json_read::Count(value);
      if (!count) {
        return Status::InvalidInput(
            fmt::format("{}anomalies.{}: expected a count, got {}", p, K(key), Quote(value)));
      }
      run.anomalies.emplace_back(key, *count);
    }
  }
  if (auto it = root.find("vehicles"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(*it, p + "vehicles"));
    NOISEVSL_RETURN_IF_ERROR(
        json_read::OptionalCount(*it, "inserted", p + "vehicles", &run.vehicles_inserted));
    NOISEVSL_RETURN_IF_ERROR(
        json_read::OptionalCount(*it, "arrived", p + "vehicles", &run.vehicles_arrived));
  }
  if (auto it = root.find("mobility"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseMobility(*it, p + "mobility", &run.mobility));
  }
  if (auto it = root.find("gantries"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseGantries(*it, p + "gantries", &run.gantries));
  }
  if (auto it = root.find("road"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseMetricTable(*it, p + "road", &run.road));
  }
  if (auto it = root.find("counts"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseCounts(*it, p + "counts", &run.counts));
  }
  if (auto it = root.find("air"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseMetricTable(*it, p + "air", &run.air));
  }
  if (auto it = root.find("receivers"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(receiver_json::ParseReceivers(*it, p + "receivers", &run.receivers));
  }
  if (auto it = root.find("indicators"); it != root.end() && !it->is_null()) {
    run.indicator_settings.emplace();
    NOISEVSL_RETURN_IF_ERROR(ParseValues(*it, p + "indicators", &*run.indicator_settings));
  }
  return Status::Ok();
}

}  // namespace

Result<RunSummary> ParseRunSummary(std::string_view text, const std::string& name) {
  auto parsed = json_read::Parse(text, name);
  if (!parsed.ok()) return parsed.status();
  const Json& root = *parsed;
  if (!root.is_object()) {
    return Status::InvalidInput(name + ": expected a JSON object at the top level");
  }
  RunSummary run;
  NOISEVSL_RETURN_IF_ERROR(ParseRunIdentity(root, name, run));
  NOISEVSL_RETURN_IF_ERROR(ParseRunResults(root, name + ": ", run));
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "error", name, &run.error));
  if (auto it = root.find("exit_code"); it != root.end() && it->is_number_integer()) {
    run.exit_code = it->get<int>();
  }
  run.seal_problem = ParseSeal(root, &run);
  return run;
}

Result<RunSummary> ReadRunSummary(const std::string& run_dir, Env* env) {
  const std::string path = run_dir + "/run.json";
  Result<std::string> text = env->ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseRunSummary(*text, path);
}

std::string RunSealProblem(const std::string& run_dir, const RunSummary& run, Env* env) {
  if (!run.seal_problem.empty()) return run_dir + "/run.json: " + run.seal_problem;
  for (const FileSeal& f : run.files) {
    const std::string path = run_dir + "/" + f.name;
    auto text = env->ReadFile(path);
    if (!text.ok()) {
      return path + ": " +
             (text.status().code() == StatusCode::kNotFound ? "missing" : text.status().message());
    }
    if (text->size() != f.bytes) {
      return fmt::format("{}: {} bytes, run.json records {} (truncated or replaced after the run)",
                         path, text->size(), f.bytes);
    }
    if (Fnv1a64Hex(*text) != f.fnv1a64) {
      return path + ": contents differ from the digest in run.json (changed after the run)";
    }
  }
  return {};
}

std::string IncompleteRunReason(const std::string& run_dir, const std::string& config_hash,
                                const std::string& scenario, std::uint32_t seed, Env* env) {
  Result<RunSummary> run = ReadRunSummary(run_dir, env);
  if (!run.ok()) return run.status().message();
  const std::string path = run_dir + "/run.json";
  if (!run->ok) return path + ": not ok";
  if (run->config_hash != config_hash) return path + ": of another configuration";
  if (run->scenario != scenario || run->seed != seed) {
    return path + ": of another scenario or seed";
  }
  return RunSealProblem(run_dir, *run, env);
}

std::string RunConfigHash(const std::string& run_dir, Env* env) {
  Result<RunSummary> run = ReadRunSummary(run_dir, env);
  return run.ok() ? run->config_hash : std::string();
}

}  // namespace noisevsl::results
