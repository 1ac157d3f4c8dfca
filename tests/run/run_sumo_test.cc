// RunOne with SUMO on short, dense horizons. One libsumo simulation per process: every
// run happens in a forked child (fork before start), the parent compares the files.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "noisevsl/config/scenario.h"
#include "noisevsl/run/run.h"
#include "noisevsl/sim/sumo_backend.h"
#include "testing/fixtures.h"

namespace noisevsl::run {
namespace {

namespace fs = std::filesystem;

// 07:45–09:00 (morning peak), 15 min discarded, demand ×1.5; SX: cars 100, HGVs 60.
constexpr const char* kToml = R"(
[control.target]
calibrate = "config"
[evaluation]
start_h = 7.5
duration_h = 1.5
discard_h = 0.25
[demand]
scale = 1.5
[[scenarios]]
name = "S1"
kind = "static"
pass_kmh = 100.0
hgv_kmh = 80.0
[[scenarios]]
name = "S3"
kind = "static"
pass_kmh = 60.0
hgv_kmh = 60.0
[[scenarios]]
name = "SX"
kind = "static"
pass_kmh = 100.0
hgv_kmh = 60.0
)";

// The folder of all runs of this process, removed at exit (kept on failure with
// NOISEVSL_KEEP_TEST_DIRS=1).
std::string Root() {
  static const test::TempDir root("run_sumo_test");
  return root.path();
}

// Runs (scenario, seed) in a child process into Root()/tag; returns the child's exit code.
int RunInChild(const std::string& scenario, std::uint32_t seed, const std::string& tag) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    auto sc = config::ParseScenario(kToml, "test.toml", NOISEVSL_SOURCE_DIR, Env::Default());
    if (!sc.ok()) {
      std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
      ::_exit(90);
    }
    RunRequest req;
    req.scenario = &sc.value();
    req.scenario_name = scenario;
    req.seed = seed;
    req.out_dir = Root() + "/" + tag;
    req.backend = &sim::SumoBackend();
    req.env = Env::Default();
    const Status st = RunOne(req);
    if (!st.ok()) std::fprintf(stderr, "%s\n", st.ToString().c_str());
    std::fflush(nullptr);
    ::_exit(st.ok() ? 0 : st.ExitCode());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

nlohmann::json RunJson(const std::string& tag) {
  return nlohmann::json::parse(test::ReadFile(Root() + "/" + tag + "/run.json"));
}

class RunSumoTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
    (void)Root();  // fixed in the parent, before any fork
    for (const auto& [sc, seed, tag] :
         std::vector<std::tuple<std::string, std::uint32_t, std::string>>{{"S1", 1, "S1_a"},
                                                                          {"S1", 1, "S1_b"},
                                                                          {"S1", 2, "S1_seed2"},
                                                                          {"S3", 1, "S3"},
                                                                          {"SX", 1, "SX"}}) {
      codes_[tag] = RunInChild(sc, seed, tag);
    }
  }
  static inline std::map<std::string, int> codes_;
};

TEST_F(RunSumoTest, AllRunsSucceed) {
  for (const auto& [tag, code] : codes_) {
    EXPECT_EQ(code, 0) << tag;
    EXPECT_TRUE(RunJson(tag).at("ok").get<bool>()) << tag;
  }
}

