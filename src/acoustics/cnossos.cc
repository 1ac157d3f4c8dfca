// CNOSSOS-EU road source model, Directive 2002/49/EC Annex II §2.2 (see docs/acoustics.md).
#include "noisevsl/acoustics/cnossos.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "noisevsl/acoustics/coefficients.h"
#include "noisevsl/acoustics/levels.h"
#include "noisevsl/common/text.h"

namespace noisevsl::acoustics {
namespace {

constexpr double kMinSpeedKmh = 20.0;  // §2.2.3: below 20 km/h use the 20 km/h emission
constexpr double kVrefKmh = 70.0;
constexpr double kLn10Over10 = 2.302585092994045684 / 10.0;
constexpr double kMaxSlope = 12.0;  // the gradient formulas use min(12, |s|)

inline double Energy(double level_db) { return std::exp(level_db * kLn10Over10); }
inline double Db(double energy) { return energy > 0 ? 10.0 * std::log10(energy) : kSilenceDb; }
inline double Floor(double v) { return v < kMinSpeedKmh ? kMinSpeedKmh : v; }  // NaN stays NaN

struct Line {
  double g0, g1;
};
// §2.2.4 gradient correction for one driving direction, as g0 + g1·v (v in km/h).
Line GradientLine(Category c, double s) {
  switch (c) {
    case Category::k1:
      if (s < -6) return {std::min(kMaxSlope, -s) - 6.0, 0.0};
      if (s > 2) return {0.0, (std::min(kMaxSlope, s) - 2.0) / 1.5 / 100.0};
      return {0.0, 0.0};
    case Category::k2: {
      if (s < -4) {
        const double k = (std::min(kMaxSlope, -s) - 4.0) / 0.7 / 100.0;  // ·(v − 20)
        return {-20.0 * k, k};
      }
      if (s > 0) return {0.0, std::min(kMaxSlope, s) / 1.0 / 100.0};
      return {0.0, 0.0};
    }
    case Category::k3: {
      if (s < -4) {
        const double k = (std::min(kMaxSlope, -s) - 4.0) / 0.5 / 100.0;  // ·(v − 10)
        return {-10.0 * k, k};
      }
      if (s > 0) return {0.0, std::min(kMaxSlope, s) / 0.8 / 100.0};
      return {0.0, 0.0};
    }
    case Category::k4a:
    case Category::k4b:
      return {0.0, 0.0};
  }
  return {0.0, 0.0};
}

std::string SurfaceList() {
  std::string out;
  for (std::string_view n : DirectiveSurfaceNames()) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

std::string_view CategoryName(Category c) {
  switch (c) {
    case Category::k1:
      return "1";
    case Category::k2:
      return "2";
    case Category::k3:
      return "3";
    case Category::k4a:
      return "4a";
    case Category::k4b:
      return "4b";
  }
  return "?";
}

std::optional<Category> ParseCategory(std::string_view name) {
  for (Category c : kAllCategories) {
    if (CategoryName(c) == name) return c;
  }
  return std::nullopt;
}

std::string_view CoefficientSetName(CoefficientSet s) {
  return s == CoefficientSet::k2015 ? "2015" : "2021";
}

std::optional<CoefficientSet> ParseCoefficientSet(std::string_view name) {
  if (name == "2015") return CoefficientSet::k2015;
  if (name == "2021") return CoefficientSet::k2021;
  return std::nullopt;
}

Result<EmissionModel> EmissionModel::Create(CoefficientSet set, const RoadConditions& road) {
  const Result<CnossosCoefficients>& coef = EmbeddedCnossosCoefficients();
  if (!coef.ok()) return coef.status();
  const SurfaceCoefficients* surface = coef->FindSurface(set, road.surface);
  if (surface == nullptr || !surface->in_directive) {
    const std::string why = surface != nullptr
                                ? " is not a surface of the Directive (French Cerema 2016 surface)"
                                : " is unknown";
    return Status::InvalidInput(fmt::format("surface: {}{}; expected one of {}",
                                            QuoteInput(road.surface), why, SurfaceList()));
  }
  if (!(road.temperature_c >= kMinTemperatureC && road.temperature_c <= kMaxTemperatureC)) {
    return Status::InvalidInput(
        fmt::format("temperature_c: expected a number in [{}, {}] °C, got {}", kMinTemperatureC,
                    kMaxTemperatureC, road.temperature_c));
  }
  if (!(road.slope_percent >= kMinSlopePercent && road.slope_percent <= kMaxSlopePercent)) {
    return Status::InvalidInput(fmt::format(
        "slope_percent: expected a number in [{}, {}] (percent, positive uphill), got {}",
        kMinSlopePercent, kMaxSlopePercent, road.slope_percent));
  }
  if (!(road.studded_months >= 0.0 && road.studded_months <= kMaxStuddedMonths)) {
    return Status::InvalidInput(
        fmt::format("studded_tyres.months: expected a number in [0, {}], got {}", kMaxStuddedMonths,
                    road.studded_months));
  }
  if (!(road.studded_fraction >= 0.0 && road.studded_fraction <= kMaxStuddedFraction)) {
    return Status::InvalidInput(
        fmt::format("studded_tyres.fraction: expected a number in [0, {}], got {}",
                    kMaxStuddedFraction, road.studded_fraction));
  }
  if (road.junction != JunctionType::kNone &&
      !(road.junction_distance_m >= 0.0 && road.junction_distance_m <= kMaxJunctionDistanceM)) {
    return Status::InvalidInput(
        fmt::format("junction.distance_m: expected a number in [0, {}], got {}",
                    kMaxJunctionDistanceM, road.junction_distance_m));
  }

  EmissionModel m;
  m.set_ = set;
  m.road_ = road;
  m.two_way_ = road.slope_direction == SlopeDirection::kTwoWay;
  m.studded_ps_ = road.studded_fraction * road.studded_months / 12.0;
  m.studded_a_ = coef->studded_a;
  m.studded_b_ = coef->studded_b;
  m.studded_vmin_ = coef->studded_vmin_kmh;
  m.studded_vmax_ = coef->studded_vmax_kmh;
  m.surface_vmin_kmh_ = surface->vmin_kmh;
  m.surface_vmax_kmh_ = surface->vmax_kmh;

  // §2.2.4 acceleration: effect factor max(1 − |x|/100, 0); k = 1 crossing, k = 2 roundabout.
  const double jf = road.junction == JunctionType::kNone
                        ? 0.0
                        : std::max(1.0 - std::abs(road.junction_distance_m) / 100.0, 0.0);
  const int k = road.junction == JunctionType::kRoundabout ? 1 : 0;
  const CoefficientSetTables& tables = coef->Set(set);
  for (Category c : kAllCategories) {
    const int ci = Index(c);
    const VehicleCoefficients& vc = tables.vehicles[ci];
    PerCategory& pc = m.cat_[ci];
    pc.has_rolling = c == Category::k1 || c == Category::k2 || c == Category::k3;
    pc.studded = c == Category::k1 && m.studded_ps_ > 0;
    const double temperature =
        coef->temperature_k[ci] * (coef->reference_temperature_c - road.temperature_c);
    for (int i = 0; i < kBands; ++i) {
      const double alpha = surface->alpha[ci][i];
      pc.roll_a[i] = vc.ar[i] + alpha + vc.cr[k] * jf + temperature;
      pc.roll_b[i] = vc.br[i] + surface->beta[ci];
      // Propulsion: AP + BP·(v − vref)/vref; porous surfaces reduce it by min(α, 0).
      pc.prop_a[i] = vc.ap[i] - vc.bp[i] + std::min(alpha, 0.0) + vc.cp[k] * jf;
      pc.prop_b[i] = vc.bp[i] / kVrefKmh;
      pc.roll_a_w[i] = pc.roll_a[i] + coef->a_weighting_db[i];
      pc.prop_a_w[i] = pc.prop_a[i] + coef->a_weighting_db[i];
    }
    const Line up = GradientLine(c, road.slope_percent);
    const Line down = GradientLine(c, -road.slope_percent);
    pc.up = {up.g0, up.g1};
    pc.down = {down.g0, down.g1};
  }
  return m;
}

double EmissionModel::GradientDb(const PerCategory& pc, double v) const {
  const double up = pc.up.g0 + pc.up.g1 * v;
  if (!two_way_) return up;
  // Half the flow drives uphill (+s), half downhill (−s): energetic mean.
  const double down = pc.down.g0 + pc.down.g1 * v;
  if (up == 0.0 && down == 0.0) return 0.0;
  return Db(0.5 * Energy(up) + 0.5 * Energy(down));
}

double EmissionModel::StuddedDb(int band, double v) const {
  const double vs = std::clamp(v, studded_vmin_, studded_vmax_);
  const double delta = studded_a_[band] + studded_b_[band] * std::log10(vs / kVrefKmh);
  return 10.0 * std::log10((1.0 - studded_ps_) + studded_ps_ * Energy(delta));
}

void EmissionModel::BandEnergies(const PerCategory& pc, double v, bool a_weighted,
                                 BandLevels& rolling, BandLevels& propulsion) const {
  const BandLevels& ra = a_weighted ? pc.roll_a_w : pc.roll_a;
  const BandLevels& pa = a_weighted ? pc.prop_a_w : pc.prop_a;
  const double grad = GradientDb(pc, v);
  for (int i = 0; i < kBands; ++i) propulsion[i] = Energy(pa[i] + pc.prop_b[i] * v + grad);
  if (!pc.has_rolling) {
    rolling.fill(0.0);
    return;
  }
  const double lgv = std::log10(v / kVrefKmh);
  for (int i = 0; i < kBands; ++i) {
    double r = ra[i] + pc.roll_b[i] * lgv;
    if (pc.studded) r += StuddedDb(i, v);
    rolling[i] = Energy(r);
  }
}

double EmissionModel::VehicleEnergyA(const PerCategory& pc, double v) const {
  BandLevels r, p;
  BandEnergies(pc, v, /*a_weighted=*/true, r, p);
  double e = 0;
  for (int i = 0; i < kBands; ++i) e += r[i] + p[i];
  return e;
}

BandLevels EmissionModel::VehicleLw(Category c, double speed_kmh) const {
  BandLevels r, p, out;
  BandEnergies(cat_[Index(c)], Floor(speed_kmh), false, r, p);
  for (int i = 0; i < kBands; ++i) out[i] = Db(r[i] + p[i]);
  return out;
}

BandLevels EmissionModel::VehicleBandEnergies(Category c, double speed_kmh) const {
  BandLevels r, p, out;
  BandEnergies(cat_[Index(c)], Floor(speed_kmh), false, r, p);
  for (int i = 0; i < kBands; ++i) out[i] = r[i] + p[i];
  return out;
}

double EmissionModel::VehicleLwA(Category c, double speed_kmh) const {
  return Db(VehicleEnergyA(cat_[Index(c)], Floor(speed_kmh)));
}

EmissionModel::VehicleSpectrum EmissionModel::VehicleComponents(Category c,
                                                                double speed_kmh) const {
  BandLevels r, p;
  BandEnergies(cat_[Index(c)], Floor(speed_kmh), false, r, p);
  VehicleSpectrum s;
  for (int i = 0; i < kBands; ++i) {
    s.rolling[i] = Db(r[i]);
    s.propulsion[i] = Db(p[i]);
    s.total[i] = Db(r[i] + p[i]);
  }
  return s;
}

BandLevels EmissionModel::LineLw(Category c, double flow_vph, double speed_kmh) const {
  BandLevels out;
  if (!(flow_vph > 0)) {
    out.fill(kSilenceDb);
    return out;
  }
  const double v = Floor(speed_kmh);
  const double flow_db = 10.0 * std::log10(flow_vph / (1000.0 * v));
  BandLevels r, p;
  BandEnergies(cat_[Index(c)], v, false, r, p);
  for (int i = 0; i < kBands; ++i) out[i] = Db(r[i] + p[i]) + flow_db;
  return out;
}

double EmissionModel::LineLwA(Category c, double flow_vph, double speed_kmh) const {
  if (!(flow_vph > 0)) return kSilenceDb;
  const double v = Floor(speed_kmh);
  return Db(VehicleEnergyA(cat_[Index(c)], v) * flow_vph / (1000.0 * v));
}

BandLevels EmissionModel::LineLwTotal(std::span<const CategoryFlow> flows) const {
  BandLevels energy{};
  for (const CategoryFlow& f : flows) {
    if (!(f.flow_vph > 0)) continue;
    const double v = Floor(f.speed_kmh);
    const double w = f.flow_vph / (1000.0 * v);
    BandLevels r, p;
    BandEnergies(cat_[Index(f.category)], v, false, r, p);
    for (int i = 0; i < kBands; ++i) energy[i] += (r[i] + p[i]) * w;
  }
  BandLevels out;
  for (int i = 0; i < kBands; ++i) out[i] = Db(energy[i]);
  return out;
}

double EmissionModel::LineLwATotal(std::span<const CategoryFlow> flows) const {
  double energy = 0;
  for (const CategoryFlow& f : flows) {
    if (!(f.flow_vph > 0)) continue;
    const double v = Floor(f.speed_kmh);
    energy += VehicleEnergyA(cat_[Index(f.category)], v) * f.flow_vph / (1000.0 * v);
  }
  return Db(energy);
}

}  // namespace noisevsl::acoustics
