// CNOSSOS-EU road traffic noise source model (Directive 2002/49/EC, Annex II §2.2 as
// replaced by Commission Directive (EU) 2015/996, coefficients Appendix F; optionally
// the coefficients of Commission Delegated Directive (EU) 2021/1226).
//
// Units: speed km/h, flow veh/h, temperature °C, slope % (positive uphill in the
// driving direction), sound power levels dB re 1 pW (per metre for line sources).
// Octave bands 63..8000 Hz (band index 0..7). See docs/acoustics.md, clause by clause.
//
// An EmissionModel is immutable once created: coefficients for one set, one road
// surface and one set of corrections are resolved into flat per-category arrays, so
// evaluating a vehicle costs a few log10/pow calls and no allocation or look-up by name.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "noisevsl/common/status.h"

namespace noisevsl::acoustics {

inline constexpr int kBands = 8;
using BandLevels = std::array<double, kBands>;
inline constexpr std::array<int, kBands> kBandCentresHz = {63,   125,  250,  500,
                                                           1000, 2000, 4000, 8000};

// Vehicle categories of §2.2.1 (Table 2.2.a): 1 light, 2 medium heavy, 3 heavy,
// 4a powered two-wheelers ≤ 50 cc, 4b powered two-wheelers > 50 cc.
enum class Category : std::uint8_t { k1 = 0, k2 = 1, k3 = 2, k4a = 3, k4b = 4 };
inline constexpr int kCategories = 5;
inline constexpr std::array<Category, kCategories> kAllCategories = {
    Category::k1, Category::k2, Category::k3, Category::k4a, Category::k4b};
constexpr int Index(Category c) { return static_cast<int>(c); }
// "1", "2", "3", "4a", "4b".
std::string_view CategoryName(Category c);
std::optional<Category> ParseCategory(std::string_view name);

enum class CoefficientSet : std::uint8_t { k2015, k2021 };
std::string_view CoefficientSetName(CoefficientSet s);  // "2015" / "2021"
std::optional<CoefficientSet> ParseCoefficientSet(std::string_view name);

enum class JunctionType : std::uint8_t { kNone, kCrossing, kRoundabout };

// A two-way road is modelled as half the flow uphill and half downhill (§2.2.4 leaves
// the direction to the source line; see docs/acoustics.md).
enum class SlopeDirection : std::uint8_t { kOneWay, kTwoWay };

// Accepted ranges of RoadConditions, defined once: EmissionModel::Create enforces them and
// the emission JSON (emission_case.h) and the TOML configuration ([acoustics]) check and
// name the same bounds (all closed intervals).
inline constexpr double kMinTemperatureC = -30.0;  // CNOSSOS temperature correction: -30..60 °C
inline constexpr double kMaxTemperatureC = 60.0;
// The gradient formulas saturate at |s| = 12 % (a 15 % slope emits like 12 %); beyond
// ±100 % (45°) a road is not a road.
inline constexpr double kMinSlopePercent = -100.0;
inline constexpr double kMaxSlopePercent = 100.0;
// The junction correction fades out at 100 m; farther values are accepted up to 1000 km.
inline constexpr double kMaxJunctionDistanceM = 1e6;
inline constexpr double kMaxStuddedMonths = 12.0;   // Ts, months per year
inline constexpr double kMaxStuddedFraction = 1.0;  // Pm, share of category-1 vehicles

// Everything about the road and its surroundings that corrects the emission.
struct RoadConditions {
  std::string surface = "DEF";  // "DEF" (reference surface) or "NL01".."NL14"
  double temperature_c = 20.0;
  double slope_percent = 0.0;
  SlopeDirection slope_direction = SlopeDirection::kOneWay;
  JunctionType junction = JunctionType::kNone;
  double junction_distance_m = 0.0;
  double studded_months = 0.0;    // Ts, months per year with studded tyres (0..12)
  double studded_fraction = 0.0;  // Pm, share of category-1 vehicles equipped (0..1)
};

// Traffic of one category on a line source.
struct CategoryFlow {
  Category category;
  double flow_vph;
  double speed_kmh;
};

class EmissionModel {
 public:
  // Validates the conditions (unknown surface, months outside 0..12, ...) against the
  // embedded coefficient file; errors name the field ("surface", "studded_tyres.months").
  static Result<EmissionModel> Create(CoefficientSet set, const RoadConditions& road);

