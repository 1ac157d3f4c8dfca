// A road description (two on-ramps, one off-ramp, a lane drop) built by netconvert and run
// by SUMO itself: the connections make proper merges, the origin–destination flows reach
// their ramps, and the road is driven without teleports or collisions (issue #25).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <pugixml.hpp>
#include <string>

#include "noisevsl/common/env.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/network/layout.h"
#include "noisevsl/sim/sumo_backend.h"
#include "noisevsl/sim/sumo_files.h"
#include "testing/fixtures.h"

namespace noisevsl::sim {
namespace {

// A 6 km road: 3 lanes, 2 from 4 km; on-ramps at 1.5 and 3 km, an off-ramp at 5 km; two
// gantries. (ParseScenario refuses kind "road" until the run loop drives several gantries:
// the Scenario is the default with this network.)
network::NetworkSpec Road() {
  network::NetworkSpec n;
  n.kind = network::NetworkKind::kRoad;
  n.sections = {{4000, 3, 0}, {2000, 2, 1.0}};
  network::RampShare s12, s10, s20;
  s12.car_pct.fill(12);
  s12.hgv_pct.fill(12);
  s10.car_pct.fill(10);
  s10.hgv_pct.fill(5);
  s20.car_pct.fill(20);
  s20.hgv_pct.fill(20);
  n.ramps = {{"on1", 1500, network::RampKind::kOn, 1, 250, 80, "", s12},
             {"on2", 3000, network::RampKind::kOn, 1, 250, 80, "", s10},
             {"off1", 5000, network::RampKind::kOff, 1, 250, 80, "", s20}};
  n.gantries = {{"g1", 2000, 1000, 1000}, {"g2", 4500, 800, 1000}};
  return n;
}

TEST(RoadSumo, NetconvertBuildsTheMergesAndSumoDrivesEveryRoute) {
  test::TempDir tmp;
  Env* env = Env::Default();
  auto sc = config::LoadScenario("", env);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  sc->network = Road();
  ASSERT_TRUE(network::ValidateNetwork(sc->network).empty());
  sc->layout = network::RoadLayout(sc->network);
  // Two hours of 2300 vehicles per hour at the entry (about 1450 per lane and hour on the
  // two lanes after the drop, with the ramps' flows: below capacity).
  const std::vector<std::array<double, 5>> flows(2, {1950, 40, 290, 0, 20});
  config::Scenario s = *sc;
  s.evaluation.duration_h = 2;
  auto files = WriteSumoFiles(s, flows, tmp.path() + "/sumo", env);
  ASSERT_TRUE(files.ok()) << files.status().message();

  // The network: the acceleration lane of on1 (4 lanes) and the lane drop (2 lanes).
  pugi::xml_document net;
  ASSERT_TRUE(net.load_file(files->net_file.c_str()));
  std::map<std::string, int> lanes;
  for (pugi::xml_node e : net.child("net").children("edge")) {
    if (std::string(e.attribute("function").as_string()) == "internal") continue;
    lanes[e.attribute("id").as_string()] =
        static_cast<int>(std::distance(e.children("lane").begin(), e.children("lane").end()));
  }
  for (const network::MainlineEdge& e : s.layout.mainline) EXPECT_EQ(lanes[e.id], e.lanes) << e.id;
  EXPECT_EQ(lanes["on1"], 1);
  EXPECT_EQ(lanes["off1"], 1);

  // SUMO itself on the files: every vehicle arrives, none teleports or collides.
  const std::string trips = tmp.path() + "/trips.xml", stats = tmp.path() + "/stats.xml";
  ToolRun run;
  run.argv = {"sumo",
              "-c",
              files->config_file,
              "--tripinfo-output",
              trips,
              "--statistic-output",
              stats,
              "--no-step-log",
              "true",
              "--seed",
              "1"};
  run.default_env = {"SUMO_HOME=/usr/share/sumo"};
  auto r = RunTool(run);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->exit_code, 0) << r->output;
  pugi::xml_document st;
  ASSERT_TRUE(st.load_file(stats.c_str()));
  pugi::xml_node stat = st.child("statistics");
  EXPECT_EQ(stat.child("teleports").attribute("total").as_int(), 0);
  EXPECT_EQ(stat.child("safety").attribute("collisions").as_int(), 0);
  const int inserted = stat.child("vehicles").attribute("inserted").as_int();
  EXPECT_GT(inserted, 5000);
  EXPECT_EQ(stat.child("vehicles").attribute("waiting").as_int(), 0);
  const int running = stat.child("vehicles").attribute("running").as_int();

