// Parsing, evaluation and JSON output of one propagation case (noisevsl propagation).
#include "noisevsl/acoustics/propagation_case.h"

#include <fmt/core.h>

#include <string>
#include <utility>

#include "acoustics/json_input.h"
#include "noisevsl/common/text.h"

namespace noisevsl::acoustics {
namespace {

using json_input::CheckKeys;
using json_input::json;
using json_input::OptNumber;
using json_input::Shown;
using json_input::TypeName;

Status Bad(std::string msg) { return Status::InvalidInput(std::move(msg)); }

Result<const json*> Member(const json& obj, std::string_view key, bool required,
                           std::string_view expected) {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) return Bad(fmt::format("{}: missing; expected {}", key, expected));
    return static_cast<const json*>(nullptr);
  }
  return &*it;
}

Status ReadPoint(const json& root, std::string_view key, ProfilePoint& out) {
  auto m = Member(root, key, true, "an object {distance_m, z_m}");
  if (!m.ok()) return m.status();
  const json& j = **m;
  const std::string k(key);
  if (!j.is_object()) return Bad(fmt::format("{}: expected an object, got {}", k, TypeName(j)));
  NOISEVSL_RETURN_IF_ERROR(CheckKeys(j, k, {"distance_m", "z_m"}));
  NOISEVSL_RETURN_IF_ERROR(
      OptNumber(j, k, "distance_m", out.d_m, -kMaxAbsDistanceM, kMaxAbsDistanceM, false, true));
  return OptNumber(j, k, "z_m", out.z_m, -kMaxAbsHeightM, kMaxAbsHeightM, false, true);
}

// An array of at most max_items arrays of exactly `width` numbers, column c in ranges[c].
Status ReadRows(const json& root, std::string_view key, std::size_t width, std::size_t max_items,
                std::span<const std::pair<double, double>> ranges,
                std::vector<std::array<double, 3>>& out) {
  const std::string expected =
      fmt::format("an array of [{}] rows", width == 2 ? "d_m, z_m" : "from_m, to_m, G");
  auto m = Member(root, key, true, expected);
  if (!m.ok()) return m.status();
  const json& j = **m;
  if (!j.is_array()) return Bad(fmt::format("{}: expected {}, got {}", key, expected, Shown(j)));
  if (j.size() > max_items) {
    return Bad(fmt::format("{}: at most {} rows, got {}", key, max_items, j.size()));
  }
  for (std::size_t n = 0; n < j.size(); ++n) {
    const json& row = j[n];
    if (!row.is_array() || row.size() != width) {
      return Bad(fmt::format("{}[{}]: expected an array of {} numbers, got {}", key, n, width,
                             row.is_array() ? fmt::format("{} values", row.size()) : Shown(row)));
    }
    std::array<double, 3> v{};
    for (std::size_t c = 0; c < width; ++c) {
      const json& x = row[c];
      const auto [lo, hi] = ranges[c];
      if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < lo ||
          x.get<double>() > hi) {
        return Bad(fmt::format("{}[{}][{}]: expected a number in [{:g}, {:g}], got {}", key, n, c,
                               lo, hi, Shown(x)));
      }
      v[c] = x.get<double>();
    }
    out.push_back(v);
  }
  return Status::Ok();
}

