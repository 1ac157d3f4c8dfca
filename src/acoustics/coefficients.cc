// Parsing of the CNOSSOS-EU coefficient file (data/cnossos/coefficients.json).
#include "noisevsl/acoustics/coefficients.h"

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "noisevsl/common/embedded.h"

namespace noisevsl::acoustics {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 15> kDirectiveSurfaces = {
    "DEF",  "NL01", "NL02", "NL03", "NL04", "NL05", "NL06", "NL07",
    "NL08", "NL09", "NL10", "NL11", "NL12", "NL13", "NL14"};

// Small helpers that read one typed value and name the key path on failure.
class Reader {
 public:
  Status Number(const json& parent, std::string_view key, const std::string& path, double& out) {
    auto it = parent.find(key);
    if (it == parent.end() || !it->is_number()) {
      return Status::Internal(fmt::format("{}.{}: expected a number", path, key));
    }
    out = it->get<double>();
    return Status::Ok();
  }
  Status Bands(const json& parent, std::string_view key, const std::string& path, BandLevels& out) {
    auto it = parent.find(key);
    if (it == parent.end() || !it->is_array() || it->size() != kBands) {
      return Status::Internal(
          fmt::format("{}.{}: expected an array of {} numbers", path, key, kBands));
    }
    for (int i = 0; i < kBands; ++i) {
      if (!(*it)[i].is_number()) {
        return Status::Internal(fmt::format("{}.{}[{}]: expected a number", path, key, i));
      }
      out[i] = (*it)[i].get<double>();
    }
    return Status::Ok();
  }
  static Result<const json*> Object(const json& parent, std::string_view key,
                                    const std::string& path) {
    auto it = parent.find(key);
    if (it == parent.end() || !it->is_object()) {
      return Status::Internal(
          fmt::format("{}{}{}: expected an object", path, path.empty() ? "" : ".", key));
    }
    return &*it;
  }
};

Status ParseSet(const json& root, std::string_view key, CoefficientSetTables& out) {
  Reader r;
  auto set = Reader::Object(root, key, "");
  if (!set.ok()) return set.status();
  const std::string sp(key);
  if (auto it = (*set)->find("label"); it != (*set)->end() && it->is_string())
    out.label = it->get<std::string>();
  auto vehicles = Reader::Object(**set, "vehicles", sp);
  if (!vehicles.ok()) return vehicles.status();
  for (Category c : kAllCategories) {
    const std::string vp = fmt::format("{}.vehicles", sp);
    auto v = Reader::Object(**vehicles, CategoryName(c), vp);
    if (!v.ok()) return v.status();
    const std::string cp = fmt::format("{}.{}", vp, CategoryName(c));
    VehicleCoefficients& vc = out.vehicles[Index(c)];
    NOISEVSL_RETURN_IF_ERROR(r.Bands(**v, "AR", cp, vc.ar));
    NOISEVSL_RETURN_IF_ERROR(r.Bands(**v, "BR", cp, vc.br));
    NOISEVSL_RETURN_IF_ERROR(r.Bands(**v, "AP", cp, vc.ap));
    NOISEVSL_RETURN_IF_ERROR(r.Bands(**v, "BP", cp, vc.bp));
    auto crcp = Reader::Object(**v, "CR_CP", cp);
    if (!crcp.ok()) return crcp.status();
    const std::array<std::string_view, 2> kJunctionKeys = {"k1_crossing", "k2_roundabout"};
    for (int k = 0; k < 2; ++k) {
      auto j = Reader::Object(**crcp, kJunctionKeys[k], cp + ".CR_CP");
      if (!j.ok()) return j.status();
      const std::string jp = fmt::format("{}.CR_CP.{}", cp, kJunctionKeys[k]);
      NOISEVSL_RETURN_IF_ERROR(r.Number(**j, "CR", jp, vc.cr[k]));
      NOISEVSL_RETURN_IF_ERROR(r.Number(**j, "CP", jp, vc.cp[k]));
    }
  }
  auto surfaces = Reader::Object(**set, "road_surfaces", sp);
  if (!surfaces.ok()) return surfaces.status();
  for (const auto& [name, s] : (*surfaces)->items()) {
    const std::string spath = fmt::format("{}.road_surfaces.{}", sp, name);
    if (!s.is_object()) return Status::Internal(spath + ": expected an object");
    SurfaceCoefficients sc;
    sc.name = name;
    if (auto it = s.find("description"); it != s.end() && it->is_string())
      sc.description = it->get<std::string>();
    NOISEVSL_RETURN_IF_ERROR(r.Number(s, "vmin_kmh", spath, sc.vmin_kmh));
    NOISEVSL_RETURN_IF_ERROR(r.Number(s, "vmax_kmh", spath, sc.vmax_kmh));
    auto alpha = Reader::Object(s, "alpha", spath);
    if (!alpha.ok()) return alpha.status();
    auto beta = Reader::Object(s, "beta", spath);
    if (!beta.ok()) return beta.status();
    for (Category c : kAllCategories) {
      NOISEVSL_RETURN_IF_ERROR(
          r.Bands(**alpha, CategoryName(c), spath + ".alpha", sc.alpha[Index(c)]));
      NOISEVSL_RETURN_IF_ERROR(
          r.Number(**beta, CategoryName(c), spath + ".beta", sc.beta[Index(c)]));
    }
    sc.in_directive = false;
    for (std::string_view d : kDirectiveSurfaces) sc.in_directive = sc.in_directive || d == name;
    out.surfaces.push_back(std::move(sc));
  }
  return Status::Ok();
}

}  // namespace

