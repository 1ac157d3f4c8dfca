// End-to-end tests of `noisevsl emission`: runs NOISEVSL_BINARY with posix_spawn and checks
// stdout JSON, stderr message and exit code. Error columns follow nlohmann-json: the last
// character of the offending token.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "testing/fixtures.h"

extern char** environ;

namespace {

using ::testing::HasSubstr;

struct ProcResult {
  int exit_code = -1;
  std::string out, err;
};

// A file of this program's tests, in one temporary folder removed at exit.
std::string TempPath(const std::string& name) {
  static const noisevsl::test::TempDir dir("emission_cli");
  return dir.File(name);
}

// Runs the binary with `args`, stdin from `stdin_text`; stdout/stderr captured in files.
ProcResult Exec(const std::vector<std::string>& args, const std::string& stdin_text = "") {
  const std::string in = TempPath("in"), out = TempPath("out"), err = TempPath("err");
  std::ofstream(in) << stdin_text;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_s = {NOISEVSL_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ProcResult r;
  if (posix_spawn(&pid, NOISEVSL_BINARY, &fa, nullptr, argv.data(), environ) != 0) {
    ADD_FAILURE() << "posix_spawn failed";
    return r;
  }
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = noisevsl::test::ReadFile(out);
  r.err = noisevsl::test::ReadFile(err);
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

const char* kGoodCase =
    R"({"coefficients": "2015", "surface": "DEF", "temperature_c": 20, "slope_percent": 0,
 "junction": {"type": "crossing", "distance_m": 50},
 "studded_tyres": {"months": 4, "fraction": 0.5},
 "traffic": [{"category": "1", "flow_vph": 1000, "speed_kmh": 70},
             {"category": "4b", "flow_vph": 20, "speed_kmh": 100}]})";

TEST(EmissionCli, GoodCaseFromStdin) {
  const ProcResult r = Exec({"emission", "--input", "-"}, kGoodCase);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("bands_hz"), nlohmann::json({63, 125, 250, 500, 1000, 2000, 4000, 8000}));
  ASSERT_EQ(j.at("lw_line_db").size(), 8u);
  for (const char* c : {"1", "4b"}) {
    const auto& cat = j.at("categories").at(c);
    EXPECT_EQ(cat.at("lw_vehicle_db").size(), 8u);
    EXPECT_EQ(cat.at("lw_line_db").size(), 8u);
    // Line = vehicle + 10 lg(Q/(1000 v)).
    const double q = std::string(c) == "1" ? 1000 : 20, v = std::string(c) == "1" ? 70 : 100;
    EXPECT_THAT(
        cat.at("lw_line_dba").get<double>(),
        noisevsl::test::DbNear(
            cat.at("lw_vehicle_dba").get<double>() + 10 * std::log10(q / (1000 * v)), 1e-9));
  }
  // Total is the energetic sum of the two categories.
  const double e = std::pow(10, j["categories"]["1"]["lw_line_dba"].get<double>() / 10) +
                   std::pow(10, j["categories"]["4b"]["lw_line_dba"].get<double>() / 10);
  EXPECT_THAT(j.at("lw_line_dba").get<double>(), noisevsl::test::DbNear(10 * std::log10(e), 1e-9));
}

TEST(EmissionCli, GoodCaseFromFileIsDeterministic) {
  const std::string path = TempPath("case.json");
  std::ofstream(path) << kGoodCase;
  const ProcResult a = Exec({"emission", "--input", path});
  const ProcResult b = Exec({"emission", "--input", path});
  std::remove(path.c_str());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(EmissionCli, QuickVehicleTable) {
  const ProcResult r = Exec({"emission", "--category", "3", "--speed", "80"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("rolling"));
  EXPECT_THAT(r.out, HasSubstr("propuls"));
  EXPECT_THAT(r.out, HasSubstr("   8000 "));
  EXPECT_THAT(r.out, HasSubstr("LW,A = "));
  const ProcResult r21 = Exec({"emission", "--category", "4a", "--speed", "50", "--coefficients",
                               "2021", "--surface", "NL10"});
  ASSERT_EQ(r21.exit_code, 0) << r21.err;
  EXPECT_THAT(r21.out, HasSubstr("2021 set"));
}

void ExpectUserError(const ProcResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "") << "nothing on stdout";
  EXPECT_THAT(r.err, HasSubstr(message));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(EmissionCli, BadInputsExitTwoWithOneMessage) {
  ExpectUserError(Exec({"emission", "--input", "-"},
                       "{\"traffic\": [\n  {\"category\": \"1\" \"flow_vph\": 1}]}"),
                  "<stdin>:2:29: malformed JSON");
  ExpectUserError(
      Exec(
          {"emission", "--input", "-"},
          R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}, {"category": "2", "flow_vph": 1, "sped_kmh": 3}]})"),
      "traffic[1].sped_kmh: unknown key");
  ExpectUserError(Exec({"emission", "--input", "-"},
                       R"({"traffic": [{"category": "7", "flow_vph": 1, "speed_kmh": 50}]})"),
                  "traffic[0].category");
  ExpectUserError(
      Exec({"emission", "--input", "-"},
           R"({"surface": "ZZ", "traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 50}]})"),
      "surface: \"ZZ\" is unknown; expected one of DEF, NL01");
  ExpectUserError(Exec({"emission", "--input", "-"},
                       R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": -3}]})"),
                  "traffic[0].speed_kmh");
  ExpectUserError(Exec({"emission", "--input", "-"},
                       R"({"traffic": [{"category": "1", "flow_vph": -1, "speed_kmh": 30}]})"),
                  "traffic[0].flow_vph");
  ExpectUserError(
      Exec(
          {"emission", "--input", "-"},
          R"({"traffic": [{"category": "1", "flow_vph": 1, "speed_kmh": 30}, {"category": "1", "flow_vph": 1, "speed_kmh": 30}]})"),
      "duplicate category");
  ExpectUserError(Exec({"emission", "--category", "3", "--speed", "0"}), "--speed");
  ExpectUserError(Exec({"emission", "--category", "9", "--speed", "50"}), "--category");
  ExpectUserError(Exec({"emission", "--category", "1", "--speed", "50", "--surface", "FR_R2"}),
                  "not a surface of the Directive");
  ExpectUserError(Exec({"emission"}), "expected --input FILE");
  ExpectUserError(Exec({"emission", "--input", TempPath("does_not_exist.json")}),
                  "does_not_exist.json");
}

