#include "noisevsl/run/run_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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
    scenario.evaluation.start_h = 6;
    scenario.evaluation.duration_h = 1.0;
    scenario.evaluation.discard_h = 0;
  }
  // A car every 4 s (free 40 m/s) and an HGV every 20 s (free 25 m/s), lanes ±3.5 m.
  std::vector<sim::ScriptedVehicle> Traffic() const {
    std::vector<sim::ScriptedVehicle> v;
    const double end = scenario.evaluation.duration_h * 3600;
    for (double t = 0; t < end; t += 4) v.push_back({Category::k1, t, 40, -3.5});
    for (double t = 2; t < end; t += 20) v.push_back({Category::k3, t, 25, 3.5});
    return v;
  }
  Result<RunResult> Run(const std::string& name, sim::ScriptedSimulator* sim,
                        std::vector<double> means = {}) {
    LoopSpec spec;
    spec.scenario = &scenario;
    for (const auto& s : scenario.scenarios) {
      if (s.name == name) spec.run = &s;
    }
    spec.model = &model;
    spec.period_means_dba = std::move(means);
    spec.receiver = ReceiverAtE2Midpoint(geo, 25, 4);
    return RunLoop(*sim, spec);
  }
};

TEST(RunLoopTest, ReceiverAtE2MidpointRightOfTravel) {
  sim::CorridorGeometry g{1000, 2000, 3000, 5.25};
  const acoustics::ReceiverPosition p = ReceiverAtE2Midpoint(g, 25, 4);
  EXPECT_DOUBLE_EQ(p.x_m, 2500);
  EXPECT_DOUBLE_EQ(p.y_m, 5.25 - 25);
  EXPECT_DOUBLE_EQ(p.z_m, 4);
}

// The controller with an unreachable target steps down one stage per N_persist = 5
// intervals; every change of the active stage reaches the simulator as SetLimits with
// that stage's limits, and E2 speeds follow.
TEST(RunLoopTest, ControllerDecisionsReachSetLimits) {
  Fixture f;
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("S2", &sim, {0, 0, 0});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& rows = r->gantries.front().control;
  ASSERT_EQ(rows.size(), 60u);  // 1 h / 60 s
  const auto& calls = sim.limit_calls();
  ASSERT_FALSE(calls.empty());
  EXPECT_DOUBLE_EQ(calls[0].time_s, 0);
  EXPECT_DOUBLE_EQ(calls[0].pass_kmh, 100);
  EXPECT_DOUBLE_EQ(calls[0].hgv_kmh, 80);
  std::size_t next_call = 1;
  int prev = 0;
  for (const ControlRow& row : rows) {
    EXPECT_EQ(row.desired_stage, 4) << row.time_s;  // target 0 − 1.5 dB(A): nothing meets it
    const auto& stage = f.scenario.control.stages[static_cast<std::size_t>(row.active_stage)];
    EXPECT_DOUBLE_EQ(row.pass_kmh, stage.pass_kmh);
    if (row.active_stage != prev) {
      EXPECT_EQ(row.active_stage, prev + 1);
      ASSERT_LT(next_call, calls.size());
      EXPECT_DOUBLE_EQ(calls[next_call].time_s, row.time_s);
      EXPECT_DOUBLE_EQ(calls[next_call].pass_kmh, stage.pass_kmh);
      EXPECT_DOUBLE_EQ(calls[next_call].hgv_kmh, stage.hgv_kmh);
      ++next_call;
    }
    prev = row.active_stage;
  }
  EXPECT_EQ(next_call, calls.size());
  EXPECT_EQ(calls.size(), 5u);  // initial + four steps down
  EXPECT_EQ(rows.back().active_stage, 4);
  // Long after the last step down, every vehicle on E2 drives at 60 km/h.
  EXPECT_NEAR(rows.back().speed_e2_kmh[kGroupCar], 60, 1e-9);
  EXPECT_NEAR(rows.back().speed_e2_kmh[kGroupHgv], 60, 1e-9);
  // Early on (stage 0) cars run at 100 and HGVs at 80.
  EXPECT_NEAR(rows[2].speed_e2_kmh[kGroupCar], 100, 1e-9);
  EXPECT_NEAR(rows[2].speed_e2_kmh[kGroupHgv], 80, 1e-9);
  // Stage statistics: the whole hour is in the day period? No: 06:00–07:00 is night.
  EXPECT_EQ(r->gantries.front().transitions[2], 4);
  // Observed flows: 15 cars and 3 HGVs per minute.
  EXPECT_NEAR(rows[10].flow_vph[0], 900, 1e-9);
  EXPECT_NEAR(rows[10].flow_vph[2], 180, 1e-9);
  EXPECT_TRUE(std::isfinite(rows[10].indicator_obs_dba));
}

