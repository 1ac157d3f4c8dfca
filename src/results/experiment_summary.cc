#include "noisevsl/results/experiment_summary.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include "noisevsl/common/text.h"
#include "noisevsl/results/csv.h"
#include "results/json_read.h"
#include "results/receiver_json.h"

namespace noisevsl::results {
namespace {

using json_read::Json;
using json_read::K;
using json_read::Quote;

// ---- reading ----

Status ParseMeanSd(const Json& j, const std::string& path, MeanSd* out) {
  if (j.is_null()) return Status::Ok();
  if (!j.is_object()) {
    return Status::InvalidInput(
        fmt::format("{}: expected {{\"mean\": x, \"sd\": x}}, got {}", path, Quote(j)));
  }
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(j, "mean", path, &out->mean, true));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(j, "sd", path, &out->sd));
  return Status::Ok();
}

// {"24h": {"mean","sd"}, "day": ...} → map.
Status ParsePeriodStats(const Json& j, const std::string& path, int n,
                        std::map<std::string, MeanSd>* out) {
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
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
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  for (const auto& [key, value] : j.items()) {
    NOISEVSL_RETURN_IF_ERROR(ParsePeriodStats(value, path + "." + K(key), n, &(*out)[key]));
  }
  return Status::Ok();
}

Status ParseShareStats(const Json& j, const std::string& path, int n, std::vector<MeanSd>* out) {
  if (!j.is_array()) {
    return Status::InvalidInput(fmt::format("{}: expected an array, got {}", path, Quote(j)));
  }
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string p = fmt::format("{}[{}]", path, k);
    MeanSd s;
    NOISEVSL_RETURN_IF_ERROR(ParseMeanSd(j[k], p, &s));
    if (std::isfinite(s.mean) && (s.mean < -1e-9 || s.mean > 1 + 1e-9)) {
      return Status::InvalidInput(
          fmt::format("{}: expected a share of control intervals in [0, 1], got {}", p, s.mean));
    }
    s.n = n;
    out->push_back(s);
  }
  return Status::Ok();
}

Status ParseRuns(const Json& sj, const std::string& sname, const std::string& path,
                 std::vector<RunEntry>* out) {
  auto runs = sj.find("runs");
  if (runs == sj.end() || !runs->is_array()) {
    return Status::InvalidInput(path + ".runs: expected an array of {\"seed\", \"ok\", \"dir\"}");
  }
  for (std::size_t i = 0; i < runs->size(); ++i) {
    const Json& rj = (*runs)[i];
    const std::string rp = fmt::format("{}.runs[{}]", path, i);
    if (!rj.is_object()) return Status::InvalidInput(rp + ": expected an object");
    RunEntry r;
    r.scenario = sname;
    auto seed = rj.find("seed");
    if (seed == rj.end() || !seed->is_number_unsigned()) {
      return Status::InvalidInput(rp + ".seed: expected a non-negative integer");
    }
    r.seed = seed->get<std::uint32_t>();
    auto ok = rj.find("ok");
    if (ok == rj.end() || !ok->is_boolean()) {
      return Status::InvalidInput(rp + ".ok: expected true or false");
    }
    r.ok = ok->get<bool>();
    NOISEVSL_RETURN_IF_ERROR(json_read::String(rj, "dir", rp, &r.dir));
    NOISEVSL_RETURN_IF_ERROR(json_read::String(rj, "error", rp, &r.error));
    // The run folder is always runs/<scenario>_seed<seed>: a "dir" naming anything else
    // (another folder, "../..") is refused, so readers stay inside DIR.
    const std::string expected_dir = fmt::format("runs/{}_seed{}", sname, r.seed);
    if (!r.dir.empty() && r.dir != expected_dir) {
      return Status::InvalidInput(
          fmt::format("{}.dir: expected \"{}\", got {}", rp, expected_dir, QuoteInput(r.dir)));
    }
    r.dir = expected_dir;
    out->push_back(std::move(r));
  }
  return Status::Ok();
}

