// [network] (config/read_network.cc, network/params.h): what the reader and the network
// layer's checks refuse, each at its key path with the TOML line (docs/networks.md).
#include <gtest/gtest.h>

#include <string>

#include "config/parse.h"

namespace noisevsl::config {
namespace {

using test_parse::Errors;
using test_parse::Parse;

// A 6 km road: two on-ramps, one off-ramp, a lane drop at 4 km; two gantries.
std::string Road(const std::string& extra = "") {
  return R"(
[network]
kind = "road"
[[network.sections]]
length_m = 4000.0
lanes = 3
[[network.sections]]
length_m = 2000.0
lanes = 2
[[network.ramps]]
name = "on1"
at_m = 1500.0
kind = "on"
share_pct = 12.0
[[network.ramps]]
name = "on2"
at_m = 3000.0
kind = "on"
share_pct = { car = 10.0, hgv = 5.0 }
[[network.ramps]]
name = "off1"
at_m = 5000.0
kind = "off"
share_pct = 20.0
[[network.gantries]]
name = "g1"
at_m = 2000.0
[[network.gantries]]
name = "g2"
at_m = 4500.0
perception_m = 800.0
)" + extra;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(NetworkConfig, TheCorridorIsTheDefaultAndItsHashIsUnchanged) {
  auto plain = Parse("");
  auto corridor = Parse("[network]\nkind = \"corridor\"\n");
  ASSERT_TRUE(plain.ok() && corridor.ok());
  EXPECT_EQ(plain->hash, corridor->hash);
  EXPECT_EQ(plain->layout.gantries.size(), 1U);
  EXPECT_EQ(plain->layout.mainline[1].id, "E1");
}

TEST(NetworkConfig, AValidRoadIsReadIntoItsLayoutAndHashed) {
  auto road = Parse(Road());
  ASSERT_TRUE(road.ok()) << road.status().message();
  EXPECT_EQ(road->layout.kind, network::NetworkKind::kRoad);
  ASSERT_EQ(road->layout.gantries.size(), 2U);
  EXPECT_EQ(road->layout.gantries[1].name, "g2");
  EXPECT_DOUBLE_EQ(road->layout.gantries[1].e1.start_m, 3700);
  ASSERT_EQ(road->network.ramps.size(), 3U);
  EXPECT_DOUBLE_EQ(road->network.ramps[1].share->hgv_pct[7], 5);
  // The hash is the road's: another from the corridor's, another when a gantry moves.
  auto plain = Parse("");
  auto moved = Parse(Replace(Road(), "at_m = 4500.0", "at_m = 4600.0"));
  ASSERT_TRUE(plain.ok() && moved.ok());
  EXPECT_NE(road->hash, plain->hash);
  EXPECT_NE(road->hash, moved->hash);
}

TEST(NetworkConfig, AUserSumoNetworkIsNotRunnableYet) {
  const std::string e = Errors(
      "[network]\nkind = \"sumo\"\nnet_file = \"a.net.xml\"\nroute = [\"e1\"]\n"
      "[[network.gantries]]\nat_m = 1200.0\n");
  EXPECT_NE(e.find("network.kind: \"sumo\": not runnable yet"), std::string::npos) << e;
}

TEST(NetworkConfig, TheLastZoneEndsBeforeTheRoadDoes) {
  const std::string e = Errors(Replace(Road(), "at_m = 4500.0", "at_m = 4950.0"));
  EXPECT_NE(e.find("network.gantries[1].at_m: gantry off the route"), std::string::npos) << e;
}

TEST(NetworkConfig, AGantryOffTheRouteOrOverlappingAnother) {
  std::string e = Errors(Replace(Road(), "at_m = 2000.0", "at_m = 500.0"));
  EXPECT_NE(e.find("t.toml:25: network.gantries[0].at_m: gantry off the route"), std::string::npos)
      << e;
  e = Errors(Replace(Road(), "at_m = 4500.0", "at_m = 3500.0"));
  EXPECT_NE(e.find("network.gantries[1].perception_m: overlaps gantry g2"), std::string::npos) << e;
}

TEST(NetworkConfig, ARampBeyondTheRoadsEnd) {
  const std::string e = Errors(Replace(Road(), "at_m = 5000.0", "at_m = 6500.0"));
  EXPECT_NE(e.find("t.toml:20: network.ramps[2].at_m: ramp beyond the road"), std::string::npos)
      << e;
}

TEST(NetworkConfig, KeysOfTheWrongKindOrUnknown) {
  EXPECT_NE(
      Errors("[network]\nkind = \"road\"\n[corridor]\nlanes = 2\n").find("corridor: describes"),
      std::string::npos);
  EXPECT_NE(
      Errors(Replace(Road(), "kind = \"road\"\n", "kind = \"road\"\nnet_file = \"x.net.xml\"\n"))
          .find("network.net_file"),
      std::string::npos);
  EXPECT_NE(Errors(Replace(Road(), "lanes = 2\n", "lanes = 2\nsurface = \"DEF\"\n"))
                .find("network.sections[1].surface"),
            std::string::npos);
  EXPECT_NE(Errors(Replace(Road(), "share_pct = 20.0", "share_pct = [1.0, 2.0]"))
                .find("network.ramps[2].share_pct: expected a share in % or an array of 24"),
            std::string::npos);
  EXPECT_NE(Errors(Replace(Road(), "share_pct = 20.0", "share_pct = 120.0"))
                .find("network.ramps[2].share_pct"),
            std::string::npos);
  EXPECT_NE(Errors("[network]\nkind = \"sumo\"\n").find("network.net_file: kind \"sumo\" needs"),
            std::string::npos);
}

TEST(NetworkConfig, MessagesQuoteWhatTheyRepeat) {
  const std::string e = Errors(Replace(Road(), "name = \"g2\"", "name = \"g\\u001b[31m\""));
  EXPECT_EQ(e.find('\x1b'), std::string::npos) << e;
  EXPECT_NE(e.find("network.gantries[1].name"), std::string::npos) << e;
}

}  // namespace
}  // namespace noisevsl::config

