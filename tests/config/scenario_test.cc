#include "noisevsl/config/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "noisevsl/common/embedded.h"
#include "testing/fixtures.h"

namespace noisevsl::config {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string PaperPath() { return std::string(NOISEVSL_SOURCE_DIR) + "/configs/paper.toml"; }

Result<Scenario> Parse(const std::string& text) {
  return ParseScenario(text, "t.toml", "/tmp", Env::Default());
}

// Parses and expects failure; returns the message.
std::string Errors(const std::string& text) {
  auto r = Parse(text);
  EXPECT_FALSE(r.ok()) << "expected an error for:\n" << text;
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  return r.status().message();
}

std::string PaperText() { return std::string(embedded::PaperConfigToml()); }

// Replaces the first occurrence of `from` in the paper text.
std::string PaperWith(const std::string& from, const std::string& to) {
  std::string t = PaperText();
  const auto pos = t.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) t.replace(pos, from.size(), to);
  return t;
}

TEST(PaperConfig, LoadsWithThePapersValues) {
  auto r = LoadScenario(PaperPath(), Env::Default());
  ASSERT_TRUE(r.ok()) << r.status().message();
  const Scenario& s = *r;
  // Table II
  ASSERT_EQ(s.control.stages.size(), 5u);
  const double pass[] = {100, 90, 80, 70, 60}, hgv[] = {80, 80, 80, 70, 60};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(s.control.stages[k].pass_kmh, pass[k]);
    EXPECT_EQ(s.control.stages[k].hgv_kmh, hgv[k]);
  }
  // Table I
  EXPECT_EQ(s.control.window_s, 60);
  EXPECT_EQ(s.control.interval_s, 60);
  EXPECT_EQ(s.control.persist_intervals, 5);
  EXPECT_EQ(s.control.target.smooth_half_width_s, 3600);
  EXPECT_EQ(s.control.target.delta_l_db, 1.5);
  EXPECT_EQ(s.control.target.calibrate, control::TargetCalibration::kBaseline);
  // §III-C
  ASSERT_EQ(s.control.target.periods.size(), 3u);
  EXPECT_EQ(s.control.target.periods[0].name, "day");
  EXPECT_EQ(s.control.target.periods[0].start_h, 7);
  EXPECT_EQ(*s.control.target.periods[0].mean_level_dba, 89.54);
  EXPECT_EQ(s.control.target.periods[1].start_h, 19);
  EXPECT_EQ(*s.control.target.periods[1].mean_level_dba, 88.10);
  EXPECT_EQ(s.control.target.periods[2].name, "night");
  EXPECT_EQ(s.control.target.periods[2].start_h, 23);
  EXPECT_EQ(*s.control.target.periods[2].mean_level_dba, 80.01);
  EXPECT_EQ(s.control.groups[acoustics::Index(acoustics::Category::k2)], traffic::LimitGroup::kHgv);
  EXPECT_EQ(s.control.groups[acoustics::Index(acoustics::Category::k4b)],
            traffic::LimitGroup::kPassenger);
  // §III-A
  EXPECT_EQ(s.corridor.warmup_m, 1000);
  EXPECT_EQ(s.corridor.e1_m, 1000);
  EXPECT_EQ(s.corridor.e2_m, 1000);
  EXPECT_EQ(s.corridor.lanes, 3);
  EXPECT_EQ(s.demand.bast_file, embedded::kBastDefaultName);
  EXPECT_EQ(s.demand.direction, "R1");
  EXPECT_EQ(s.demand.day_group, demand::DayGroup::kAllDays);  // the Q_* means are over all days
  EXPECT_EQ(s.demand.station.number, 6912);                   // the paper's A 66 (R1), 2023
  EXPECT_EQ(s.demand.station.file, embedded::kStationsA66Name);
  EXPECT_EQ(s.control.actuation.mode, control::ActuationMode::kGantry);
  EXPECT_EQ(s.demand.class_map.at("Lzg"), "3");
  EXPECT_EQ(s.demand.class_map.at("Son"), "share");
  EXPECT_EQ(s.demand.class_map.size(), 8u);
  ASSERT_EQ(s.fleet.classes.size(), 4u);
  EXPECT_EQ(s.fleet.classes[2].vclass, "trailer");
  ASSERT_EQ(s.fleet.profiles.size(), 3u);
  EXPECT_EQ(s.fleet.profiles[0].probability, 0.3);
  EXPECT_EQ(s.fleet.profiles[1].probability, 0.5);
  EXPECT_EQ(s.fleet.profiles[2].probability, 0.2);
  EXPECT_EQ(s.fleet.profiles[2].tau_s, 1.0);
  // §III-E
  EXPECT_EQ(s.evaluation.receiver_offset_m, 25);
  EXPECT_EQ(s.evaluation.receiver_height_m, 4);
  EXPECT_EQ(s.evaluation.sample_interval_s, 10);
  EXPECT_EQ(s.evaluation.start_h, 6);
  EXPECT_EQ(s.evaluation.duration_h, 25);
  EXPECT_EQ(s.evaluation.discard_h, 1);
  ASSERT_EQ(s.scenarios.size(), 3u);
  EXPECT_EQ(s.scenarios[0].name, "S1");
  EXPECT_EQ(s.scenarios[0].limits.pass_kmh, 100);
  EXPECT_EQ(s.scenarios[1].kind, ScenarioKind::kController);
  EXPECT_EQ(s.scenarios[2].limits.hgv_kmh, 60);
  EXPECT_EQ(s.experiment.seeds, (std::vector<std::uint32_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(s.hash.size(), 16u);
}

TEST(PaperConfig, EmbeddedEqualsFileAndEmptyPathLoadsIt) {
  auto file = LoadScenario(PaperPath(), Env::Default());
  auto builtin = LoadScenario("", Env::Default());
  ASSERT_TRUE(file.ok() && builtin.ok());
  EXPECT_EQ(builtin->source_name, "builtin:paper.toml");
  EXPECT_EQ(file->hash, builtin->hash);
}

TEST(PaperConfig, EmptyFileGivesThePaperDefaults) {
  auto empty = Parse("");
  auto paper = LoadScenario("", Env::Default());
  ASSERT_TRUE(empty.ok()) << empty.status().message();
  EXPECT_EQ(CanonicalText(*empty), CanonicalText(*paper));
  EXPECT_EQ(empty->hash, paper->hash);
}

TEST(ShortConfig, Loads) {
  auto r = LoadScenario(std::string(NOISEVSL_SOURCE_DIR) + "/configs/short.toml", Env::Default());
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->experiment.seeds.size(), 2u);
  EXPECT_LT(r->evaluation.duration_h, 3);
}