// Speeds on E2 follow the active limits, cars and HGVs separately (lane limit for cars,
// speed factor for HGVs): cars run below their limit (dense traffic: 0.7–1.0 × limit),
// HGVs at most at theirs.
TEST_F(RunSumoTest, E2SpeedsFollowTheLimitsPerClass) {
  struct Case {
    std::string tag;
    double car_limit, hgv_limit;
  };
  for (const Case& c : {Case{"S1_a", 100, 80}, Case{"S3", 60, 60}, Case{"SX", 100, 60}}) {
    const auto j = RunJson(c.tag);
    const double car = j["speed_kmh"]["car"]["24h"].get<double>();
    const double hgv = j["speed_kmh"]["hgv"]["24h"].get<double>();
    EXPECT_GT(car, 0.7 * c.car_limit) << c.tag;
    EXPECT_LT(car, 1.0 * c.car_limit) << c.tag;
    EXPECT_LE(hgv, c.hgv_limit * 1.01) << c.tag;
    EXPECT_GT(hgv, 0.8 * c.hgv_limit) << c.tag;
  }
  // The HGV limit alone (SX 100/60): HGVs slow down to their limit, cars stay well above
  // it (the HGV limit is no lane cap; cars are still slowed by the slower HGVs ahead).
  const auto s1 = RunJson("S1_a"), sx = RunJson("SX");
  EXPECT_GT(sx["speed_kmh"]["car"]["24h"].get<double>(), 60.0 + 5.0);
  EXPECT_LT(sx["speed_kmh"]["hgv"]["24h"].get<double>(),
            s1["speed_kmh"]["hgv"]["24h"].get<double>() - 10.0);
}

TEST_F(RunSumoTest, StaticLowIsQuieterAtTheReceiver) {
  const double s1 = RunJson("S1_a")["leq_dba"]["24h"].get<double>();
  const double s3 = RunJson("S3")["leq_dba"]["24h"].get<double>();
  EXPECT_LT(s3, s1 - 1.0);
  EXPECT_GT(s3, s1 - 10.0);
}

