// PlanExperiment: which runs, in which order, what each waits for, which are complete —
// pure (no folder, no fork): completeness comes from a predicate.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "noisevsl/experiment/experiment.h"

namespace noisevsl::experiment {
namespace {

config::Scenario ThreeScenarios(config::TargetCalibration calibrate) {
  config::Scenario s;
  s.source_name = "test.toml";
  s.hash = "h";
  s.control.target.periods = {{"day", 7, 89.5}, {"evening", 19, 88.1}, {"night", 23, 80.0}};
  s.control.target.calibrate = calibrate;
  s.scenarios = {{"S1", "baseline", config::ScenarioKind::kStatic, {100, 80}},
                 {"S2", "vsl", config::ScenarioKind::kController, {}},
                 {"S3", "low", config::ScenarioKind::kStatic, {60, 60}}};
  s.experiment.seeds = {1, 2, 3};
  s.experiment.calibration_scenario = "S1";
  return s;
}

ExperimentOptions Opts(int seeds = 0, std::vector<std::string> scenarios = {}) {
  ExperimentOptions o;
  o.seeds = seeds;
  o.scenarios = std::move(scenarios);
  return o;
}

const CompleteFn kNoneComplete = [](const PlannedRun&) { return false; };

std::vector<std::string> StartOrder(const Plan& p) {
  std::vector<std::string> out;
  for (std::size_t i : p.start_order) out.push_back(p.runs[i].dir);
  return out;
}

TEST(PlanExperiment, BaselineStartsTheCalibrationSourcesFirstAndS2WaitsForThem) {
  Result<Plan> p =
      PlanExperiment(ThreeScenarios(config::TargetCalibration::kBaseline), Opts(2), kNoneComplete);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->seeds, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(p->scenarios, (std::vector<std::string>{"S1", "S2", "S3"}));
  ASSERT_EQ(p->runs.size(), 6u);
  EXPECT_EQ(p->runs[0].dir, "runs/S1_seed1");  // configuration order
  EXPECT_EQ(p->runs[5].dir, "runs/S3_seed2");
  EXPECT_TRUE(p->calibrate_from_runs);
  EXPECT_TRUE(p->any_controller);
  for (const PlannedRun& r : p->runs) {
    EXPECT_EQ(r.calibration_source, r.scenario == "S1") << r.dir;
    EXPECT_EQ(r.needs_calibration, r.scenario == "S2") << r.dir;
    EXPECT_FALSE(r.complete);
  }
  EXPECT_EQ(StartOrder(*p),
            (std::vector<std::string>{"runs/S1_seed1", "runs/S1_seed2", "runs/S2_seed1",
                                      "runs/S2_seed2", "runs/S3_seed1", "runs/S3_seed2"}));
}

TEST(PlanExperiment, ConfigCalibrationWaitsForNothing) {
  Result<Plan> p =
      PlanExperiment(ThreeScenarios(config::TargetCalibration::kConfig), Opts(1), kNoneComplete);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_FALSE(p->calibrate_from_runs);
  for (const PlannedRun& r : p->runs) {
    EXPECT_FALSE(r.needs_calibration);
    EXPECT_FALSE(r.calibration_source);
  }
  EXPECT_EQ(StartOrder(*p),
            (std::vector<std::string>{"runs/S1_seed1", "runs/S2_seed1", "runs/S3_seed1"}));
}

// Complete runs are marked (the scheduler skips them); of a scenario not selected only
// the complete runs stay in the plan (the summary still describes them); a controller
// scenario pulls in the calibration scenario.
TEST(PlanExperiment, CompleteAndUnselectedRuns) {
  const std::set<std::string> complete = {"runs/S1_seed1", "runs/S3_seed2"};
  const CompleteFn is_complete = [&](const PlannedRun& r) { return complete.count(r.dir) > 0; };
  Result<Plan> p = PlanExperiment(ThreeScenarios(config::TargetCalibration::kBaseline),
                                  Opts(2, {"S2"}), is_complete);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  std::vector<std::string> dirs;
  for (const PlannedRun& r : p->runs) dirs.push_back(r.dir + (r.complete ? " complete" : ""));
  EXPECT_EQ(dirs,
            (std::vector<std::string>{"runs/S1_seed1 complete", "runs/S1_seed2", "runs/S2_seed1",
                                      "runs/S2_seed2", "runs/S3_seed2 complete"}));
  EXPECT_EQ(p->scenarios, (std::vector<std::string>{"S1", "S2", "S3"}));

  // S3 alone under "baseline": no calibration needed, S1 is not pulled in.
  p = PlanExperiment(ThreeScenarios(config::TargetCalibration::kBaseline), Opts(2, {"S3"}),
                     kNoneComplete);
  ASSERT_TRUE(p.ok());
  ASSERT_EQ(p->runs.size(), 2u);
  EXPECT_EQ(p->runs[0].scenario, "S3");
  EXPECT_FALSE(p->any_controller);
}

TEST(PlanExperiment, BadOptionsAreInputErrors) {
  const config::Scenario sc = ThreeScenarios(config::TargetCalibration::kBaseline);
  EXPECT_EQ(PlanExperiment(sc, Opts(4), kNoneComplete).status().code(), StatusCode::kInvalidInput);
  EXPECT_EQ(PlanExperiment(sc, Opts(-1), kNoneComplete).status().code(), StatusCode::kInvalidInput);
  Result<Plan> unknown = PlanExperiment(sc, Opts(0, {"S9"}), kNoneComplete);
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(unknown.status().message().find("S1, S2, S3"), std::string::npos);
  config::Scenario no_source = sc;
  no_source.experiment.calibration_scenario = "S2";  // a controller scenario
  EXPECT_EQ(PlanExperiment(no_source, Opts(), kNoneComplete).status().code(),
            StatusCode::kInvalidInput);
  config::Scenario unsafe = sc;
  unsafe.scenarios[2].name = "../S3";
  EXPECT_EQ(PlanExperiment(unsafe, Opts(), kNoneComplete).status().code(),
            StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace noisevsl::experiment