Status ParseScenario(const std::string& sname, const Json& sj, const std::string& name,
                     ExperimentSummary* out) {
  if (!IsSafeName(sname)) {
    return Status::InvalidInput(name + ": scenarios: " + SafeNameProblem(sname));
  }
  const std::string path = name + ": scenarios." + sname;
  if (!sj.is_object()) return Status::InvalidInput(path + ": expected an object, got " + Quote(sj));
  ScenarioSummary s;
  s.name = sname;
  NOISEVSL_RETURN_IF_ERROR(ParseRuns(sj, sname, path, &s.runs));
  const int n = s.OkRuns();
  if (n == 0 && !s.runs.empty()) {  // every run failed: no statistics (empty, or null)
    s.failed = true;
    out->scenarios.push_back(std::move(s));
    return Status::Ok();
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
  if (auto it = sj.find("receivers"); it != sj.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(
        receiver_json::ParseReceiverStats(*it, path + ".receivers", n, &s.receivers));
  }
  if (auto it = sj.find("stages"); it != sj.end() && !it->is_null()) {
    if (!it->is_object()) return Status::InvalidInput(path + ".stages: expected an object");
    s.has_stages = true;
    for (const auto& [period, pj] : it->items()) {
      const std::string pp = path + ".stages." + K(period);
      if (!pj.is_object()) return Status::InvalidInput(pp + ": expected an object");
      if (auto sh = pj.find("share"); sh != pj.end()) {
        NOISEVSL_RETURN_IF_ERROR(ParseShareStats(*sh, pp + ".share", n, &s.stage_share[period]));
      }
      if (auto tr = pj.find("transitions"); tr != pj.end()) {
        MeanSd t;
        NOISEVSL_RETURN_IF_ERROR(ParseMeanSd(*tr, pp + ".transitions", &t));
        t.n = n;
        s.transitions[period] = t;
      }
    }
  }
  if (auto it = sj.find("mobility"); it != sj.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(*it, path + ".mobility"));
    for (const auto& [period, pj] : it->items()) {
      NOISEVSL_RETURN_IF_ERROR(
          ParseNestedStats(pj, path + ".mobility." + K(period), n, &s.mobility[period]));
    }
  }
  if (auto it = sj.find("air"); it != sj.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseNestedStats(*it, path + ".air", n, &s.air));
  }
  if (auto it = sj.find("road"); it != sj.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(ParseNestedStats(*it, path + ".road", n, &s.road));
  }
  for (const auto& [period, stat] : s.leq_dba) {
    (void)stat;
    if (period == "24h") continue;
    if (std::find(out->periods.begin(), out->periods.end(), period) == out->periods.end()) {
      out->periods.push_back(period);
    }
  }
  out->scenarios.push_back(std::move(s));
  return Status::Ok();
}

// ---- writing ----

using receiver_json::AggregateValues;
using receiver_json::StatsJson;

void AddKey(std::vector<std::string>* keys, const std::string& k) {
  if (std::find(keys->begin(), keys->end(), k) == keys->end()) keys->push_back(k);
}

template <typename T, typename Name>
std::vector<std::string> UnionOfNames(const std::vector<const RunSummary*>& runs,
                                      std::vector<T> RunSummary::*member, Name name) {
  std::vector<std::string> names;
  for (const RunSummary* r : runs) {
    for (const T& item : r->*member) AddKey(&names, name(item));
  }
  return names;
}

template <typename T, typename Name>
std::vector<const T*> ItemsNamed(const std::vector<const RunSummary*>& runs,
                                 std::vector<T> RunSummary::*member, Name name,
                                 const std::string& wanted) {
  std::vector<const T*> out;
  for (const RunSummary* r : runs) {
    for (const T& item : r->*member) {
      if (name(item) == wanted) {
        out.push_back(&item);
        break;
      }
    }
  }
  return out;
}

double CountOrNaN(const std::optional<std::int64_t>& c) {
  return c ? static_cast<double>(*c) : kNaN;
}

