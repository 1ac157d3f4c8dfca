// network/station_split.h: the ramps' flows from counts along the road (docs/networks.md
// §Demand from stations).
#include "noisevsl/network/station_split.h"

#include <gtest/gtest.h>

#include "noisevsl/network/od.h"

namespace noisevsl::network {
namespace {

// A 6 km road with stations at 500, 2500 and 5500 m: an on-ramp at 1500 between the first
// two, an off-ramp at 3500 and an on-ramp at 4000 between the last two.
NetworkSpec Road() {
  NetworkSpec n;
  n.kind = NetworkKind::kRoad;
  n.ramp_flows_from_counts = true;
  n.sections = {{6000, 3, 0}};
  n.ramps = {{"on1", 1500, RampKind::kOn, 1, 250, 80, "", std::nullopt},
             {"off1", 3500, RampKind::kOff, 1, 250, 80, "", std::nullopt},
             {"on2", 4000, RampKind::kOn, 1, 250, 80, "", std::nullopt}};
  n.gantries = {{"g1", 2000, 1000, 1000}};
  n.count_points = {{"st1", 1, 500, {}}, {"st2", 2, 2500, {}}, {"st3", 3, 5500, {}}};
  return n;
}

GroupHourFlows Flat(double car, double hgv) {
  GroupHourFlows f{};
  f[0].fill(car);
  f[1].fill(hgv);
  return f;
}

// The mainline flow after every ramp, from the shares, as the OD multipliers carry it.
double FlowAtEnd(const NetworkSpec& n, const std::vector<RampShare>& shares, double q0, bool hgv) {
  NetworkSpec s = n;
  for (std::size_t k = 0; k < shares.size(); ++k) s.ramps[k].share = shares[k];
  const Layout l = RoadLayout(s);
  const std::vector<OdRoute> routes = OdRoutes(l);
  const std::vector<double> m = OdMultipliers(s, l, 8, hgv);
  double out = 0;
  for (std::size_t r = 0; r < routes.size(); ++r)
    if (routes[r].id.ends_with("_out")) out += q0 * m[r];
  return out;
}

TEST(RampSharesFromCounts, TheRampsCarryTheChangeBetweenStations) {
  const NetworkSpec n = Road();
  SplitCounts a;
  const auto shares =
      RampSharesFromCounts(n, {Flat(1000, 100), Flat(1200, 100), Flat(1100, 150)}, 0, &a);
  ASSERT_EQ(shares.size(), 3u);
  EXPECT_NEAR(shares[0].car_pct[8], 20.0, 1e-9);  // +200 on 1000
  EXPECT_NEAR(shares[0].hgv_pct[8], 0.0, 1e-9);
  // −100 cars: off1 takes 100 of 1200; +50 HGVs: on2 adds 50 on 100.
  EXPECT_NEAR(shares[1].car_pct[8], 100.0 / 12.0, 1e-9);
  EXPECT_NEAR(shares[2].hgv_pct[8], 50.0, 1e-9);
  EXPECT_NEAR(FlowAtEnd(n, shares, 1000, false), 1100, 1e-6);
  EXPECT_NEAR(FlowAtEnd(n, shares, 100, true), 150, 1e-6);
  EXPECT_EQ(a.rise_without_on_ramp + a.fall_without_off_ramp + a.off_capped, 0);
}

TEST(RampSharesFromCounts, AnExchangeLeavesAndReturnsWhereBothKindsLie) {
  const NetworkSpec n = Road();
  SplitCounts a;
  const auto shares =
      RampSharesFromCounts(n, {Flat(1000, 100), Flat(1000, 100), Flat(1000, 100)}, 10, &a);
  EXPECT_NEAR(shares[0].car_pct[8], 0.0, 1e-9);          // only an on-ramp: no exchange
  EXPECT_NEAR(shares[1].car_pct[8], 10.0, 1e-9);         // 100 of 1000 leave
  EXPECT_NEAR(shares[2].car_pct[8], 100.0 / 9.0, 1e-9);  // and 100 return onto 900
  EXPECT_NEAR(FlowAtEnd(n, shares, 1000, false), 1000, 1e-6);
}

TEST(RampSharesFromCounts, WhatNoRampCanCarryIsCountedAndDoesNotAccumulate) {
  const NetworkSpec n = Road();
  SplitCounts a;
  // A fall between st1 and st2 (only an on-ramp there), then the flow of st3.
  const auto shares =
      RampSharesFromCounts(n, {Flat(1000, 100), Flat(800, 100), Flat(900, 100)}, 0, &a);
  EXPECT_EQ(a.fall_without_off_ramp, 24);  // car, every hour
  EXPECT_NEAR(shares[0].car_pct[8], 0.0, 1e-9);
  // Against the modelled 1000 (not the counted 800): off1 takes 100.
  EXPECT_NEAR(FlowAtEnd(n, shares, 1000, false), 900, 1e-6);
  // A ramp before the first station gets nothing and is counted once.
  NetworkSpec m = n;
  m.count_points[0].at_m = 1600;
  SplitCounts b;
  (void)RampSharesFromCounts(m, {Flat(1000, 100), Flat(1000, 100), Flat(1000, 100)}, 0, &b);
  EXPECT_EQ(b.ramps_outside_counts, 1);
}

TEST(RampSharesFromCounts, AnOffRampTakesAtMostTheCap) {
  const NetworkSpec n = Road();
  SplitCounts a;
  const auto shares =
      RampSharesFromCounts(n, {Flat(1000, 100), Flat(1000, 100), Flat(0, 100)}, 0, &a);
  EXPECT_NEAR(shares[1].car_pct[8], 100.0 * kMaxOffShare, 1e-9);
  EXPECT_EQ(a.off_capped, 24);
}

}  // namespace
}  // namespace noisevsl::network
