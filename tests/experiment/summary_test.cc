// Aggregation over seeds, calibration from S1 series, the resume rule: SUMO-free, from
// synthetic run folders.
#include "noisevsl/experiment/summary.h"

#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "noisevsl/common/env.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/results/run_summary.h"
#include "testing/fixtures.h"

namespace noisevsl::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json RunJson(const std::string& scenario, int seed, double leq24, double car_speed, int teleports) {
  json j;
  j["ok"] = true;
  j["scenario"] = scenario;
  j["seed"] = seed;
  j["config_hash"] = "h1";
  j["sumo_version"] = "1.15.0";
  j["noisevsl_version"] = "0.1.0";
  j["wall_time_s"] = 100.0 + seed;  // must not reach summary.json
  j["leq_dba"] = {{"24h", leq24}, {"day", leq24 + 1}, {"evening", leq24}, {"night", leq24 - 5}};
  j["speed_kmh"] = {{"car", {{"24h", car_speed}, {"day", car_speed}}},
                    {"hgv", {{"24h", 80.0}}},
                    {"all", {{"24h", car_speed - 1}}}};
  j["stability"] = {{"car",
                     {{"speed_sd_mps", 0.5 * seed},
                      {"max_decel_mps2", 1.0},
                      {"reversals", 2},
                      {"vehicles", 10}}}};
  if (scenario == "S2") {
    j["stages"] = {
        {"day",
         {{"share", {0.0, 0.1 * seed, 0.5, 0.4 - 0.1 * seed, 0.0}}, {"transitions", 4 * seed}}}};
  }
  j["anomalies"] = {{"teleports", teleports}, {"collisions", 0}};
  return j;
}