Json AggregateSpeeds(const std::vector<const RunSummary*>& runs) {
  auto name = [](const ClassSpeed& c) { return c.name; };
  Json out = Json::object();
  for (const std::string& cls : UnionOfNames(runs, &RunSummary::speed_kmh, name)) {
    const auto items = ItemsNamed(runs, &RunSummary::speed_kmh, name, cls);
    std::vector<const NamedValues*> values;
    std::vector<double> samples;
    bool any_samples = false;
    for (const ClassSpeed* c : items) {
      values.push_back(&c->period_kmh);
      samples.push_back(CountOrNaN(c->samples));
      any_samples = any_samples || c->samples.has_value();
    }
    Json cj = AggregateValues(values);
    if (any_samples) cj["samples"] = StatsJson(samples);
    out[cls] = std::move(cj);
  }
  return out;
}

Json AggregateStability(const std::vector<const RunSummary*>& runs) {
  auto name = [](const ClassStability& c) { return c.name; };
  Json out = Json::object();
  for (const std::string& cls : UnionOfNames(runs, &RunSummary::stability, name)) {
    std::vector<double> sd, decel, reversals, vehicles;
    for (const ClassStability* c : ItemsNamed(runs, &RunSummary::stability, name, cls)) {
      sd.push_back(c->speed_sd_mps);
      decel.push_back(c->max_decel_mps2);
      reversals.push_back(c->reversals);
      vehicles.push_back(static_cast<double>(c->vehicles));
    }
    out[cls] = {{"speed_sd_mps", StatsJson(sd)},
                {"max_decel_mps2", StatsJson(decel)},
                {"reversals", StatsJson(reversals)},
                {"vehicles", StatsJson(vehicles)}};
  }
  return out;
}

Json AggregateStages(const std::vector<const RunSummary*>& runs) {
  auto name = [](const PeriodStages& s) { return s.period; };
  Json out = Json::object();
  for (const std::string& period : UnionOfNames(runs, &RunSummary::stages, name)) {
    const auto items = ItemsNamed(runs, &RunSummary::stages, name, period);
    std::size_t stages = 0;
    bool any_transitions = false, any_intervals = false;
    for (const PeriodStages* s : items) {
      stages = std::max(stages, s->share.size());
      any_transitions = any_transitions || s->transitions.has_value();
      any_intervals = any_intervals || s->intervals.has_value();
    }
    Json pj = Json::object();
    if (stages > 0) {
      Json share = Json::array();
      for (std::size_t k = 0; k < stages; ++k) {
        std::vector<double> xs;
        for (const PeriodStages* s : items) {
          if (k < s->share.size()) xs.push_back(s->share[k]);
        }
        share.push_back(StatsJson(xs));
      }
      pj["share"] = std::move(share);
    }
    std::vector<double> transitions, intervals;
    for (const PeriodStages* s : items) {
      transitions.push_back(CountOrNaN(s->transitions));
      intervals.push_back(CountOrNaN(s->intervals));
    }
    if (any_transitions) pj["transitions"] = StatsJson(transitions);
    if (any_intervals) pj["intervals"] = StatsJson(intervals);
    out[period] = std::move(pj);
  }
  return out;
}

// The same MetricTable of several runs: per name (union, first-seen order) AggregateValues.
Json AggregateMetricTable(const std::vector<const MetricTable*>& tables) {
  std::vector<std::string> names;
  for (const MetricTable* t : tables) {
    for (const auto& [n, v] : *t) AddKey(&names, n);
  }
  Json out = Json::object();
  for (const std::string& n : names) {
    std::vector<const NamedValues*> values;
    for (const MetricTable* t : tables) {
      for (const auto& [tn, v] : *t) {
        if (tn == n) values.push_back(&v);
      }
    }
    out[n] = AggregateValues(values);
  }
  return out;
}

