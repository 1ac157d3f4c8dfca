// Security issue #11 classes in the configuration loader: (a) every accepted value runs —
// each range's largest/smallest accepted value loads AND is accepted by the model, the
// controller or the live loop; the first rejected value is rejected naming key and range;
// (b) names that become file names, XML ids or plot text are safe names; (c) input
// fragments in messages are quoted, escaped and bounded (one message = one line);
// (d) demand.bast_file is a regular file with a BASt header, checked without blocking.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/parse.h"
#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/levels.h"
#include "noisevsl/acoustics/params.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/controller.h"
#include "noisevsl/control/target.h"
#include "noisevsl/traffic/estimator.h"
#include "testing/fixtures.h"

namespace noisevsl::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using test_parse::Errors;
using test_parse::Parse;

// No byte of `msg` is a control character other than '\n' (no ESC, NUL, CR, DEL), and
// it is valid UTF-8 of printable characters as far as EscapeInput guarantees.
void ExpectTerminalSafe(const std::string& msg) {
  for (unsigned char c : msg) {
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c != 0x7F))
        << "raw byte " << static_cast<int>(c) << " in: " << msg;
  }
}

int LineCount(const std::string& msg) {
  return msg.empty() ? 0 : 1 + static_cast<int>(std::count(msg.begin(), msg.end(), '\n'));
}

// ---- (a) ranges: boundary accepted and runs, first value beyond rejected ----------------

struct Boundary {
  const char* name;
  std::string accepted;  // TOML with the extreme accepted value
  std::string rejected;  // TOML with the first rejected value
  std::string message;   // in the rejection: key path and range
};

class RangeBoundary : public ::testing::TestWithParam<Boundary> {};

TEST_P(RangeBoundary, ExtremeAcceptedLoadsFirstRejectedNamesKeyAndRange) {
  auto ok = Parse(GetParam().accepted);
  EXPECT_TRUE(ok.ok()) << GetParam().accepted << "\n" << ok.status().message();
  const std::string msg = Errors(GetParam().rejected);
  EXPECT_THAT(msg, HasSubstr(GetParam().message));
  EXPECT_EQ(LineCount(msg), 1) << msg;
}

// `prefix` + n × c + `suffix`, appended (GCC 12 warns falsely on "x" + std::string).
std::string Repeat(const char* prefix, std::size_t n, char c, const char* suffix) {
  std::string out = prefix;
  out.append(n, c);
  out += suffix;
  return out;
}

const char* kOneProfile = "[[fleet.profiles]]\nname = \"p\"\nprobability = 1\n";