TEST(ExperimentSummary, MeanAndSampleSdOverSuccessfulSeeds) {
  const test::TempDir dir_tmp("summary_agg");
  const std::string dir = dir_tmp.path();
  SummaryInput in;
  in.config_hash = "h1";
  in.seeds = {1, 2, 3};
  in.scenarios = {"S1", "S2"};
  const double leq[3] = {60, 62, 64};
  for (int seed = 1; seed <= 3; ++seed) {
    test::WriteFile(dir + "/runs/S1_seed" + std::to_string(seed) + "/run.json",
                    RunJson("S1", seed, leq[seed - 1], 90 + seed, seed).dump());
    in.runs.push_back(
        {"S1", static_cast<std::uint32_t>(seed), true, "runs/S1_seed" + std::to_string(seed), ""});
  }
  // S2: seeds 1 and 2 ok, seed 3 failed (its folder holds junk that must not be read).
  for (int seed = 1; seed <= 2; ++seed) {
    test::WriteFile(dir + "/runs/S2_seed" + std::to_string(seed) + "/run.json",
                    RunJson("S2", seed, 58 + seed, 70, 0).dump());
    in.runs.push_back(
        {"S2", static_cast<std::uint32_t>(seed), true, "runs/S2_seed" + std::to_string(seed), ""});
  }
  test::WriteFile(dir + "/runs/S2_seed3/run.json", "{not json");
  in.runs.push_back({"S2", 3, false, "runs/S2_seed3", "external tool: SUMO failed"});

  Result<std::string> text = SummaryJson(dir, in, Env::Default());
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  const json s = json::parse(*text);
  EXPECT_EQ(s["config_hash"], "h1");
  EXPECT_EQ(s["sumo_version"], "1.15.0");
  EXPECT_EQ(s["seeds"], json({1, 2, 3}));
  const json& s1 = s["scenarios"]["S1"];
  EXPECT_DOUBLE_EQ(s1["leq_dba"]["24h"]["mean"].get<double>(), 62.0);
  EXPECT_DOUBLE_EQ(s1["leq_dba"]["24h"]["sd"].get<double>(), 2.0);  // sample sd (n-1)
  EXPECT_DOUBLE_EQ(s1["leq_dba"]["night"]["mean"].get<double>(), 57.0);
  EXPECT_DOUBLE_EQ(s1["speed_kmh"]["car"]["24h"]["mean"].get<double>(), 92.0);
  EXPECT_DOUBLE_EQ(s1["speed_kmh"]["car"]["24h"]["sd"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s1["stability"]["car"]["speed_sd_mps"]["mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s1["stability"]["car"]["speed_sd_mps"]["sd"].get<double>(), 0.5);
  EXPECT_FALSE(s1.contains("stages"));
  EXPECT_EQ(s1["runs"].size(), 3u);

  const json& s2 = s["scenarios"]["S2"];
  EXPECT_EQ(s2["seeds_ok"], 2);
  EXPECT_DOUBLE_EQ(s2["leq_dba"]["24h"]["mean"].get<double>(), 59.5);
  EXPECT_THAT(s2["leq_dba"]["24h"]["sd"].get<double>(), test::DbNear(std::sqrt(0.5), 1e-12));
  ASSERT_EQ(s2["stages"]["day"]["share"].size(), 5u);
  EXPECT_NEAR(s2["stages"]["day"]["share"][1]["mean"].get<double>(), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(s2["stages"]["day"]["transitions"]["mean"].get<double>(), 6.0);
  EXPECT_EQ(s2["runs"][2]["ok"], false);
  EXPECT_EQ(s2["runs"][2]["error"], "external tool: SUMO failed");
  EXPECT_EQ(s["failed_runs"], json({"S2_seed3"}));
  EXPECT_EQ(s["anomalies"]["teleports"], 6);  // 1+2+3 (S1) + 0 + 0
  EXPECT_EQ(text->find("wall_time"), std::string::npos);
  EXPECT_TRUE(s["calibration"].is_null());

  // One seed: the mean is that seed's value, the sample sd is undefined (null).
  SummaryInput one = in;
  one.runs = {in.runs[0]};
  one.scenarios = {"S1"};
  const json s_one = json::parse(*SummaryJson(dir, one, Env::Default()));
  EXPECT_DOUBLE_EQ(s_one["scenarios"]["S1"]["leq_dba"]["24h"]["mean"].get<double>(), 60.0);
  EXPECT_TRUE(s_one["scenarios"]["S1"]["leq_dba"]["24h"]["sd"].is_null());

  // The per-run CSV.
  Result<std::string> csv = SummaryRunsCsv(dir, in, Env::Default());
  ASSERT_TRUE(csv.ok());
  EXPECT_NE(
      csv->find("S1,2,true,62.000,63.000,62.000,57.000,92.000,80.000,91.000,2,runs/S1_seed2,\n"),
      std::string::npos)
      << *csv;
  EXPECT_NE(csv->find("S2,3,false,,,,,,,,,runs/S2_seed3,external tool: SUMO failed\n"),
            std::string::npos)
      << *csv;
}

TEST(ExperimentSummary, ErrorNamesTheBrokenRunJson) {
  const test::TempDir dir_tmp("summary_broken");
  const std::string dir = dir_tmp.path();
  test::WriteFile(dir + "/runs/S1_seed1/run.json", "{\"ok\": tru");
  SummaryInput in;
  in.scenarios = {"S1"};
  in.runs = {{"S1", 1, true, "runs/S1_seed1", ""}};
  Result<std::string> text = SummaryJson(dir, in, Env::Default());
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.status().message().find("runs/S1_seed1/run.json"), std::string::npos);
}

TEST(ExperimentSummary, CompleteRunRule) {
  const test::TempDir dir_tmp("summary_complete");
  const std::string dir = dir_tmp.path();
  const std::string run = dir + "/runs/S1_seed2";
  EXPECT_FALSE(IsCompleteRun(run, "h1", "S1", 2, Env::Default()));  // no folder
  test::WriteFile(run + "/receiver_10s.csv", "time_s\n");
  EXPECT_FALSE(IsCompleteRun(run, "h1", "S1", 2, Env::Default()));  // no run.json
  json j = RunJson("S1", 2, 60, 90, 0);
  test::WriteFile(run + "/run.json", j.dump());
  EXPECT_FALSE(
      IsCompleteRun(run, "h1", "S1", 2, Env::Default()));  // not sealed (no "files", no "digest")
  EXPECT_NE(results::IncompleteRunReason(run, "h1", "S1", 2, Env::Default()).find("digest"),
            std::string::npos);
  const std::vector<std::pair<std::string, std::string>> files = {{"receiver_10s.csv", "time_s\n"}};
  test::WriteFile(run + "/run.json", *results::SealRunJson(j.dump(), files));
  EXPECT_TRUE(IsCompleteRun(run, "h1", "S1", 2, Env::Default()))
      << results::IncompleteRunReason(run, "h1", "S1", 2, Env::Default());
  EXPECT_FALSE(IsCompleteRun(run, "h2", "S1", 2, Env::Default()));  // other configuration
  EXPECT_FALSE(IsCompleteRun(run, "h1", "S1", 3, Env::Default()));  // other seed
  EXPECT_FALSE(IsCompleteRun(run, "h1", "S3", 2, Env::Default()));  // other scenario
  j["ok"] = false;
  test::WriteFile(run + "/run.json", j.dump());
  EXPECT_FALSE(IsCompleteRun(run, "h1", "S1", 2, Env::Default()));
  test::WriteFile(run + "/run.json", j.dump().substr(0, 20));  // truncated
  EXPECT_FALSE(IsCompleteRun(run, "h1", "S1", 2, Env::Default()));
}

// A sealed run folder is complete only while every file it lists is as written.
TEST(ExperimentSummary, SealDetectsDeletedTruncatedReplacedFilesAndEditedRunJson) {
  const test::TempDir dir_tmp("summary_seal");
  const std::string dir = dir_tmp.path();
  const std::string run = dir + "/runs/S1_seed1";
  const std::string csv = "time_s,lp_dba\n10,60.0\n20,61.0\n";
  const std::vector<std::pair<std::string, std::string>> files = {{"receiver_10s.csv", csv}};
  const std::string sealed = *results::SealRunJson(RunJson("S1", 1, 60, 90, 0).dump(), files);
  auto reset = [&] {
    test::WriteFile(run + "/receiver_10s.csv", csv);
    test::WriteFile(run + "/run.json", sealed);
    ASSERT_TRUE(IsCompleteRun(run, "h1", "S1", 1, Env::Default()))
        << results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default());
  };
  reset();
  fs::remove(run + "/receiver_10s.csv");  // deleted
  EXPECT_NE(results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default())
                .find("receiver_10s.csv: missing"),
            std::string::npos);
  reset();
  test::WriteFile(run + "/receiver_10s.csv", csv.substr(0, 20));  // truncated
  EXPECT_NE(results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default()).find("truncated"),
            std::string::npos);
  reset();
  std::string same_size = csv;
  same_size[same_size.size() - 3] = '9';  // replaced, same size
  test::WriteFile(run + "/receiver_10s.csv", same_size);
  EXPECT_NE(
      results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default()).find("contents differ"),
      std::string::npos);
  reset();
  json edited = json::parse(sealed);
  edited["leq_dba"]["24h"] = 50.0;  // a hand edit of a value
  test::WriteFile(run + "/run.json", edited.dump(2));
  EXPECT_NE(results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default()).find("edited"),
            std::string::npos);
  reset();
  // A listed name outside the folder is refused before it is read, digest or not.
  nlohmann::ordered_json traversal = nlohmann::ordered_json::parse(sealed);
  traversal.erase("digest");
  traversal["files"]["../../etc/passwd"] = {{"bytes", 1}, {"fnv1a64", "0"}};
  traversal["digest"] = Fnv1a64Hex(traversal.dump());
  test::WriteFile(run + "/run.json", traversal.dump(2));
  EXPECT_NE(results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default())
                .find("files: expected a name of letters"),
            std::string::npos)
      << results::IncompleteRunReason(run, "h1", "S1", 1, Env::Default());
}

