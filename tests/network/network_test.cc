// network/: ValidateNetwork's rules and RoadLayout's edges and zones (docs/networks.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "noisevsl/network/layout.h"
#include "noisevsl/network/od.h"
#include "noisevsl/network/params.h"

namespace noisevsl::network {
namespace {

// A 6 km road: 3 lanes, then 2 from 4 km (a lane drop); on-ramps at 1.5 and 3 km, an
// off-ramp at 5 km; two gantries.
NetworkSpec Road() {
  NetworkSpec n;
  n.kind = NetworkKind::kRoad;
  n.sections = {{4000, 3, 0}, {2000, 2, 1.0}};
  RampShare share;
  share.car_pct.fill(10);
  share.hgv_pct.fill(5);
  n.ramps = {{"on1", 1500, RampKind::kOn, 1, 250, 80, "", share},
             {"on2", 3000, RampKind::kOn, 1, 300, 80, "", share},
             {"off1", 5000, RampKind::kOff, 1, 250, 80, "", share}};
  n.gantries = {{"g1", 2000, 1000, 1000}, {"g2", 4500, 1000, 1000}};
  return n;
}

bool HasKey(const Problems& p, const std::string& key) {
  return std::any_of(p.begin(), p.end(), [&](const Problem& x) { return x.key == key; });
}

TEST(ValidateNetwork, AValidRoadHasNoProblem) {
  EXPECT_TRUE(ValidateNetwork(Road()).empty());
  EXPECT_DOUBLE_EQ(RoadLengthM(Road()), 6000);
}

TEST(ValidateNetwork, TheCorridorHasNoLists) {
  NetworkSpec n;
  EXPECT_TRUE(ValidateNetwork(n).empty());
  n.gantries = {{"g1", 2000, 1000, 1000}};
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "kind"));
}

TEST(ValidateNetwork, ARampBeyondTheRoadsEnd) {
  NetworkSpec n = Road();
  n.ramps[2].at_m = 6500;
  const Problems p = ValidateNetwork(n);
  ASSERT_TRUE(HasKey(p, "ramps[2].at_m"));
  EXPECT_EQ(p.front().element, 2);
}

TEST(ValidateNetwork, AnAccelerationLaneIntoTheNextRampOrOverASectionBoundary) {
  NetworkSpec n = Road();
  n.ramps[0].accel_lane_m = 1600;  // ends at 3.1 km, after on2 at 3 km
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "ramps[0].accel_lane_m"));
  n = Road();
  n.ramps[1].at_m = 3900;  // its lane would cross the lane drop at 4 km
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "ramps[1].accel_lane_m"));
}

TEST(ValidateNetwork, AGantryOffTheRouteOrOverlappingAnother) {
  NetworkSpec n = Road();
  n.gantries[0].at_m = 500;  // E1 would start at −500 m
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "gantries[0].at_m"));
  n = Road();
  n.gantries[1].at_m = 3500;  // E1 [2500, 3500] overlaps g1's E2 [2000, 3000]
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "gantries[1].perception_m"));
  n = Road();
  n.gantries[1].at_m = 5500;  // E2 would end at 6.5 km
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "gantries[1].at_m"));
}

TEST(ValidateNetwork, NamesAreUniqueAndRampsNeedTheirDemand) {
  NetworkSpec n = Road();
  n.gantries[1].name = "g1";
  n.ramps[1].share.reset();
  const Problems p = ValidateNetwork(n);
  EXPECT_TRUE(HasKey(p, "gantries[1].name"));
  EXPECT_TRUE(HasKey(p, "ramps[1].share_pct"));
}

TEST(ValidateNetwork, RampNamesKeepEdgeAndRouteIdsUnique) {
  for (const char* bad : {"m3", "in", "out", "a_b"}) {
    NetworkSpec n = Road();
    n.ramps[0].name = bad;
    EXPECT_TRUE(HasKey(ValidateNetwork(n), "ramps[0].name")) << bad;
  }
  NetworkSpec n = Road();
  n.ramps[0].name = "main-1.b";
  EXPECT_TRUE(ValidateNetwork(n).empty());
}

