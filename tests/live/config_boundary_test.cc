// Every value `config check` accepts runs (issue #11): the configuration's shortest
// accepted control interval and window, run through the live controller (a layer above
// config, so the test lives here).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "noisevsl/config/scenario.h"
#include "noisevsl/live/live_controller.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::live {
namespace {

Result<config::Scenario> Parse(const std::string& text) {
  return config::ParseScenario(text, "t.toml", "/tmp", Env::Default());
}

// The shortest accepted control interval and window: the controller and the estimator
// accept them, and the live controller decides a day of silence in bounded work
// (86400 intervals) — with interval_s = 1e-300 this loop never ended.
TEST(RangeBoundaryRuns, ShortestIntervalRunsInTheLiveController) {
  auto s = Parse("[control]\ninterval_s = 1\nwindow_s = 1\n");
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_TRUE(traffic::WindowEstimator::Create(s->control.window_s).ok());
  std::int64_t decisions = 0;
  auto live =
      LiveController::Create(s->acoustics, s->control, [&](const IntervalResult&) { ++decisions; });
  ASSERT_TRUE(live.ok()) << live.status().message();
  Record r;
  r.kind = RecordKind::kPassage;
  r.time_s = r.passage.time_s = 0.5;
  r.passage.speed_kmh = 90;
  ASSERT_TRUE(live->Add(r).empty());
  r.time_s = r.passage.time_s = 0.7;  // confirms the first record (docs/live.md)
  ASSERT_TRUE(live->Add(r).empty());
  r.time_s = r.passage.time_s = 86400.5;
  ASSERT_TRUE(live->Add(r).empty());  // a day ahead: held until the next record confirms it
  r.time_s = r.passage.time_s = 86400.7;
  ASSERT_TRUE(live->Add(r).empty());
  EXPECT_TRUE(live->Finish().empty());
  EXPECT_EQ(decisions, 86401);
}

}  // namespace
}  // namespace noisevsl::live