INSTANTIATE_TEST_SUITE_P(
    Config, RangeBoundary,
    ::testing::Values(
        // The emission model's own ranges (cnossos.h), shared with the emission JSON.
        Boundary{"TemperatureLow", "[acoustics]\ntemperature_c = -30\n",
                 "[acoustics]\ntemperature_c = -30.5\n",
                 "t.toml:2: acoustics.temperature_c: expected a number in [-30, 60], got -30.5"},
        Boundary{"TemperatureHigh", "[acoustics]\ntemperature_c = 60\n",
                 "[acoustics]\ntemperature_c = 60.5\n",
                 "acoustics.temperature_c: expected a number in [-30, 60], got 60.5"},
        Boundary{"SlopeLow", "[acoustics]\nslope_percent = -100\n",
                 "[acoustics]\nslope_percent = -100.5\n",
                 "acoustics.slope_percent: expected a number in [-100, 100], got -100.5"},
        Boundary{"SlopeHigh", "[acoustics]\nslope_percent = 100\n",
                 "[acoustics]\nslope_percent = 100.5\n",
                 "acoustics.slope_percent: expected a number in [-100, 100], got 100.5"},
        Boundary{"JunctionDistance",
                 "[acoustics]\njunction = \"crossing\"\njunction_distance_m = 1e6\n",
                 "[acoustics]\njunction = \"crossing\"\njunction_distance_m = 1000000.5\n",
                 "acoustics.junction_distance_m: expected a number in [0, 1000000], got 1000000.5"},
        // Control: at least 1 s, at most a day; a multiple of the step.
        Boundary{"IntervalMin", "[control]\ninterval_s = 1\n", "[control]\ninterval_s = 0.999\n",
                 "control.interval_s: expected a number in [1, 86400], got 0.999"},
        Boundary{"IntervalTiny", "[control]\ninterval_s = 1\n", "[control]\ninterval_s = 1e-300\n",
                 "control.interval_s: expected a number in [1, 86400], got 1e-300"},
        Boundary{"IntervalMax", "[control]\ninterval_s = 86400\n",
                 "[control]\ninterval_s = 86401\n",
                 "control.interval_s: expected a number in [1, 86400], got 86401"},
        Boundary{"IntervalOnSteps",
                 "[control]\ninterval_s = 1.5\n[evaluation]\nstep_length_s = 0.5\n",
                 "[control]\ninterval_s = 1.5\n",
                 "t.toml:2: control.interval_s: expected a whole multiple of "
                 "evaluation.step_length_s (1 s), got 1.5"},
        Boundary{"WindowMin", "[control]\nwindow_s = 1\n", "[control]\nwindow_s = 0.999\n",
                 "control.window_s: expected a number in [1, 86400], got 0.999"},
        // SUMO: steps of whole milliseconds, 1 ms to 1 s.
        Boundary{"StepMin", "[evaluation]\nstep_length_s = 0.001\n",
                 "[evaluation]\nstep_length_s = 0.0009\n",
                 "evaluation.step_length_s: expected a number in [0.001, 1], got 0.0009"},
        Boundary{"StepMax", "[evaluation]\nstep_length_s = 1\n",
                 "[evaluation]\nstep_length_s = 1.001\n",
                 "evaluation.step_length_s: expected a number in [0.001, 1], got 1.001"},
        Boundary{"StepWholeMs", "[evaluation]\nstep_length_s = 0.002\n",
                 "[evaluation]\nstep_length_s = 0.0015\n",
                 "evaluation.step_length_s: expected a whole multiple of 0.001 s (SUMO counts "
                 "milliseconds), got 0.0015"},
        Boundary{"SampleOnSteps", "[evaluation]\nsample_interval_s = 2\nleq_window_s = 60\n",
                 "[evaluation]\nsample_interval_s = 2.5\n",
                 "evaluation.sample_interval_s: expected a whole multiple of "
                 "evaluation.step_length_s (1 s), got 2.5"},
        Boundary{"SampleMax", "[evaluation]\nsample_interval_s = 3600\nleq_window_s = 3600\n",
                 "[evaluation]\nsample_interval_s = 3601\nleq_window_s = 3601\n",
                 "evaluation.sample_interval_s: expected a number in (0, 3600], got 3601"},
        Boundary{"LeqOnSamples", "[evaluation]\nleq_window_s = 70\n",
                 "[evaluation]\nleq_window_s = 65\n",
                 "evaluation.leq_window_s: expected a whole multiple of "
                 "evaluation.sample_interval_s (10 s), got 65"},
        Boundary{"LeqMax", "[evaluation]\nleq_window_s = 86400\n",
                 "[evaluation]\nleq_window_s = 86410\n",
                 "evaluation.leq_window_s: expected a number in (0, 86400], got 86410"},
        // Duration: the evaluated time holds one control interval and one Leq window (60 s).
        Boundary{
            "DurationMin", "[evaluation]\nduration_h = 0.016666666666666666\ndiscard_h = 0\n",
            "[evaluation]\nduration_h = 0.0165\ndiscard_h = 0\n",
            "t.toml:2: evaluation.duration_h: the evaluated time (duration_h - discard_h = 59.4"},
        Boundary{"DurationTiny", "[evaluation]\nduration_h = 0.016666666666666666\ndiscard_h = 0\n",
                 "[evaluation]\nduration_h = 1e-9\ndiscard_h = 0\n",
                 "evaluation.duration_h: the evaluated time"},
        Boundary{"DiscardLeavesAnInterval", "[evaluation]\nduration_h = 2\ndiscard_h = 1.5\n",
                 "[evaluation]\nduration_h = 2\ndiscard_h = 1.99\n",
                 "evaluation.duration_h: the evaluated time"},
        Boundary{"DurationOnSteps", "[evaluation]\nduration_h = 2.0025\n",
                 "[evaluation]\nduration_h = 2.0001\n",
                 "evaluation.duration_h: duration_h x 3600 (7200.36"},
        Boundary{"DurationMax", "[evaluation]\nduration_h = 336\n",
                 "[evaluation]\nduration_h = 336.5\n",
                 "evaluation.duration_h: expected a number in (0, 336], got 336.5"},
        // The receiver: Eq. 5 levels meaningful (≤ 10 km), never at zero distance.
        Boundary{"ReceiverFar", "[evaluation]\nreceiver_offset_m = 10000\n",
                 "[evaluation]\nreceiver_offset_m = 10000.5\n",
                 "evaluation.receiver_offset_m: expected a number in (0, 10000], got 10000.5"},
        Boundary{"ReceiverVeryFar", "[evaluation]\nreceiver_offset_m = 10000\n",
                 "[evaluation]\nreceiver_offset_m = 1e300\n",
                 "evaluation.receiver_offset_m: expected a number in (0, 10000], got 1e+300"},
        Boundary{"ReceiverHigh", "[evaluation]\nreceiver_height_m = 1000\n",
                 "[evaluation]\nreceiver_height_m = 1000.5\n",
                 "evaluation.receiver_height_m: expected a number in [0, 1000], got 1000.5"},
        Boundary{"ReceiverAtSourceHeight", "[evaluation]\nreceiver_height_m = 0.06\n",
                 "[evaluation]\nreceiver_height_m = 0.05\n",
                 "evaluation.receiver_height_m: must differ from source_height_m (0.05)"},
        Boundary{"SourceHigh", "[evaluation]\nsource_height_m = 10\n",
                 "[evaluation]\nsource_height_m = 10.5\n",
                 "evaluation.source_height_m: expected a number in [0, 10], got 10.5"},
        // SUMO corridor and vehicles.
        Boundary{"SpeedMin", "[[scenarios]]\nname = \"S1\"\npass_kmh = 5\nhgv_kmh = 5\n",
                 "[[scenarios]]\nname = \"S1\"\npass_kmh = 4.9\nhgv_kmh = 5\n",
                 "scenarios[0].pass_kmh: expected a number in [5, 200], got 4.9"},
        Boundary{"SectionMin", "[corridor]\ne1_m = 50\n", "[corridor]\ne1_m = 49.9\n",
                 "corridor.e1_m: expected a number in [50, 100000], got 49.9"},
        Boundary{"SectionMax", "[corridor]\nwarmup_m = 100000\n", "[corridor]\nwarmup_m = 1e300\n",
                 "corridor.warmup_m: expected a number in [50, 100000], got 1e+300"},
        Boundary{"LaneWidthMin", "[corridor]\nlane_width_m = 2\n",
                 "[corridor]\nlane_width_m = 1.9\n",
                 "corridor.lane_width_m: expected a number in [2, 10], got 1.9"},
        Boundary{"ScaleMin", "[demand]\nscale = 0.01\n", "[demand]\nscale = 1e-300\n",
                 "demand.scale: expected a number in [0.01, 10], got 1e-300"},
        Boundary{"ScaleMax", "[demand]\nscale = 10\n", "[demand]\nscale = 10.5\n",
                 "demand.scale: expected a number in [0.01, 10], got 10.5"},
        Boundary{"SpeedFactorMin", std::string(kOneProfile) + "speed_factor_mean = 0.2\n",
                 std::string(kOneProfile) + "speed_factor_mean = 0.19\n",
                 "fleet.profiles[0].speed_factor_mean: expected a number in [0.2, 2], got 0.19"},
        Boundary{"AccelMin", std::string(kOneProfile) + "accel_mps2 = 0.1\n",
                 std::string(kOneProfile) + "accel_mps2 = 1e-300\n",
                 "fleet.profiles[0].accel_mps2: expected a number in [0.1, 10], got 1e-300"},
        Boundary{"TauMin", std::string(kOneProfile) + "tau_s = 0.05\n",
                 std::string(kOneProfile) + "tau_s = 0.04\n",
                 "fleet.profiles[0].tau_s: expected a number in [0.05, 10], got 0.04"},
        Boundary{"AssertiveMax", std::string(kOneProfile) + "lc_assertive = 100\n",
                 std::string(kOneProfile) + "lc_assertive = 1e300\n",
                 "fleet.profiles[0].lc_assertive: expected a number in (0, 100], got 1e+300"}),
    [](const ::testing::TestParamInfo<Boundary>& info) { return std::string(info.param.name); });