// Issue #11 item 8: keys and values of the JSON are quoted, escaped and bounded; no raw
// control byte reaches stderr and one message stays one line.
TEST(EmissionCli, EchoedInputIsEscapedOnOneLine) {
  auto no_raw_bytes = [](const ProcResult& r) {
    for (unsigned char c : r.err)
      EXPECT_TRUE(c == '\n' || (c >= 0x20 && c != 0x7F)) << static_cast<int>(c);
    EXPECT_LT(r.err.size(), 1000u);
  };
  const char* row = R"([{"category": "1", "flow_vph": 1, "speed_kmh": 50}])";
  ProcResult r = Exec({"emission", "--input", "-"},
                      std::string(R"({"a\nnoisevsl: forged": 1, "traffic": )") + row + "}");
  ExpectUserError(r, "\"a\\nnoisevsl: forged\": unknown key");
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"},
           std::string(R"({"\u001b[2J": 1, "traffic": )") + row + "}");
  ExpectUserError(r, "\"\\x1B[2J\": unknown key");
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"},
           std::string("{\"").append(10'000'000, 'k').append("\": 1}"));
  ExpectUserError(r, "…(10000000 bytes)\": unknown key");
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"},
           std::string(R"({"surface": "\u001b[31mNL01", "traffic": )") + row + "}");
  ExpectUserError(r, "surface: expected \"DEF\" or \"NL01\"..\"NL14\", got \"\\x1B[31mNL01\"");
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"},
           R"({"traffic": [{"category": "1\u0000", "flow_vph": 1, "speed_kmh": 50}]})");
  ExpectUserError(
      r,
      "traffic[0].category: expected one of \"1\", \"2\", \"3\", \"4a\", \"4b\", got \"1\\x00\"");
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"},
           std::string(R"({"traffic": [{"category": "1", "flow_vph": ")")
               .append(5'000'000, 'x')
               .append(R"(", "speed_kmh": 50}]})"));
  ExpectUserError(r, "traffic[0].flow_vph: expected a number in [0, 1000000], got string \"xxxx");
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"}, "{\"traffic\": [\"\xff\xfe\"]}");  // invalid UTF-8
  EXPECT_EQ(r.exit_code, 2);
  no_raw_bytes(r);
  r = Exec({"emission", "--input", "-"},
           "{\"traffic\": \x1b[31m}");  // malformed, ESC in "last read"
  ExpectUserError(r, "malformed JSON");
  no_raw_bytes(r);
}

// Item 4: the emission JSON and the configuration share the model's ranges (cnossos.h)
// and both know junction "none".
TEST(EmissionCli, RangesAreTheModelsAndTheConfigurations) {
  const std::string row = R"("traffic": [{"category": "3", "flow_vph": 100, "speed_kmh": 80}])";
  for (const char* ok :
       {R"("temperature_c": -30, )", R"("temperature_c": 60, )", R"("slope_percent": -100, )",
        R"("slope_percent": 100, )", R"("junction": {"type": "none"}, )",
        R"("junction": {"type": "crossing", "distance_m": 1e6}, )"}) {
    std::string text = "{";
    text += ok;
    text += row;
    text += '}';
    const ProcResult r = Exec({"emission", "--input", "-"}, text);
    EXPECT_EQ(r.exit_code, 0) << ok << r.err;
  }
  ExpectUserError(Exec({"emission", "--input", "-"}, R"({"temperature_c": -30.5, )" + row + "}"),
                  "temperature_c: expected a number in [-30, 60], got -30.5");
  ExpectUserError(Exec({"emission", "--input", "-"}, R"({"slope_percent": 100.5, )" + row + "}"),
                  "slope_percent: expected a number in [-100, 100], got 100.5");
  ExpectUserError(
      Exec({"emission", "--input", "-"}, R"({"junction": {"type": "crossing"}, )" + row + "}"),
      "junction.distance_m: missing");
}

}  // namespace