// "mobility": period → class → metric → {mean, sd}; "air": period → metric → {mean, sd}.
void AggregateOperatorMetrics(const std::vector<const RunSummary*>& runs, Json* sc) {
  std::vector<std::string> periods;
  for (const RunSummary* r : runs) {
    for (const PeriodMobility& pm : r->mobility) AddKey(&periods, pm.period);
  }
  if (!periods.empty()) {
    Json m = Json::object();
    for (const std::string& p : periods) {
      std::vector<const MetricTable*> tables;
      for (const RunSummary* r : runs) {
        for (const PeriodMobility& pm : r->mobility) {
          if (pm.period == p) tables.push_back(&pm.classes);
        }
      }
      m[p] = AggregateMetricTable(tables);
    }
    (*sc)["mobility"] = std::move(m);
  }
  std::vector<const MetricTable*> air;
  for (const RunSummary* r : runs) {
    if (!r->air.empty()) air.push_back(&r->air);
  }
  if (!air.empty()) (*sc)["air"] = AggregateMetricTable(air);
  std::vector<const MetricTable*> road;  // a road's whole mainline (issue #25)
  for (const RunSummary* r : runs) {
    if (!r->road.empty()) road.push_back(&r->road);
  }
  if (!road.empty()) (*sc)["road"] = AggregateMetricTable(road);
}

Json ScenarioJson(const std::string& name, const SummaryInput& input,
                  const std::vector<RunSummary>& summaries) {
  Json sc = Json::object();
  std::vector<const RunSummary*> ok_runs;
  Json runs = Json::array();
  for (std::size_t i = 0; i < input.runs.size(); ++i) {
    const RunEntry& r = input.runs[i];
    if (r.scenario != name) continue;
    Json e = Json::object();
    e["seed"] = r.seed;
    e["ok"] = r.ok;
    e["dir"] = r.dir;
    if (r.ok) {
      ok_runs.push_back(&summaries[i]);
    } else {
      e["error"] = r.error;
    }
    runs.push_back(std::move(e));
  }
  sc["seeds_ok"] = ok_runs.size();
  // A section no successful run has: an empty object (a failed scenario; docs/outputs.md),
  // but no "stages" at all.
  auto having = [&](auto has) {
    std::vector<const RunSummary*> out;
    for (const RunSummary* r : ok_runs) {
      if (has(*r)) out.push_back(r);
    }
    return out;
  };
  const auto with_leq = having([](const RunSummary& r) { return !r.leq_dba.empty(); });
  std::vector<const NamedValues*> leq;
  leq.reserve(with_leq.size());
  for (const RunSummary* r : with_leq) leq.push_back(&r->leq_dba);
  sc["leq_dba"] = AggregateValues(leq);
  sc["speed_kmh"] =
      AggregateSpeeds(having([](const RunSummary& r) { return !r.speed_kmh.empty(); }));
  sc["stability"] =
      AggregateStability(having([](const RunSummary& r) { return !r.stability.empty(); }));
  const auto with_stages = having([](const RunSummary& r) { return !r.stages.empty(); });
  if (!with_stages.empty()) sc["stages"] = AggregateStages(with_stages);
  if (input.receivers) sc["receivers"] = receiver_json::ReceiverStatsJson(ok_runs);
  sc["runs"] = std::move(runs);
  AggregateOperatorMetrics(ok_runs, &sc);  // after "runs": older keys keep their bytes
  return sc;
}

// Distinct values of one version string over the ok runs, in run order, ", "-joined.
std::string Versions(const SummaryInput& input, const std::vector<RunSummary>& summaries,
                     std::string RunSummary::*member) {
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < input.runs.size(); ++i) {
    if (!input.runs[i].ok) continue;
    const std::string& v = summaries[i].*member;
    if (!v.empty()) AddKey(&seen, v);
  }
  std::string out;
  for (const std::string& v : seen) out += (out.empty() ? "" : ", ") + v;
  return out;
}

std::string Fixed3(double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : ""; }

double SpeedOf(const RunSummary& r, std::string_view cls, std::string_view period) {
  for (const ClassSpeed& c : r.speed_kmh) {
    if (c.name == cls) return ValueOf(c.period_kmh, period);
  }
  return kNaN;
}

}  // namespace

int ScenarioSummary::OkRuns() const {
  int n = 0;
  for (const auto& r : runs) n += r.ok ? 1 : 0;
  return n;
}

std::string ScenarioRoles::PaperName(std::string_view scenario) const {
  if (!baseline.empty() && scenario == baseline) return "S1";
  if (!controller.empty() && scenario == controller) return "S2";
  if (!low.empty() && scenario == low) return "S3";
  return std::string(scenario);
}