// The extreme accepted acoustics values are accepted by the emission model itself and give
// finite levels: the configuration and the model agree.
TEST(RangeBoundaryRuns, AcousticsExtremesAreAcceptedByTheEmissionModel) {
  for (const std::string& text :
       {std::string("[acoustics]\ntemperature_c = -30\nslope_percent = -100\n"),
        std::string("[acoustics]\ntemperature_c = 60\nslope_percent = 100\ntwo_way = true\n"),
        std::string("[acoustics]\njunction = \"roundabout\"\njunction_distance_m = 1e6\n"
                    "[acoustics.studded_tyres]\nmonths = 12\nfraction = 1\n")}) {
    auto s = Parse(text);
    ASSERT_TRUE(s.ok()) << s.status().message();
    auto model = acoustics::EmissionModel::Create(s->acoustics.coefficients, s->acoustics.road);
    ASSERT_TRUE(model.ok()) << text << model.status().message();
    EXPECT_TRUE(std::isfinite(model->VehicleLwA(acoustics::Category::k3, 80))) << text;
  }
  // One step beyond: the model refuses it too (the same constants).
  acoustics::RoadConditions road;
  road.temperature_c = acoustics::kMinTemperatureC - 0.5;
  EXPECT_FALSE(acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, road).ok());
  road = {};
  road.slope_percent = acoustics::kMaxSlopePercent + 0.5;
  EXPECT_FALSE(acoustics::EmissionModel::Create(acoustics::CoefficientSet::k2015, road).ok());
}

