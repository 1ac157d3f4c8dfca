// Property tests (rapidcheck) of the CNOSSOS-EU model.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/coefficients.h"
#include "noisevsl/acoustics/levels.h"

namespace noisevsl::acoustics {
namespace {

rc::Gen<Category> GenCategory() {
  return rc::gen::elementOf(std::vector<Category>(kAllCategories.begin(), kAllCategories.end()));
}
rc::Gen<CoefficientSet> GenSet() {
  return rc::gen::element(CoefficientSet::k2015, CoefficientSet::k2021);
}
rc::Gen<std::string> GenSurface() {
  std::vector<std::string> names;
  for (std::string_view n : DirectiveSurfaceNames()) names.emplace_back(n);
  return rc::gen::elementOf(names);
}
// A double in [lo, hi] from a 1e6-step grid.
rc::Gen<double> GenIn(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange(0, 1000001),
                      [lo, hi](int k) { return lo + (hi - lo) * k / 1e6; });
}

// Arbitrary valid road conditions.
RoadConditions GenRoad() {
  RoadConditions r;
  r.surface = *GenSurface();
  r.temperature_c = *GenIn(-30, 60);
  r.slope_percent = *GenIn(-15, 15);
  r.slope_direction = *rc::gen::element(SlopeDirection::kOneWay, SlopeDirection::kTwoWay);
  r.junction =
      *rc::gen::element(JunctionType::kNone, JunctionType::kCrossing, JunctionType::kRoundabout);
  r.junction_distance_m = *GenIn(0, 200);
  r.studded_months = *GenIn(0, 12);
  r.studded_fraction = *GenIn(0, 1);
  return r;
}

EmissionModel MakeOrFail(CoefficientSet set, const RoadConditions& r) {
  auto m = EmissionModel::Create(set, r);
  RC_ASSERT(m.ok());
  return std::move(m).value();
}

RC_GTEST_PROP(CnossosProperties, DoublingFlowAddsThreeDb, ()) {
  const EmissionModel m = MakeOrFail(*GenSet(), GenRoad());
  const Category c = *GenCategory();
  const double q = *GenIn(0.1, 5000), v = *GenIn(1, 200);
  const double step = 10 * std::log10(2.0);
  RC_ASSERT(std::abs(m.LineLwA(c, 2 * q, v) - m.LineLwA(c, q, v) - step) < 1e-9);
  const BandLevels a = m.LineLw(c, q, v), b = m.LineLw(c, 2 * q, v);
  for (int i = 0; i < kBands; ++i) RC_ASSERT(std::abs(b[i] - a[i] - step) < 1e-9);
  // Totals over categories, too.
  const std::vector<CategoryFlow> f1 = {{Category::k1, q, v}, {Category::k3, q / 3, v}};
  const std::vector<CategoryFlow> f2 = {{Category::k1, 2 * q, v}, {Category::k3, 2 * q / 3, v}};
  RC_ASSERT(std::abs(m.LineLwATotal(f2) - m.LineLwATotal(f1) - step) < 1e-9);
}

RC_GTEST_PROP(CnossosProperties, LwaRisesWithSpeedAboveThirty, ()) {
  // Default corrections; every set, surface and category.
  RoadConditions r;
  r.surface = *GenSurface();
  const EmissionModel m = MakeOrFail(*GenSet(), r);
  const Category c = *GenCategory();
  const double v1 = *GenIn(30, 200);
  const double v2 = v1 + *GenIn(0.1, 50);
  RC_ASSERT(m.VehicleLwA(c, v2) > m.VehicleLwA(c, v1));
}

// Data check (docs/acoustics.md): in the shipped tables every 2021 rolling term
// (AR + α + β lg(v/70)) exceeds the 2015 one by ≥ 1.6 dB for 20..250 km/h and every 2021
// propulsion term (AP + min(α, 0)) the 2015 one, for every Directive surface and band.
// The corrections are the same in both sets, so a 2021 vehicle is louder in EVERY band,
// category, surface and condition for speeds up to 250 km/h.
RC_GTEST_PROP(CnossosProperties, Set2021LouderThan2015EveryBand, ()) {
  const RoadConditions r = GenRoad();
  const EmissionModel a = MakeOrFail(CoefficientSet::k2015, r);
  const EmissionModel b = MakeOrFail(CoefficientSet::k2021, r);
  const Category c = *GenCategory();
  const double v = *GenIn(1, 250);
  const BandLevels la = a.VehicleLw(c, v), lb = b.VehicleLw(c, v);
  for (int i = 0; i < kBands; ++i) RC_ASSERT(lb[i] > la[i]);
  RC_ASSERT(b.VehicleLwA(c, v) > a.VehicleLwA(c, v));
}

double PropulsionShift(const RoadConditions& r, Category c, double v) {
  RoadConditions flat = r;
  flat.slope_percent = 0;
  const EmissionModel m = MakeOrFail(CoefficientSet::k2015, r);
  const EmissionModel f = MakeOrFail(CoefficientSet::k2015, flat);
  return m.VehicleComponents(c, v).propulsion[4] - f.VehicleComponents(c, v).propulsion[4];
}

RC_GTEST_PROP(CnossosProperties, GradientVanishesInsideFlatRange, ()) {
  const double v = *GenIn(1, 200);
  RoadConditions r;
  r.slope_percent = *GenIn(-6, 2);
  RC_ASSERT(PropulsionShift(r, Category::k1, v) == 0.0);
  r.slope_percent = *GenIn(-4, 0);
  RC_ASSERT(PropulsionShift(r, Category::k2, v) == 0.0);
  RC_ASSERT(PropulsionShift(r, Category::k3, v) == 0.0);
  r.slope_percent = *GenIn(-15, 15);
  r.slope_direction = *rc::gen::element(SlopeDirection::kOneWay, SlopeDirection::kTwoWay);
  RC_ASSERT(PropulsionShift(r, Category::k4a, v) == 0.0);
  RC_ASSERT(PropulsionShift(r, Category::k4b, v) == 0.0);
  // Outside the flat range the correction is positive (v > 20 for cat 2 downhill).
  r.slope_direction = SlopeDirection::kOneWay;
  r.slope_percent = *GenIn(2.5, 15);
  RC_ASSERT(PropulsionShift(r, Category::k1, v) > 0.0);
}

RC_GTEST_PROP(CnossosProperties, JunctionVanishesBeyondHundredMetres, ()) {
  RoadConditions r = GenRoad();
  const CoefficientSet set = *GenSet();
  const Category c = *GenCategory();
  const double v = *GenIn(1, 200);
  RoadConditions none = r;
  none.junction = JunctionType::kNone;
  const double ref = MakeOrFail(set, none).VehicleLwA(c, v);
  r.junction = *rc::gen::element(JunctionType::kCrossing, JunctionType::kRoundabout);
  r.junction_distance_m = *GenIn(100, 5000);
  RC_ASSERT(MakeOrFail(set, r).VehicleLwA(c, v) == ref);
  // With no junction the distance is irrelevant.
  none.junction_distance_m = *GenIn(0, 100);
  RC_ASSERT(MakeOrFail(set, none).VehicleLwA(c, v) == ref);
}

RC_GTEST_PROP(CnossosProperties, TemperatureVanishesAtTwentyDegrees, ()) {
  RoadConditions r = GenRoad();
  const CoefficientSet set = *GenSet();
  const Category c = *GenCategory();
  const double v = *GenIn(1, 200);
  r.temperature_c = 20;
  const BandLevels at20 = MakeOrFail(set, r).VehicleLw(c, v);
  r.temperature_c = *GenIn(-30, 60);
  const BandLevels other = MakeOrFail(set, r).VehicleLw(c, v);
  const EmissionModel m20 = [&] {
    RoadConditions q = r;
    q.temperature_c = 20;
    return MakeOrFail(set, q);
  }();
  for (int i = 0; i < kBands; ++i) RC_ASSERT(m20.VehicleLw(c, v)[i] == at20[i]);
  // Colder is louder for categories with rolling noise; 4a/4b unaffected.
  if (c == Category::k4a || c == Category::k4b) {
    for (int i = 0; i < kBands; ++i) RC_ASSERT(other[i] == at20[i]);
  } else if (r.temperature_c < 19.99) {
    for (int i = 0; i < kBands; ++i) RC_ASSERT(other[i] > at20[i]);
  }
}

RC_GTEST_PROP(CnossosProperties, ALevelIsAWeightedSumOfBands, ()) {
  const EmissionModel m = MakeOrFail(*GenSet(), GenRoad());
  const Category c = *GenCategory();
  const double v = *GenIn(1, 250);
  RC_ASSERT(std::abs(m.VehicleLwA(c, v) - AWeightedTotal(m.VehicleLw(c, v))) < 1e-9);
  const auto s = m.VehicleComponents(c, v);
  for (int i = 0; i < kBands; ++i) {
    const double e = std::pow(10, s.rolling[i] / 10) + std::pow(10, s.propulsion[i] / 10);
    RC_ASSERT(std::abs(s.total[i] - 10 * std::log10(e)) < 1e-9);
  }
}

}  // namespace
}  // namespace noisevsl::acoustics
