// The CNOSSOS-EU receiver (receiver.h CreateCnossos): its table against the propagation
// computed directly, the paper model untouched, a barrier, and the site's validation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "noisevsl/acoustics/levels.h"
#include "noisevsl/acoustics/propagation.h"
#include "noisevsl/acoustics/receiver.h"
#include "testing/fixtures.h"

namespace noisevsl::acoustics {
namespace {

EmissionModel Model() {
  auto m = EmissionModel::Create(CoefficientSet::k2015, RoadConditions{});
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  return m.value();
}

// The paper's corridor: 3 lanes of 3.5 m, road y in [−10.5, 0], receiver 25 m from the
// centreline (y = −30.25), 4 m high, at x = 2500; E2 2000..3000.
RoadSite Road() {
  RoadSite r;
  r.site.model = ReceiverModel::kCnossos;
  r.lane_y_m = {-8.75, -5.25, -1.75};
  r.road_edge_y_m = -10.5;
  r.x_min_m = 1950;
  r.x_max_m = 3050;
  return r;
}
constexpr ReceiverPosition kAt{2500, -30.25, 4};

// The level of one vehicle computed without the table.
double Direct(const EmissionModel& m, const RoadSite& road, const PointSource& v) {
  auto a = ComputeAttenuation(RoadPath(road, kAt, v.x_m, v.y_m, 0.05), road.site.atmosphere);
  EXPECT_TRUE(a.ok()) << a.status().message();
  const BandLevels att = LongTermAttenuationDb(*a, road.site.p_favourable);
  const BandLevels lw = m.VehicleLw(v.category, v.speed_mps * 3.6);
  BandLevels la{};
  for (int i = 0; i < kBands; ++i) la[i] = lw[i] - att[i] + kAWeightingDb[i];
  return EnergeticSum(la);
}

TEST(CnossosReceiver, TableMatchesDirectComputation) {
  const EmissionModel m = Model();
  const RoadSite road = Road();
  auto r = Receiver::CreateCnossos(m, kAt, 0.05, road);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->model(), ReceiverModel::kCnossos);
  for (double y : road.lane_y_m) {
    for (double x : {2000.0, 2400.0, 2500.0, 2500.25, 2537.7, 2999.0}) {
      PointSource v{Category::k3, x, y, 22.0};
      // On grid points exact; between them a linear interpolation of 0.5 m.
      EXPECT_NEAR(r->VehicleLevel(v), Direct(m, road, v), 0.01) << x << " " << y;
    }
  }
  // A snapshot: the CNOSSOS-EU sum and, from the same spectra, the paper's Eq. 5 sum.
  auto paper = Receiver::Create(m, kAt, 0.05);
  ASSERT_TRUE(paper.ok());
  const std::vector<PointSource> cars = {{Category::k1, 2400, -1.75, 30.0},
                                         {Category::k3, 2510, -8.75, 22.0},
                                         {Category::k4b, 2999, -5.25, 5.0}};  // 18 km/h: clamped
  const ReceiverSample both = r->Sample(cars), eq5 = paper->Sample(cars);
  EXPECT_NEAR(both.lp_paper_dba, eq5.lp_dba, 1e-9);
  EXPECT_DOUBLE_EQ(eq5.lp_paper_dba, eq5.lp_dba);
  EXPECT_EQ(both.clamped, 1);
  std::vector<double> each;
  for (const PointSource& v : cars) each.push_back(r->VehicleLevel(v));
  EXPECT_NEAR(both.lp_dba, EnergeticSum(each), 1e-9);
  // A vehicle between lanes is evaluated on the nearest lane.
  PointSource between{Category::k1, 2450, -5.0, 30.0};
  PointSource on_lane{Category::k1, 2450, -5.25, 30.0};
  EXPECT_DOUBLE_EQ(r->VehicleLevel(between), r->VehicleLevel(on_lane));
}

TEST(CnossosReceiver, PaperLevelIsEqFiveAndHardGroundAddsThreeDecibels) {
  const EmissionModel m = Model();
  RoadSite road = Road();
  road.site.verge_g = 0;  // hard everywhere: A_ground,H = −3 dB in every band
  road.site.p_favourable = 0;
  auto paper = Receiver::Create(m, kAt, 0.05);
  auto cnossos = Receiver::CreateCnossos(m, kAt, 0.05, road);
  ASSERT_TRUE(paper.ok() && cnossos.ok());
  EXPECT_EQ(paper->model(), ReceiverModel::kPaper);
  for (double x : {2500.0, 2460.0, 2100.0}) {
    const PointSource v{Category::k1, x, -1.75, 25.0};
    EXPECT_DOUBLE_EQ(cnossos->PaperLevel(v), paper->VehicleLevel(v));
    // Eq. 5 is A_div alone (the same 3-D distance); CNOSSOS-EU adds the ground reflection
    // (+3 dB) and subtracts A_atm per band.
    const double d = std::sqrt((x - 2500) * (x - 2500) + 28.5 * 28.5 + 3.95 * 3.95);
    const BandLevels alpha = AirAbsorptionDbPerKm(road.site.atmosphere);
    const BandLevels lw = m.VehicleLw(v.category, 90);
    BandLevels la{};
    for (int i = 0; i < kBands; ++i) {
      la[i] = lw[i] + kAWeightingDb[i] - (20 * std::log10(d) + 11) + 3 - alpha[i] * d / 1000;
    }
    EXPECT_NEAR(cnossos->VehicleLevel(v), EnergeticSum(la), 0.01) << x;
    EXPECT_NEAR(paper->VehicleLevel(v), m.VehicleLwA(v.category, 90) - 20 * std::log10(d) - 11,
                1e-9);
  }
}

TEST(CnossosReceiver, BarrierLowersTheLevel) {
  const EmissionModel m = Model();
  RoadSite road = Road();
  road.site.verge_g = 0;
  auto open = Receiver::CreateCnossos(m, kAt, 0.05, road);
  road.site.barrier_from_road_edge_m = 10;
  road.site.barrier_height_m = 4;
  auto wall = Receiver::CreateCnossos(m, kAt, 0.05, road);
  ASSERT_TRUE(open.ok() && wall.ok()) << wall.status().message();
  for (double y : road.lane_y_m) {
    const PointSource v{Category::k3, 2500, y, 22.0};
    EXPECT_LT(wall->VehicleLevel(v), open->VehicleLevel(v) - 5) << y;
  }
  // The barrier's plane position scales with the lateral distance: 10 m beyond the edge.
  const PropagationPath p = RoadPath(road, kAt, 2500, -1.75, 0.05);
  ASSERT_EQ(p.screens.size(), 1u);
  EXPECT_NEAR(p.screens[0].distance_m, 8.75 + 10, 1e-9);
  EXPECT_NEAR(p.ground[0].to_m, 8.75, 1e-9);
}

TEST(CnossosReceiver, SiteValidationNamesTheKey) {
  const EmissionModel m = Model();
  RoadSite road = Road();
  road.site.barrier_from_road_edge_m = 25;  // receiver is 19.75 m from the edge
  road.site.barrier_height_m = 4;
  auto r = Receiver::CreateCnossos(m, kAt, 0.05, road);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("acoustics.propagation.barrier_from_road_edge_m", 0), 0u)
      << r.status().message();
  road = Road();
  road.site.p_favourable = 1.5;
  r = Receiver::CreateCnossos(m, kAt, 0.05, road);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("acoustics.propagation.p_favourable", 0), 0u);
  road = Road();
  road.site.atmosphere.humidity_pct = 5;
  r = Receiver::CreateCnossos(m, kAt, 0.05, road);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("acoustics.propagation.atmosphere.humidity_pct", 0), 0u);
  EXPECT_EQ(ReceiverModelName(ReceiverModel::kPaper), "paper");
  EXPECT_EQ(ReceiverModelName(ReceiverModel::kCnossos), "cnossos");
}

}  // namespace
}  // namespace noisevsl::acoustics