namespace noisevsl::config {
namespace {

// The road of Road() with its ramp flows from three A 66 stations of the built-in file.
std::string StationsRoad(const std::string& stations) {
  std::string road = Road();
  for (const char* share :
       {"share_pct = 12.0\n", "share_pct = { car = 10.0, hgv = 5.0 }\n", "share_pct = 20.0\n"})
    road = Replace(road, share, "");
  return road + "[demand.stations]\n" + stations;
}

TEST(NetworkConfig, StationsGiveTheEntryTheRampsAndTheCountPoints) {
  auto s = Parse(StationsRoad("numbers = [6902, 6832, 6894]\nat_m = [500.0, 2500.0, 5500.0]\n"));
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->demand.station.number, 6902);
  ASSERT_EQ(s->network.count_points.size(), 3u);
  EXPECT_EQ(s->network.count_points[1].name, "st6832");
  EXPECT_GT(s->network.count_points[0].observed_vph[0][8], 1000);  // cars at 08:00, Ri1
  for (const network::RampSpec& r : s->network.ramps) EXPECT_TRUE(r.share.has_value());
  ASSERT_EQ(s->layout.counts.size(), 3u);
  // Chainages from Betriebs_km: 24.7, 21.5, 20.7 km from origin 24.7.
  auto by_km = Parse(StationsRoad("numbers = [6902, 6832, 6894]\n"));
  ASSERT_TRUE(by_km.ok()) << by_km.status().message();
  EXPECT_NEAR(by_km->network.count_points[1].at_m, 3200, 1e-6);
  EXPECT_NEAR(by_km->network.count_points[2].at_m, 4000, 1e-6);
  EXPECT_NE(s->hash, by_km->hash);
}

TEST(NetworkConfig, BadStationsAreRefusedAtTheirKey) {
  // A station missing from the file.
  EXPECT_NE(Errors(StationsRoad("numbers = [6902, 1234567]\nat_m = [500.0, 2500.0]\n"))
                .find("demand.stations.numbers[1]"),
            std::string::npos);
  // Not in driving order, beyond the road's end, a station without statistics.
  EXPECT_NE(Errors(StationsRoad("numbers = [6902, 6832]\nat_m = [2500.0, 500.0]\n"))
                .find("demand.stations.at_m[1]"),
            std::string::npos);
  EXPECT_NE(Errors(StationsRoad("numbers = [6902, 6832]\nat_m = [500.0, 6500.0]\n"))
                .find("beyond the road's end"),
            std::string::npos);
  EXPECT_NE(Errors(StationsRoad("numbers = [6902, 6893]\nat_m = [500.0, 2500.0]\n"))
                .find("demand.stations.numbers[1]"),
            std::string::npos);
  // share_pct with stations, stations on the corridor, one station, a number for the entry.
  EXPECT_NE(Errors(Road("[demand.stations]\nnumbers = [6902, 6832]\n"))
                .find("network.ramps[0].share_pct"),
            std::string::npos);
  EXPECT_NE(Errors("[demand.stations]\nnumbers = [6902, 6832]\n").find("demand.stations"),
            std::string::npos);
  EXPECT_NE(Errors(StationsRoad("numbers = [6902]\n")).find("demand.stations.numbers"),
            std::string::npos);
  EXPECT_NE(Errors(StationsRoad("numbers = [6902, 6832]\n") + "[demand.station]\nnumber = 6902\n")
                .find("demand.station.number"),
            std::string::npos);
  // Without stations a ramp needs its share.
  EXPECT_NE(Errors(Replace(Road(), "share_pct = 12.0\n", "")).find("network.ramps[0].share_pct"),
            std::string::npos);
}

}  // namespace
}  // namespace noisevsl::config
