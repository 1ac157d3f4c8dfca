// End-to-end tests of `noisevsl propagation`: TC01–TC03 through the program (stdin and file),
// the output's keys exactly as documented, and bad input: one clear message, exit 2,
// nothing on stdout.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli/errors_exec.h"
#include "testing/fixtures.h"

namespace noisevsl::errors_test {
namespace {

using nlohmann::json;

const json& Golden() {
  static const json kGolden = json::parse(
      test::ReadFile(std::string(NOISEVSL_TEST_DATA_DIR) + "/golden/iso17534_4_tc01_tc03.json"));
  return kGolden;
}

ExecOptions Stdin(std::string text) {
  ExecOptions o;
  o.stdin_text = std::move(text);
  return o;
}

json Tc02() { return Golden().at("cases").at(1).at("input"); }

TEST(PropagationCli, GoldenCasesFromStdinWithinTolerance) {
  for (const json& c : Golden().at("cases")) {
    SCOPED_TRACE(c.at("id").get<std::string>());
    const Proc r = Exec({"propagation", "--input", "-"}, Stdin(c.at("input").dump()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const json out = json::parse(r.out);
    std::vector<std::string> keys;
    for (const auto& [k, v] : out.items()) keys.push_back(k);
    EXPECT_THAT(keys, ::testing::ElementsAre("a_atm_db", "a_div_db", "bands_hz", "favourable",
                                             "homogeneous", "l_db", "la_dba"));
    const json& e = c.at("expected");
    for (const char* k : {"a_div_db", "a_atm_db", "l_db", "la_dba"}) {
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(out[k][i].get<double>(), e[k][i].get<double>(), 0.02);
    }
    for (const char* cond : {"homogeneous", "favourable"}) {
      for (const char* k : {"a_boundary_db", "l_db"}) {
        for (int i = 0; i < 8; ++i) {
          EXPECT_NEAR(out[cond][k][i].get<double>(), e[cond][k][i].get<double>(), 0.02)
              << cond << "." << k << "[" << i << "]";
        }
      }
    }
  }
}

TEST(PropagationCli, FileInputAndScreens) {
  const test::TempDir dir("propagation_cli");
  json c = Tc02();
  c["screens"] = json::array({{{"distance_m", 20.0}, {"top_z_m", 6.0}}});
  const std::string path = dir.File("case.json");
  test::WriteFile(path, c.dump());
  const Proc r = Exec({"propagation", "--input", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  // A 6 m screen blocks the ray: more attenuation than over open ground in every band.
  for (int i = 0; i < 8; ++i) {
    EXPECT_GT(out["homogeneous"]["a_boundary_db"][i].get<double>(),
              Golden()["cases"][1]["expected"]["homogeneous"]["a_boundary_db"][i].get<double>());
  }
}

struct BadCase {
  const char* name;
  std::function<void(json&)> edit;
  const char* message;
};

class PropagationBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(PropagationBadInput, OneMessageExitTwo) {
  json c = Tc02();
  GetParam().edit(c);
  const Proc r = Exec({"propagation", "--input", "-"}, Stdin(c.dump()));
  ExpectOneMessage(r, 2, std::string("noisevsl propagation: <stdin>: ") + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PropagationBadInput,
    ::testing::Values(
        BadCase{"UnknownKey", [](json& c) { c["colour"] = 1; },
                "colour: unknown key; expected one of source, receiver"},
        BadCase{"MissingLw", [](json& c) { c.erase("lw_db"); }, "lw_db: missing"},
        BadCase{"SevenBands", [](json& c) { c["lw_db"].erase(0); },
                "lw_db: expected an array of 8 numbers"},
        BadCase{"TerrainShort", [](json& c) { c["terrain"] = json::parse("[[0,0],[100,0]]"); },
                "terrain: must cover the path [0, 194.165] m"},
        BadCase{"TerrainNotIncreasing",
                [](json& c) { c["terrain"] = json::parse("[[0,0],[100,0],[90,0],[200,0]]"); },
                "terrain[2]: distances must increase strictly"},
        BadCase{"TerrainRowWidth", [](json& c) { c["terrain"][1] = json::parse("[1,2,3]"); },
                "terrain[1]: expected an array of 2 numbers, got 3 values"},
        BadCase{"GroundGap",
                [](json& c) { c["ground"] = json::parse("[[0,100,0.5],[101,194.165,1]]"); },
                "ground[1]: must start where ground[0] ends (100 m)"},
        BadCase{"GroundFactor", [](json& c) { c["ground"][0][2] = 1.5; },
                "ground[0][2]: expected a number in [0, 1], got 1.5"},
        BadCase{
            "ScreenOutside",
            [](json& c) { c["screens"] = json::parse(R"([{"distance_m": 300, "top_z_m": 4}])"); },
            "screens[0].distance_m: must lie strictly between"},
        BadCase{"ScreenKey",
                [](json& c) { c["screens"] = json::parse(R"([{"distance_m": 30, "top": 4}])"); },
                "screens[0].top: unknown key"},
        BadCase{"ReceiverUnderground", [](json& c) { c["receiver"]["z_m"] = -1; },
                "receiver.z_m: must be at least 0.01 m above the terrain"},
        BadCase{"SourceAfterReceiver", [](json& c) { c["source"]["distance_m"] = 194.165; },
                "receiver.distance_m: must exceed source.distance_m"},
        BadCase{"Humidity", [](json& c) { c["atmosphere"]["humidity_pct"] = 5; },
                "atmosphere.humidity_pct: expected a number in [10, 100], got 5"},
        BadCase{"Probability", [](json& c) { c["p_favourable"] = "half"; },
                "p_favourable: expected a number in [0, 1], got string \"half\""},
        BadCase{"EscapedKey", [](json& c) { c["\x1b[31m"] = 1; }, "\"\\x1B[31m\": unknown key"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PropagationCli, MalformedJsonNamesLineAndColumn) {
  const Proc r = Exec({"propagation", "--input", "-"}, Stdin("{\n  \"source\": ,\n}"));
  ExpectOneMessage(r, 2, "noisevsl propagation: <stdin>:2:");
}

TEST(PropagationCli, MissingFileIsNotFound) {
  const Proc r = Exec({"propagation", "--input", "/nonexistent/case.json"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

}  // namespace
}  // namespace noisevsl::errors_test
