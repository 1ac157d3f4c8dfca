#include "noisevsl/report/results.h"

#include <gtest/gtest.h>

#include "report/synthetic.h"
#include "testing/fixtures.h"

namespace noisevsl::report {
namespace {

TEST(LoadExperiment, ReadsSummaryRunsAndCalibration) {
  const test::TempDir dir_tmp("results_load");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir, /*with_series=*/false);
  auto r = LoadExperiment(dir.string(), Env::Default());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->scenarios.size(), 3u);
  EXPECT_EQ(r->scenarios[0].name, "S1");
  EXPECT_EQ(r->scenarios[2].name, "S3");
  EXPECT_EQ(r->periods, (std::vector<std::string>{"day", "evening", "night"}));
  EXPECT_EQ(r->seeds, (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(r->sumo_version, "SUMO 1.15.0");
  const ScenarioResults* s3 = r->Find("S3");
  ASSERT_NE(s3, nullptr);
  EXPECT_EQ(s3->OkRuns(), 2);
  EXPECT_FALSE(s3->runs[2].ok);
  EXPECT_EQ(s3->runs[2].error, "SUMO: teleport storm (150 > 100)");
  EXPECT_EQ(r->failed_runs, (std::vector<std::string>{"S3_seed3"}));
  EXPECT_DOUBLE_EQ(s3->leq_dba.at("24h").mean, 62.5);
  EXPECT_EQ(s3->leq_dba.at("24h").n, 2);
  const RunRecord* run = r->Find("S2")->FindRun(2);
  ASSERT_NE(run, nullptr);
  EXPECT_DOUBLE_EQ(run->leq_dba.at("24h"), 64.1);
  EXPECT_DOUBLE_EQ(run->speed_kmh.at("all").at("day"), 69.5 - 1 + 1.0);
  EXPECT_EQ(run->stage_share.at("day").size(), 5u);
  EXPECT_DOUBLE_EQ(run->vehicles_inserted, 50002);
  EXPECT_TRUE(r->Find("S2")->has_stages);
  EXPECT_TRUE(r->Find("S1")->has_stages);  // static scenarios report their fixed stage
  ASSERT_TRUE(r->calibration.present);
  ASSERT_EQ(r->calibration.periods.size(), 3u);
  EXPECT_DOUBLE_EQ(r->calibration.periods[1].target_dba, 86.5);
  EXPECT_EQ(r->calibration.source_runs.size(), 3u);
  EXPECT_NE(r->config_toml.find("bast_file"), std::string::npos);
  EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
}

TEST(LoadExperiment, MissingSummaryIsNotFoundNamingTheFile) {
  const test::TempDir dir_tmp("results_missing");
  const std::filesystem::path dir = dir_tmp.path();
  auto r = LoadExperiment(dir.string(), Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find((dir / "summary.json").string()), std::string::npos)
      << r.status().message();
}

TEST(LoadExperiment, MalformedFilesAreInvalidInputNamingFileAndKey) {
  const test::TempDir dir_tmp("results_malformed");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir, false);
  test::WriteFile(
      dir / "summary.json",
      "{\"scenarios\": {\"S1\": {\"runs\": [], \"leq_dba\": {\"24h\": {\"mean\": \"loud\"}}}}}");
  auto r = LoadExperiment(dir.string(), Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find(
                "summary.json: scenarios.S1.leq_dba.24h.mean: expected a number, got \"loud\""),
            std::string::npos)
      << r.status().message();

  test::WriteFile(dir / "summary.json", "{\"scenarios\": [1, 2");
  r = LoadExperiment(dir.string(), Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("summary.json: not valid JSON"), std::string::npos)
      << r.status().message();

  testing::WriteSyntheticExperiment(dir, false);
  test::WriteFile(dir / "runs/S2_seed2/run.json",
                  "{\"leq_dba\": {\"24h\": 64.1}, \"stages\": {\"day\": {\"share\": [40, 60]}}}");
  r = LoadExperiment(dir.string(), Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find(
                "runs/S2_seed2/run.json: stages.day.share[0]: expected a share of control "
                "intervals in [0, 1], got 40"),
            std::string::npos)
      << r.status().message();
}

TEST(LoadExperiment, MissingRunJsonIsAWarning) {
  const test::TempDir dir_tmp("results_norunjson");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir, false);
  std::filesystem::remove(dir / "runs/S1_seed3/run.json");
  auto r = LoadExperiment(dir.string(), Env::Default());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("S1_seed3/run.json"), std::string::npos);
  EXPECT_EQ(r->Find("S1")->FindRun(3), nullptr);
}

}  // namespace
}  // namespace noisevsl::report