  // Arrivals per destination edge and departures per origin: the shares of network/od.h.
  pugi::xml_document tr;
  ASSERT_TRUE(tr.load_file(trips.c_str()));
  std::map<std::string, int> from, to;
  for (pugi::xml_node t : tr.child("tripinfos").children("tripinfo")) {
    const std::string dep = t.attribute("departLane").as_string();
    const std::string arr = t.attribute("arrivalLane").as_string();
    ++from[dep.substr(0, dep.rfind('_'))];
    ++to[arr.substr(0, arr.rfind('_'))];
  }
  const int entry = from["m0"];
  EXPECT_NEAR(from["on1"], 0.12 * entry, 0.02 * entry);
  EXPECT_GT(from["on2"], 0);
  const int total_before_off = entry + from["on1"] + from["on2"];
  EXPECT_NEAR(to["off1"], 0.2 * total_before_off, 0.02 * total_before_off);
  EXPECT_EQ(to["off1"] + to[s.layout.mainline.back().id] + running, inserted);
}

// The adapter on the same road: two gantries, each read and actuated on its own zone's
// edges (lane mode: g1 shows 100 km/h, g2 60 km/h), entries and exits per gantry, the
// zone ends seen by the induction loops.
TEST(RoadSumo, TheAdapterDrivesEachGantrysZone) {
  test::TempDir tmp;
  Env* env = Env::Default();
  auto sc = config::LoadScenario("", env);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  sc->network = Road();
  sc->layout = network::RoadLayout(sc->network);
  sc->control.actuation.mode = control::ActuationMode::kLane;
  sc->evaluation.duration_h = 1;
  const std::vector<std::array<double, 5>> flows(1, {1950, 40, 290, 0, 20});
  SimulatorBackend& backend = SumoBackend();
  auto files = backend.WriteInputs(*sc, flows, tmp.path() + "/sumo", env);
  ASSERT_TRUE(files.ok()) << files.status().message();
  EXPECT_TRUE(files->detectors);
  auto sim = backend.Start({&*sc, &*files, 1});
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  Simulator& s = **sim;
  ASSERT_EQ(s.gantry_count(), 2U);
  ASSERT_TRUE(s.SetLimits(0, 100, 80).ok());
  ASSERT_TRUE(s.SetLimits(1, 60, 60).ok());
  EXPECT_FALSE(s.SetLimits(2, 60, 60).ok());
  std::array<std::size_t, 2> entries{}, exits{}, e2_exits{};
  std::array<double, 2> speed_sum{};
  std::array<std::size_t, 2> samples{};
  std::vector<traffic::Observation> obs;
  std::vector<int> handles;
  std::vector<traffic::VehicleSample> on;
  for (int step = 1; step <= 2400; ++step) {
    ASSERT_TRUE(s.Step().ok());
    for (std::size_t g = 0; g < 2; ++g) {
      obs.clear();
      s.TakeE1Entries(g, &obs);
      entries[g] += obs.size();
      handles.clear();
      s.TakeE1Exits(g, &handles);
      exits[g] += handles.size();
      handles.clear();
      s.TakeE2Exits(g, &handles);
      e2_exits[g] += handles.size();
      if (step % 10 != 0 || step < 900) continue;
      s.VehiclesOn(g, Zone::kE2, &on);
      for (const traffic::VehicleSample& v : on) speed_sum[g] += v.speed_mps * 3.6;
      samples[g] += on.size();
    }
  }
  EXPECT_EQ(s.counters().teleports, 0);
  for (std::size_t g = 0; g < 2; ++g) {
    SCOPED_TRACE(g);
    EXPECT_GT(entries[g], 1000U);  // 40 min at about 2500–2800 veh/h
    EXPECT_GT(exits[g], 0.95 * static_cast<double>(entries[g]) - 150);
    ASSERT_GT(samples[g], 0U);
  }
  // g1's E2 (2–3 km) has on2's merge at 3 km at its end: nearly all leave it at its end;
  // g2's E2 (4.5–5.5 km) holds off1 at 5 km, which takes 20 % of the flow.
  EXPECT_GT(e2_exits[0], 0.95 * static_cast<double>(exits[0]) - 100);
  EXPECT_LE(e2_exits[0], exits[0]);
  const double through = static_cast<double>(e2_exits[1]) / static_cast<double>(exits[1]);
  EXPECT_GT(through, 0.72);
  EXPECT_LT(through, 0.84);
  const double g1_kmh = speed_sum[0] / static_cast<double>(samples[0]);
  const double g2_kmh = speed_sum[1] / static_cast<double>(samples[1]);
  EXPECT_GT(g1_kmh, 80);
  EXPECT_LT(g2_kmh, 66);  // the 60 km/h lane limit, times speed factors around 1
  EXPECT_GT(g2_kmh, 45);
}

// Gantry mode with adjacent zones (g2's E1 starts where g1's E2 ends), both showing 60 km/h:
// a vehicle takes g2's limits as it enters g2's zone and keeps them there; g1 giving back
// the own speed factor of vehicles past its zone must not undo g2's (a regression: it did,
// and g2's E2 ran at 73 km/h here, 55 km/h with the fix).
TEST(RoadSumo, AdjacentZonesInGantryModeKeepTheNextGantrysLimits) {
  test::TempDir tmp;
  Env* env = Env::Default();
  auto sc = config::LoadScenario("", env);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  sc->network = Road();
  sc->network.gantries[1].perception_m = 1500;  // E1 [3000, 4500]: adjacent to g1's E2
  sc->network.sections = {{6000, 3, 0}};        // no lane drop: free flow in both zones
  ASSERT_TRUE(network::ValidateNetwork(sc->network).empty());
  sc->layout = network::RoadLayout(sc->network);
  sc->control.actuation.mode = control::ActuationMode::kGantry;
  sc->evaluation.duration_h = 1;
  const std::vector<std::array<double, 5>> flows(1, {1950, 40, 290, 0, 20});
  SimulatorBackend& backend = SumoBackend();
  auto files = backend.WriteInputs(*sc, flows, tmp.path() + "/sumo", env);
  ASSERT_TRUE(files.ok()) << files.status().message();
  auto sim = backend.Start({&*sc, &*files, 1});
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  Simulator& s = **sim;
  ASSERT_TRUE(s.SetLimits(0, 60, 60).ok());
  ASSERT_TRUE(s.SetLimits(1, 60, 60).ok());
  std::array<double, 2> sum{};
  std::array<std::size_t, 2> n{};
  std::vector<traffic::VehicleSample> on;
  std::vector<traffic::Observation> obs;
  std::vector<int> handles;
  for (int step = 1; step <= 2400; ++step) {
    ASSERT_TRUE(s.Step().ok());
    for (std::size_t g = 0; g < 2; ++g) {  // drain what the loop would take
      obs.clear();
      s.TakeE1Entries(g, &obs);
      handles.clear();
      s.TakeE1Exits(g, &handles);
      s.TakeE2Exits(g, &handles);
      if (step % 10 != 0) continue;
      s.VehiclesOn(g, Zone::kE2, &on);
      if (step < 900) continue;
      for (const traffic::VehicleSample& v : on) sum[g] += v.speed_mps * 3.6;
      n[g] += on.size();
    }
  }
  ASSERT_GT(n[0], 0U);
  ASSERT_GT(n[1], 0U);
  std::printf("E2 mean speeds: g1 %.1f, g2 %.1f km/h\n", sum[0] / static_cast<double>(n[0]),
              sum[1] / static_cast<double>(n[1]));
  EXPECT_LT(sum[0] / static_cast<double>(n[0]), 64);
  EXPECT_LT(sum[1] / static_cast<double>(n[1]), 64);
}

}  // namespace
}  // namespace noisevsl::sim
