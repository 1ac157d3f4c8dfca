// Bad configuration files through the three commands that load one: `config check`,
// `control --config` and `experiment --config` (docs/errors.md §1). Each must exit 2 with
// the file, line and key path on stderr, print nothing on stdout and write no output folder.
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/errors_exec.h"

namespace noisevsl::errors_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct BadConfig {
  const char* name;
  std::string toml;
  std::string message;  // expected on stderr (after the command's prefix)
};

std::vector<BadConfig> Cases() {
  return {
      {"Syntax", "[control]\nwindow_s = = 60\n", "bad.toml:2:12: TOML syntax error"},
      {"UnterminatedString", "[demand]\nday = \"tue-thu\n", "bad.toml:2:"},
      {"UnknownKey", "[control]\nwindo_s = 60\n", "bad.toml:2: control.windo_s: unknown key"},
      {"UnknownSection", "[controll]\nwindow_s = 60\n", "bad.toml:1: controll: unknown key"},
      {"WrongType", "[control]\nwindow_s = \"x\"\n",
       "bad.toml:2: control.window_s: expected a number in [1, 86400], got \"x\""},
      {"IntegerGotFloat", "[corridor]\nlanes = 2.5\n",
       "bad.toml:2: corridor.lanes: expected an integer"},
      {"OutOfRange", "[corridor]\nlanes = 9\n",
       "bad.toml:2: corridor.lanes: expected an integer in [1, 8], got 9"},
      {"NaN", "[control]\ninterval_s = nan\n",
       "control.interval_s: expected a number in [1, 86400], got nan"},
      {"StagesIncreasing",
       "[[control.stages]]\npass_kmh = 100\nhgv_kmh = 80\n[[control.stages]]\npass_kmh = "
       "110\nhgv_kmh = 80\n"
       "[[control.stages]]\npass_kmh = 60\nhgv_kmh = 60\n",
       "bad.toml:4: control.stages[1].pass_kmh: must be <= stages[0].pass_kmh (100), got 110 "
       "(limits are non-increasing in k)"},
      {"PeriodsOutOfOrder",
       "[[control.target.periods]]\nname = \"night\"\nstart_h = "
       "22\n[[control.target.periods]]\nname = \"day\"\nstart_h = 6\n",
       "control.target.periods[1].start_h: must be > periods[0].start_h (22), got 6"},
      {"PeriodsOverlapSameStart",
       "[[control.target.periods]]\nname = \"day\"\nstart_h = 6\n[[control.target.periods]]\nname "
       "= \"night\"\nstart_h = 6\n",
       "control.target.periods[1].start_h: must be > periods[0].start_h (6), got 6"},
      {"PeriodBeyond24h",
       "[[control.target.periods]]\nname = \"day\"\nstart_h = 7\n[[control.target.periods]]\nname "
       "= \"night\"\nstart_h = 24\n",
       "bad.toml:6: control.target.periods[1].start_h: expected a number in [0, 24), got 24"},
      {"SinglePeriod", "[[control.target.periods]]\nname = \"night\"\nstart_h = 0\n",
       "control.target.periods: expected at least 2 [[control.target.periods]] tables, got 1"},
      {"ReceiverInsideRoad", "[evaluation]\nreceiver_offset_m = 5\n",
       "bad.toml:2: evaluation.receiver_offset_m: receiver inside the road: expected a number > "
       "5.25"},
      {"MissingBastFile", "[demand]\nbast_file = \"no/such.csv\"\n",
       "demand.bast_file: cannot read the demand file"},
      {"BastFileIsAFolder", "[demand]\nbast_file = \".\"\n",
       "demand.bast_file: cannot read the demand file"},
      // Issue #11 item 2: names that become folder names or plot text.
      {"ScenarioNamePathTraversal",
       "[[scenarios]]\nname = \"../../victim\"\npass_kmh = 100\nhgv_kmh = 80\n",
       "bad.toml:2: scenarios[0].name: expected a name of letters, digits, '_', '-' or '.' (not "
       "leading '.' or '-'), "
       "1 to 64 characters, got \"../../victim\""},
      {"ScenarioNameGnuplotBackquote",
       "[[scenarios]]\nname = \"X`id>PWN`\"\npass_kmh = 100\nhgv_kmh = 80\n",
       "bad.toml:2: scenarios[0].name: expected a name of letters, digits, '_', '-' or '.'"},
      {"PeriodNameWithSlash",
       "[control.target]\nnight_period = \"n\"\n[[control.target.periods]]\nname = "
       "\"a/b\"\nstart_h = 7\n"
       "[[control.target.periods]]\nname = \"n\"\nstart_h = 22\n",
       "bad.toml:4: control.target.periods[0].name: expected a name"},
      {"CalibrationScenarioTraversal", "[experiment]\ncalibration_scenario = \"../S1\"\n",
       "bad.toml:2: experiment.calibration_scenario: expected a name"},
      // Item 4: values that hung or crashed a run, now refused naming key and range.
      {"IntervalTinyHungControl", "[control]\ninterval_s = 1e-300\n",
       "bad.toml:2: control.interval_s: expected a number in [1, 86400], got 1e-300"},
      {"DurationTinyWasInternalError", "[evaluation]\nduration_h = 1e-9\ndiscard_h = 0\n",
       "bad.toml:2: evaluation.duration_h: the evaluated time (duration_h - discard_h = 3.6e-06 s) "
       "must hold "
       "at least one control interval and one Leq window (60 s)"},
      {"StepBelowSumoMinimum", "[evaluation]\nstep_length_s = 0.0001\n",
       "bad.toml:2: evaluation.step_length_s: expected a number in [0.001, 1], got 0.0001"},
      {"StepNotWholeMilliseconds", "[evaluation]\nstep_length_s = 0.0015\n",
       "bad.toml:2: evaluation.step_length_s: expected a whole multiple of 0.001 s"},
      {"SampleIntervalOffTheStepGrid", "[evaluation]\nsample_interval_s = 2.5\n",
       "bad.toml:2: evaluation.sample_interval_s: expected a whole multiple of "
       "evaluation.step_length_s (1 s), "
       "got 2.5"},
      {"ReceiverFarAwayAllLevelsNull", "[evaluation]\nreceiver_offset_m = 1e300\n",
       "bad.toml:2: evaluation.receiver_offset_m: expected a number in (0, 10000], got 1e+300"},
      {"ReceiverAtSourceHeight", "[evaluation]\nreceiver_height_m = 0.05\n",
       "bad.toml:2: evaluation.receiver_height_m: must differ from source_height_m (0.05)"},
      {"TemperatureTheModelRejects", "[acoustics]\ntemperature_c = -40\n",
       "bad.toml:2: acoustics.temperature_c: expected a number in [-30, 60], got -40"},
      {"CorridorOfAHugeLength", "[corridor]\ne2_m = 1e300\n",
       "bad.toml:2: corridor.e2_m: expected a number in [50, 100000], got 1e+300"},
      // Item 8: untrusted bytes on stderr: quoted, escaped, bounded, one line.
      {"KeyWithNewlineForgesNoLine", "[control]\n\"x\\nbad.toml:1: forged\" = 1\n",
       "bad.toml:2: control.\"x\\nbad.toml:1: forged\": unknown key"},
      {"KeyWithEscape", "\"\\u001b[2J\\u001b]0;owned\\u0007\" = 1\n",
       "bad.toml:1: \"\\x1B[2J\\x1B]0;owned\\x07\": unknown key"},
      {"KeyWithNul", "\"a\\u0000b\" = 1\n", "bad.toml:1: \"a\\x00b\": unknown key"},
      {"ValueWithEscape", "[demand]\nday = \"\\u001b[31mred\"\n", "got \"\\x1B[31mred\""},
      {"HugeKey", std::string("\"").append(10'000'000, 'k').append("\" = 1\n"),
       "…(10000000 bytes)\": unknown key"},
      {"InvalidUtf8", "a = \"\xC3\x28\"\n", "bad.toml:1:"},
  };
}