control::TargetSpec ThreePeriods() {
  control::TargetSpec t;
  t.periods = {
      {"day", 7, std::nullopt}, {"evening", 19, std::nullopt}, {"night", 23, std::nullopt}};
  t.delta_l_db = 1.5;
  t.smooth_half_width_s = 0;
  return t;
}

// A control_60s.csv with one sample per hour from 06:30 over 25 h: value = base + period
// offset; the night hour 02:30 is an empty window (no vehicles: empty field).
std::string ControlCsv(double base) {
  std::string out = "time_s,clock_s,period,indicator_obs_dba,target_dba\n";
  for (int i = 0; i < 25; ++i) {
    const double clock = 6.5 * 3600 + i * 3600.0;
    const double h = std::fmod(clock / 3600.0, 24.0);
    const double offset = (h >= 7 && h < 19) ? 10 : (h >= 19 && h < 23) ? 8 : 0;
    std::string value = std::to_string(base + offset);
    if (std::abs(h - 2.5) < 1e-9) value = "";
    out += std::to_string(i * 3600) + "," + std::to_string(clock) + ",x," + value + ",0\n";
  }
  return out;
}

TEST(ExperimentCalibration, MeanOverRunsOfPerRunPeriodMeans) {
  const test::TempDir dir_tmp("summary_cal");
  const std::string dir = dir_tmp.path();
  test::WriteFile(dir + "/runs/S1_seed1/control_60s.csv", ControlCsv(80));
  test::WriteFile(dir + "/runs/S1_seed2/control_60s.csv", ControlCsv(81));
  Result<Calibration> cal =
      CalibrateFromRuns(ThreePeriods(), dir, {"runs/S1_seed1", "runs/S1_seed2"}, Env::Default());
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  ASSERT_EQ(cal->mean_level_dba.size(), 3u);
  EXPECT_THAT(cal->mean_level_dba[0], test::DbNear(90.5, 1e-9));
  EXPECT_THAT(cal->mean_level_dba[1], test::DbNear(88.5, 1e-9));
  EXPECT_THAT(cal->mean_level_dba[2], test::DbNear(80.5, 1e-9));
  EXPECT_THAT(cal->sd_over_runs_dba[0], test::DbNear(std::sqrt(0.5), 1e-9));
  EXPECT_EQ(cal->per_run_dba[2], (std::vector<double>{80, 81}));

  const json j = json::parse(CalibrationJson(*cal, "h1"));
  EXPECT_EQ(j["method"], "baseline");
  EXPECT_EQ(j["periods"][0]["name"], "day");
  EXPECT_THAT(j["periods"][0]["target_dba"].get<double>(), test::DbNear(89.0, 1e-9));
  EXPECT_DOUBLE_EQ(j["periods"][0]["paper_mean_level_dba"].get<double>(), 89.54);
  EXPECT_EQ(j["source_runs"], json({"runs/S1_seed1", "runs/S1_seed2"}));

  // Round trip through calibration.json, checked against the configuration.
  test::WriteFile(dir + "/calibration.json", CalibrationJson(*cal, "h1"));
  Result<std::vector<double>> back = LoadCalibration(dir, ThreePeriods(), "h1", Env::Default());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, cal->mean_level_dba);
  Result<std::vector<double>> other = LoadCalibration(dir, ThreePeriods(), "h2", Env::Default());
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.status().message().find("config_hash"), std::string::npos);
}

