// The comparators (schedule, traffic VSL) and the operator metrics (mobility, air) through
// the run loop, against the scripted simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "noisevsl/run/operator_metrics.h"
#include "noisevsl/run/run_loop.h"
#include "testing/test_scenario.h"

namespace noisevsl::run {
namespace {

using acoustics::Category;

struct Fixture {
  config::Scenario scenario = testing::PaperLikeScenario();
  acoustics::EmissionModel model =
      acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, {}).value();
  sim::CorridorGeometry geo{1000, 2000, 3000, 0};

  Fixture() {
    scenario.evaluation.start_h = 21;
    scenario.evaluation.duration_h = 2.0;
    scenario.evaluation.discard_h = 0;
    config::ScenarioSpec a66;
    a66.name = "A66";
    a66.kind = config::ScenarioKind::kSchedule;
    a66.schedule = {{{6, 120, 80}, {22, 100, 80}}};
    scenario.scenarios.push_back(a66);
    config::ScenarioSpec bav;
    bav.name = "BAV";
    bav.kind = config::ScenarioKind::kSchedule;
    bav.schedule = {{{6, 100, 80}, {22, 80, 60}}};
    scenario.scenarios.push_back(bav);
    config::ScenarioSpec tr;
    tr.name = "TRAFFIC";
    tr.kind = config::ScenarioKind::kTraffic;
    control::TrafficLevelSpec h;
    h.name = "harmonisation";
    h.pass_kmh = 80;
    h.hgv_kmh = 80;
    h.on_flow_vph_lane = 600;  // 1800 veh/h on 3 lanes
    h.off_flow_vph_lane = 400;
    tr.traffic.baseline = {100, 80};
    tr.traffic.levels = {h};
    scenario.scenarios.push_back(tr);
  }
  // Cars (free 40 m/s) every `car_s` seconds and an HGV (free 25 m/s) every 20 s.
  std::vector<sim::ScriptedVehicle> Traffic(double car_s = 4, double until_s = -1) const {
    std::vector<sim::ScriptedVehicle> v;
    const double end = until_s > 0 ? until_s : scenario.evaluation.duration_h * 3600;
    for (double t = 0; t < end; t += car_s) v.push_back({Category::k1, t, 40, -3.5});
    for (double t = 2; t < end; t += 20) v.push_back({Category::k3, t, 25, 3.5});
    return v;
  }
  Result<RunResult> Run(const std::string& name, sim::ScriptedSimulator* sim) {
    LoopSpec spec;
    spec.scenario = &scenario;
    for (const auto& s : scenario.scenarios) {
      if (s.name == name) spec.run = &s;
    }
    spec.model = &model;
    spec.receiver = ReceiverAtE2Midpoint(geo, 25, 4);
    return RunLoop(*sim, spec);
  }
};

// 21:00–23:00: the A 66 schedule shows 120/80 until 22:00 and 100/80 from 22:00 on, the
// Bavarian one 100/80 then 80/60; each change reaches the simulator once, at 22:00.
TEST(OperatorsRunLoopTest, ScheduleChangesTheLimitsAtTheConfiguredHour) {
  for (const auto& [name, day, night] :
       {std::tuple{"A66", control::StageSpec{120, 80}, control::StageSpec{100, 80}},
        std::tuple{"BAV", control::StageSpec{100, 80}, control::StageSpec{80, 60}}}) {
    Fixture f;
    sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
    auto r = f.Run(name, &sim);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const auto& calls = sim.limit_calls();
    ASSERT_EQ(calls.size(), 2u) << name;
    EXPECT_DOUBLE_EQ(calls[0].time_s, 0);
    EXPECT_DOUBLE_EQ(calls[0].pass_kmh, day.pass_kmh);
    EXPECT_DOUBLE_EQ(calls[0].hgv_kmh, day.hgv_kmh);
    EXPECT_DOUBLE_EQ(calls[1].time_s, 3600);  // 22:00
    EXPECT_DOUBLE_EQ(calls[1].pass_kmh, night.pass_kmh);
    EXPECT_DOUBLE_EQ(calls[1].hgv_kmh, night.hgv_kmh);
    ASSERT_EQ(r->gantries.front().limit_changes.size(), 2u);
    EXPECT_EQ(r->gantries.front().limit_changes[1].stage,
              name == std::string("A66") ? 0 : -1);  // 80/60: off table
    EXPECT_EQ(r->gantries.front().limit_changes[0].stage, name == std::string("A66") ? -1 : 0);
    for (const ControlRow& row : r->gantries.front().control) {
      const control::StageSpec want = row.clock_s < 22 * 3600 ? day : night;
      EXPECT_DOUBLE_EQ(row.pass_kmh, want.pass_kmh) << row.clock_s;
      EXPECT_EQ(row.reason, "schedule");
    }
    // Long after 22:00 the cars drive the night limit on E2 (min(free 40 m/s, limit)).
    EXPECT_NEAR(r->gantries.front().control.back().speed_e2_kmh[kGroupCar], night.pass_kmh, 1e-9);
    std::int64_t transitions = 0;
    for (std::int64_t t : r->gantries.front().transitions) transitions += t;
    EXPECT_EQ(transitions, 1);
  }
}

// Dense traffic (a car every 2 s + an HGV every 20 s = 1980 veh/h = 660 per lane) switches
// the harmonisation level on; after the cars stop (t = 1800 s) it switches off again.
TEST(OperatorsRunLoopTest, TrafficVslSwitchesOnFlowWithHysteresis) {
  Fixture f;
  auto traffic = f.Traffic(2, 1800);
  sim::ScriptedSimulator sim(f.geo, traffic, f.scenario.control.groups, 1.0);
  auto r = f.Run("TRAFFIC", &sim);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& calls = sim.limit_calls();
  ASSERT_EQ(calls.size(), 3u);
  EXPECT_DOUBLE_EQ(calls[0].pass_kmh, 100);
  EXPECT_DOUBLE_EQ(calls[1].pass_kmh, 80);
  EXPECT_DOUBLE_EQ(calls[1].time_s, 60);  // the first full window
  EXPECT_DOUBLE_EQ(calls[2].pass_kmh, 100);
  EXPECT_GT(calls[2].time_s, 1800);
  EXPECT_LE(calls[2].time_s, 1800 + 120);
  EXPECT_EQ(r->gantries.front().control[10].reason, "harmonisation");
  EXPECT_EQ(r->gantries.front().control.back().reason, "baseline");
  EXPECT_EQ(r->gantries.front().control[10].active_stage, 2);  // 80/80 is stage 2 of the table
}

// Travel time through E1 + E2 (2000 m): cars at min(40 m/s, 100 km/h) = 27.78 m/s take 72 s,
// HGVs at min(25 m/s, 80 km/h) = 22.22 m/s take 90 s, both to within one step; the
// free-flow reference is the stage-0 limit, so the delay is that quantisation only.
TEST(OperatorsRunLoopTest, MobilityOfTheScriptedTraffic) {
  Fixture f;
  f.scenario.evaluation.start_h = 6;
  f.scenario.evaluation.duration_h = 1;
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("S1", &sim);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const std::size_t P = r->period_names.size();
  const MobilityAcc& car = r->mobility[P][kGroupCar];
  const MobilityAcc& hgv = r->mobility[P][kGroupHgv];
  const MobilityAcc& all = r->mobility[P][kGroupAll];
  ASSERT_GT(car.passages, 800);  // a car every 4 s, the last 72 s do not leave
  EXPECT_EQ(all.passages, car.passages + hgv.passages);
  EXPECT_NEAR(car.travel_time_sum_s / static_cast<double>(car.passages), 72, 1.0);
  EXPECT_NEAR(hgv.travel_time_sum_s / static_cast<double>(hgv.passages), 90, 1.0);
  EXPECT_NEAR(r->free_flow_s[0], 72, 1e-9);
  EXPECT_NEAR(r->free_flow_s[1], 90, 1e-9);
  EXPECT_LT(std::fabs(car.delay_sum_s / static_cast<double>(car.passages)), 1.0);
  EXPECT_EQ(car.stops, 0);
  // Throughput: exits in the hour (period "night" 06:00–07:00 holds the whole hour).
  EXPECT_DOUBLE_EQ(r->evaluated_s[P], 3600);
  EXPECT_EQ(car.exits, car.passages);
  results::RunSummary s;
  AddOperatorMetrics(*r, &s);
  ASSERT_EQ(s.mobility.size(), P + 1);
  EXPECT_EQ(s.mobility[0].period, "24h");
  const results::NamedValues& cv = s.mobility[0].classes[0].second;
  EXPECT_DOUBLE_EQ(results::ValueOf(cv, "throughput_vph"), static_cast<double>(car.exits));
  EXPECT_NEAR(results::ValueOf(cv, "travel_time_p95_s"), 72, 1.0);
  EXPECT_NEAR(results::ValueOf(cv, "vehicle_hours_h"), car.travel_time_sum_s / 3600, 1e-9);
}

// A static 60/60 limit below which the scripted cars never fall gives no stops; the
// fake's speed drop at a limit change is instantaneous, so a stop needs < 10 km/h: with a
// 5 km/h limit every vehicle in the zone stops once.
TEST(OperatorsRunLoopTest, StopsCountSpeedsBelowTenKmh) {
  Fixture f;
  f.scenario.evaluation.start_h = 6;
  f.scenario.evaluation.duration_h = 0.5;
  config::ScenarioSpec crawl;
  crawl.name = "CRAWL";
  crawl.limits = {5, 5};
  f.scenario.scenarios.push_back(crawl);
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("CRAWL", &sim);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const std::size_t P = r->period_names.size();
  const MobilityAcc& all = r->mobility[P][kGroupAll];
  ASSERT_GT(all.passages, 0);          // 2000 m at 1.39 m/s: 1440 s; the first vehicles leave
  EXPECT_EQ(all.stops, all.passages);  // exactly one stop each
  EXPECT_NEAR(all.travel_time_sum_s / static_cast<double>(all.passages), 1440, 1.0);
}

// Air: the fake emits fixed rates per vehicle on E1 + E2; the run sums rate × time in the
// zone, per km it is the rate over the speed.
TEST(OperatorsRunLoopTest, AirSumsTheSimulatorsZoneTotals) {
  Fixture f;
  f.scenario.evaluation.start_h = 6;
  f.scenario.evaluation.duration_h = 1;
  std::vector<sim::ScriptedVehicle> cars;
  for (double t = 0; t < 3600; t += 4) cars.push_back({Category::k1, t, 40, 0});
  sim::ScriptedSimulator sim(f.geo, cars, f.scenario.control.groups, 1.0);
  std::array<sim::ScriptedSimulator::EmissionRates, acoustics::kCategories> rates{};
  rates[0] = {2000, 50, 2};  // mg/s
  sim.set_emission_rates(rates);
  auto r = f.Run("S1", &sim);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const std::size_t P = r->period_names.size();
  const AirAcc& a = r->air[P];
  // Vehicle-seconds in the zone = vehicle_m / speed (all at 27.78 m/s): CO2 = 2000 mg/s x that.
  const double vehicle_s = a.vehicle_m / (100 / 3.6);
  EXPECT_NEAR(a.co2_mg, 2000 * vehicle_s, 1e-6 * a.co2_mg);
  EXPECT_NEAR(a.nox_mg, 50 * vehicle_s, 1e-6 * a.nox_mg);
  // ~ 18 cars in the zone at a time (72 s / 4 s) for an hour.
  EXPECT_NEAR(vehicle_s, 18 * 3600, 0.02 * 18 * 3600);
  results::RunSummary s;
  AddOperatorMetrics(*r, &s);
  const results::NamedValues& air = s.air[0].second;
  EXPECT_EQ(s.air[0].first, "24h");
  EXPECT_NEAR(results::ValueOf(air, "co2_kg"), a.co2_mg * 1e-6, 1e-12);
  EXPECT_NEAR(results::ValueOf(air, "co2_kg_per_h"), a.co2_mg * 1e-6, 1e-9);  // 1 h
  // g/vkm = (2 g/s) / (0.02778 km/s) = 72 g/km.
  EXPECT_NEAR(results::ValueOf(air, "co2_g_per_vkm"), 72, 1e-6);
}

TEST(OperatorsRunLoopTest, Percentile95IsTheNearestRank) {
  EXPECT_TRUE(std::isnan(Percentile95({})));
  EXPECT_DOUBLE_EQ(Percentile95({3}), 3);
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(Percentile95(v), 95);
  EXPECT_DOUBLE_EQ(Percentile95({1, 2}), 2);
}

}  // namespace
}  // namespace noisevsl::run
