#include "noisevsl/report/paper.h"

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "noisevsl/common/embedded.h"

namespace noisevsl::report {
namespace {

using Json = nlohmann::json;

// Thrown inside this file only, turned into a Status at the API edge.
struct PathError {
  std::string message;
};

const Json& At(const Json& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) throw PathError{path + "." + key + ": missing"};
  return j.at(key);
}

double Num(const Json& j, const std::string& path) {
  if (!j.is_number()) throw PathError{path + ": expected a number"};
  return j.get<double>();
}

std::string Str(const Json& j, const std::string& key, const std::string& path) {
  const Json& v = At(j, key, path);
  if (!v.is_string()) throw PathError{path + "." + key + ": expected a string"};
  return v.get<std::string>();
}

std::map<std::string, double> NumMap(const Json& j, const std::string& path) {
  if (!j.is_object()) throw PathError{path + ": expected an object"};
  std::map<std::string, double> out;
  for (const auto& [k, v] : j.items()) out[k] = Num(v, fmt::format("{}.{}", path, k));
  return out;
}

}  // namespace

std::optional<double> Lookup(const std::map<std::string, double>& m, const std::string& key) {
  auto it = m.find(key);
  if (it == m.end()) return std::nullopt;
  return it->second;
}

Result<PaperResults> ParsePaperResults(std::string_view json_text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(json_text.begin(), json_text.end());
  } catch (const Json::parse_error& e) {
    return Status::InvalidInput(fmt::format("{}: not valid JSON: {}", name, e.what()));
  }
  PaperResults p;
  try {
    const std::string r = name + ":";
    const Json& src = At(root, "source", r);
    p.title = Str(src, "title", r + "source");
    p.venue = Str(src, "venue", r + "source");
    p.demand = Str(src, "demand", r + "source");
    p.seeds = static_cast<int>(Num(At(src, "seeds", r + "source"), r + "source.seeds"));

    const Json& t3 = At(root, "table3", r);
    p.table3_cite = Str(t3, "cite", r + "table3");
    p.leq_24h_dba = NumMap(At(t3, "leq_24h_dba", r + "table3"), r + "table3.leq_24h_dba");
    p.delta_leq_dba = NumMap(At(t3, "delta_leq_dba", r + "table3"), r + "table3.delta_leq_dba");
    for (const auto& [cls, cj] : At(t3, "speed_kmh", r + "table3").items()) {
      p.speed_kmh[cls] = NumMap(cj, fmt::format("{}table3.speed_kmh.{}", r, cls));
    }

    const Json& t4 = At(root, "table4", r);
    p.table4_cite = Str(t4, "cite", r + "table4");
    for (const auto& [period, pj] : At(t4, "periods", r + "table4").items()) {
      const std::string pp = fmt::format("{}table4.periods.{}", r, period);
      p.period_leq_dba[period] = NumMap(At(pj, "leq_dba", pp), pp + ".leq_dba");
      p.period_speed_kmh[period] = NumMap(At(pj, "speed_kmh", pp), pp + ".speed_kmh");
    }

    const Json& t5 = At(root, "table5", r);
    p.table5_cite = Str(t5, "cite", r + "table5");
    p.transitions_cite = Str(t5, "transitions_cite", r + "table5");
    for (const auto& [period, arr] : At(t5, "share_pct", r + "table5").items()) {
      const std::string pp = fmt::format("{}table5.share_pct.{}", r, period);
      if (!arr.is_array()) throw PathError{pp + ": expected an array"};
      for (std::size_t k = 0; k < arr.size(); ++k) {
        p.stage_share_pct[period].push_back(Num(arr[k], fmt::format("{}[{}]", pp, k)));
      }
    }
    p.transitions = NumMap(At(t5, "transitions", r + "table5"), r + "table5.transitions");

    const Json& st = At(root, "stability", r);
    p.stability_cite = Str(st, "cite", r + "stability");
    for (const char* cls : {"car", "hgv"}) {
      const Json& cj = At(st, cls, r + "stability");
      for (const auto& [metric, mj] : cj.items()) {
        p.stability[cls][metric] = NumMap(mj, fmt::format("{}stability.{}.{}", r, cls, metric));
      }
    }

    const Json& cal = At(root, "calibration", r);
    p.calibration_cite = Str(cal, "cite", r + "calibration");
    p.calibration_mean_level_dba =
        NumMap(At(cal, "mean_level_dba", r + "calibration"), r + "calibration.mean_level_dba");
    p.delta_l_db = Num(At(cal, "delta_l_db", r + "calibration"), r + "calibration.delta_l_db");

    const Json& h = At(root, "headline", r);
    p.headline_cite = Str(h, "cite", r + "headline");
    p.s2_minus_s3_speed_kmh =
        Num(At(h, "s2_minus_s3_speed_kmh", r + "headline"), r + "headline.s2_minus_s3_speed_kmh");
  } catch (const PathError& e) {
    return Status::InvalidInput(e.message);
  } catch (const Json::exception& e) {
    return Status::InvalidInput(fmt::format("{}: {}", name, e.what()));
  }
  return p;
}

Result<PaperResults> EmbeddedPaperResults() {
  auto parsed = ParsePaperResults(embedded::PaperResultsJson(), "data/paper/paper_results.json");
  if (!parsed.ok()) return Status::Internal("embedded " + parsed.status().message());
  return parsed;
}

}  // namespace noisevsl::report