struct RuleCase {
  const char* name;
  std::string text;
  const char* expected;  // substring of the message (key path + expectation)
};

class ValidationRule : public ::testing::TestWithParam<RuleCase> {};

TEST_P(ValidationRule, NamesTheKeyPath) {
  EXPECT_THAT(Errors(GetParam().text), HasSubstr(GetParam().expected));
}

const char* kTwoStages = "[[control.stages]]\npass_kmh = 100\nhgv_kmh = 80\n";

INSTANTIATE_TEST_SUITE_P(
    Config, ValidationRule,
    ::testing::Values(
        RuleCase{"WrongType", "[control]\nwindow_s = \"x\"\n",
                 "t.toml:2: control.window_s: expected a number in [1, 86400], got \"x\""},
        RuleCase{"Interval", "[control]\ninterval_s = 0\n",
                 "control.interval_s: expected a number in [1, 86400], got 0"},
        RuleCase{"Persist", "[control]\npersist_intervals = 0\n",
                 "control.persist_intervals: expected an integer in [1, 10000], got 0"},
        RuleCase{"PersistFloat", "[control]\npersist_intervals = 2.5\n",
                 "control.persist_intervals: expected an integer"},
        RuleCase{"StagesEmpty", "[control]\nstages = []\n", "control.stages: expected 1 to 16"},
        RuleCase{"StagesNotTables", "[control]\nstages = [1, 2]\n",
                 "control.stages[0]: expected a table, got 1"},
        RuleCase{
            "StageHgvFast",
            std::string(kTwoStages) + "[[control.stages]]\npass_kmh = 90\nhgv_kmh = \"fast\"\n",
            "t.toml:6: control.stages[1].hgv_kmh: expected a number in [5, 200], got \"fast\""},
        RuleCase{"StageIncreasing",
                 std::string(kTwoStages) + "[[control.stages]]\npass_kmh = 90\nhgv_kmh = 90\n",
                 "control.stages[1].hgv_kmh: must be <= stages[0].hgv_kmh (80), got 90"},
        RuleCase{"StageMissing", "[[control.stages]]\npass_kmh = 100\n",
                 "control.stages[0].hgv_kmh: required key missing"},
        RuleCase{"StageNegative", "[[control.stages]]\npass_kmh = -5\nhgv_kmh = 80\n",
                 "control.stages[0].pass_kmh: expected a number in [5, 200], got -5"},
        RuleCase{"FailsafeRange", "[control.outage]\nfailsafe_stage = 5\n",
                 "control.outage.failsafe_stage: expected an integer in [0, 4], got 5"},
        RuleCase{"Group", "[control.groups]\n2 = \"truck\"\n",
                 "control.groups.2: expected \"pass\" or \"hgv\", got \"truck\""},
        RuleCase{"OnePeriod", "[[control.target.periods]]\nname = \"all\"\nstart_h = 0\n",
                 "control.target.periods: expected at least 2"},
        RuleCase{"PeriodOrder",
                 "[[control.target.periods]]\nname = \"night\"\nstart_h = "
                 "22\n[[control.target.periods]]\nname = \"day\"\nstart_h = 6\n",
                 "control.target.periods[1].start_h: must be > periods[0].start_h (22), got 6"},
        RuleCase{"PeriodHour24", "[[control.target.periods]]\nname = \"a\"\nstart_h = 24\n",
                 "control.target.periods[0].start_h: expected a number in [0, 24), got 24"},
        RuleCase{"PeriodDuplicate",
                 "[[control.target.periods]]\nname = \"night\"\nstart_h = "
                 "6\n[[control.target.periods]]\nname = \"night\"\nstart_h = 20\n",
                 "control.target.periods[1].name: duplicate period name \"night\""},
        RuleCase{"NightPeriod", "[control.target]\nnight_period = \"nacht\"\n",
                 "control.target.night_period: expected the name of one of control.target.periods, "
                 "got \"nacht\""},
        RuleCase{"Smooth", "[control.target]\nsmooth_half_width_s = 7201\n",
                 "control.target.smooth_half_width_s: 2 x smooth_half_width_s (14402 s) must be <= "
                 "the length of period \"evening\" (14400 s)"},
        RuleCase{"CalibrateConfigNeedsMeans",
                 "[control.target]\ncalibrate = \"config\"\n[[control.target.periods]]\nname = "
                 "\"night\"\nstart_h = 6\nmean_level_dba = 80\n[[control.target.periods]]\nname = "
                 "\"b\"\nstart_h = 20\n",
                 "control.target.periods[1].mean_level_dba: required when control.target.calibrate "
                 "= \"config\""},
        RuleCase{"Calibrate", "[control.target]\ncalibrate = \"s1\"\n",
                 "control.target.calibrate: expected \"config\" or \"baseline\", got \"s1\""},
        RuleCase{"CorridorLength", "[corridor]\ne1_m = 0\n",
                 "corridor.e1_m: expected a number in [50, 100000], got 0"},
        RuleCase{"Lanes", "[corridor]\nlanes = 9\n",
                 "corridor.lanes: expected an integer in [1, 8], got 9"},
        RuleCase{
            "ReceiverInsideRoad", "[evaluation]\nreceiver_offset_m = 5\n",
            "evaluation.receiver_offset_m: receiver inside the road: expected a number > 5.25"},
        RuleCase{"ReceiverInsideWiderRoad", "[corridor]\nlanes = 8\nlane_width_m = 7\n",
                 "evaluation.receiver_offset_m: receiver inside the road: expected a number > 28"},
        RuleCase{"Height", "[evaluation]\nreceiver_height_m = -1\n",
                 "evaluation.receiver_height_m: expected a number in [0, 1000], got -1"},
        RuleCase{"Discard", "[evaluation]\nduration_h = 2\ndiscard_h = 2\n",
                 "evaluation.discard_h: must be < duration_h (2), got 2"},
        RuleCase{"Step", "[evaluation]\nstep_length_s = 2\n",
                 "evaluation.step_length_s: expected a number in [0.001, 1], got 2"},
        RuleCase{"Direction", "[demand]\ndirection = \"R3\"\n",
                 "demand.direction: expected \"R1\" or \"R2\", got \"R3\""},
        RuleCase{"DayWord", "[demand]\nday = \"monday\"\n",
                 "demand.day: expected \"tue-thu\", \"all\", \"saturday\", \"sunday-holiday\" or a "
                 "date"},
        RuleCase{"BadDate", "[demand]\nday = \"2021-02-29\"\n",
                 "demand.day: expected a calendar date \"YYYY-MM-DD\", got \"2021-02-29\""},
        RuleCase{"Flagged", "[demand]\nflagged = \"maybe\"\n",
                 "demand.flagged: expected \"use\", \"skip\" or \"fail\""},
        RuleCase{"ClassMapKey",
                 "[demand.class_map]\nPkw=\"1\"\nLfw=\"1\"\nPmA=\"1\"\nMot=\"4b\"\nBus=\"2\"\nLoA="
                 "\"2\"\nLzg=\"3\"\nSon=\"share\"\nKfz=\"1\"\n",
                 "demand.class_map.Kfz: unknown BASt class"},
        RuleCase{"ClassMapValue",
                 "[demand.class_map]\nPkw=\"1\"\nLfw=\"1\"\nPmA=\"1\"\nMot=\"4c\"\nBus=\"2\"\nLoA="
                 "\"2\"\nLzg=\"3\"\nSon=\"share\"\n",
                 "demand.class_map.Mot: expected \"1\", \"2\", \"3\", \"4a\", \"4b\" or \"share\", "
                 "got \"4c\""},
        RuleCase{"ClassMapMissing", "[demand.class_map]\nPkw=\"1\"\n",
                 "demand.class_map: missing BASt class \"Lfw\""},
        RuleCase{
            "ClassMapNeedsFleet",
            "[demand.class_map]\nPkw=\"1\"\nLfw=\"1\"\nPmA=\"1\"\nMot=\"4a\"\nBus=\"2\"\nLoA="
            "\"2\"\nLzg=\"3\"\nSon=\"share\"\n",
            "fleet.classes: no vehicle class for category \"4a\" (demand.class_map.Mot = \"4a\")"},
        RuleCase{"CalibrateToUnknownPeriod", "[demand.calibrate_to_dba]\nmorning = 80\n",
                 "demand.calibrate_to_dba.morning: unknown period"},
        RuleCase{"MissingBastFile", "[demand]\nbast_file = \"no/such.csv\"\n",
                 "demand.bast_file: cannot read the demand file \"/tmp/no/such.csv\""},
        RuleCase{"ProfileSum",
                 "[[fleet.profiles]]\nname = \"a\"\nprobability = 0.6\n[[fleet.profiles]]\nname = "
                 "\"b\"\nprobability = 0.3\n",
                 "fleet.profiles: probabilities must sum to 1 (within 1e-9), got 0.9"},
        RuleCase{"ProfileDuplicate",
                 "[[fleet.profiles]]\nname = \"a\"\nprobability = 0.5\n[[fleet.profiles]]\nname = "
                 "\"a\"\nprobability = 0.5\n",
                 "fleet.profiles[1].name: duplicate profile name \"a\""},
        RuleCase{"VClass", "[[fleet.classes]]\ncategory = \"1\"\nvclass = \"car\"\n",
                 "fleet.classes[0].vclass: expected a SUMO road vehicle class"},
        RuleCase{"ScenarioNameEmpty", "[[scenarios]]\nname = \"\"\npass_kmh = 100\nhgv_kmh = 80\n",
                 "scenarios[0].name: expected a non-empty string, got \"\""},
        RuleCase{"ScenarioDuplicate",
                 "[[scenarios]]\nname = \"S1\"\npass_kmh = 100\nhgv_kmh = 80\n[[scenarios]]\nname "
                 "= \"S1\"\npass_kmh = 60\nhgv_kmh = 60\n",
                 "scenarios[1].name: duplicate scenario name \"S1\""},
        RuleCase{"StaticNeedsLimits",
                 "[[scenarios]]\nname = \"S1\"\nkind = \"static\"\npass_kmh = 100\n",
                 "scenarios[0].hgv_kmh: required key missing"},
        RuleCase{"StaticLimitPositive",
                 "[[scenarios]]\nname = \"S1\"\npass_kmh = 0\nhgv_kmh = 80\n",
                 "scenarios[0].pass_kmh: expected a number in [5, 200], got 0"},
        RuleCase{"ControllerNoLimits",
                 "[[scenarios]]\nname = \"S1\"\npass_kmh = 100\nhgv_kmh = 80\n[[scenarios]]\nname "
                 "= \"S2\"\nkind = \"controller\"\npass_kmh = 90\n",
                 "scenarios[1].pass_kmh: only allowed for kind = \"static\""},
        RuleCase{"CalibrationScenario", "[experiment]\ncalibration_scenario = \"S9\"\n",
                 "experiment.calibration_scenario: expected the name of a static scenario"},
        RuleCase{"SeedsEmpty", "[experiment]\nseeds = []\n",
                 "experiment.seeds: expected a non-empty array of integers"},
        RuleCase{"SeedsDuplicate", "[experiment]\nseeds = [1, 2, 1]\n",
                 "experiment.seeds[2]: duplicate seed 1"},
        RuleCase{"SeedsType", "[experiment]\nseeds = [1, \"2\"]\n",
                 "experiment.seeds[1]: expected an integer in [0, 2147483647], got \"2\""},
        RuleCase{"Surface", "[acoustics]\nsurface = \"NL15\"\n",
                 "acoustics.surface: expected \"DEF\" or \"NL01\"..\"NL14\", got \"NL15\""},
        RuleCase{"Coefficients", "[acoustics]\ncoefficients = \"2019\"\n",
                 "acoustics.coefficients: expected \"2015\" or \"2021\", got \"2019\""},
        RuleCase{"Studded", "[acoustics.studded_tyres]\nmonths = 13\n",
                 "acoustics.studded_tyres.months: expected a number in [0, 12], got 13"},
        RuleCase{"NaN", "[control]\nwindow_s = nan\n",
                 "control.window_s: expected a number in [1, 86400], got nan"},
        RuleCase{"SectionNotTable", "control = 3\n", "t.toml:1: control: expected a table, got 3"}),
    [](const ::testing::TestParamInfo<RuleCase>& info) { return std::string(info.param.name); });