TEST(RoadLayout, EdgesCutAtEveryPointThatMatters) {
  const Layout l = RoadLayout(Road());
  ASSERT_FALSE(l.mainline.empty());
  EXPECT_DOUBLE_EQ(l.mainline.front().start_m, 0);
  EXPECT_DOUBLE_EQ(l.mainline.back().end_m, 6000);
  for (std::size_t i = 1; i < l.mainline.size(); ++i)
    EXPECT_DOUBLE_EQ(l.mainline[i].start_m, l.mainline[i - 1].end_m);
  // Cut points: 0 1000 1500 1750 2000 3000 3300 3500 4000 4500 5000 5500 6000.
  EXPECT_EQ(l.mainline.size(), 12U);
  // The acceleration lane of on1: 1500–1750 m, 3 + 1 lanes; the lane drop at 4 km.
  const auto at = [&](double x) {
    for (const MainlineEdge& e : l.mainline)
      if (e.start_m <= x && x < e.end_m) return e;
    return MainlineEdge{};
  };
  EXPECT_EQ(at(1600).lanes, 4);
  EXPECT_EQ(at(1600).accel_lanes, 1);
  EXPECT_EQ(at(1800).lanes, 3);
  EXPECT_EQ(at(4200).lanes, 2);
  EXPECT_DOUBLE_EQ(at(4200).gradient_pct, 1.0);
}

TEST(RoadLayout, GantryZonesAreWholeEdges) {
  const Layout l = RoadLayout(Road());
  ASSERT_EQ(l.gantries.size(), 2U);
  const GantryLayout& g1 = l.gantries[0];
  EXPECT_DOUBLE_EQ(g1.e1.start_m, 1000);
  EXPECT_DOUBLE_EQ(g1.e1.end_m, 2000);
  EXPECT_EQ(g1.e1.edges.size(), 3U);  // 1000–1500, 1500–1750, 1750–2000
  EXPECT_DOUBLE_EQ(g1.e2.start_m, 2000);
  EXPECT_DOUBLE_EQ(g1.e2.end_m, 3000);
  EXPECT_EQ(g1.lanes, 3);
  EXPECT_EQ(l.gantries[1].lanes, 2);
  ASSERT_EQ(l.ramps.size(), 3U);
  EXPECT_DOUBLE_EQ(l.mainline[l.ramps[2].node].start_m, 5000);
}

TEST(RoadLayout, CloseCutPointsMerge) {
  NetworkSpec n = Road();
  n.gantries[0].at_m = 2000.4;  // 0.4 m from nothing else: kept; E1 start 1000.4
  n.ramps[0].at_m = 1000.2;     // 0.2 m after E1's start: merges into it
  const Layout l = RoadLayout(n);
  for (const MainlineEdge& e : l.mainline) EXPECT_GE(e.end_m - e.start_m, kMinEdgeM);
}

TEST(CorridorLayout, ThreeEdgesOneGantry) {
  const Layout l = CorridorLayout(1000, 1000, 1000, 3, 3.5, 100);
  ASSERT_EQ(l.mainline.size(), 3U);
  EXPECT_EQ(l.mainline[1].id, "E1");
  ASSERT_EQ(l.gantries.size(), 1U);
  EXPECT_EQ(l.gantries[0].e1.edges, std::vector<std::string>{"E1"});
  EXPECT_EQ(l.gantries[0].e2.edges, std::vector<std::string>{"E2"});
  EXPECT_DOUBLE_EQ(l.gantries[0].at_m, 2000);
}

}  // namespace
}  // namespace noisevsl::network

namespace noisevsl::network {
namespace {

TEST(OdRoutes, EveryOriginToEveryDestinationDownstream) {
  const Layout l = RoadLayout(Road());
  const std::vector<OdRoute> r = OdRoutes(l);
  std::vector<std::string> ids;
  for (const OdRoute& x : r) ids.push_back(x.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"in_off1", "in_out", "on1_off1", "on1_out", "on2_off1",
                                           "on2_out"}));
  EXPECT_EQ(r[2].edges.front(), "on1");
  EXPECT_EQ(r[2].edges.back(), "off1");
  EXPECT_EQ(r[1].edges.size(), l.mainline.size());
}

