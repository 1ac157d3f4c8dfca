// run.json "gantries" (results/run_summary.h): every gantry's zone under its name, read
// back in driving order (issue #25).
#include <gtest/gtest.h>

#include <string>

#include "noisevsl/results/run_summary.h"

namespace noisevsl::results {
namespace {

RunSummary WithGantries() {
  RunSummary r;
  r.ok = true;
  r.scenario = "S2";
  r.seed = 1;
  for (const char* name : {"g2", "g10", "a1"}) {  // driving order unlike the keys' order
    GantrySummary g;
    g.name = name;
    g.speed_kmh = {{"all", {{"24h", 88.5}}, 12}};
    g.stages = {{"day", {0.5, 0.5}, 3, 10}};
    g.stability = {{"car", 0.4, 1.2, 2, 7}};
    g.mobility = {{"24h", {{"all", {{"passages", 7}}}}}};
    g.air = {{"24h", {{"co2_kg", 1.5}}}};
    r.gantries.push_back(g);
  }
  return r;
}

TEST(RunSummaryGantries, RoundTripInDrivingOrder) {
  const std::string text = RunSummaryJson(WithGantries());
  auto back = ParseRunSummary(text, "run.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->gantries.size(), 3U);
  EXPECT_EQ(back->gantries[0].name, "g2");
  EXPECT_EQ(back->gantries[1].name, "g10");
  EXPECT_EQ(back->gantries[2].name, "a1");
  EXPECT_EQ(RunSummaryJson(*back), text);
}

TEST(RunSummaryGantries, AbsentForTheCorridor) {
  RunSummary r = WithGantries();
  r.gantries.clear();
  EXPECT_EQ(RunSummaryJson(r).find("gantries"), std::string::npos);
}

TEST(RunSummaryGantries, ABadIndexOrAMissingKeyIsNamed) {
  std::string text = RunSummaryJson(WithGantries());
  const std::string bad = text.replace(text.find("\"index\": 2"), 10, "\"index\": 7");
  auto r = ParseRunSummary(bad, "run.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("gantries.a1.index"), std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace noisevsl::results