ScenarioRoles RolesOf(const config::Scenario& sc) {
  ScenarioRoles roles;
  const config::ScenarioSpec* cal = config::FindScenario(sc, sc.experiment.calibration_scenario);
  if (cal != nullptr && cal->kind == config::ScenarioKind::kStatic) roles.baseline = cal->name;
  for (const config::ScenarioSpec& s : sc.scenarios) {
    if (s.kind == config::ScenarioKind::kStatic && roles.baseline.empty()) roles.baseline = s.name;
    if (s.kind == config::ScenarioKind::kController && roles.controller.empty())
      roles.controller = s.name;
  }
  for (const config::ScenarioSpec& s : sc.scenarios) {
    if (s.kind == config::ScenarioKind::kStatic && s.name != roles.baseline) {
      roles.low = s.name;
      break;
    }
  }
  return roles;
}

ScenarioRoles PaperNamedRoles() { return {"S1", "S2", "S3"}; }

ExperimentSetup SetupOf(const config::Scenario& sc) {
  ExperimentSetup out;
  out.demand_source = sc.demand.station.enabled() ? "station" : "hourly";
  out.demand_description = demand::DescribeDemandSource(sc.demand);
  out.demand_title = demand::DemandSourceTitle(sc.demand);
  out.start_h = sc.evaluation.start_h;
  out.duration_h = sc.evaluation.duration_h;
  out.discard_h = sc.evaluation.discard_h;
  out.roles = RolesOf(sc);
  if (sc.layout.kind != network::NetworkKind::kCorridor)
    for (const network::GantryLayout& g : sc.layout.gantries) out.gantries.push_back(g.name);
  return out;
}

namespace {

Json SetupJson(const ExperimentSetup& s) {
  Json j = {
      {"demand_source", s.demand_source},
      {"demand_description", s.demand_description},
      {"demand_title", s.demand_title},
      {"start_h", s.start_h},
      {"duration_h", s.duration_h},
      {"discard_h", s.discard_h},
      {"roles",
       {{"baseline", s.roles.baseline}, {"controller", s.roles.controller}, {"low", s.roles.low}}}};
  if (!s.gantries.empty()) j["gantries"] = s.gantries;
  return j;
}

Status ParseSetup(const Json& j, const std::string& name, ExperimentSetup* out) {
  const std::string path = name + ": setup";
  NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(j, path));
  NOISEVSL_RETURN_IF_ERROR(json_read::String(j, "demand_source", path, &out->demand_source));
  if (out->demand_source != "station" && out->demand_source != "hourly") {
    return Status::InvalidInput(path + ".demand_source: expected \"station\" or \"hourly\"");
  }
  NOISEVSL_RETURN_IF_ERROR(
      json_read::String(j, "demand_description", path, &out->demand_description));
  NOISEVSL_RETURN_IF_ERROR(json_read::String(j, "demand_title", path, &out->demand_title));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(j, "start_h", path, &out->start_h, true));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(j, "duration_h", path, &out->duration_h, true));
  NOISEVSL_RETURN_IF_ERROR(json_read::Number(j, "discard_h", path, &out->discard_h, true));
  if (auto it = j.find("gantries"); it != j.end()) {
    if (!it->is_array() || it->size() > network::kMaxGantries)
      return Status::InvalidInput(fmt::format("{}.gantries: expected an array of at most {} names",
                                              path, network::kMaxGantries));
    for (const Json& g : *it) {
      if (!g.is_string() || !IsSafeName(g.get<std::string>()))
        return Status::InvalidInput(path + ".gantries: expected gantry names (safe names)");
      out->gantries.push_back(g.get<std::string>());
    }
  }
  out->roles = PaperNamedRoles();
  if (auto it = j.find("roles"); it != j.end()) {
    const std::string roles = path + ".roles";
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(*it, roles));
    out->roles = ScenarioRoles{};
    NOISEVSL_RETURN_IF_ERROR(json_read::String(*it, "baseline", roles, &out->roles.baseline));
    NOISEVSL_RETURN_IF_ERROR(json_read::String(*it, "controller", roles, &out->roles.controller));
    NOISEVSL_RETURN_IF_ERROR(json_read::String(*it, "low", roles, &out->roles.low));
    // Scenario names (safe names at load): they label figures and tables.
    for (const std::string* name :
         {&out->roles.baseline, &out->roles.controller, &out->roles.low}) {
      if (!name->empty() && !IsSafeName(*name))
        return Status::InvalidInput(roles + ": " + SafeNameProblem(*name));
    }
  }
  return Status::Ok();
}

}  // namespace

