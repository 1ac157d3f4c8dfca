// Checks made at load time that used to wait for the runs: a configuration whose
// calibration runs cannot give a period's mean level is refused by `config check`, not
// after every run of the calibration scenario (issue #12). And the sections' own checks
// live in their layers (control::ValidateStages / ValidateTarget), reported with the
// section's prefix and the TOML line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "config/parse.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/params.h"

namespace noisevsl::config {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using test_parse::Errors;
using test_parse::Parse;

// Three periods without mean_level_dba: L̄_p from the S1 runs (calibrate = "baseline").
std::string Periods(bool evening_mean = false, bool night_mean = false) {
  return std::string("[[control.target.periods]]\nname = \"day\"\nstart_h = 7\n") +
         "[[control.target.periods]]\nname = \"evening\"\nstart_h = 19\n" +
         (evening_mean ? "mean_level_dba = 88\n" : "") +
         "[[control.target.periods]]\nname = \"night\"\nstart_h = 23\n" +
         (night_mean ? "mean_level_dba = 80\n" : "");
}

TEST(LoadTime, CalibrationPeriodOutsideTheEvaluatedTimeIsRefused) {
  // 07:00-08:30 evaluated (short.toml's window): evening and night are never reached.
  const std::string window = "[evaluation]\nstart_h = 6.5\nduration_h = 2\ndiscard_h = 0.5\n";
  const std::string m = Errors(Periods() + window);
  EXPECT_EQ(m,
            "t.toml:4: control.target.periods[1].mean_level_dba: required: no evaluated control "
            "interval falls in period \"evening\" (evaluation.start_h = 6.5, discard_h = 0.5, "
            "duration_h = 2), so the calibration runs (control.target.calibrate = \"baseline\") "
            "cannot give its mean level\n"
            "t.toml:7: control.target.periods[2].mean_level_dba: required: no evaluated control "
            "interval falls in period \"night\" (evaluation.start_h = 6.5, discard_h = 0.5, "
            "duration_h = 2), so the calibration runs (control.target.calibrate = \"baseline\") "
            "cannot give its mean level");
  // Given means for the periods not reached: accepted (they keep their configured value).
  EXPECT_TRUE(Parse(Periods(true, true) + window).ok());
  EXPECT_THAT(Errors(Periods(true, false) + window),
              HasSubstr("control.target.periods[2].mean_level_dba: required"));
  // The paper's 25 h window reaches every period.
  EXPECT_TRUE(Parse(Periods()).ok());
}

TEST(LoadTime, OnlyWhenACalibrationIsNeeded) {
  const std::string window = "[evaluation]\nstart_h = 6.5\nduration_h = 2\ndiscard_h = 0.5\n";
  // No controller scenario: no calibration.
  EXPECT_TRUE(
      Parse(Periods() + window + "[[scenarios]]\nname = \"S1\"\npass_kmh = 100\nhgv_kmh = 80\n")
          .ok());
}

TEST(LoadTime, ControlInstantsFollowTheRunLoop) {
  // 18:00-19:00, no discard: the last control interval ends at 19:00, which is evening
  // (a period includes its start): only night is missing.
  const std::string m =
      Errors(Periods() + "[evaluation]\nstart_h = 18\nduration_h = 1\ndiscard_h = 0\n");
  EXPECT_THAT(m, HasSubstr("periods[2].mean_level_dba"));
  EXPECT_THAT(m, Not(HasSubstr("periods[1]")));
  EXPECT_THAT(m, Not(HasSubstr("periods[0]")));
  // 18:00-20:00 with the first hour discarded: intervals (19:00, 20:00]: day not reached.
  const std::string d =
      Errors(Periods() + "[evaluation]\nstart_h = 18\nduration_h = 2\ndiscard_h = 1\n");
  EXPECT_THAT(d, HasSubstr("periods[0].mean_level_dba"));
  EXPECT_THAT(d, Not(HasSubstr("periods[1]")));
}

// The layers' checks keep the loader's messages, key paths and lines.
const std::string kFailsafe0 = "[control.outage]\nfailsafe_stage = 0\n";  // fits 2 stages
TEST(LayerChecks, StageAndPeriodProblemsCarryTheSectionPrefixAndLine) {
  EXPECT_EQ(Errors("[[control.stages]]\npass_kmh = 100\nhgv_kmh = 80\n"
                   "[[control.stages]]\npass_kmh = 110\nhgv_kmh = 80\n" +
                   kFailsafe0),
            "t.toml:4: control.stages[1].pass_kmh: must be <= stages[0].pass_kmh (100), got 110 "
            "(limits are non-increasing in k)");
  // A rejected value is reported once (by the reader), not compared with its neighbours.
  EXPECT_EQ(Errors("[[control.stages]]\npass_kmh = 100\nhgv_kmh = 80\n"
                   "[[control.stages]]\npass_kmh = \"x\"\nhgv_kmh = 80\n" +
                   kFailsafe0),
            "t.toml:5: control.stages[1].pass_kmh: expected a number in [5, 200], got \"x\"");
  EXPECT_EQ(Errors("[control]\nstages = [1, {pass_kmh = 90, hgv_kmh = 80}]\n" + kFailsafe0),
            "t.toml:2: control.stages[0]: expected a table, got 1");
  EXPECT_EQ(Errors("[control.target]\nperiods = 3\n"),
            "t.toml:2: control.target.periods: expected an array of tables "
            "([[control.target.periods]]), got 3");
  EXPECT_EQ(Errors("[[control.target.periods]]\nname = \"day\"\nstart_h = 7\nmean_level_dba = 1\n"
                   "[[control.target.periods]]\nname = \"day\"\nstart_h = 6\n"
                   "mean_level_dba = 1\n"),
            "t.toml:1: control.target.night_period: expected the name of one of "
            "control.target.periods, got \"night\"\n"
            "t.toml:5: control.target.periods[1].name: duplicate period name \"day\"\n"
            "t.toml:5: control.target.periods[1].start_h: must be > periods[0].start_h (7), got "
            "6 (start hours strictly increasing)");
}

TEST(LayerChecks, DefaultsAreThePapersValues) {
  auto s = Parse("");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->control.target.periods.size(), control::PaperPeriods().size());
  for (std::size_t p = 0; p < control::PaperPeriods().size(); ++p) {
    EXPECT_EQ(s->control.target.periods[p].mean_level_dba,
              control::PaperMeanLevelDba(control::PaperPeriods()[p].name));
  }
  EXPECT_EQ(s->control.stages.size(), control::PaperStages().size());
  EXPECT_TRUE(control::ValidateStages(s->control.stages).empty());
  EXPECT_TRUE(control::ValidateTarget(s->control.target).empty());
}

}  // namespace
}  // namespace noisevsl::config
