// `noisevsl experiment` on a road of the user's (configs/road_example.toml, shortened to
// 07:00–08:30 and one seed): two gantries each run their own controller, limits.csv names
// the gantry of every change, run.json holds every gantry's zone, nothing teleports
// (issue #25).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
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

// The same road with its ramps' flows from three A 66 stations, S1 alone, 07:00–09:00 (the
// first hour discarded): the stations' count sections, the calibration file and its share,
// the whole road's totals and its space–time file.
TEST(RoadExperiment, StationsGiveTheDemandAndTheCalibration) {
  const noisevsl::test::TempDir tmp("road_stations");
  std::string cfg =
      noisevsl::test::ReadFile(fs::path(NOISEVSL_SOURCE_DIR) / "configs/road_example.toml");
  ASSERT_FALSE(cfg.empty());
  cfg = std::regex_replace(cfg, std::regex("\nshare_pct = [^\n]*"), "");
  cfg = std::regex_replace(cfg, std::regex("\nnumber = 6912[^\n]*"), "");
  const std::size_t station = cfg.find("\n[demand.station]\n");
  ASSERT_NE(station, std::string::npos);
  cfg.insert(station,
             "\n[demand.stations]\nnumbers = [6902, 6832, 6894]\n"
             "at_m = [500.0, 2500.0, 5500.0]\nexchange_pct = 5.0\n");
  const std::size_t ev = cfg.find("\n[evaluation]");
  const std::size_t sc = cfg.find("\n[[scenarios]]");
  const std::size_t ex = cfg.find("\n[experiment]");
  ASSERT_TRUE(ev != std::string::npos && sc != std::string::npos && ex != std::string::npos);
  std::string tail = cfg.substr(ev, sc - ev);
  tail = std::regex_replace(tail, std::regex("\nstart_h = [0-9.]+"), "\nstart_h = 7.0",
                            std::regex_constants::format_first_only);
  tail = std::regex_replace(tail, std::regex("\nduration_h = [0-9.]+"), "\nduration_h = 2.0");
  tail = std::regex_replace(tail, std::regex("\ndiscard_h = [0-9.]+"), "\ndiscard_h = 1.0");
  cfg = cfg.substr(0, ev) + tail +
        "\n[[scenarios]]\nname = \"S1\"\nkind = \"static\"\npass_kmh = 100.0\nhgv_kmh = 80.0\n" +
        cfg.substr(ex);
  noisevsl::test::WriteFile(fs::path(tmp.path()) / "road.toml", cfg);
  const std::string cmd = fmt::format(
      "cd '{}' && SUMO_HOME=/usr/share/sumo '{}' experiment --config road.toml --out out "
      "--seeds 1 --jobs 1 --no-report >out.txt 2>err.txt",
      tmp.path(), NOISEVSL_BINARY);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << noisevsl::test::ReadFile(tmp.File("err.txt"));
  const fs::path out = fs::path(tmp.path()) / "out";
  const auto run = nlohmann::json::parse(noisevsl::test::ReadFile(out / "runs/S1_seed1/run.json"));
  ASSERT_TRUE(run.contains("counts"));
  ASSERT_EQ(run["counts"].size(), 3U);
  EXPECT_EQ(run["counts"]["st6832"]["index"], 1);
  EXPECT_GT(run["counts"]["st6894"]["car"][1].get<double>(), 500);
  const double vkm = run["road"]["24h"]["vehicle_km"].get<double>();
  const double v = run["road"]["24h"]["mean_speed_kmh"].get<double>();
  EXPECT_GT(vkm, 5000);  // > 6 km × 1000 veh
  EXPECT_GT(v, 20);
  EXPECT_LT(v, 130);
  const std::string st = noisevsl::test::ReadFile(out / "runs/S1_seed1/spacetime_60s.csv");
  EXPECT_EQ(st.rfind("time_s,clock_s,start_m,end_m,vehicles,speed_kmh\n", 0), 0U);
  const std::string cal = noisevsl::test::ReadFile(out / "calibration_stations.csv");
  ASSERT_EQ(cal.rfind("station,hour,group,observed_vph,simulated_vph,geh\n", 0), 0U) << cal;
  EXPECT_EQ(std::count(cal.begin(), cal.end(), '\n'), 1 + 3 * 3);  // 3 stations × 08:00 × 3
  // The entry station's flow is the demand that enters: GEH well below 5.
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(cal, r, std::regex("\n6902,8,all,([0-9.]+),([0-9.]+),([0-9.]+)\n"));
    return r;
  }();
  ASSERT_EQ(m.size(), 4U) << cal;
  EXPECT_LT(std::stod(m[3].str()), 2.0) << cal;
  const auto summary = nlohmann::json::parse(noisevsl::test::ReadFile(out / "summary.json"));
  const auto& c = summary["calibration_stations"];
  EXPECT_EQ(c["station_hours"], 3);
  EXPECT_EQ(c["runs"], 1);
  EXPECT_GE(c["geh_lt5_share"].get<double>(), 0.0);
  EXPECT_LE(c["geh_lt5_share"].get<double>(), 1.0);
  EXPECT_TRUE(summary["scenarios"]["S1"].contains("road"));
}

}  // namespace
