// `noisevsl experiment` on a road of the user's (configs/road_example.toml, shortened to
// 07:00–08:30 and one seed): two gantries each run their own controller, limits.csv names
// the gantry of every change, run.json holds every gantry's zone, nothing teleports
// (issue #25).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "testing/fixtures.h"

namespace {

namespace fs = std::filesystem;

TEST(RoadExperiment, EveryGantryControlsAndAccountsItsZone) {
  const noisevsl::test::TempDir tmp("road");
  std::string cfg =
      noisevsl::test::ReadFile(fs::path(NOISEVSL_SOURCE_DIR) / "configs/road_example.toml");
  ASSERT_FALSE(cfg.empty());
  // The time frame of [evaluation] (the periods' start_h stay).
  const std::size_t ev = cfg.find("\n[evaluation]");
  ASSERT_NE(ev, std::string::npos);
  std::string tail = cfg.substr(ev);
  tail = std::regex_replace(tail, std::regex("\nstart_h = [0-9.]+"), "\nstart_h = 7.0",
                            std::regex_constants::format_first_only);
  tail = std::regex_replace(tail, std::regex("\nduration_h = [0-9.]+"), "\nduration_h = 1.5");
  tail = std::regex_replace(tail, std::regex("\ndiscard_h = [0-9.]+"), "\ndiscard_h = 0.25");
  cfg = cfg.substr(0, ev) + tail;
  noisevsl::test::WriteFile(fs::path(tmp.path()) / "road.toml", cfg);
  const std::string cmd = fmt::format(
      "cd '{}' && SUMO_HOME=/usr/share/sumo '{}' experiment --config road.toml --out out "
      "--seeds 1 --jobs 2 --no-report >out.txt 2>err.txt",
      tmp.path(), NOISEVSL_BINARY);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << noisevsl::test::ReadFile(tmp.File("err.txt"));
  for (const char* run : {"S1_seed1", "S2_seed1", "S3_seed1"}) {
    SCOPED_TRACE(run);
    const fs::path dir = fs::path(tmp.path()) / "out" / "runs" / run;
    const auto j = nlohmann::json::parse(noisevsl::test::ReadFile(dir / "run.json"));
    EXPECT_EQ(j["anomalies"]["teleports"], 0);
    EXPECT_EQ(j["anomalies"]["collisions"], 0);
    ASSERT_TRUE(j.contains("gantries"));
    ASSERT_EQ(j["gantries"].size(), 2U);
    EXPECT_EQ(j["gantries"]["g1"]["index"], 0);
    EXPECT_EQ(j["gantries"]["g2"]["index"], 1);
    for (const char* g : {"g1", "g2"}) {
      EXPECT_GT(j["gantries"][g]["mobility"]["24h"]["all"]["passages"].get<double>(), 1000) << g;
      EXPECT_GT(j["gantries"][g]["air"]["24h"]["co2_kg"].get<double>(), 0) << g;
    }
    // The run level is the first gantry's zone.
    EXPECT_EQ(j["speed_kmh"], j["gantries"]["g1"]["speed_kmh"]);
    const std::string limits = noisevsl::test::ReadFile(dir / "limits.csv");
    EXPECT_EQ(limits.rfind("gantry,time_s,", 0), 0U) << limits;
    EXPECT_NE(limits.find("\ng1,0.0,"), std::string::npos) << limits;
    EXPECT_NE(limits.find("\ng2,0.0,"), std::string::npos) << limits;
  }
  // S3 (60/60 everywhere) is slower than S1 in both zones.
  const auto s1 = nlohmann::json::parse(
      noisevsl::test::ReadFile(fs::path(tmp.path()) / "out/runs/S1_seed1/run.json"));
  const auto s3 = nlohmann::json::parse(
      noisevsl::test::ReadFile(fs::path(tmp.path()) / "out/runs/S3_seed1/run.json"));
  for (const char* g : {"g1", "g2"}) {
    EXPECT_LT(s3["gantries"][g]["speed_kmh"]["all"]["24h"].get<double>() + 15,
              s1["gantries"][g]["speed_kmh"]["all"]["24h"].get<double>())
        << g;
  }
}

}  // namespace