// The farthest accepted receiver still gets a finite, positive-energy level (Eq. 5) from
// the quietest vehicle at the lowest evaluated speed: levels are not null.
TEST(RangeBoundaryRuns, FarthestReceiverGetsFiniteLevels) {
  auto s = Parse(
      "[evaluation]\nreceiver_offset_m = 10000\nreceiver_height_m = 1000\nsource_height_m = 0\n");
  ASSERT_TRUE(s.ok()) << s.status().message();
  auto model = acoustics::EmissionModel::Create(s->acoustics.coefficients, s->acoustics.road);
  ASSERT_TRUE(model.ok());
  const double d = std::hypot(s->evaluation.receiver_offset_m, s->evaluation.receiver_height_m);
  const double lp = acoustics::PointSourceLevel(model->VehicleLwA(acoustics::Category::k4a, 20), d);
  EXPECT_TRUE(std::isfinite(lp));
  acoustics::EnergyAccumulator acc;
  acc.Add(lp);
  EXPECT_GT(acc.energy(), 0);
  EXPECT_TRUE(std::isfinite(acc.SumDb()));
}

// The shortest accepted control interval runs in the live controller:
// tests/live/config_boundary_test.cc.

// The longest accepted duration at the shortest step is a step count the run loop's
// int64 arithmetic holds exactly (run/run_loop.cc: llround(duration·3600/dt)).
TEST(RangeBoundaryRuns, LongestDurationAtShortestStepFitsTheStepCounter) {
  auto s = Parse("[evaluation]\nduration_h = 336\nstep_length_s = 0.001\n");
  ASSERT_TRUE(s.ok()) << s.status().message();
  const double steps = s->evaluation.duration_h * 3600.0 / s->evaluation.step_length_s;
  EXPECT_LT(steps, 9.007199254740992e15);  // 2^53: every step count exact in a double
  EXPECT_EQ(std::llround(steps), 1209600000);
}

// ---- (b) names ---------------------------------------------------------------------------

struct NameCase {
  const char* name;
  std::string toml;
  std::string message;
};

class UnsafeName : public ::testing::TestWithParam<NameCase> {};