class ConfigErrors : public ::testing::TestWithParam<BadConfig> {};

// No raw control byte (ESC, NUL, CR, ...) and no flood reaches the terminal, whatever the
// configuration holds.
void ExpectTerminalSafe(const std::string& err) {
  for (unsigned char c : err) {
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c != 0x7F)) << "raw byte " << static_cast<int>(c);
  }
  EXPECT_LT(err.size(), 2000u);
}

// `noisevsl config check FILE`: every error, one per line; here exactly one.
TEST_P(ConfigErrors, ConfigCheckExitsTwoNamingLineAndKey) {
  const test::TempDir dir_tmp("errors_cfg");
  const fs::path dir = dir_tmp.path();
  test::WriteFile(dir / "bad.toml", GetParam().toml);
  const Proc r = Exec({"config", "check", (dir / "bad.toml").string()});
  ExpectOneMessage(r, 2, GetParam().message);
  ExpectTerminalSafe(r.err);
}

TEST_P(ConfigErrors, ControlExitsTwoBeforeReadingStdin) {
  const test::TempDir dir_tmp("errors_cfg");
  const fs::path dir = dir_tmp.path();
  test::WriteFile(dir / "bad.toml", GetParam().toml);
  ExecOptions o;
  o.stdin_text = "{\"time\": 100, \"category\": \"1\", \"speed_kmh\": 90}\n";
  const Proc r = Exec({"control", "--config", (dir / "bad.toml").string()}, o);
  ExpectOneMessage(r, 2, GetParam().message);
  ExpectTerminalSafe(r.err);
}