TEST(OdMultipliers, RampsAddAndTakeTheirShareOfTheFlowUpstream) {
  const NetworkSpec n = Road();
  const Layout l = RoadLayout(n);
  const std::vector<double> m = OdMultipliers(n, l, 8, false);  // cars: 10 % everywhere
  ASSERT_EQ(m.size(), 6U);
  // Mainline after on1: 1 + 0.1; after on2: 1.1 · 1.1 = 1.21; off1 takes 10 % of it.
  const double total_before_off = 1.21;
  EXPECT_NEAR(m[0] + m[2] + m[4], 0.1 * total_before_off, 1e-12);  // everyone to off1
  EXPECT_NEAR(m[1] + m[3] + m[5], 0.9 * total_before_off, 1e-12);
  EXPECT_NEAR(m[0] / (m[0] + m[1]), 0.1, 1e-12);                 // each origin alike
  EXPECT_NEAR(m[2] + m[3], 0.1, 1e-12);                          // on1's own flow
  const std::vector<double> hgv = OdMultipliers(n, l, 8, true);  // 5 %
  EXPECT_NEAR(hgv[2] + hgv[3], 0.05, 1e-12);
}

}  // namespace
}  // namespace noisevsl::network

namespace noisevsl::network {
namespace {

TEST(ValidateNetwork, ADecelerationLaneAfterThePreviousRampAndOffSectionBoundaries) {
  NetworkSpec n = Road();
  n.ramps[2].decel_lane_m = 250;  // off1 at 5000: [4750, 5000)
  EXPECT_TRUE(ValidateNetwork(n).empty());
  n.ramps[2].decel_lane_m = 1800;  // starts at 3200, before on2's acceleration lane ends (3300)
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "ramps[2].decel_lane_m"));
  n.ramps[2].decel_lane_m = 1500;  // [3500, 5000) holds the section boundary at 4000
  EXPECT_TRUE(HasKey(ValidateNetwork(n), "ramps[2].decel_lane_m"));
}

TEST(RoadLayout, ADecelerationLaneIsAnExtraLaneBeforeTheDiverge) {
  NetworkSpec n = Road();
  n.ramps[2].decel_lane_m = 250;
  const Layout l = RoadLayout(n);
  int with_decel = 0;
  for (const MainlineEdge& e : l.mainline) {
    if (e.decel_lanes == 0) continue;
    ++with_decel;
    EXPECT_DOUBLE_EQ(e.start_m, 4750);
    EXPECT_DOUBLE_EQ(e.end_m, 5000);
    EXPECT_EQ(e.lanes, 3);  // 2 through lanes + 1 deceleration lane
  }
  EXPECT_EQ(with_decel, 1);
}

TEST(RoadLayout, CountSectionsLieOnTheEdgeHoldingTheirChainage) {
  NetworkSpec n = Road();
  n.count_points = {{"st1", 1, 100, {}}, {"st2", 2, 4500, {}}, {"st3", 3, 6000, {}}};
  const Layout l = RoadLayout(n);
  ASSERT_EQ(l.counts.size(), 3u);
  for (const CountSection& c : l.counts) {
    const auto e = std::find_if(l.mainline.begin(), l.mainline.end(),
                                [&](const MainlineEdge& m) { return m.id == c.edge; });
    ASSERT_NE(e, l.mainline.end());
    EXPECT_GE(c.pos_m, 0.5);
    EXPECT_LE(c.pos_m, e->end_m - e->start_m - 0.5 + 1e-9);
    EXPECT_EQ(c.lanes, e->lanes);
  }
  // 4500 is g2's display cross-section, where an edge starts: the loop 0.5 m inside it.
  EXPECT_NEAR(l.counts[1].pos_m, 0.5, 1e-9);
}

}  // namespace
}  // namespace noisevsl::network