TEST_P(UnsafeName, IsRejectedAtLoadNamingTheKey) {
  const std::string msg = Errors(GetParam().toml);
  EXPECT_THAT(msg, HasSubstr(GetParam().message));
  ExpectTerminalSafe(msg);
}

std::string Scenario1(const std::string& name) {
  std::string t = "[[scenarios]]\nname = \"";
  t += name;
  t += "\"\npass_kmh = 100\nhgv_kmh = 80\n";
  return t;
}
std::string Periods(const std::string& name) {
  std::string t = "[control.target]\nnight_period = \"n\"\n[[control.target.periods]]\nname = \"";
  t += name;
  t += "\"\nstart_h = 7\n[[control.target.periods]]\nname = \"n\"\nstart_h = 22\n";
  return t;
}

INSTANTIATE_TEST_SUITE_P(
    Config, UnsafeName,
    ::testing::Values(
        NameCase{"ScenarioPathTraversal", Scenario1("../../victim"),
                 "t.toml:2: scenarios[0].name: expected a name of letters, digits, '_', '-' or '.' "
                 "(not leading '.' or "
                 "'-'), 1 to 64 characters, got \"../../victim\""},
        NameCase{"ScenarioGnuplotBackquote", Scenario1("X`id>PWN`"),
                 "scenarios[0].name: expected a name"},
        NameCase{"ScenarioSlash", Scenario1("a/b"), "scenarios[0].name: expected a name"},
        NameCase{"ScenarioLeadingDot", Scenario1(".hidden"), "scenarios[0].name: expected a name"},
        NameCase{"ScenarioLeadingDash", Scenario1("-rf"), "scenarios[0].name: expected a name"},
        NameCase{"ScenarioSpace", Scenario1("S 1"), "scenarios[0].name: expected a name"},
        NameCase{"ScenarioNonAscii", Scenario1("Szenario\xC3\xA4"),
                 "scenarios[0].name: expected a name"},
        NameCase{"ScenarioNewlineEscape", Scenario1("a\\nb"), "got \"a\\nb\""},
        NameCase{"ScenarioTooLong", Scenario1(std::string(65, 'x')),
                 "scenarios[0].name: expected a name"},
        NameCase{"CalibrationScenario", "[experiment]\ncalibration_scenario = \"../S1\"\n",
                 "experiment.calibration_scenario: expected a name"},
        NameCase{"PeriodSlash", Periods("d/ay"), "control.target.periods[0].name: expected a name"},
        NameCase{"PeriodQuote", Periods("day\\\"x"),
                 "control.target.periods[0].name: expected a name"},
        NameCase{"PeriodReserved24h", Periods("24h"),
                 "control.target.periods[0].name: \"24h\" is reserved (a fixed key of run.json)"},
        NameCase{"PeriodReservedSamples", Periods("samples"),
                 "control.target.periods[0].name: \"samples\" is reserved"},
        NameCase{"ProfileDot", "[[fleet.profiles]]\nname = \"a.b\"\nprobability = 1\n",
                 "fleet.profiles[0].name: expected a name of letters, digits, '_' or '-'"},
        NameCase{"ProfileXml", "[[fleet.profiles]]\nname = \"a\\\"/><x\"\nprobability = 1\n",
                 "fleet.profiles[0].name: expected a name of letters, digits, '_' or '-'"}),
    [](const ::testing::TestParamInfo<NameCase>& info) { return std::string(info.param.name); });

TEST(SafeNames, LongestAndDottedNamesAreAccepted) {
  EXPECT_TRUE(Parse(Scenario1(std::string(64, 'x'))).ok());
  EXPECT_TRUE(Parse(Scenario1("S1.v2_low-60")).ok());
  EXPECT_TRUE(Parse(Scenario1("_1")).ok());
  EXPECT_TRUE(Parse(Periods("day-1.a")).ok());
}

// ---- (c) echoed input: quoted, escaped, bounded; one message = one line ------------------

struct EchoCase {
  const char* name;
  std::string toml;
  std::string message;  // the escaped rendering expected in the message
};

class EchoedInput : public ::testing::TestWithParam<EchoCase> {};