// limits.csv lists every actuation the simulator received, the warm-up included (the
// control rows start after discard_h): it is what replay.sumocfg re-drives in bare SUMO.
TEST(RunLoopTest, LimitChangesRecordEveryActuationWarmUpIncluded) {
  Fixture f;
  f.scenario.evaluation.discard_h = 0.25;
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("S2", &sim, {0, 0, 0});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& calls = sim.limit_calls();
  ASSERT_EQ(r->gantries.front().limit_changes.size(), calls.size());
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_DOUBLE_EQ(r->gantries.front().limit_changes[i].time_s, calls[i].time_s) << i;
    EXPECT_DOUBLE_EQ(r->gantries.front().limit_changes[i].clock_s, 6 * 3600 + calls[i].time_s) << i;
    EXPECT_DOUBLE_EQ(r->gantries.front().limit_changes[i].pass_kmh, calls[i].pass_kmh) << i;
    EXPECT_DOUBLE_EQ(r->gantries.front().limit_changes[i].hgv_kmh, calls[i].hgv_kmh) << i;
    EXPECT_EQ(r->gantries.front().limit_changes[i].stage, static_cast<int>(i))
        << i;  // one stage down each time
  }
  // Stage 0 at t = 0, then down by one every 5 intervals: the first changes fall in the
  // discarded quarter hour, before the first control row.
  ASSERT_GE(calls.size(), 3u);
  EXPECT_LT(r->gantries.front().limit_changes[1].time_s,
            r->gantries.front().control.front().time_s);
  const std::string csv = LimitsCsv(*r);
  std::size_t three_lines = 0;
  for (int k = 0; k < 3; ++k) three_lines = csv.find('\n', three_lines) + 1;
  EXPECT_EQ(csv.substr(0, three_lines),
            "time_s,clock_s,stage,pass_kmh,hgv_kmh\n"
            "0.0,21600.0,0,100.0,80.0\n"
            "300.0,21900.0,1,90.0,80.0\n");
}

TEST(RunLoopTest, HighTargetHoldsStageZero) {
  Fixture f;
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("S2", &sim, {200, 200, 200});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(sim.limit_calls().size(), 1u);
  for (const ControlRow& row : r->gantries.front().control) EXPECT_EQ(row.active_stage, 0);
}

TEST(RunLoopTest, ControllerWithoutMeansIsAnInputError) {
  Fixture f;
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("S2", &sim);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
}

