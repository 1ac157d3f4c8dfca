#include "noisevsl/acoustics/receiver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "noisevsl/acoustics/levels.h"
#include "testing/fixtures.h"

namespace noisevsl::acoustics {
namespace {

acoustics::EmissionModel Model() {
  auto m = acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015,
                                            acoustics::RoadConditions{});
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  return m.value();
}

// One car passing at 90 km/h on the centreline: at the closest point the 3-D distance is
// sqrt(25² + (4 − 0.05)²) = 25.31012 m, so Lp = LW,A(90) − 20 lg 25.31012 − 11
// = LW,A − 28.06588 − 11.
TEST(ReceiverTest, OneVehiclePassingMatchesHandComputation) {
  const acoustics::EmissionModel model = Model();
  auto r = Receiver::Create(model, {2500, -25, 4}, 0.05);
  ASSERT_TRUE(r.ok());
  const double lwa = model.VehicleLwA(acoustics::Category::k1, 90);
  ASSERT_TRUE(std::isfinite(lwa));
  PointSource v;
  v.category = acoustics::Category::k1;
  v.speed_mps = 25;  // 90 km/h
  v.y_m = 0;
  for (double x : {2000.0, 2400.0, 2500.0, 2530.0, 2999.0}) {
    v.x_m = x;
    const double d = std::sqrt((x - 2500) * (x - 2500) + 25.0 * 25.0 + 3.95 * 3.95);
    const double expected = lwa - 20 * std::log10(d) - 11;
    const ReceiverSample s = r->Sample(std::vector<PointSource>{v});
    EXPECT_THAT(s.lp_dba, test::DbNear(expected, 1e-9)) << "x = " << x;
    EXPECT_EQ(s.vehicles, 1);
  }
  v.x_m = 2500;
  EXPECT_THAT(r->VehicleLevel(v), test::DbNear(lwa - 28.06588 - 11, 1e-4));
}

TEST(ReceiverTest, EnergeticSumAndSilence) {
  const acoustics::EmissionModel model = Model();
  auto r = Receiver::Create(model, {2500, -25, 4}, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->Sample({}).lp_dba, acoustics::kSilenceDb);
  PointSource a{Category::k1, 2500, 0, 25};
  PointSource b{Category::k3, 2450, 3.5, 22};
  const double la = r->VehicleLevel(a), lb = r->VehicleLevel(b);
  const ReceiverSample s = r->Sample(std::vector<PointSource>{a, b});
  EXPECT_THAT(s.lp_dba,
              test::DbNear(10 * std::log10(std::pow(10, la / 10) + std::pow(10, lb / 10)), 1e-9));
  // Two identical vehicles at the same spot: +3.0103 dB.
  const ReceiverSample twice = r->Sample(std::vector<PointSource>{a, a});
  EXPECT_THAT(twice.lp_dba - la, test::DbNear(10 * std::log10(2.0), 1e-9));
  // Below the CNOSSOS speed floor the vehicle counts as clamped.
  a.speed_mps = 3;
  EXPECT_EQ(r->Sample(std::vector<PointSource>{a}).clamped, 1);
}

TEST(ReceiverTest, RejectsZeroDistanceGeometry) {
  const acoustics::EmissionModel model = Model();
  EXPECT_FALSE(Receiver::Create(model, {0, 0, 0.05}, 0.05).ok());
  EXPECT_FALSE(Receiver::Create(model, {0, 0, 4}, -1).ok());
}

// Leq over the last 6 snapshots: 10 lg(mean 10^(L/10)); silence counts as zero energy.
TEST(SlidingLeqTest, WindowArithmetic) {
  SlidingLeq w(6);
  EXPECT_EQ(w.LeqDb(), acoustics::kSilenceDb);
  w.Add(60);
  EXPECT_THAT(w.LeqDb(), test::DbNear(60, 1e-12));  // partial window: mean over what there is
  w.Add(70);
  EXPECT_THAT(w.LeqDb(), test::DbNear(10 * std::log10((1e6 + 1e7) / 2), 1e-9));
  for (int i = 0; i < 4; ++i) w.Add(60);
  EXPECT_TRUE(w.full());
  // {60, 70, 60, 60, 60, 60}
  EXPECT_THAT(w.LeqDb(), test::DbNear(10 * std::log10((5e6 + 1e7) / 6), 1e-9));
  w.Add(acoustics::kSilenceDb);  // drops the first 60: {70, 60, 60, 60, 60, -inf}
  EXPECT_THAT(w.LeqDb(), test::DbNear(10 * std::log10((4e6 + 1e7) / 6), 1e-9));
  w.Add(acoustics::kSilenceDb);  // drops 70: {60 ×4, -inf ×2}
  EXPECT_THAT(w.LeqDb(), test::DbNear(10 * std::log10(4e6 / 6), 1e-9));
  for (int i = 0; i < 4; ++i) w.Add(acoustics::kSilenceDb);
  EXPECT_EQ(w.LeqDb(), acoustics::kSilenceDb);
}

}  // namespace
}  // namespace noisevsl::acoustics