Result<ExperimentSummary> ParseSummaryJson(std::string_view text, const std::string& name) {
  auto parsed = json_read::Parse(text, name);
  if (!parsed.ok()) return parsed.status();
  const Json& root = *parsed;
  if (!root.is_object()) {
    return Status::InvalidInput(name + ": expected a JSON object at the top level");
  }
  ExperimentSummary out;
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "config_hash", name, &out.config_hash));
  NOISEVSL_RETURN_IF_ERROR(
      json_read::String(root, "noisevsl_version", name, &out.noisevsl_version));
  NOISEVSL_RETURN_IF_ERROR(json_read::String(root, "sumo_version", name, &out.sumo_version));
  if (auto it = root.find("seeds"); it != root.end()) {
    if (!it->is_array()) {
      return Status::InvalidInput(name + ": seeds: expected an array of integers");
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_number_unsigned()) {
        return Status::InvalidInput(fmt::format(
            "{}: seeds[{}]: expected a non-negative integer, got {}", name, i, Quote((*it)[i])));
      }
      out.seeds.push_back((*it)[i].get<std::uint32_t>());
    }
  }
  auto scen = root.find("scenarios");
  if (scen == root.end() || !scen->is_object() || scen->empty()) {
    return Status::InvalidInput(name +
                                ": scenarios: expected a non-empty object {\"S1\": {...}, ...}");
  }
  for (const auto& [sname, sj] : scen->items()) {
    NOISEVSL_RETURN_IF_ERROR(ParseScenario(sname, sj, name, &out));
  }
  if (auto it = root.find("setup"); it != root.end()) {
    ExperimentSetup setup;
    NOISEVSL_RETURN_IF_ERROR(ParseSetup(*it, name, &setup));
    out.setup = std::move(setup);
  }
  if (auto it = root.find("calibration"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(*it, name + ": calibration"));
    for (const auto& [key, value] : it->items()) {
      if (!value.is_null() && !value.is_number()) {
        return Status::InvalidInput(fmt::format("{}: calibration.{}: expected a number, got {}",
                                                name, K(key), Quote(value)));
      }
      out.calibration[key] = value.is_null() ? kNaN : value.get<double>();
    }
  }
  if (auto it = root.find("anomalies"); it != root.end() && !it->is_null()) {
    NOISEVSL_RETURN_IF_ERROR(json_read::ExpectObject(*it, name + ": anomalies"));
    for (const auto& [key, value] : it->items()) {
      if (!value.is_number()) {
        return Status::InvalidInput(
            fmt::format("{}: anomalies.{}: expected a count, got {}", name, K(key), Quote(value)));
      }
      out.anomalies.emplace_back(key, value.get<double>());
    }
  }
  if (auto it = root.find("failed_runs"); it != root.end() && !it->is_null()) {
    if (!it->is_array()) {
      return Status::InvalidInput(name + ": failed_runs: expected an array of run names");
    }
    for (const auto& f : *it) {
      if (!f.is_string()) {
        return Status::InvalidInput(name + ": failed_runs: expected strings, got " + Quote(f));
      }
      out.failed_runs.push_back(f.get<std::string>());
    }
  }
  return out;
}