TEST(Config, SeveralErrorsAtOnceOnePerLineSortedByLine) {
  const std::string msg = Errors(
      "[control]\n"
      "window_s = -1\n"
      "persist_intervals = 0\n"
      "[corridor]\n"
      "lanes = 0\n"
      "[experiment]\n"
      "seeds = []\n");
  EXPECT_EQ(msg,
            "t.toml:2: control.window_s: expected a number in [1, 86400], got -1\n"
            "t.toml:3: control.persist_intervals: expected an integer in [1, 10000], got 0\n"
            "t.toml:5: corridor.lanes: expected an integer in [1, 8], got 0\n"
            "t.toml:7: experiment.seeds: expected a non-empty array of integers");
}

TEST(Config, UnknownKeysAtSeveralDepths) {
  const std::string msg = Errors(
      "colour = 1\n"
      "[control]\n"
      "windo_s = 60\n"
      "[control.target]\n"
      "delta = 1\n"
      "[[control.target.periods]]\n"
      "name = \"a\"\n"
      "start_h = 0\n"
      "mean = 3\n"
      "[[control.target.periods]]\n"
      "name = \"night\"\n"
      "start_h = 12\n"
      "[acoustics.studded_tyres]\n"
      "month = 2\n"
      "[[scenarios]]\n"
      "name = \"S1\"\n"
      "pass_kmh = 100\n"
      "hgv_kmh = 80\n"
      "hgv = 1\n");
  EXPECT_THAT(msg, HasSubstr("t.toml:1: colour: unknown key"));
  EXPECT_THAT(msg, HasSubstr("t.toml:3: control.windo_s: unknown key"));
  EXPECT_THAT(msg, HasSubstr("t.toml:5: control.target.delta: unknown key"));
  EXPECT_THAT(msg, HasSubstr("t.toml:9: control.target.periods[0].mean: unknown key"));
  EXPECT_THAT(msg, HasSubstr("t.toml:14: acoustics.studded_tyres.month: unknown key"));
  EXPECT_THAT(msg, HasSubstr("t.toml:19: scenarios[0].hgv: unknown key"));
}

