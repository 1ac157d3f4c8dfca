// Parsing, evaluation and JSON output of one emission case (noisevsl emission --input).
#include "noisevsl/acoustics/emission_case.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "acoustics/json_input.h"
#include "noisevsl/acoustics/levels.h"
#include "noisevsl/common/text.h"

namespace noisevsl::acoustics {
namespace {

using json_input::CheckKeys;
using json_input::json;
using json_input::OptNumber;
using json_input::Shown;
using json_input::TypeName;
constexpr std::size_t kMaxPathChars = json_input::kMaxPathChars;

Result<const json*> OptObject(const json& obj, std::string_view key) {
  auto it = obj.find(key);
  if (it == obj.end()) return static_cast<const json*>(nullptr);
  if (!it->is_object())
    return Status::InvalidInput(fmt::format("{}: expected an object, got {}", key, TypeName(*it)));
  return &*it;
}

// The road of a case: coefficients, surface, temperature, slope, junction, studded tyres.
Status ParseCaseRoad(const json& root, EmissionCase& c) {
  if (auto it = root.find("coefficients"); it != root.end()) {
    std::string name;
    if (it->is_string())
      name = it->get<std::string>();
    else if (it->is_number_integer())
      name = std::to_string(it->get<long long>());
    auto set = ParseCoefficientSet(name);
    if (!set)
      return Status::InvalidInput(
          fmt::format("coefficients: expected \"2015\" or \"2021\", got {}", Shown(*it)));
    c.coefficients = *set;
  }
  if (auto it = root.find("surface"); it != root.end()) {
    if (!it->is_string())
      return Status::InvalidInput(fmt::format("surface: expected a string, got {}", TypeName(*it)));
    c.road.surface = it->get<std::string>();
    // Every surface name is a safe name; anything else is refused here, quoted, before the
    // model's own message (which repeats the name) could carry raw input bytes.
    if (!IsSafeName(c.road.surface)) {
      return Status::InvalidInput(fmt::format(
          "surface: expected \"DEF\" or \"NL01\"..\"NL14\", got {}", QuoteInput(c.road.surface)));
    }
  }
  NOISEVSL_RETURN_IF_ERROR(OptNumber(root, "", "temperature_c", c.road.temperature_c,
                                     kMinTemperatureC, kMaxTemperatureC, false, false));
  NOISEVSL_RETURN_IF_ERROR(OptNumber(root, "", "slope_percent", c.road.slope_percent,
                                     kMinSlopePercent, kMaxSlopePercent, false, false));
  if (auto it = root.find("two_way"); it != root.end()) {
    if (!it->is_boolean())
      return Status::InvalidInput(
          fmt::format("two_way: expected true or false, got {}", Shown(*it)));
    c.road.slope_direction = it->get<bool>() ? SlopeDirection::kTwoWay : SlopeDirection::kOneWay;
  }
  auto junction = OptObject(root, "junction");
  if (!junction.ok()) return junction.status();
  if (*junction != nullptr) {
    const json& j = **junction;
    NOISEVSL_RETURN_IF_ERROR(CheckKeys(j, "junction", {"type", "distance_m"}));
    auto t = j.find("type");
    // "none" as in the configuration's acoustics.junction (then distance_m is optional).
    if (t == j.end() || !t->is_string() ||
        (*t != "none" && *t != "crossing" && *t != "roundabout")) {
      return Status::InvalidInput(
          fmt::format("junction.type: expected \"none\", \"crossing\" or \"roundabout\", got {}",
                      t == j.end() ? std::string("nothing") : Shown(*t)));
    }
    c.road.junction = *t == "none"       ? JunctionType::kNone
                      : *t == "crossing" ? JunctionType::kCrossing
                                         : JunctionType::kRoundabout;
    NOISEVSL_RETURN_IF_ERROR(OptNumber(j, "junction", "distance_m", c.road.junction_distance_m, 0,
                                       kMaxJunctionDistanceM, false,
                                       c.road.junction != JunctionType::kNone));
  }
  auto studded = OptObject(root, "studded_tyres");
  if (!studded.ok()) return studded.status();
  if (*studded != nullptr) {
    const json& s = **studded;
    NOISEVSL_RETURN_IF_ERROR(CheckKeys(s, "studded_tyres", {"months", "fraction"}));
    NOISEVSL_RETURN_IF_ERROR(OptNumber(s, "studded_tyres", "months", c.road.studded_months, 0,
                                       kMaxStuddedMonths, false, true));
    NOISEVSL_RETURN_IF_ERROR(OptNumber(s, "studded_tyres", "fraction", c.road.studded_fraction, 0,
                                       kMaxStuddedFraction, false, true));
  }
  return Status::Ok();
}

// The case's traffic: one {category, flow_vph, speed_kmh} per category.
Status ParseCaseTraffic(const json& root, EmissionCase& c) {
  auto traffic = root.find("traffic");
  if (traffic == root.end())
    return Status::InvalidInput(
        "traffic: missing; expected an array of {category, flow_vph, speed_kmh}");
  if (!traffic->is_array() || traffic->empty()) {
    return Status::InvalidInput(
        fmt::format("traffic: expected a non-empty array, got {}",
                    traffic->is_array() ? std::string("an empty array") : Shown(*traffic)));
  }
  std::array<int, kCategories> seen;
  seen.fill(-1);
  for (std::size_t n = 0; n < traffic->size(); ++n) {
    const json& t = (*traffic)[n];
    const std::string path = fmt::format("traffic[{}]", n);
    if (!t.is_object())
      return Status::InvalidInput(fmt::format("{}: expected an object, got {}", path, TypeName(t)));
    NOISEVSL_RETURN_IF_ERROR(CheckKeys(t, path, {"category", "flow_vph", "speed_kmh"}));
    auto cat_it = t.find("category");
    std::optional<Category> cat;
    if (cat_it != t.end() && cat_it->is_string()) cat = ParseCategory(cat_it->get<std::string>());
    if (!cat) {
      return Status::InvalidInput(
          fmt::format("{}.category: expected one of \"1\", \"2\", \"3\", \"4a\", \"4b\", got {}",
                      path, cat_it == t.end() ? std::string("nothing") : Shown(*cat_it)));
    }
    if (seen[Index(*cat)] >= 0) {
      return Status::InvalidInput(fmt::format(
          "{}.category: duplicate category \"{}\" (also traffic[{}]); give one entry per "
          "category with its total flow and mean speed",
          path, CategoryName(*cat), seen[Index(*cat)]));
    }
    seen[Index(*cat)] = static_cast<int>(n);
    CategoryFlow f{*cat, 0, 0};
    NOISEVSL_RETURN_IF_ERROR(OptNumber(t, path, "flow_vph", f.flow_vph, 0, 1e6, false, true));
    NOISEVSL_RETURN_IF_ERROR(OptNumber(t, path, "speed_kmh", f.speed_kmh, 0, 300, true, true));
    c.traffic.push_back(f);
  }
  return Status::Ok();
}

Result<EmissionCase> ParseRoot(const json& root) {
  if (!root.is_object())
    return Status::InvalidInput(fmt::format("expected a JSON object, got {}", TypeName(root)));
  NOISEVSL_RETURN_IF_ERROR(CheckKeys(root, "",
                                     {"coefficients", "surface", "temperature_c", "slope_percent",
                                      "two_way", "junction", "studded_tyres", "traffic"}));
  EmissionCase c;
  NOISEVSL_RETURN_IF_ERROR(ParseCaseRoad(root, c));
  NOISEVSL_RETURN_IF_ERROR(ParseCaseTraffic(root, c));
  // Road conditions: the model's own validation (surface names etc.).
  auto model = EmissionModel::Create(c.coefficients, c.road);
  if (!model.ok()) return model.status();
  return c;
}

json Levels(const BandLevels& b) {
  json a = json::array();
  for (double v : b) a.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return a;
}
json Level(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

Result<EmissionCase> ParseEmissionCase(std::string_view json_text, std::string_view source_name) {
  const std::string src = EscapeInput(source_name, kMaxPathChars);
  auto parsed = json_input::ParseStrict(json_text, source_name);
  if (!parsed.ok()) return parsed.status();
  const json& root = *parsed;
  try {
    auto c = ParseRoot(root);
    if (!c.ok()) return c.status().WithContext(src);
    return c;
  } catch (const json::exception& e) {  // defensive: every access above is type-checked
    return Status::InvalidInput(fmt::format("{}: {}", src, EscapeInput(e.what(), 200)));
  }
}

Result<EmissionResult> EvaluateEmissionCase(const EmissionCase& c) {
  auto model = EmissionModel::Create(c.coefficients, c.road);
  if (!model.ok()) return model.status();
  EmissionResult r;
  r.coefficients = c.coefficients;
  r.surface = c.road.surface;
  r.surface_vmin_kmh = model->surface_vmin_kmh();
  r.surface_vmax_kmh = model->surface_vmax_kmh();
  r.lw_line_db = model->LineLwTotal(c.traffic);
  r.lw_line_dba = model->LineLwATotal(c.traffic);
  for (const CategoryFlow& f : c.traffic) {
    CategoryEmission e;
    e.category = f.category;
    e.speed_used_kmh = std::max(f.speed_kmh, 20.0);
    e.in_surface_speed_range = model->InSurfaceSpeedRange(e.speed_used_kmh);
    e.lw_vehicle_db = model->VehicleLw(f.category, f.speed_kmh);
    e.lw_vehicle_dba = model->VehicleLwA(f.category, f.speed_kmh);
    e.lw_line_db = model->LineLw(f.category, f.flow_vph, f.speed_kmh);
    e.lw_line_dba = model->LineLwA(f.category, f.flow_vph, f.speed_kmh);
    r.categories.push_back(e);
  }
  return r;
}

std::string EmissionResultToJson(const EmissionResult& r) {
  json out;  // nlohmann's default object is sorted by key: deterministic
  json bands = json::array();
  for (int f : kBandCentresHz) bands.push_back(f);
  out["bands_hz"] = bands;
  out["coefficients"] = std::string(CoefficientSetName(r.coefficients));
  out["surface"] = r.surface;
  out["surface_speed_range_kmh"] = json::array({r.surface_vmin_kmh, r.surface_vmax_kmh});
  out["lw_line_db"] = Levels(r.lw_line_db);
  out["lw_line_dba"] = Level(r.lw_line_dba);
  json cats = json::object();
  for (const CategoryEmission& e : r.categories) {
    json c;
    c["speed_used_kmh"] = e.speed_used_kmh;
    c["in_surface_speed_range"] = e.in_surface_speed_range;
    c["lw_vehicle_db"] = Levels(e.lw_vehicle_db);
    c["lw_vehicle_dba"] = Level(e.lw_vehicle_dba);
    c["lw_line_db"] = Levels(e.lw_line_db);
    c["lw_line_dba"] = Level(e.lw_line_dba);
    cats[std::string(CategoryName(e.category))] = c;
  }
  out["categories"] = cats;
  return out.dump(2) + "\n";
}

}  // namespace noisevsl::acoustics