TEST_P(EchoedInput, IsEscapedOnOneBoundedLine) {
  const std::string msg = Errors(GetParam().toml);
  EXPECT_THAT(msg, HasSubstr(GetParam().message));
  ExpectTerminalSafe(msg);
  EXPECT_EQ(LineCount(msg), 1) << msg;
  EXPECT_LT(msg.size(), 400u) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Config, EchoedInput,
    ::testing::Values(
        EchoCase{"KeyWithNewline", "[control]\n\"a\\nt.toml:9: forged\" = 1\n",
                 "t.toml:2: control.\"a\\nt.toml:9: forged\": unknown key"},
        EchoCase{"KeyWithEsc", "\"\\u001b[31mred\" = 1\n",
                 "t.toml:1: \"\\x1B[31mred\": unknown key"},
        EchoCase{"KeyWithNul", "[demand]\n\"a\\u0000b\" = 1\n", "demand.\"a\\x00b\": unknown key"},
        EchoCase{"KeyWithC1Csi", "\"\\u009b2J\" = 1\n", "\"\\xC2\\x9B2J\": unknown key"},
        EchoCase{"HugeKey", Repeat("\"", 10'000'000, 'k', "\" = 1\n"),
                 "…(10000000 bytes)\": unknown key"},
        EchoCase{"DottedKeyOfHugeTable", Repeat("[\"", 100'000, 't', "\"]\nx = 1\n"),
                 "…(100000 bytes)\": unknown key"},
        EchoCase{"ClassMapKey",
                 "[demand.class_map]\nPkw=\"1\"\nLfw=\"1\"\nPmA=\"1\"\nMot=\"4b\"\nBus=\"2\"\nLoA="
                 "\"2\"\nLzg=\"3\"\nSon=\"share\"\n"
                 "\"K\\rfz\"=\"1\"\n",
                 "demand.class_map.\"K\\rfz\": unknown BASt class"},
        EchoCase{"CalibrateToPeriodKey", "[demand.calibrate_to_dba]\n\"night\\u001b[2J\" = 80\n",
                 "demand.calibrate_to_dba.\"night\\x1B[2J\": unknown period"},
        EchoCase{"StringValueWithEsc", "[control]\nwindow_s = \"\\u001b]0;pwn\\u0007\"\n",
                 "control.window_s: expected a number in [1, 86400], got \"\\x1B]0;pwn\\x07\""},
        EchoCase{"HugeStringValue", Repeat("[demand]\nday = \"", 5'000'000, 'd', "\"\n"),
                 "demand.day: expected \"tue-thu\", \"all\", \"saturday\", \"sunday-holiday\" or a "
                 "date"},
        EchoCase{"SurfaceWithNewline", "[acoustics]\nsurface = \"NL01\\nx\"\n", "got \"NL01\\nx\""},
        EchoCase{"VClassWithEsc", "[[fleet.classes]]\ncategory = \"1\"\nvclass = \"\\u001bcar\"\n",
                 "got \"\\x1Bcar\""},
        EchoCase{"NightPeriodWithNewline", "[control.target]\nnight_period = \"n\\nx\"\n",
                 "got \"n\\nx\""},
        EchoCase{"RawControlByteIsASyntaxError", "a = \"x\x1b[31m\"\n", "t.toml:1:"},
        EchoCase{"InvalidUtf8IsASyntaxError", "a = \"\xff\xfe\"\n", "TOML syntax error"},
        EchoCase{"EscInABareKeyPosition", "\x1b[31m = 1\n", "TOML syntax error"}),
    [](const ::testing::TestParamInfo<EchoCase>& info) { return std::string(info.param.name); });

TEST(EchoedInputFile, SourceNameIsEscaped) {
  auto r = ParseScenario("x = 1\n", "evil\n\x1b[31m.toml", "/tmp", Env::Default());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "evil\\n\\x1B[31m.toml:1: x: unknown key");
  auto syntax = ParseScenario("x = = 1\n", "evil\n.toml", "/tmp", Env::Default());
  ASSERT_FALSE(syntax.ok());
  EXPECT_THAT(syntax.status().message(), HasSubstr("evil\\n.toml:1:"));
  ExpectTerminalSafe(syntax.status().message());
}