TEST(Config, SyntaxErrorHasLineAndColumn) {
  const std::string msg = Errors("[control]\nwindow_s = 60\npersist_intervals = = 5\n");
  EXPECT_THAT(msg, HasSubstr("t.toml:3:"));
  EXPECT_THAT(msg, HasSubstr("TOML syntax error"));
}

TEST(Config, MissingFileIsNotFound) {
  auto r = LoadScenario("/nonexistent/x.toml", Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().ExitCode(), 2);
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/x.toml"));
}

TEST(Config, RelativeBastFileResolvesAgainstConfigFolder) {
  const test::TempDir tmp("config_test");
  const std::filesystem::path dir = tmp.path();
  std::filesystem::create_directories(dir / "data");
  const std::string header =
      std::string(embedded::BastDefaultCsv().substr(0, embedded::BastDefaultCsv().find('\n') + 1));
  { std::ofstream(dir / "data" / "b.csv") << header; }
  { std::ofstream(dir / "c.toml") << "[demand]\nbast_file = \"data/b.csv\"\n"; }
  auto r = LoadScenario((dir / "c.toml").string(), Env::Default());
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->demand.bast_file, (dir / "data" / "b.csv").string());
  // The file's bytes enter the hash, its path does not.
  auto paper = LoadScenario("", Env::Default());
  EXPECT_NE(r->hash, paper->hash);
  { std::ofstream(dir / "data" / "b.csv") << header << "changed\n"; }
  auto r2 = LoadScenario((dir / "c.toml").string(), Env::Default());
  ASSERT_TRUE(r2.ok());
  EXPECT_NE(r->hash, r2->hash);
}