// Static scenarios: limits set once; the indicator of every stage is still evaluated, and
// S3 is quieter at the receiver than S1 (same scripted traffic).
TEST(RunLoopTest, StaticScenariosAndReceiverOrdering) {
  Fixture f;
  f.scenario.evaluation.discard_h = 0.25;
  sim::ScriptedSimulator s1(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  sim::ScriptedSimulator s3(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r1 = f.Run("S1", &s1);
  auto r3 = f.Run("S3", &s3);
  ASSERT_TRUE(r1.ok()) << r1.status().ToString();
  ASSERT_TRUE(r3.ok()) << r3.status().ToString();
  EXPECT_EQ(s1.limit_calls().size(), 1u);
  EXPECT_EQ(s3.limit_calls().size(), 1u);
  EXPECT_EQ(r1->gantries.front().control.front().active_stage, 0);
  EXPECT_EQ(r3->gantries.front().control.front().active_stage, 4);
  EXPECT_TRUE(std::isnan(r1->gantries.front().control.front().target_dba));  // no means given
  // Evaluated: 45 min → 270 receiver samples, 45 control rows.
  EXPECT_EQ(r1->receivers.front().rows.size(), 270u);
  EXPECT_EQ(r1->gantries.front().control.size(), 45u);
  EXPECT_DOUBLE_EQ(r1->receivers.front().rows.front().time_s, 910);
  const std::size_t P = r1->period_names.size();
  EXPECT_LT(r3->receivers.front().leq[P].LeqDb(), r1->receivers.front().leq[P].LeqDb() - 1.0);
  // The stage indicators are the same traffic → the same ordering in both runs.
  const ControlRow& row = r1->gantries.front().control[5];
  for (int k = 1; k < 5; ++k) EXPECT_LE(row.indicator_dba[k], row.indicator_dba[k - 1] + 1e-9);
  // Stability: every car crosses E1 at a constant speed after entry.
  EXPECT_GT(r1->stability_car.vehicles, 100);
  EXPECT_NEAR(r1->stability_car.speed_sd_mps, 0.0, 1e-9);
  EXPECT_EQ(r1->stability.size(), r1->stability_names.size());
  // Files: header + rows; -inf never printed.
  const std::string csv = ReceiverCsv(*r1);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
  EXPECT_EQ(csv.rfind("time_s,clock_s,lp_dba,leq60_dba,vehicles_e2\n", 0), 0u);
  const std::string ctl = ControlCsv(*r1);
  EXPECT_NE(ctl.find(",indicator_stage4_dba,target_dba,"), std::string::npos);
  const std::string json = RunJson(*r1, RunMeta{});
  EXPECT_NE(json.find("\"ok\": true"), std::string::npos);
}

TEST(RunLoopTest, SameInputsGiveIdenticalFiles) {
  Fixture f;
  sim::ScriptedSimulator a(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  sim::ScriptedSimulator b(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto ra = f.Run("S2", &a, {80, 80, 75});
  auto rb = f.Run("S2", &b, {80, 80, 75});
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(ControlCsv(*ra), ControlCsv(*rb));
  EXPECT_EQ(ReceiverCsv(*ra), ReceiverCsv(*rb));
  EXPECT_EQ(StabilityCsv(*ra), StabilityCsv(*rb));
}

// The time grid is checked at load (config); a hand-made scenario off the grid is a bug.
TEST(RunLoopTest, RejectsIntervalsOffTheStepGrid) {
  Fixture f;
  f.scenario.evaluation.sample_interval_s = 2.5;
  sim::ScriptedSimulator sim(f.geo, f.Traffic(), f.scenario.control.groups, 1.0);
  auto r = f.Run("S1", &sim);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInternal);
  EXPECT_NE(r.status().message().find("evaluation.sample_interval_s = 2.5"), std::string::npos);
  EXPECT_FALSE(config::ParseScenario("[evaluation]\nsample_interval_s = 2.5\n", "t.toml", "/tmp",
                                     Env::Default())
                   .ok());
}

}  // namespace
}  // namespace noisevsl::run

namespace noisevsl::run {
namespace {

// [control.actuation] mode: in lane mode a limit change reaches the vehicles already in
// the zone; in gantry mode a vehicle keeps the limits shown when it entered E1.
TEST(ScriptedActuation, GantryVehiclesKeepTheLimitsTheyPassed) {
  const sim::CorridorGeometry geo{1000, 2000, 3000, 0};
  auto speed_after_change = [&](bool gantry) {
    // Car enters at t = 0 (free 40 m/s); the limit drops from 100 to 60 km/h at t = 5 s;
    // a second car enters at t = 10 s.
    std::vector<sim::ScriptedVehicle> v = {{acoustics::Category::k1, 0, 40, 0},
                                           {acoustics::Category::k1, 10, 40, 0}};
    sim::ScriptedSimulator sim(geo, v, traffic::kPaperLimitGroups, 1.0);
    sim.set_gantry(gantry);
    EXPECT_TRUE(sim.SetLimits(0, 100, 80).ok());
    std::vector<traffic::VehicleSample> e1;
    for (int t = 1; t <= 12; ++t) {
      if (t == 5) {
        EXPECT_TRUE(sim.SetLimits(0, 60, 60).ok());
      }
      EXPECT_TRUE(sim.Step().ok());
    }
    sim.VehiclesOn(0, sim::Zone::kE1, &e1);
    EXPECT_EQ(e1.size(), 2u);
    return std::pair<double, double>(e1.at(0).speed_mps * 3.6, e1.at(1).speed_mps * 3.6);
  };
  const auto lane = speed_after_change(false);
  EXPECT_NEAR(lane.first, 60, 1e-9);
  EXPECT_NEAR(lane.second, 60, 1e-9);
  const auto gantry = speed_after_change(true);
  EXPECT_NEAR(gantry.first, 100, 1e-9);  // passed the sign at 100 km/h
  EXPECT_NEAR(gantry.second, 60, 1e-9);  // passed it at 60 km/h
}

}  // namespace
}  // namespace noisevsl::run