TEST(EchoedInputFile, AMillionUnknownKeysGiveABoundedMessage) {
  std::string text;
  for (int i = 0; i < 1000; ++i) {
    text += 'k';
    text += std::to_string(i);
    text += " = 1\n";
  }
  const std::string msg = Errors(text);
  EXPECT_EQ(LineCount(msg), 101) << msg.substr(0, 500);
  EXPECT_THAT(msg, HasSubstr("t.toml: 900 more errors not shown"));
}

// ---- (d) demand.bast_file ------------------------------------------------------------------

class BastFile : public ::testing::Test {
 protected:
  std::string Load(const std::string& bast_file) {
    { std::ofstream(dir_ / "c.toml") << "[demand]\nbast_file = \"" << bast_file << "\"\n"; }
    auto r = LoadScenario((dir_ / "c.toml").string(), Env::Default());
    EXPECT_FALSE(r.ok()) << bast_file;
    return r.ok() ? "" : r.status().message();
  }
  static std::string Header() {
    const std::string_view csv = embedded::BastDefaultCsv();
    return std::string(csv.substr(0, csv.find('\n') + 1));
  }
  test::TempDir scratch_{"bastfile"};
  fs::path dir_ = scratch_.path();
};

// A FIFO nobody writes to: opening it for reading would block forever. The loader must
// return (this test would hang, not fail, if it opened the FIFO).
TEST_F(BastFile, FifoIsRefusedWithoutOpeningIt) {
  ASSERT_EQ(::mkfifo((dir_ / "b.csv").c_str(), 0600), 0);
  const std::string msg = Load("b.csv");
  EXPECT_THAT(msg, HasSubstr("c.toml:2: demand.bast_file: cannot read the demand file"));
  EXPECT_THAT(msg, HasSubstr("it is a FIFO (named pipe), not a regular file"));
}

TEST_F(BastFile, DevicesAndFoldersAreRefused) {
  EXPECT_THAT(Load("/dev/zero"),
              HasSubstr("demand.bast_file: cannot read the demand file \"/dev/zero\""));
  EXPECT_THAT(Load("/dev/zero"), HasSubstr("it is a device, not a regular file"));
  EXPECT_THAT(Load("/dev/null"), HasSubstr("it is a device"));
  EXPECT_THAT(Load("."), HasSubstr("it is a folder"));
  EXPECT_THAT(Load("gone.csv"), HasSubstr("no such file"));
}

TEST_F(BastFile, SymlinkToAFifoIsRefused) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  fs::create_symlink(dir_ / "fifo", dir_ / "b.csv");
  EXPECT_THAT(Load("b.csv"), HasSubstr("it is a FIFO"));
}

TEST_F(BastFile, AFileThatIsNotBastDataIsRefusedAtCheckTime) {
  { std::ofstream(dir_ / "b.csv") << "hello world\n"; }
  EXPECT_THAT(Load("b.csv"),
              HasSubstr("c.toml:2: demand.bast_file: not a BASt hourly file: b.csv:1: expected a "
                        "';'-separated BASt header"));
  { std::ofstream(dir_ / "b.csv") << "a;b;c\n1;2;3\n"; }
  EXPECT_THAT(
      Load("b.csv"),
      HasSubstr("not a BASt hourly file: b.csv:1: missing column(s) Datum, Wotag, Fahrtzw"));
  { std::ofstream(dir_ / "b.csv"); }
  EXPECT_THAT(Load("b.csv"), HasSubstr("not a BASt hourly file: b.csv: empty file"));
  std::string header = Header();
  header.replace(header.find("Lzg_R2"), 6, "Lzg_RX");
  { std::ofstream(dir_ / "b.csv") << header; }
  EXPECT_THAT(Load("b.csv"), HasSubstr("missing column(s) Lzg_R2 (expected a BASt hourly file"));
}

TEST_F(BastFile, ABastHeaderIsAccepted) {
  { std::ofstream(dir_ / "b.csv") << "\xEF\xBB\xBF" << Header(); }  // with a UTF-8 BOM
  { std::ofstream(dir_ / "c.toml") << "[demand]\nbast_file = \"b.csv\"\n"; }
  auto r = LoadScenario((dir_ / "c.toml").string(), Env::Default());
  EXPECT_TRUE(r.ok()) << r.status().message();
}

