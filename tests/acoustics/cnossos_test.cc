// Unit tests of the CNOSSOS-EU model: hand-computed values, validation, levels.h.
#include "noisevsl/acoustics/cnossos.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "noisevsl/acoustics/coefficients.h"
#include "noisevsl/acoustics/levels.h"
#include "testing/fixtures.h"

namespace noisevsl::acoustics {
namespace {

using ::testing::HasSubstr;

EmissionModel Make(CoefficientSet set = CoefficientSet::k2015, RoadConditions road = {}) {
  auto m = EmissionModel::Create(set, road);
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  return std::move(m).value();
}

TEST(Coefficients, EmbeddedFileParsesAndMatchesConstants) {
  const auto& c = EmbeddedCnossosCoefficients();
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  for (int i = 0; i < kBands; ++i) EXPECT_DOUBLE_EQ(c->a_weighting_db[i], kAWeightingDb[i]);
  EXPECT_DOUBLE_EQ(c->reference_speed_kmh, 70.0);
  EXPECT_DOUBLE_EQ(c->minimum_speed_kmh, 20.0);
  EXPECT_DOUBLE_EQ(c->Set(CoefficientSet::k2015).vehicles[0].ar[0], 79.7);
  EXPECT_DOUBLE_EQ(c->Set(CoefficientSet::k2021).vehicles[0].ar[0], 83.1);
  EXPECT_EQ(DirectiveSurfaceNames().size(), 15u);
  const SurfaceCoefficients* fr = c->FindSurface(CoefficientSet::k2015, "FR_R2");
  ASSERT_NE(fr, nullptr);
  EXPECT_FALSE(fr->in_directive);
  EXPECT_TRUE(c->FindSurface(CoefficientSet::k2021, "NL14")->in_directive);
}

TEST(Coefficients, BrokenFileNamesTheKey) {
  auto r = ParseCnossosCoefficients(R"({"a_weighting_db": [1, 2]})");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("a_weighting_db"));
  EXPECT_FALSE(ParseCnossosCoefficients("{").ok());
}

TEST(Cnossos, NamesRoundTrip) {
  for (Category c : kAllCategories) EXPECT_EQ(ParseCategory(CategoryName(c)), c);
  EXPECT_FALSE(ParseCategory("5").has_value());
  EXPECT_EQ(ParseCoefficientSet("2021"), CoefficientSet::k2021);
  EXPECT_FALSE(ParseCoefficientSet("2019").has_value());
}

TEST(Cnossos, ReferenceSpeedIsArPlusApEnergetic) {
  // At 70 km/h on DEF without corrections: LW = AR ⊕ AP per band.
  const EmissionModel m = Make();
  const BandLevels lw = m.VehicleLw(Category::k1, 70);
  const double expect = 10 * std::log10(std::pow(10, 7.97) + std::pow(10, 9.45));  // 63 Hz
  EXPECT_THAT(lw[0], test::DbNear(expect, 1e-9));
  // 4a has propulsion only: LW = AP at vref.
  EXPECT_THAT(m.VehicleLw(Category::k4a, 70)[0], test::DbNear(88.0, 1e-12));
  EXPECT_EQ(m.VehicleComponents(Category::k4b, 70).rolling[3], kSilenceDb);
}

TEST(Cnossos, HandComputedNinetyKmh) {
  // Category 2, 90 km/h, 1 kHz: LWR = 97.4 + 30.1 lg(90/70), LWP = 98.6 + 6.5·20/70.
  const EmissionModel m = Make();
  const double r = 97.4 + 30.1 * std::log10(90.0 / 70.0);
  const double p = 98.6 + 6.5 * 20.0 / 70.0;
  const auto s = m.VehicleComponents(Category::k2, 90);
  EXPECT_THAT(s.rolling[4], test::DbNear(r, 1e-9));
  EXPECT_THAT(s.propulsion[4], test::DbNear(p, 1e-9));
  EXPECT_THAT(s.total[4],
              test::DbNear(10 * std::log10(std::pow(10, r / 10) + std::pow(10, p / 10)), 1e-9));
  EXPECT_THAT(m.VehicleLwA(Category::k2, 90),
              test::DbNear(AWeightedTotal(m.VehicleLw(Category::k2, 90)), 1e-9));
}

TEST(Cnossos, TwentyKmhFloorForPowerAndFlowTerm) {
  const EmissionModel m = Make();
  for (Category c : kAllCategories) {
    EXPECT_DOUBLE_EQ(m.VehicleLwA(c, 5), m.VehicleLwA(c, 20));
    EXPECT_DOUBLE_EQ(m.VehicleLwA(c, 0), m.VehicleLwA(c, 20));
    // Flow term 10 lg(Q/(1000·max(v, 20))): finite at v = 0 and equal to the 20 km/h value.
    EXPECT_DOUBLE_EQ(m.LineLwA(c, 600, 0), m.LineLwA(c, 600, 20));
    EXPECT_THAT(m.LineLwA(c, 600, 20),
                test::DbNear(m.VehicleLwA(c, 20) + 10 * std::log10(600.0 / 20000.0), 1e-9));
  }
}

TEST(Cnossos, ZeroFlowIsSilence) {
  const EmissionModel m = Make();
  EXPECT_EQ(m.LineLwA(Category::k1, 0, 80), kSilenceDb);
  EXPECT_EQ(m.LineLw(Category::k3, 0, 80)[2], kSilenceDb);
  EXPECT_EQ(m.LineLwATotal({}), kSilenceDb);
  const std::vector<CategoryFlow> flows = {{Category::k1, 0, 100}, {Category::k3, 100, 80}};
  EXPECT_THAT(m.LineLwATotal(flows), test::DbNear(m.LineLwA(Category::k3, 100, 80), 1e-12));
}

TEST(Cnossos, StuddedTyresHandComputed) {
  RoadConditions road;
  road.studded_months = 6;
  road.studded_fraction = 0.5;  // ps = 0.25
  const EmissionModel m = Make(CoefficientSet::k2015, road);
  const EmissionModel ref = Make();
  // 100 km/h → v' = 90; 8 kHz: Δ = 9.2 − 11.4 lg(90/70).
  const double delta = 9.2 - 11.4 * std::log10(90.0 / 70.0);
  const double expect = 10 * std::log10(0.75 + 0.25 * std::pow(10, delta / 10));
  EXPECT_THAT(m.VehicleComponents(Category::k1, 100).rolling[7] -
                  ref.VehicleComponents(Category::k1, 100).rolling[7],
              test::DbNear(expect, 1e-9));
  // No effect on 63 Hz (a = b = 0), on propulsion, or on other categories.
  EXPECT_THAT(m.VehicleComponents(Category::k1, 100).rolling[0],
              test::DbNear(ref.VehicleComponents(Category::k1, 100).rolling[0], 1e-12));
  EXPECT_DOUBLE_EQ(m.VehicleComponents(Category::k1, 100).propulsion[5],
                   ref.VehicleComponents(Category::k1, 100).propulsion[5]);
  EXPECT_DOUBLE_EQ(m.VehicleLwA(Category::k2, 100), ref.VehicleLwA(Category::k2, 100));
}

TEST(Cnossos, GradientHandComputed) {
  RoadConditions road;
  road.slope_percent = 15;  // capped at 12
  const EmissionModel m = Make(CoefficientSet::k2015, road);
  const EmissionModel ref = Make();
  auto dprop = [&](Category c, double v) {
    return m.VehicleComponents(c, v).propulsion[3] - ref.VehicleComponents(c, v).propulsion[3];
  };
  EXPECT_THAT(dprop(Category::k1, 90), test::DbNear((12 - 2) / 1.5 * 0.9, 1e-9));
  EXPECT_THAT(dprop(Category::k2, 90), test::DbNear(12 / 1.0 * 0.9, 1e-9));
  EXPECT_THAT(dprop(Category::k3, 90), test::DbNear(12 / 0.8 * 0.9, 1e-9));
  EXPECT_THAT(dprop(Category::k4b, 90), test::DbNear(0, 1e-12));
  road.slope_percent = -8;
  const EmissionModel down = Make(CoefficientSet::k2015, road);
  auto ddown = [&](Category c, double v) {
    return down.VehicleComponents(c, v).propulsion[3] - ref.VehicleComponents(c, v).propulsion[3];
  };
  EXPECT_THAT(ddown(Category::k1, 90), test::DbNear(2.0, 1e-9));
  EXPECT_THAT(ddown(Category::k2, 90), test::DbNear(4 / 0.7 * 0.7, 1e-9));
  EXPECT_THAT(ddown(Category::k3, 90), test::DbNear(4 / 0.5 * 0.8, 1e-9));
}

TEST(Cnossos, TwoWayIsEnergeticMeanOfBothDirections) {
  RoadConditions up, down, both;
  up.slope_percent = 8;
  down.slope_percent = -8;
  both.slope_percent = 8;
  both.slope_direction = SlopeDirection::kTwoWay;
  const EmissionModel mu = Make(CoefficientSet::k2015, up), md = Make(CoefficientSet::k2015, down),
                      mb = Make(CoefficientSet::k2015, both);
  for (Category c : kAllCategories) {
    for (double v : {30.0, 80.0, 120.0}) {
      const BandLevels lu = mu.VehicleLw(c, v), ld = md.VehicleLw(c, v), lb = mb.VehicleLw(c, v);
      for (int i = 0; i < kBands; ++i) {
        const double mean =
            10 * std::log10(0.5 * std::pow(10, lu[i] / 10) + 0.5 * std::pow(10, ld[i] / 10));
        EXPECT_THAT(lb[i], test::DbNear(mean, 1e-9));
      }
      // Equivalently half the flow uphill plus half downhill.
      const std::vector<CategoryFlow> half = {{c, 500, v}};
      EXPECT_THAT(mb.LineLwA(c, 1000, v),
                  test::DbNear(EnergeticSum(std::vector<double>{mu.LineLwATotal(half),
                                                                md.LineLwATotal(half)}),
                               1e-9));
    }
  }
}

TEST(Cnossos, TemperatureHandComputed) {
  RoadConditions road;
  road.temperature_c = 5;
  const EmissionModel m = Make(CoefficientSet::k2015, road);
  const EmissionModel ref = Make();
  EXPECT_THAT(m.VehicleComponents(Category::k1, 80).rolling[2] -
                  ref.VehicleComponents(Category::k1, 80).rolling[2],
              test::DbNear(0.08 * 15, 1e-9));
  EXPECT_THAT(m.VehicleComponents(Category::k3, 80).rolling[2] -
                  ref.VehicleComponents(Category::k3, 80).rolling[2],
              test::DbNear(0.04 * 15, 1e-9));
  EXPECT_DOUBLE_EQ(m.VehicleComponents(Category::k3, 80).propulsion[2],
                   ref.VehicleComponents(Category::k3, 80).propulsion[2]);
}

TEST(Cnossos, JunctionHandComputed) {
  RoadConditions road;
  road.junction = JunctionType::kCrossing;
  road.junction_distance_m = 25;  // factor 0.75
  const EmissionModel m = Make(CoefficientSet::k2015, road);
  const EmissionModel ref = Make();
  const auto a = m.VehicleComponents(Category::k3, 50), b = ref.VehicleComponents(Category::k3, 50);
  EXPECT_THAT(a.rolling[4] - b.rolling[4], test::DbNear(-4.0 * 0.75, 1e-9));
  EXPECT_THAT(a.propulsion[4] - b.propulsion[4], test::DbNear(9.0 * 0.75, 1e-9));
}

TEST(Cnossos, SurfaceRange) {
  RoadConditions road;
  road.surface = "NL04";
  const EmissionModel m = Make(CoefficientSet::k2015, road);
  EXPECT_DOUBLE_EQ(m.surface_vmin_kmh(), 40);
  EXPECT_DOUBLE_EQ(m.surface_vmax_kmh(), 80);
  EXPECT_TRUE(m.InSurfaceSpeedRange(80));
  EXPECT_FALSE(m.InSurfaceSpeedRange(100));
  // Outside the range the correction is extrapolated, not clamped.
  EXPECT_NE(m.VehicleLwA(Category::k1, 100), m.VehicleLwA(Category::k1, 80));
}

TEST(Cnossos, ValidationNamesTheKey) {
  auto err = [](RoadConditions r) {
    auto m = EmissionModel::Create(CoefficientSet::k2015, r);
    EXPECT_FALSE(m.ok());
    return m.ok() ? std::string() : m.status().message();
  };
  RoadConditions r;
  r.surface = "NL15";
  EXPECT_THAT(err(r), HasSubstr("surface: \"NL15\""));
  EXPECT_THAT(err(r), HasSubstr("DEF, NL01"));
  EXPECT_THAT(err(r), HasSubstr("NL14"));
  r.surface = "FR_R2";
  EXPECT_THAT(err(r), HasSubstr("not a surface of the Directive"));
  r = {};
  r.temperature_c = 70;
  EXPECT_THAT(err(r), HasSubstr("temperature_c"));
  r = {};
  r.studded_months = 13;
  EXPECT_THAT(err(r), HasSubstr("studded_tyres.months"));
  r = {};
  r.studded_fraction = -0.1;
  EXPECT_THAT(err(r), HasSubstr("studded_tyres.fraction"));
  r = {};
  r.junction = JunctionType::kRoundabout;
  r.junction_distance_m = -1;
  EXPECT_THAT(err(r), HasSubstr("junction.distance_m"));
  r = {};
  r.slope_percent = std::nan("");
  EXPECT_THAT(err(r), HasSubstr("slope_percent"));
  r = {};
  r.slope_percent = 20;  // allowed; the formulas cap at 12
  EXPECT_TRUE(EmissionModel::Create(CoefficientSet::k2015, r).ok());
}

}  // namespace
}  // namespace noisevsl::acoustics