TEST_P(ConfigErrors, ExperimentExitsTwoAndCreatesNoOutputFolder) {
  if (!HasSubcommand("experiment")) GTEST_SKIP() << "built without SUMO";
  const test::TempDir dir_tmp("errors_cfg");
  const fs::path dir = dir_tmp.path();
  test::WriteFile(dir / "bad.toml", GetParam().toml);
  const Proc r = Exec(
      {"experiment", "--config", (dir / "bad.toml").string(), "--out", (dir / "out").string()});
  ExpectOneMessage(r, 2, "noisevsl experiment: ");
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_FALSE(fs::exists(dir / "out")) << "no output folder for a configuration error";
}

INSTANTIATE_TEST_SUITE_P(Errors, ConfigErrors, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BadConfig>& info) {
                           return std::string(info.param.name);
                         });

// Several errors: all reported at once, one per line, sorted by line, exit 2.
TEST(ConfigErrorsAtOnce, EveryErrorOnItsOwnLineSortedByLine) {
  const test::TempDir dir_tmp("errors_several");
  const fs::path dir = dir_tmp.path();
  test::WriteFile(dir / "bad.toml",
                  "[evaluation]\nreceiver_offset_m = 1\n"
                  "[control]\nwindow_s = -1\ncolour = \"red\"\n"
                  "[corridor]\nlanes = 0\n");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"config", "check", (dir / "bad.toml").string()},
        std::vector<std::string>{"control", "--config", (dir / "bad.toml").string()}}) {
    const Proc r = Exec(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(Lines(r.err), 4) << r.err;
    const auto p0 =
        r.err.find("bad.toml:2: evaluation.receiver_offset_m: receiver inside the road");
    const auto p1 =
        r.err.find("bad.toml:4: control.window_s: expected a number in [1, 86400], got -1");
    const auto p2 = r.err.find("bad.toml:5: control.colour: unknown key");
    const auto p3 = r.err.find("bad.toml:7: corridor.lanes: expected an integer in [1, 8], got 0");
    EXPECT_NE(p1, std::string::npos) << r.err;
    EXPECT_NE(p2, std::string::npos) << r.err;
    EXPECT_NE(p3, std::string::npos) << r.err;
    EXPECT_NE(p0, std::string::npos) << r.err;
    EXPECT_LT(p0, p1);
    EXPECT_LT(p1, p2);
    EXPECT_LT(p2, p3);
  }
}