Result<PropagationCase> ParseRoot(const json& root) {
  if (!root.is_object()) return Bad(fmt::format("expected a JSON object, got {}", TypeName(root)));
  NOISEVSL_RETURN_IF_ERROR(CheckKeys(root, "",
                                     {"source", "receiver", "terrain", "ground", "source_ground_g",
                                      "screens", "atmosphere", "p_favourable", "lw_db"}));
  PropagationCase c;
  PropagationPath& p = c.path;
  NOISEVSL_RETURN_IF_ERROR(ReadPoint(root, "source", p.source));
  NOISEVSL_RETURN_IF_ERROR(ReadPoint(root, "receiver", p.receiver));
  std::vector<std::array<double, 3>> rows;
  const std::array<std::pair<double, double>, 2> terrain_limits{
      {{-kMaxAbsDistanceM, kMaxAbsDistanceM}, {-kMaxAbsHeightM, kMaxAbsHeightM}}};
  NOISEVSL_RETURN_IF_ERROR(ReadRows(root, "terrain", 2, kMaxTerrainPoints, terrain_limits, rows));
  for (const auto& r : rows) p.terrain.push_back({r[0], r[1]});
  rows.clear();
  const std::array<std::pair<double, double>, 3> ground_limits{
      {{-kMaxAbsDistanceM, kMaxAbsDistanceM}, {-kMaxAbsDistanceM, kMaxAbsDistanceM}, {0.0, 1.0}}};
  NOISEVSL_RETURN_IF_ERROR(ReadRows(root, "ground", 3, kMaxGroundSpans, ground_limits, rows));
  for (const auto& r : rows) p.ground.push_back({r[0], r[1], r[2]});
  NOISEVSL_RETURN_IF_ERROR(
      OptNumber(root, "", "source_ground_g", p.source_ground_g, 0, 1, false, true));
  if (auto it = root.find("screens"); it != root.end()) {
    if (!it->is_array()) {
      return Bad(
          fmt::format("screens: expected an array of {{distance_m, top_z_m}}, got {}", Shown(*it)));
    }
    if (it->size() > kMaxScreens) {
      return Bad(fmt::format("screens: at most {} screens, got {}", kMaxScreens, it->size()));
    }
    for (std::size_t n = 0; n < it->size(); ++n) {
      const json& s = (*it)[n];
      const std::string path = fmt::format("screens[{}]", n);
      if (!s.is_object()) return Bad(fmt::format("{}: expected an object, got {}", path, Shown(s)));
      NOISEVSL_RETURN_IF_ERROR(CheckKeys(s, path, {"distance_m", "top_z_m"}));
      Screen sc;
      NOISEVSL_RETURN_IF_ERROR(OptNumber(s, path, "distance_m", sc.distance_m, -kMaxAbsDistanceM,
                                         kMaxAbsDistanceM, false, true));
      NOISEVSL_RETURN_IF_ERROR(
          OptNumber(s, path, "top_z_m", sc.top_z_m, -kMaxAbsHeightM, kMaxAbsHeightM, false, true));
      p.screens.push_back(sc);
    }
  }
  if (auto it = root.find("atmosphere"); it != root.end()) {
    if (!it->is_object())
      return Bad(fmt::format("atmosphere: expected an object, got {}", TypeName(*it)));
    NOISEVSL_RETURN_IF_ERROR(
        CheckKeys(*it, "atmosphere", {"temperature_c", "humidity_pct", "pressure_pa"}));
    Atmosphere& a = c.atmosphere;
    NOISEVSL_RETURN_IF_ERROR(OptNumber(*it, "atmosphere", "temperature_c", a.temperature_c,
                                       kMinAtmTemperatureC, kMaxAtmTemperatureC, false, false));
    NOISEVSL_RETURN_IF_ERROR(OptNumber(*it, "atmosphere", "humidity_pct", a.humidity_pct,
                                       kMinHumidityPct, kMaxHumidityPct, false, false));
    NOISEVSL_RETURN_IF_ERROR(OptNumber(*it, "atmosphere", "pressure_pa", a.pressure_pa,
                                       kMinPressurePa, kMaxPressurePa, false, false));
  }
  NOISEVSL_RETURN_IF_ERROR(OptNumber(root, "", "p_favourable", c.p_favourable, 0, 1, false, true));
  auto lw = Member(root, "lw_db", true, fmt::format("an array of {} band levels", kBands));
  if (!lw.ok()) return lw.status();
  const json& l = **lw;
  if (!l.is_array() || l.size() != static_cast<std::size_t>(kBands)) {
    return Bad(fmt::format("lw_db: expected an array of {} numbers (63 Hz..8 kHz), got {}", kBands,
                           l.is_array() ? fmt::format("{} values", l.size()) : Shown(l)));
  }
  for (int i = 0; i < kBands; ++i) {
    const json& x = l[static_cast<std::size_t>(i)];
    if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < kMinCaseLwDb ||
        x.get<double>() > kMaxCaseLwDb) {
      return Bad(fmt::format("lw_db[{}]: expected a number in [{:g}, {:g}], got {}", i,
                             kMinCaseLwDb, kMaxCaseLwDb, Shown(x)));
    }
    c.lw_db[i] = x.get<double>();
  }
  NOISEVSL_RETURN_IF_ERROR(ValidatePath(p));
  NOISEVSL_RETURN_IF_ERROR(ValidateAtmosphere(c.atmosphere));
  return c;
}

json Bands(const BandLevels& b) {
  json a = json::array();
  for (double v : b) a.push_back(v + 0.0);  // + 0.0: no "-0.0" in the output
  return a;
}

}  // namespace

Result<PropagationCase> ParsePropagationCase(std::string_view json_text,
                                             std::string_view source_name) {
  const std::string src = EscapeInput(source_name, json_input::kMaxPathChars);
  auto parsed = json_input::ParseStrict(json_text, source_name);
  if (!parsed.ok()) return parsed.status();
  try {
    auto c = ParseRoot(*parsed);
    if (!c.ok()) return c.status().WithContext(src);
    return c;
  } catch (const json::exception& e) {  // defensive: every access above is type-checked
    return Bad(fmt::format("{}: {}", src, EscapeInput(e.what(), 200)));
  }
}

Result<PropagationResult> EvaluatePropagationCase(const PropagationCase& c) {
  auto a = ComputeAttenuation(c.path, c.atmosphere);
  if (!a.ok()) return a.status();
  PropagationResult r;
  r.attenuation = *a;
  r.levels = ReceiverLevels(c.lw_db, r.attenuation, c.p_favourable);
  return r;
}

std::string PropagationResultToJson(const PropagationResult& r) {
  json out;  // sorted by key: deterministic
  json bands = json::array();
  for (int f : kBandCentresHz) bands.push_back(f);
  out["bands_hz"] = bands;
  const PathAttenuation& a = r.attenuation;
  out["a_div_db"] = Bands(a.a_div_db);
  out["a_atm_db"] = Bands(a.a_atm_db);
  out["homogeneous"] = {{"a_boundary_db", Bands(a.a_boundary_h_db)},
                        {"l_db", Bands(r.levels.l_h_db)}};
  out["favourable"] = {{"a_boundary_db", Bands(a.a_boundary_f_db)},
                       {"l_db", Bands(r.levels.l_f_db)}};
  out["l_db"] = Bands(r.levels.l_db);
  out["la_dba"] = Bands(r.levels.la_dba);
  return out.dump(2) + "\n";
}

}  // namespace noisevsl::acoustics