  // Single-vehicle sound power per band, LW,i,m (dB re 1 pW), rolling ⊕ propulsion.
  // Speeds below 20 km/h are evaluated at 20 km/h.
  [[nodiscard]] BandLevels VehicleLw(Category c, double speed_kmh) const;
  // The same as energies 10^(LW_i/10) (relative to 1 pW), without the logarithms.
  [[nodiscard]] BandLevels VehicleBandEnergies(Category c, double speed_kmh) const;
  // A-weighted single-vehicle sound power LW,A,m (dB(A) re 1 pW).
  [[nodiscard]] double VehicleLwA(Category c, double speed_kmh) const;
  // Line source per metre for one category: LW,i,m + 10 lg(Q/(1000 v)) (paper Eq. 2).
  // Returns -inf for zero flow. Flow term uses max(v, 20 km/h) like the power term.
  [[nodiscard]] BandLevels LineLw(Category c, double flow_vph, double speed_kmh) const;
  [[nodiscard]] double LineLwA(Category c, double flow_vph, double speed_kmh) const;

  // Energetic sum over categories of LineLw / LineLwA (paper Eq. 3); -inf when every
  // flow is zero or the span is empty. A category may appear more than once.
  [[nodiscard]] BandLevels LineLwTotal(std::span<const CategoryFlow> flows) const;
  [[nodiscard]] double LineLwATotal(std::span<const CategoryFlow> flows) const;

  // Rolling, propulsion and total single-vehicle LW per band (dB re 1 pW); rolling is
  // -inf for categories 4a/4b (no rolling source, §2.2.3).
  struct VehicleSpectrum {
    BandLevels rolling{}, propulsion{}, total{};
  };
  [[nodiscard]] VehicleSpectrum VehicleComponents(Category c, double speed_kmh) const;

  // Speed range (km/h) for which the road surface correction was derived (Table F-4).
  // Outside it the formulas are extrapolated (nothing is clamped); callers that care count
  // the occurrences with InSurfaceSpeedRange.
  [[nodiscard]] double surface_vmin_kmh() const { return surface_vmin_kmh_; }
  [[nodiscard]] double surface_vmax_kmh() const { return surface_vmax_kmh_; }
  [[nodiscard]] bool InSurfaceSpeedRange(double speed_kmh) const {
    return speed_kmh >= surface_vmin_kmh_ && speed_kmh <= surface_vmax_kmh_;
  }

  [[nodiscard]] CoefficientSet coefficient_set() const { return set_; }
  [[nodiscard]] const RoadConditions& road() const { return road_; }

 private:
  EmissionModel() = default;
  // Resolved per-category constants (filled by Create); v in km/h, floored at 20:
  //   rolling    LWR,i = roll_a[i] + roll_b[i]·lg(v/70) + ΔLstud,i(v)
  //   propulsion LWP,i = prop_a[i] + prop_b[i]·v + ΔLWP,grad(v)
  // roll_a = AR + α + CR·jf + K(20 − τ), roll_b = BR + β,
  // prop_a = AP − BP + min(α, 0) + CP·jf, prop_b = BP / 70; *_w: the same + A-weighting.
  struct Gradient {
    double g0 = 0, g1 = 0;  // ΔLWP,grad = g0 + g1·v for one direction
  };
  struct PerCategory {
    BandLevels roll_a{}, roll_b{}, prop_a{}, prop_b{};
    BandLevels roll_a_w{}, prop_a_w{};
    Gradient up{}, down{};  // down used only for two-way roads
    bool has_rolling = true;
    bool studded = false;  // category 1 with ps > 0
  };
  [[nodiscard]] double GradientDb(const PerCategory& pc, double v) const;
  [[nodiscard]] double StuddedDb(int band, double v) const;
  // Per-band energies 10^(L/10) of rolling and propulsion at floored speed v.
  void BandEnergies(const PerCategory& pc, double v, bool a_weighted, BandLevels& rolling,
                    BandLevels& propulsion) const;
  [[nodiscard]] double VehicleEnergyA(const PerCategory& pc, double v) const;

  CoefficientSet set_ = CoefficientSet::k2015;
  RoadConditions road_;
  std::array<PerCategory, kCategories> cat_{};
  bool two_way_ = false;
  double studded_ps_ = 0;                 // Pm·Ts/12
  BandLevels studded_a_{}, studded_b_{};  // Table F-2
  double studded_vmin_ = 50, studded_vmax_ = 90;
  double surface_vmin_kmh_ = 0, surface_vmax_kmh_ = 0;
};

}  // namespace noisevsl::acoustics