const SurfaceCoefficients* CnossosCoefficients::FindSurface(CoefficientSet s,
                                                            std::string_view name) const {
  for (const SurfaceCoefficients& sc : Set(s).surfaces) {
    if (sc.name == name) return &sc;
  }
  return nullptr;
}

std::span<const std::string_view> DirectiveSurfaceNames() { return kDirectiveSurfaces; }

Result<CnossosCoefficients> ParseCnossosCoefficients(std::string_view json_text) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    return Status::Internal(fmt::format("coefficients.json: {}", e.what()));
  }
  if (!root.is_object()) return Status::Internal("coefficients.json: expected an object");
  CnossosCoefficients c;
  Reader r;
  NOISEVSL_RETURN_IF_ERROR(r.Bands(root, "a_weighting_db", "", c.a_weighting_db));
  NOISEVSL_RETURN_IF_ERROR(r.Number(root, "reference_speed_kmh", "", c.reference_speed_kmh));
  NOISEVSL_RETURN_IF_ERROR(
      r.Number(root, "reference_temperature_c", "", c.reference_temperature_c));
  NOISEVSL_RETURN_IF_ERROR(r.Number(root, "minimum_speed_kmh", "", c.minimum_speed_kmh));
  auto k = Reader::Object(root, "temperature_K_db_per_degC", "");
  if (!k.ok()) return k.status();
  for (Category cat : kAllCategories) {
    NOISEVSL_RETURN_IF_ERROR(
        r.Number(**k, CategoryName(cat), "temperature_K_db_per_degC", c.temperature_k[Index(cat)]));
  }
  auto stud = Reader::Object(root, "studded_tyres_cat1", "");
  if (!stud.ok()) return stud.status();
  NOISEVSL_RETURN_IF_ERROR(r.Bands(**stud, "a", "studded_tyres_cat1", c.studded_a));
  NOISEVSL_RETURN_IF_ERROR(r.Bands(**stud, "b", "studded_tyres_cat1", c.studded_b));
  auto clamp = (*stud)->find("speed_clamp_kmh");
  if (clamp == (*stud)->end() || !clamp->is_array() || clamp->size() != 2 ||
      !(*clamp)[0].is_number() || !(*clamp)[1].is_number()) {
    return Status::Internal("studded_tyres_cat1.speed_clamp_kmh: expected [vmin, vmax]");
  }
  c.studded_vmin_kmh = (*clamp)[0].get<double>();
  c.studded_vmax_kmh = (*clamp)[1].get<double>();
  NOISEVSL_RETURN_IF_ERROR(
      ParseSet(root, "set_2015", c.sets[static_cast<int>(CoefficientSet::k2015)]));
  NOISEVSL_RETURN_IF_ERROR(
      ParseSet(root, "set_2021", c.sets[static_cast<int>(CoefficientSet::k2021)]));
  for (const CoefficientSetTables& set : c.sets) {
    for (std::string_view name : kDirectiveSurfaces) {
      bool found = false;
      for (const auto& s : set.surfaces) found = found || s.name == name;
      if (!found)
        return Status::Internal(fmt::format("coefficients.json: surface {} missing", name));
    }
  }
  return c;
}

const Result<CnossosCoefficients>& EmbeddedCnossosCoefficients() {
  static const Result<CnossosCoefficients> kParsed =
      ParseCnossosCoefficients(embedded::CnossosCoefficientsJson());
  return kParsed;
}

}  // namespace noisevsl::acoustics
