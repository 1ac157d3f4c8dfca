// configs/operators.toml end to end with SUMO, in a short variant (21:00–23:30, one seed,
// plus a traffic VSL with low thresholds that must switch): every comparator runs, its limit
// changes reach limits.csv, run.json and summary.json carry mobility and air, and the report
// shows the comparators beside S1–S3 with the mobility and air tables and the trade-off figure.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "testing/fixtures.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kShort = R"(
[[scenarios]]
name = "TLOW"
description = "traffic VSL with thresholds low enough to switch at night"
kind = "traffic"
[scenarios.traffic]
min_vehicles = 1
[[scenarios.traffic.levels]]
name = "low_90"
pass_kmh = 90.0
hgv_kmh = 80.0
on_flow_vph_lane = 150.0
off_flow_vph_lane = 100.0

[control.target]
calibrate = "config"

[evaluation]
start_h = 21.0
duration_h = 2.5
discard_h = 0.5

[experiment]
seeds = [1]
)";

TEST(OperatorsPreset, RunsWithSumoAndTheReportShowsTheComparators) {
  const noisevsl::test::TempDir tmp("operators");
  const fs::path dir = tmp.path();
  {
    std::ofstream cfg(dir / "ops.toml");
    // configs/operators.toml's [demand] (the A 4 study's), 1.2 times denser.
    std::string ops =
        noisevsl::test::ReadFile(fs::path(NOISEVSL_SOURCE_DIR) / "configs/operators.toml");
    const std::string demand = "[demand]\n";
    ASSERT_NE(ops.find(demand), std::string::npos);
    ops.insert(ops.find(demand) + demand.size(), "scale = 1.2\n");
    cfg << ops << kShort;
  }
  const std::string cmd = fmt::format(
      "cd '{}' && SUMO_HOME=/usr/share/sumo '{}' experiment --config ops.toml --out out -j 2 "
      ">out.txt 2>err.txt",
      dir.string(), NOISEVSL_BINARY);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << noisevsl::test::ReadFile(dir / "err.txt");
  const fs::path out = dir / "out";
  // Schedules: the night limits from 22:00 (t = 3600 s).
  const std::string a66 = noisevsl::test::ReadFile(out / "runs/A66N_seed1/limits.csv");
  EXPECT_EQ(a66,
            "time_s,clock_s,stage,pass_kmh,hgv_kmh\n0.0,75600.0,,120.0,80.0\n"
            "3600.0,79200.0,0,100.0,80.0\n");
  const std::string bay = noisevsl::test::ReadFile(out / "runs/BAYN_seed1/limits.csv");
  EXPECT_EQ(bay,
            "time_s,clock_s,stage,pass_kmh,hgv_kmh\n0.0,75600.0,0,100.0,80.0\n"
            "3600.0,79200.0,,80.0,60.0\n");
  // The low-threshold traffic VSL switches its level on (90/80 is stage 1).
  const std::string tlow = noisevsl::test::ReadFile(out / "runs/TLOW_seed1/limits.csv");
  EXPECT_NE(tlow.find(",1,90.0,80.0\n"), std::string::npos) << tlow;
  EXPECT_NE(noisevsl::test::ReadFile(out / "runs/TLOW_seed1/control_60s.csv").find(",low_90,"),
            std::string::npos);

  const json summary = json::parse(noisevsl::test::ReadFile(out / "summary.json"));
  auto tt = [&](const char* s) {
    return summary["scenarios"][s]["mobility"]["24h"]["all"]["travel_time_mean_s"]["mean"]
        .get<double>();
  };
  // 120 km/h before 22:00 is faster than S1; 80/60 after 22:00 slower; S3 (60/60) slowest.
  EXPECT_LT(tt("A66N"), tt("S1"));
  EXPECT_LT(tt("S1"), tt("BAYN"));
  EXPECT_LT(tt("BAYN"), tt("S3"));
  for (const char* s : {"S1", "S2", "S3", "A66N", "BAYN", "TVSL", "TLOW"}) {
    const json& air = summary["scenarios"][s]["air"]["24h"];
    const double g_per_vkm = air["co2_g_per_vkm"]["mean"].get<double>();
    EXPECT_GT(g_per_vkm, 100) << s;  // cars 150–250, HGVs 700–1000 g/km in HBEFA3
    EXPECT_LT(g_per_vkm, 1500) << s;
    EXPECT_GT(air["nox_g_per_h"]["mean"].get<double>(), 0) << s;
    EXPECT_GT(air["pm10_g_per_h"]["mean"].get<double>(), 0) << s;
    const json& mob = summary["scenarios"][s]["mobility"]["24h"]["all"];
    EXPECT_GT(mob["passages"]["mean"].get<double>(), 1000) << s;
    EXPECT_GT(mob["throughput_vph"]["mean"].get<double>(), 500) << s;
  }
  // run.json holds the same numbers the summary averages (one seed: mean = the run's value).
  const json run = json::parse(noisevsl::test::ReadFile(out / "runs/BAYN_seed1/run.json"));
  EXPECT_DOUBLE_EQ(run["mobility"]["24h"]["all"]["travel_time_mean_s"].get<double>(), tt("BAYN"));
  EXPECT_DOUBLE_EQ(run["air"]["24h"]["co2_kg"].get<double>(),
                   summary["scenarios"]["BAYN"]["air"]["24h"]["co2_kg"]["mean"].get<double>());

  const std::string report = noisevsl::test::ReadFile(out / "report.md");
  EXPECT_NE(report.find("Mobility through E1 + E2"), std::string::npos);
  EXPECT_NE(report.find("Air pollutants on E1 + E2"), std::string::npos);
  EXPECT_NE(report.find("| Travel time, mean | A66N | all |"), std::string::npos);
  EXPECT_NE(report.find("| CO2 | TVSL | 24h |"), std::string::npos);
  EXPECT_NE(report.find("| ΔLeq vs S1 | BAYN |"), std::string::npos);
  if (std::system("gnuplot --version >/dev/null 2>&1") == 0) {
    const fs::path fig = out / "figures/fig8_tradeoff3.svg";
    ASSERT_TRUE(fs::exists(fig));
    const std::string svg = noisevsl::test::ReadFile(fig);
    for (const char* s : {"A66N", "BAYN", "TVSL", "S2"}) EXPECT_NE(svg.find(s), std::string::npos);
  }
}

}  // namespace