TEST(ExperimentCalibration, BadSeriesNamesFileAndLine) {
  const test::TempDir dir_tmp("summary_calbad");
  const std::string dir = dir_tmp.path();
  test::WriteFile(dir + "/runs/S1_seed1/control_60s.csv",
                  "time_s,clock_s,indicator_obs_dba\n0,23400,80\n60,23460,loud\n");
  Result<Calibration> cal =
      CalibrateFromRuns(ThreePeriods(), dir, {"runs/S1_seed1"}, Env::Default());
  ASSERT_FALSE(cal.ok());
  EXPECT_NE(cal.status().message().find("control_60s.csv:3: indicator_obs_dba: expected a number"),
            std::string::npos)
      << cal.status().message();
  test::WriteFile(dir + "/runs/S1_seed1/control_60s.csv", "time_s,clock_s\n0,1\n");
  cal = CalibrateFromRuns(ThreePeriods(), dir, {"runs/S1_seed1"}, Env::Default());
  ASSERT_FALSE(cal.ok());
  EXPECT_NE(cal.status().message().find("indicator_obs_dba"), std::string::npos);
}

TEST(ExperimentCalibration, PeriodOutsideTheSimulatedWindowKeepsItsConfiguredMean) {
  const test::TempDir dir_tmp("summary_calshort");
  const std::string dir = dir_tmp.path();
  // 07:00–08:00 only (a short study): day samples, no evening or night sample.
  test::WriteFile(dir + "/runs/S1_seed1/control_60s.csv",
                  "clock_s,indicator_obs_dba\n25200,84\n27000,86\n");
  control::TargetSpec t = ThreePeriods();
  Result<Calibration> cal = CalibrateFromRuns(t, dir, {"runs/S1_seed1"}, Env::Default());
  ASSERT_FALSE(cal.ok());  // no configured mean to fall back on
  EXPECT_NE(cal.status().message().find("no indicator sample in period \"evening\""),
            std::string::npos)
      << cal.status().message();
  t.periods[1].mean_level_dba = 88.10;
  t.periods[2].mean_level_dba = 80.01;
  cal = CalibrateFromRuns(t, dir, {"runs/S1_seed1"}, Env::Default());
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  EXPECT_DOUBLE_EQ(cal->mean_level_dba[0], 85.0);
  EXPECT_DOUBLE_EQ(cal->mean_level_dba[1], 88.10);
  EXPECT_DOUBLE_EQ(cal->mean_level_dba[2], 80.01);
  EXPECT_EQ(cal->period_source, (std::vector<std::string>{"baseline", "config", "config"}));
}