TEST_F(RunSumoTest, SameSeedGivesIdenticalFilesOtherSeedDiffers) {
  for (const char* f :
       {"receiver_10s.csv", "control_60s.csv", "stability_e1.csv", "sumo/demand.rou.xml"}) {
    const std::string a = test::ReadFile(Root() + "/S1_a/" + f),
                      b = test::ReadFile(Root() + "/S1_b/" + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  auto ja = RunJson("S1_a"), jb = RunJson("S1_b");
  // wall_time_s differs, and so the digest that seals run.json; the files' digests do not.
  for (const char* k : {"wall_time_s", "digest"}) {
    ja.erase(k);
    jb.erase(k);
  }
  EXPECT_EQ(ja.dump(), jb.dump());
  EXPECT_NE(test::ReadFile(Root() + "/S1_a/receiver_10s.csv"),
            test::ReadFile(Root() + "/S1_seed2/receiver_10s.csv"));
  EXPECT_NE(test::ReadFile(Root() + "/S1_a/stability_e1.csv"),
            test::ReadFile(Root() + "/S1_seed2/stability_e1.csv"));
}

TEST_F(RunSumoTest, RunFilesHaveTheContractedShape) {
  const std::string rec = test::ReadFile(Root() + "/S1_a/receiver_10s.csv");
  // 1.25 h evaluated at 10 s: 450 rows + header.
  EXPECT_EQ(std::count(rec.begin(), rec.end(), '\n'), 451);
  const std::string ctl = test::ReadFile(Root() + "/S1_a/control_60s.csv");
  EXPECT_EQ(std::count(ctl.begin(), ctl.end(), '\n'), 76);
  const auto j = RunJson("S1_a");
  EXPECT_GT(j["stability"]["car"]["vehicles"].get<int>(), 100);
  EXPECT_GT(j["stability"]["hgv"]["vehicles"].get<int>(), 10);
  EXPECT_EQ(j["anomalies"]["unmapped_classes"].get<int>(), 0);
}

// limits.csv lists the actuations; sumo/replay.sumocfg re-drives the lane limits in bare
// `sumo` (variable speed signs), which must give the traffic noisevsl had: E2's mean speed
// after the warm-up (edgeData, every step) matches run.json's (10 s snapshots) within 1 %,
// while the uncontrolled corridor.sumocfg runs clearly faster. The 60/60 scenario has no
// HGV limit below the lane limit, so the replay is complete (docs/simulation.md).
TEST_F(RunSumoTest, ReplayInBareSumoReproducesTheRun) {
  EXPECT_EQ(test::ReadFile(Root() + "/S1_a/limits.csv"),
            "time_s,clock_s,stage,pass_kmh,hgv_kmh\n0.0,27000.0,0,100.0,80.0\n");
  EXPECT_EQ(test::ReadFile(Root() + "/S3/limits.csv"),
            "time_s,clock_s,stage,pass_kmh,hgv_kmh\n0.0,27000.0,4,60.0,60.0\n");
  const std::string dir = Root() + "/S3/sumo";
  auto e2_speed = [&](const std::string& cfg, const std::string& additional) {
    const std::string out = fmt::format("{}/{}.edgedata.xml", dir, cfg);
    const std::string add = fmt::format("{}/{}.edgedata.add.xml", dir, cfg);
    std::ofstream(add) << fmt::format(
        "<additional><edgeData id=\"e2\" file=\"{}\" begin=\"900\" "
        "excludeEmpty=\"true\"/></additional>\n",
        out);
    const std::string cmd = fmt::format(
        "cd '{}' && sumo -c {} --seed 1 --no-step-log true --no-warnings true --xml-validation "
        "never "
        "--additional-files {},{} > {}.log 2>&1",
        dir, cfg, additional, add, cfg);
    EXPECT_EQ(std::system(cmd.c_str()), 0) << test::ReadFile(dir + "/" + cfg + ".log");
    const std::string xml = test::ReadFile(out);
    const std::size_t e2 = xml.find("<edge id=\"E2\"");
    const std::size_t at = xml.find(" speed=\"", e2);
    EXPECT_NE(e2, std::string::npos) << xml;
    return e2 == std::string::npos || at == std::string::npos ? 0.0
                                                              : std::stod(xml.substr(at + 8)) * 3.6;
  };
  const double noisevsl_kmh = RunJson("S3")["speed_kmh"]["all"]["24h"].get<double>();
  const double replay_kmh = e2_speed("replay.sumocfg", "vtypes.add.xml,replay_vss.add.xml");
  const double bare_kmh = e2_speed("corridor.sumocfg", "vtypes.add.xml");
  EXPECT_NEAR(replay_kmh, noisevsl_kmh, 0.01 * noisevsl_kmh);
  EXPECT_GT(bare_kmh, noisevsl_kmh + 10.0);
}

TEST(RunSumoErrors, UnknownScenarioIsAnInputError) {
  auto sc = config::ParseScenario("", "empty.toml", NOISEVSL_SOURCE_DIR, Env::Default());
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  RunRequest req;
  req.scenario = &sc.value();
  req.scenario_name = "S9";
  req.out_dir = "/tmp/unused";
  req.backend = &sim::SumoBackend();
  req.env = Env::Default();
  const Status st = RunOne(req);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("S1"), std::string::npos);
}

}  // namespace
}  // namespace noisevsl::run

namespace noisevsl::run {
namespace {

// A ',' in --out: netconvert's --node-files/--edge-files and SUMO's file options are
// comma-separated lists, so both get relative names from their own folder (issue #11).
TEST(RunSumo, CommaInTheOutputFolderRuns) {
  const fs::path out = fs::path(Root()) / "with,comma" / "out";
  const std::string cmd = fmt::format(
      "SUMO_HOME=/usr/share/sumo '{}' run --config '{}/configs/short.toml' --scenario S1 --seed 1 "
      "--out '{}' --quiet "
      ">/dev/null 2>'{}/comma.err'",
      NOISEVSL_BINARY, NOISEVSL_SOURCE_DIR, out.string(), Root());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::ReadFile(Root() + "/comma.err");
  const auto j = nlohmann::json::parse(test::ReadFile((out / "runs/S1_seed1/run.json").string()));
  EXPECT_TRUE(j.at("ok").get<bool>());
  EXPECT_GT(fs::file_size(out / "runs/S1_seed1/receiver_10s.csv"), 1000u);
}

}  // namespace
}  // namespace noisevsl::run
