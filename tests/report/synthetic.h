// A small synthetic experiment folder with known values (docs/outputs.md layout) for the
// report tests: S1, S2 with seeds 1–3, S3 with seeds 1–2 ok and seed 3 failed.
//
// Per run, a level is base[scenario][period] + kLeqOffset[scenario][seed−1]; a speed is
// base + 10 × that offset. summary.json carries the means (= bases, the offsets average to
// zero) and sample sds of those offsets, so every expected table cell is hand-computable:
//   leq sd: S1 0.2, S2 sqrt(0.07), S3 sqrt(0.02); paired ΔLeq sd: S2−S1 0.1 (n 3),
//   S3−S1 sqrt(0.08) (n 2); paired S2−S3 speed sd sqrt(18) (n 2).
#pragma once

#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "noisevsl/report/results.h"
#include "testing/fixtures.h"

namespace noisevsl::report::testing {

inline const std::map<std::string, std::map<std::string, double>> kLeqBase = {
    {"S1", {{"24h", 67.0}, {"day", 68.5}, {"evening", 67.0}, {"night", 60.0}}},
    {"S2", {{"24h", 64.0}, {"day", 65.8}, {"evening", 64.5}, {"night", 56.2}}},
    {"S3", {{"24h", 62.5}, {"day", 64.0}, {"evening", 62.5}, {"night", 55.5}}}};
// class → scenario → 24 h speed; period speeds of "all" = 24 h + kPeriodSpeedDelta.
inline const std::map<std::string, std::map<std::string, double>> kSpeedBase = {
    {"car", {{"S1", 95.0}, {"S2", 70.0}, {"S3", 58.0}}},
    {"hgv", {{"S1", 80.0}, {"S2", 74.0}, {"S3", 57.0}}},
    {"all", {{"S1", 94.0}, {"S2", 69.5}, {"S3", 57.8}}}};
inline const std::map<std::string, double> kPeriodSpeedDelta = {
    {"24h", 0}, {"day", -1}, {"evening", 1}, {"night", 3}};
inline const std::map<std::string, std::vector<double>> kLeqOffset = {
    {"S1", {-0.2, 0.0, 0.2}}, {"S2", {-0.3, 0.1, 0.2}}, {"S3", {0.1, -0.1}}};
inline const std::map<std::string, double> kLeqSd = {
    {"S1", 0.2}, {"S2", std::sqrt(0.07)}, {"S3", std::sqrt(0.02)}};
// Stage shares of S2 (fractions) and transitions.
inline const std::map<std::string, std::vector<double>> kShares = {
    {"day", {0.0, 0.02, 0.40, 0.50, 0.08}},
    {"evening", {0.0, 0.10, 0.20, 0.50, 0.20}},
    {"night", {0.0, 0.0, 0.0, 0.05, 0.95}}};
inline const std::map<std::string, double> kTransitions = {
    {"day", 8}, {"evening", 6}, {"night", 2}};
// class → metric → scenario (summary means; sd 0.1 each).
inline const std::map<std::string, std::map<std::string, std::map<std::string, double>>>
    kStability = {{"car",
                   {{"speed_sd_mps", {{"S1", 0.8}, {"S2", 1.5}, {"S3", 2.4}}},
                    {"max_decel_mps2", {{"S1", 1.8}, {"S2", 3.0}, {"S3", 3.6}}},
                    {"reversals", {{"S1", 2.0}, {"S2", 2.1}, {"S3", 2.2}}}}},
                  {"hgv",
                   {{"speed_sd_mps", {{"S1", 0.2}, {"S2", 0.5}, {"S3", 0.9}}},
                    {"max_decel_mps2", {{"S1", 0.6}, {"S2", 1.5}, {"S3", 2.5}}},
                    {"reversals", {{"S1", 1.0}, {"S2", 1.1}, {"S3", 1.2}}}}}};

inline std::string PeriodAt(double clock_h) {
  const double h = std::fmod(clock_h, 24.0);
  if (h >= 7 && h < 19) return "day";
  if (h >= 19 && h < 23) return "evening";
  return "night";
}

// Piecewise-linear target: plateaus 87.5 / 86.5 / 79.0, ±1 h linear transitions.
inline double TargetAt(double clock_h) {
  const double plateau_day = 87.5, plateau_eve = 86.5, plateau_night = 79.0;
  auto lerp = [](double a, double b, double x) { return a + (b - a) * x; };
  const double h = clock_h;  // 7 .. 31
  if (h < 8) return lerp(plateau_night, plateau_day, (h - 6) / 2);
  if (h < 18) return plateau_day;
  if (h < 20) return lerp(plateau_day, plateau_eve, (h - 18) / 2);
  if (h < 22) return plateau_eve;
  if (h < 24) return lerp(plateau_eve, plateau_night, (h - 22) / 2);
  if (h < 30) return plateau_night;
  return lerp(plateau_night, plateau_day, (h - 30) / 2);
}

inline nlohmann::ordered_json Stat(double mean, double sd) { return {{"mean", mean}, {"sd", sd}}; }

// Writes the folder; `with_series` adds control_60s.csv, receiver_10s.csv, demand_hourly.csv.
inline void WriteSyntheticExperiment(const std::filesystem::path& dir, bool with_series = true) {
  using nlohmann::ordered_json;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<std::string> periods = {"24h", "day", "evening", "night"};
  ordered_json summary;
  summary["config_hash"] = "abc123";
  summary["noisevsl_version"] = "0.1.0";
  summary["sumo_version"] = "SUMO 1.15.0";
  summary["seeds"] = {1, 2, 3};
  for (const std::string s : {"S1", "S2", "S3"}) {
    const auto& off = kLeqOffset.at(s);
    ordered_json sj;
    for (const auto& p : periods) sj["leq_dba"][p] = Stat(kLeqBase.at(s).at(p), kLeqSd.at(s));
    for (const std::string cls : {"car", "hgv", "all"}) {
      for (const auto& p : periods) {
        sj["speed_kmh"][cls][p] =
            Stat(kSpeedBase.at(cls).at(s) + kPeriodSpeedDelta.at(p), 10 * kLeqSd.at(s));
      }
      sj["speed_kmh"][cls]["samples"] = 123456;  // extra scalar keys are ignored
    }
    for (const auto& [cls, metrics] : kStability) {
      for (const auto& [metric, values] : metrics)
        sj["stability"][cls][metric] = Stat(values.at(s), 0.1);
    }
    if (s != "S2") {
      // Static scenarios report their fixed stage (docs/simulation.md), 0 transitions.
      for (const auto& [p, shares] : kShares) {
        ordered_json arr = ordered_json::array();
        for (int k = 0; k < 5; ++k)
          arr.push_back(Stat((s == "S1" ? k == 0 : k == 4) ? 1.0 : 0.0, 0.0));
        sj["stages"][p]["share"] = arr;
        sj["stages"][p]["transitions"] = Stat(0, 0);
      }
    } else {
      for (const auto& [p, shares] : kShares) {
        ordered_json arr = ordered_json::array();
        for (double v : shares) arr.push_back(Stat(v, 0.01));
        sj["stages"][p]["share"] = arr;
        sj["stages"][p]["transitions"] = Stat(kTransitions.at(p), 1.0);
      }
    }
    sj["runs"] = ordered_json::array();
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const std::string name = fmt::format("{}_seed{}", s, seed);
      const bool ok = seed <= off.size();
      ordered_json rj = {{"seed", seed}, {"ok", ok}, {"dir", "runs/" + name}};
      if (!ok) rj["error"] = "SUMO: teleport storm (150 > 100)";
      sj["runs"].push_back(rj);
      if (!ok) continue;
      const double o = off[seed - 1];
      ordered_json run;
      run["ok"] = true;
      run["scenario"] = s;
      run["seed"] = seed;
      run["config_hash"] = "abc123";
      run["sumo_version"] = "SUMO 1.15.0";
      run["noisevsl_version"] = "0.1.0";
      run["wall_time_s"] = 100.0 + seed;
      for (const auto& p : periods) run["leq_dba"][p] = kLeqBase.at(s).at(p) + o;
      for (const std::string cls : {"car", "hgv", "all"}) {
        for (const auto& p : periods)
          run["speed_kmh"][cls][p] = kSpeedBase.at(cls).at(s) + kPeriodSpeedDelta.at(p) + 10 * o;
      }
      for (const auto& [cls, metrics] : kStability) {
        for (const auto& [metric, values] : metrics) run["stability"][cls][metric] = values.at(s);
        run["stability"][cls]["vehicles"] = 1000;
      }
      if (s == "S2") {
        for (const auto& [p, shares] : kShares) {
          run["stages"][p]["share"] = shares;
          run["stages"][p]["transitions"] = kTransitions.at(p);
        }
      }
      run["period_means_dba"] = {{"day", 89.0}, {"evening", 88.0}, {"night", 80.5}};
      run["anomalies"] = {{"teleports", seed - 1}, {"collisions", 0},
                          {"emergency_brakes", 0}, {"clamped_speeds", 2 * seed},
                          {"unmapped_classes", 0}, {"demand_gaps", 0}};
      run["vehicles"] = {{"inserted", 50000 + seed}, {"arrived", 49990 + seed}};
      // run.json last, sealed with the files it lists, as RunOne writes it.
      std::vector<std::pair<std::string, std::string>> files;
      if (!with_series) {
        test::WriteFile(dir / "runs" / name / "run.json",
                        *results::SealRunJson(run.dump(2), files));
        continue;
      }
      // control_60s.csv: 07:00 .. 07:00 next day.
      std::string control =
          "time_s,clock_s,period,flow_1_vph,flow_2_vph,flow_3_vph,flow_4a_vph,flow_4b_vph,"
          "indicator_obs_dba,"
          "indicator_stage0_dba,indicator_stage1_dba,indicator_stage2_dba,indicator_stage3_dba,"
          "indicator_stage4_dba,"
          "target_dba,desired_stage,active_stage,persistence_count,reason,pass_kmh,hgv_kmh,speed_"
          "car_e2_kmh,"
          "speed_hgv_e2_kmh,speed_all_e2_kmh\n";
      const double stage_pass[] = {100, 90, 80, 70, 60}, stage_hgv[] = {80, 80, 80, 70, 60};
      for (int i = 1; i <= 1440; ++i) {
        const double clock_s = 7 * 3600.0 + 60.0 * i;
        const double h = clock_s / 3600;
        const std::string period = PeriodAt(h - 1.0 / 120);
        const double base = period == "day" ? 89.0 : (period == "evening" ? 88.0 : 80.5);
        const double wiggle = 0.8 * std::sin(h * 1.3 + seed) + 0.3 * std::sin(i * 0.7 * seed);
        int stage = 0;
        if (s == "S2")
          stage = period == "night"
                      ? 4
                      : (period == "evening" ? ((i / 47) % 2 ? 3 : 1) : ((i / 61) % 2 ? 3 : 2));
        if (s == "S3") stage = 4;
        control += fmt::format(
            "{:.0f},{:.0f},{},3000,200,400,0,30,{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{},"
            "0,{},{:.0f},{:.0f},"
            "90.0,78.0,88.0\n",
            clock_s - 6 * 3600, clock_s, period, base + wiggle, base + 1, base, base - 1, base - 2,
            base - 3, s == "S2" ? fmt::format("{:.3f}", TargetAt(h)) : std::string(), stage, stage,
            "ok", stage_pass[stage], stage_hgv[stage]);
      }
      test::WriteFile(dir / "runs" / name / "control_60s.csv", control);
      std::string receiver = "time_s,clock_s,lp_dba,leq60_dba,vehicles_e2\n";
      for (int i = 1; i <= 8640; ++i) {
        const double clock_s = 7 * 3600.0 + 10.0 * i;
        const double h = clock_s / 3600;
        const std::string period = PeriodAt(h);
        const double level = kLeqBase.at(s).at(period) + o + 1.5 * std::sin(i * 0.37 + seed);
        const bool silent = period == "night" && i % 17 == 0;
        receiver += fmt::format("{:.0f},{:.0f},{},{},{}\n", clock_s - 6 * 3600, clock_s,
                                silent ? "" : fmt::format("{:.3f}", level),
                                silent ? "" : fmt::format("{:.3f}", level), silent ? 0 : 12);
      }
      test::WriteFile(dir / "runs" / name / "receiver_10s.csv", receiver);
      files = {{"control_60s.csv", control}, {"receiver_10s.csv", receiver}};
      test::WriteFile(dir / "runs" / name / "run.json", *results::SealRunJson(run.dump(2), files));
    }
    summary["scenarios"][s] = sj;
  }
  summary["calibration"] = {{"day", 89.0}, {"evening", 88.0}, {"night", 80.5}};
  summary["anomalies"] = {{"teleports", 7},       {"collisions", 0},       {"emergency_brakes", 0},
                          {"clamped_speeds", 30}, {"unmapped_classes", 0}, {"demand_gaps", 0}};
  summary["failed_runs"] = {"S3_seed3"};
  summary["setup"] = {{"demand_source", "hourly"},
                      {"demand_description",
                       "BASt station 5651 (A 4, 2021, zst5651_2021.csv) hourly counts, direction "
                       "R1, Tue-Thu working days"},
                      {"demand_title", "BASt station 5651 (A 4, 2021, zst5651_2021.csv), R1"},
                      {"start_h", 6.0},
                      {"duration_h", 25.0},
                      {"discard_h", 1.0}};
  test::WriteFile(dir / "summary.json", summary.dump(2));
  nlohmann::ordered_json cal = {
      {"method", "mean of S1 indicator_obs_dba per period"},
      {"periods",
       {{{"name", "day"},
         {"mean_level_dba", 89.0},
         {"target_dba", 87.5},
         {"paper_mean_level_dba", 89.54}},
        {{"name", "evening"},
         {"mean_level_dba", 88.0},
         {"target_dba", 86.5},
         {"paper_mean_level_dba", 88.10}},
        {{"name", "night"},
         {"mean_level_dba", 80.5},
         {"target_dba", 79.0},
         {"paper_mean_level_dba", 80.01}}}},
      {"source_runs", {"runs/S1_seed1", "runs/S1_seed2", "runs/S1_seed3"}}};
  test::WriteFile(dir / "calibration.json", cal.dump(2));
  test::WriteFile(dir / "config.toml",
                  "# synthetic test configuration\n[demand]\nbast_file = "
                  "\"builtin:zst5651_2021.csv\"\ndirection = \"R1\"\n"
                  "[control.target]\ndelta_l_db = 1.5\n");
  if (with_series) {
    std::string demand =
        "hour,clock_h,flow_1_vph,flow_2_vph,flow_3_vph,flow_4a_vph,flow_4b_vph,total_vph,hgv_share_"
        "pct\n";
    for (int hour = 0; hour < 25; ++hour) {
      const double clock_h = 6 + hour;
      const double hod = std::fmod(clock_h, 24);
      const double total = 600 + 2600 * std::exp(-std::pow(hod - 8, 2) / 6) +
                           2800 * std::exp(-std::pow(hod - 17, 2) / 8) +
                           (hod > 9 && hod < 16 ? 1500 : 0);
      const double hgv_pct = hod < 5 || hod > 22 ? 30.0 : 14.0;
      const double hgv = total * hgv_pct / 100;
      // As the experiment writes it: clock_h is the hour of the day (..., 23, 0, 1, ...).
      demand += fmt::format("{},{:.0f},{:.1f},{:.1f},{:.1f},0.0,{:.1f},{:.1f},{:.2f}\n", hour, hod,
                            total - hgv - 20, hgv * 0.3, hgv * 0.7, 20.0, total, hgv_pct);
    }
    test::WriteFile(dir / "demand_hourly.csv", demand);
  }
}

}  // namespace noisevsl::report::testing