TEST(Config, DateDayGroup) {
  auto r = Parse("[demand]\nday = \"2021-06-15\"\n");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->demand.day_group, demand::DayGroup::kDate);
  EXPECT_EQ(r->demand.date, "2021-06-15");
}

TEST(Hash, StableUnderCommentsWhitespaceAndReordering) {
  const std::string a = "[control]\nwindow_s = 60\ninterval_s = 60\n[corridor]\nlanes = 3\n";
  const std::string b =
      "# a comment\n[corridor]\n  lanes   = 3   # three\n\n[control]\ninterval_s = 60.0\nwindow_s "
      "= 60\n";
  auto ra = Parse(a), rb = Parse(b);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(ra->hash, rb->hash);
  // Paper file without its comments hashes the same as with them.
  std::string stripped;
  for (std::size_t i = 0, n = PaperText().size(); i < n;) {
    const std::string t = PaperText();
    std::size_t eol = t.find('\n', i);
    if (eol == std::string::npos) eol = n;
    std::string line = t.substr(i, eol - i);
    // Comments in paper.toml never sit inside strings containing '#'.
    const auto hash_pos = line.find('#');
    if (hash_pos != std::string::npos) line.erase(hash_pos);
    stripped += line + "\n";
    i = eol + 1;
  }
  auto rs = Parse(stripped);
  ASSERT_TRUE(rs.ok()) << rs.status().message();
  EXPECT_EQ(rs->hash, LoadScenario("", Env::Default())->hash);
}

TEST(Hash, ChangesWithAnyValue) {
  const std::string base = LoadScenario("", Env::Default())->hash;
  const std::pair<const char*, const char*> edits[] = {
      {"delta_l_db = 1.5", "delta_l_db = 1.6"},
      {"seeds = [1, 2, 3, 4, 5]", "seeds = [1, 2, 3, 4, 6]"},
      {"seeds = [1, 2, 3, 4, 5]", "seeds = [2, 1, 3, 4, 5]"},
      {"mean_level_dba = 80.01", "mean_level_dba = 80.02"},
      {"Mot = \"4b\"", "Mot = \"1\""},
      {"name = \"aggressive\"", "name = \"wild\""},
      {"receiver_offset_m = 25.0", "receiver_offset_m = 25.000000001"},
  };
  for (const auto& [from, to] : edits) {
    auto r = Parse(PaperWith(from, to));
    ASSERT_TRUE(r.ok()) << to << ": " << r.status().message();
    EXPECT_NE(r->hash, base) << to;
  }
  // The description is cosmetic.
  auto d =
      Parse(PaperWith("description = \"noise-aware VSL controller\"", "description = \"other\""));
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->hash, base);
}

}  // namespace
}  // namespace noisevsl::config