TEST_F(BastFile, PathInTheMessageIsEscaped) {
  const std::string msg = Load("no\\u001b[31m.csv");
  EXPECT_THAT(msg, HasSubstr("no\\x1B[31m.csv"));
  ExpectTerminalSafe(msg);
  EXPECT_EQ(LineCount(msg), 1);
}

}  // namespace
}  // namespace noisevsl::config

namespace noisevsl::config {
namespace {

using test_parse::Errors;
using test_parse::Parse;
using ::testing::HasSubstr;

TEST(PropagationConfig, CnossosSiteIsReadAndHashedDefaultIsNot) {
  auto paper = Parse("");
  ASSERT_TRUE(paper.ok());
  EXPECT_EQ(paper->acoustics.propagation.model, acoustics::ReceiverModel::kPaper);
  // Naming the default model explicitly changes nothing, not even the hash.
  auto named = Parse("[acoustics.propagation]\nmodel = \"paper\"\n");
  ASSERT_TRUE(named.ok());
  EXPECT_EQ(named->hash, paper->hash);
  auto c = Parse(
      "[acoustics.propagation]\nmodel = \"cnossos\"\nroad_g = 0.1\nverge_g = 0.7\n"
      "p_favourable = 0.25\nbarrier_from_road_edge_m = 10\nbarrier_height_m = 4\n"
      "[acoustics.propagation.atmosphere]\ntemperature_c = 10\nhumidity_pct = 80\n"
      "pressure_pa = 100000\n");
  ASSERT_TRUE(c.ok()) << c.status().message();
  const auto& p = c->acoustics.propagation;
  EXPECT_EQ(p.model, acoustics::ReceiverModel::kCnossos);
  EXPECT_EQ(p.road_g, 0.1);
  EXPECT_EQ(p.verge_g, 0.7);
  EXPECT_EQ(p.p_favourable, 0.25);
  ASSERT_TRUE(p.barrier_from_road_edge_m.has_value());
  EXPECT_EQ(*p.barrier_from_road_edge_m, 10);
  EXPECT_EQ(p.barrier_height_m, 4);
  EXPECT_EQ(p.atmosphere.humidity_pct, 80);
  EXPECT_NE(c->hash, paper->hash);
  EXPECT_TRUE(acoustics::ValidatePropagationSite(p).ok());
}

TEST(PropagationConfig, ErrorsNameTheKeyPath) {
  EXPECT_THAT(Errors("[acoustics.propagation]\nmodel = \"iso\"\n"),
              HasSubstr("acoustics.propagation.model: expected \"paper\" or \"cnossos\""));
  EXPECT_THAT(Errors("[acoustics.propagation]\nverge_g = 1.1\n"),
              HasSubstr("acoustics.propagation.verge_g: expected a number in [0, 1], got 1.1"));
  EXPECT_THAT(Errors("[acoustics.propagation]\nbarrier_height_m = 4\n"),
              HasSubstr("acoustics.propagation.barrier_from_road_edge_m: a barrier needs both"));
  EXPECT_THAT(Errors("[acoustics.propagation]\nbarrier_from_road_edge_m = 19.75\n"
                     "barrier_height_m = 4\n"),
              HasSubstr("acoustics.propagation.barrier_from_road_edge_m: must be less than the "
                        "receiver's distance from the road edge"));
  EXPECT_THAT(Errors("[acoustics.propagation.atmosphere]\nhumidity_pct = 5\n"),
              HasSubstr("acoustics.propagation.atmosphere.humidity_pct: expected a number in "
                        "[10, 100]"));
  EXPECT_THAT(Errors("[acoustics.propagation]\nmodel = \"cnossos\"\n"
                     "[evaluation]\nsource_height_m = 0\n"),
              HasSubstr("evaluation.source_height_m: must be at least 0.01 m"));
  EXPECT_THAT(Errors("[acoustics.propagation]\nwall = 1\n"),
              HasSubstr("acoustics.propagation.wall: unknown key"));
}

}  // namespace
}  // namespace noisevsl::config