// "calibration_stations": the GEH shares (station-hours of all vehicles, and per group),
// whose runs, and the ramp split's anomalies (docs/networks.md §Calibration).
Json StationCalibrationJson(const SummaryInput& input) {
  const StationCalibration& c = *input.stations;
  auto share = [&](std::string_view group) {
    const double v = GehAcceptableShare(c, group);
    return std::isfinite(v) ? Json(v) : Json(nullptr);
  };
  std::int64_t station_hours = 0;
  for (const StationCalibrationRow& r : c.rows) station_hours += r.group == "all" ? 1 : 0;
  const network::SplitCounts& a = input.station_split;
  return {{"scenario", c.scenario},
          {"runs", c.runs},
          {"station_hours", station_hours},
          {"geh_lt5_share", share("all")},
          {"geh_lt5_share_by_group",
           {{"car", share("car")}, {"hgv", share("hgv")}, {"all", share("all")}}},
          {"file", "calibration_stations.csv"},
          {"split_anomalies",
           {{"rise_without_on_ramp", a.rise_without_on_ramp},
            {"fall_without_off_ramp", a.fall_without_off_ramp},
            {"off_capped", a.off_capped},
            {"ramps_outside_counts", a.ramps_outside_counts},
            {"on_onto_empty_mainline", a.on_onto_empty_mainline}}}};
}

std::string SummaryJson(const SummaryInput& input, const std::vector<RunSummary>& summaries) {
  Json s = Json::object();
  s["config_hash"] = input.config_hash;
  s["noisevsl_version"] = Versions(input, summaries, &RunSummary::noisevsl_version);
  s["sumo_version"] = Versions(input, summaries, &RunSummary::sumo_version);
  s["seeds"] = input.seeds;
  s["averaging"] =
      "mean and sample sd (n-1) over the successful seeds; levels averaged arithmetically in dB";
  Json scenarios = Json::object();
  for (const std::string& name : input.scenarios) {
    scenarios[name] = ScenarioJson(name, input, summaries);
  }
  s["scenarios"] = std::move(scenarios);
  if (input.calibration) {
    Json cal = Json::object();
    for (const CalibrationPeriod& p : input.calibration->periods) cal[p.name] = p.mean_level_dba;
    s["calibration"] = std::move(cal);
    s["calibration_method"] = input.calibration->method;
  } else {
    s["calibration"] = nullptr;
  }
  Json anomalies = Json::object();
  std::vector<std::string> failed;
  for (std::size_t i = 0; i < input.runs.size(); ++i) {
    const RunEntry& r = input.runs[i];
    if (!r.ok) {
      failed.push_back(r.dir.substr(r.dir.rfind('/') + 1));
      continue;
    }
    for (const auto& [k, v] : summaries[i].anomalies) {
      if (!anomalies.contains(k)) anomalies[k] = 0;
      anomalies[k] = anomalies[k].get<std::int64_t>() + v;
    }
  }
  s["anomalies"] = std::move(anomalies);
  s["failed_runs"] = failed;
  if (input.setup) s["setup"] = SetupJson(*input.setup);
  if (input.stations) s["calibration_stations"] = StationCalibrationJson(input);
  return s.dump(2) + "\n";
}

std::string SummaryRunsCsv(const SummaryInput& input, const std::vector<RunSummary>& summaries) {
  std::string out =
      "scenario,seed,ok,leq_24h_dba,leq_day_dba,leq_evening_dba,leq_night_dba,"
      "speed_car_24h_kmh,speed_hgv_24h_kmh,speed_all_24h_kmh,teleports,dir,error\n";
  const RunSummary none;
  for (std::size_t i = 0; i < input.runs.size(); ++i) {
    const RunEntry& r = input.runs[i];
    const RunSummary& run = r.ok ? summaries[i] : none;
    std::string teleports;
    for (const auto& [k, v] : run.anomalies) {
      if (k == "teleports") teleports = fmt::format("{}", v);
    }
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.scenario, r.seed,
                       r.ok ? "true" : "false", Fixed3(ValueOf(run.leq_dba, "24h")),
                       Fixed3(ValueOf(run.leq_dba, "day")), Fixed3(ValueOf(run.leq_dba, "evening")),
                       Fixed3(ValueOf(run.leq_dba, "night")), Fixed3(SpeedOf(run, "car", "24h")),
                       Fixed3(SpeedOf(run, "hgv", "24h")), Fixed3(SpeedOf(run, "all", "24h")),
                       teleports, r.dir, CsvField(r.error));
  }
  return out;
}

}  // namespace noisevsl::results