TEST(ExperimentCalibration, FromConfigNeedsEveryMean) {
  control::TargetSpec t = ThreePeriods();
  EXPECT_FALSE(CalibrationFromConfig(t).ok());
  t.periods[0].mean_level_dba = 89.54;
  t.periods[1].mean_level_dba = 88.10;
  t.periods[2].mean_level_dba = 80.01;
  Result<Calibration> cal = CalibrationFromConfig(t);
  ASSERT_TRUE(cal.ok());
  EXPECT_EQ(cal->method, "config");
  EXPECT_EQ(cal->mean_level_dba, (std::vector<double>{89.54, 88.10, 80.01}));
}

TEST(ExperimentCalibration, PaperValuesMatchThePaperResultsFile) {
  Result<std::string> text =
      Env::Default()->ReadFile(std::string(NOISEVSL_SOURCE_DIR) + "/data/paper/paper_results.json");
  ASSERT_TRUE(text.ok());
  const json paper = json::parse(*text)["calibration"]["mean_level_dba"];
  for (const auto& [name, value] : paper.items()) {
    ASSERT_TRUE(PaperMeanLevelDba(name).has_value()) << name;
    EXPECT_DOUBLE_EQ(*PaperMeanLevelDba(name), value.get<double>()) << name;
  }
  EXPECT_FALSE(PaperMeanLevelDba("weekend").has_value());
}

}  // namespace
}  // namespace noisevsl::experiment
