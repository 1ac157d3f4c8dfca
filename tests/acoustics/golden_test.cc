// Golden tests: the JRC/DGMR reference source module V1.10 (2015 set), from
// tests/golden/cnossos_reference_vectors.json. Every value within its stated tolerance.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/levels.h"
#include "testing/fixtures.h"

namespace noisevsl::acoustics {
namespace {

using nlohmann::json;

json LoadGolden() {
  const std::string text = test::ReadFile(std::string(NOISEVSL_TEST_DATA_DIR) +
                                          "/golden/cnossos_reference_vectors.json");
  EXPECT_FALSE(text.empty());  // the file was read
  return json::parse(text);
}

const json& Vector(std::string_view id) {
  static const json kGolden = LoadGolden();
  for (const json& v : kGolden.at("vectors")) {
    if (v.at("id") == id) return v;
  }
  static const json kNull;
  ADD_FAILURE() << "no vector " << id;
  return kNull;
}

std::vector<CategoryFlow> Flows(const json& inputs) {
  std::vector<CategoryFlow> flows;
  for (Category c : kAllCategories) {
    const std::string n(CategoryName(c));
    flows.push_back({c, inputs.at("flows_veh_per_h").at(n).get<double>(),
                     inputs.at("speeds_kmh").at(n).get<double>()});
  }
  return flows;
}

TEST(CnossosGolden, JrcDllExampleLineSourcePerBand) {
  const json& v = Vector("JRC-DLL-example-input-output");
  const json& in = v.at("inputs");
  ASSERT_EQ(v.at("coefficient_set"), "2015");
  ASSERT_EQ(in.at("way"), 1);            // way 1: slope as given, one direction
  ASSERT_EQ(in.at("junction_type"), 1);  // crossing with traffic lights
  RoadConditions road;
  road.surface = in.at("surface").get<std::string>();
  road.temperature_c = in.at("temperature_c").get<double>();
  road.slope_percent = in.at("slope_pct_as_set").get<double>();
  road.junction = JunctionType::kCrossing;
  road.junction_distance_m = in.at("junction_distance_m").get<double>();
  road.studded_months = in.at("studded_Ts_months").get<double>();
  road.studded_fraction = in.at("studded_Pm_ratio_cat1").get<double>();
  auto model = EmissionModel::Create(CoefficientSet::k2015, road);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const auto flows = Flows(in);
  const BandLevels total = model->LineLwTotal(flows);
  const double tol = v.at("tolerance_abs_db").get<double>();
  for (int i = 0; i < kBands; ++i) {
    EXPECT_THAT(total[i], test::DbNear(v.at("expected_per_band")[i].get<double>(), tol))
        << "band " << kBandCentresHz[i];
  }
  // The A-weighted total is consistent with the bands.
  EXPECT_THAT(model->LineLwATotal(flows), test::DbNear(AWeightedTotal(total), 1e-9));
}

TEST(CnossosGolden, JrcDllExampleNeedsPropulsionSurfaceMinAlpha) {
  // Documented check: with the full alpha (not min(alpha, 0)) on propulsion, the 63..250 Hz
  // bands miss the reference by ~0.9..1.8 dB; the implemented min(alpha, 0) reproduces them.
  // Here: the NL01 cat-1 alpha at 125 Hz is +3.3 and must not raise propulsion.
  RoadConditions def;
  RoadConditions nl01;
  nl01.surface = "NL01";
  auto a = EmissionModel::Create(CoefficientSet::k2015, def);
  auto b = EmissionModel::Create(CoefficientSet::k2015, nl01);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_DOUBLE_EQ(a->VehicleComponents(Category::k1, 70).propulsion[1],
                   b->VehicleComponents(Category::k1, 70).propulsion[1]);
  // ...but does lower it where alpha < 0 (1 kHz: -1.3).
  EXPECT_THAT(b->VehicleComponents(Category::k1, 70).propulsion[4],
              test::DbNear(a->VehicleComponents(Category::k1, 70).propulsion[4] - 1.3, 1e-12));
}

TEST(CnossosGolden, AnnexEPerVehicleAndLineTotal) {
  const json& v = Vector("JRC-DLL-programming-guide-AnnexE");
  const json& in = v.at("inputs");
  ASSERT_EQ(in.at("junction_type"), 2);  // roundabout
  RoadConditions road;                   // reference surface, 20 °C, no studs, no slope
  road.temperature_c = in.at("temperature_c").get<double>();
  road.slope_percent = in.at("slope_pct").get<double>();
  road.junction = JunctionType::kRoundabout;
  road.junction_distance_m = in.at("junction_distance_m").get<double>();
  auto model = EmissionModel::Create(CoefficientSet::k2015, road);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const double tol = v.at("tolerance_abs_db").get<double>();
  for (Category c : kAllCategories) {
    const std::string n(CategoryName(c));
    const BandLevels lw = model->VehicleLw(c, in.at("speeds_kmh").at(n).get<double>());
    for (int i = 0; i < kBands; ++i) {
      EXPECT_THAT(lw[i],
                  test::DbNear(v.at("expected_vehicle_LW_per_band").at(n)[i].get<double>(), tol))
          << "category " << n << " band " << kBandCentresHz[i];
    }
  }
  const BandLevels total = model->LineLwTotal(Flows(in));
  for (int i = 0; i < kBands; ++i) {
    EXPECT_THAT(total[i], test::DbNear(v.at("expected_line_total_per_band")[i].get<double>(), tol))
        << "band " << kBandCentresHz[i];
  }
}

}  // namespace
}  // namespace noisevsl::acoustics