TEST(ConfigFileErrors, MissingConfigFileExitsTwoNamingIt) {
  const Proc check = Exec({"config", "check", "/nonexistent/noisevsl.toml"});
  ExpectOneMessage(check, 2, "/nonexistent/noisevsl.toml");
  const Proc control = Exec({"control", "--config", "/nonexistent/noisevsl.toml"});
  ExpectOneMessage(control, 2, "/nonexistent/noisevsl.toml");
}

TEST(ConfigFileErrors, FolderGivenAsConfigFileIsAnError) {
  const test::TempDir dir_tmp("errors_folder");
  const fs::path dir = dir_tmp.path();
  const Proc r = Exec({"config", "check", dir.string()});
  EXPECT_NE(r.exit_code, 0) << "a folder is not an (empty) configuration: " << r.out;
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr(dir.filename().string()));
}

// Issue #11 item 14: `config check` blocked forever on a FIFO named as bast_file; now
// it is refused from its stat, without being opened (a hang here is the old defect).
TEST(ConfigFileErrors, BastFileFifoOrDeviceIsRefusedWithoutBlocking) {
  const test::TempDir dir_tmp("errors_fifo");
  const fs::path dir = dir_tmp.path();
  ASSERT_EQ(::mkfifo((dir / "b.csv").c_str(), 0600), 0);
  test::WriteFile(dir / "f.toml", "[demand]\nbast_file = \"b.csv\"\n");
  ExpectOneMessage(Exec({"config", "check", (dir / "f.toml").string()}), 2,
                   "f.toml:2: demand.bast_file: cannot read the demand file");
  EXPECT_THAT(Exec({"config", "check", (dir / "f.toml").string()}).err,
              HasSubstr("it is a FIFO (named pipe)"));
  test::WriteFile(dir / "d.toml", "[demand]\nbast_file = \"/dev/zero\"\n");
  ExpectOneMessage(Exec({"config", "check", (dir / "d.toml").string()}), 2,
                   "d.toml:2: demand.bast_file: cannot read the demand file \"/dev/zero\"");
}

// `config check` accepted any file as BASt data; it now reads the header line.
TEST(ConfigFileErrors, BastFileThatIsNotBastDataIsRefusedAtCheck) {
  const test::TempDir dir_tmp("errors_notbast");
  const fs::path dir = dir_tmp.path();
  test::WriteFile(dir / "b.csv", "name,value\nx,1\n");
  test::WriteFile(dir / "c.toml", "[demand]\nbast_file = \"b.csv\"\n");
  ExpectOneMessage(
      Exec({"config", "check", (dir / "c.toml").string()}), 2,
      "c.toml:2: demand.bast_file: not a BASt hourly file: b.csv:1: expected a ';'-separated BASt "
      "header (found ',': wrong separator?)");
  test::WriteFile(dir / "b.csv", "#!/bin/sh;rm -rf /\n");
  ExpectOneMessage(
      Exec({"config", "check", (dir / "c.toml").string()}), 2,
      "not a BASt hourly file: b.csv:1: missing column(s) Datum, Wotag, Fahrtzw, Stunde, Pkw_R1");
  std::string header =
      test::ReadFile(std::string(NOISEVSL_SOURCE_DIR) + "/data/bast/zst5651_2021.csv");
  header.resize(header.find('\n') + 1);
  test::WriteFile(dir / "b.csv", header);
  EXPECT_EQ(Exec({"config", "check", (dir / "c.toml").string()}).exit_code, 0);
}

TEST(ConfigFileErrors, GoodConfigStillPasses) {
  const Proc r =
      Exec({"config", "check", std::string(NOISEVSL_SOURCE_DIR) + "/configs/short.toml"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::StartsWith("ok "));
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace noisevsl::errors_test
