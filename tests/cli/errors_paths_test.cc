// Issue #11, the classes of names to paths and to gnuplot, result integrity, the
// configuration guard and failed scenarios — each the way a user or an attacker meets it:
// through the binary (docs/errors.md §9).
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/errors_exec.h"
#include "noisevsl/config/scenario.h"
#include "report/synthetic.h"

namespace noisevsl::errors_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string ScenarioToml(const std::string& name) {
  return "[control.target]\ncalibrate = \"config\"\n[[scenarios]]\nname = \"" + name +
         "\"\nkind = \"static\"\npass_kmh = 100.0\nhgv_kmh = 80.0\n";
}

// A scenario name that walks out of --out (was: `experiment` deleted ./victim_seed1 and
// wrote there). Refused when the configuration is loaded; nothing outside is touched.
TEST(NamesToPaths, HostileScenarioNamesNeverTouchAVictim) {
  if (!HasSubcommand("experiment")) GTEST_SKIP() << "built without SUMO";
  const test::TempDir dir_tmp("errors_traversal");
  const fs::path dir = dir_tmp.path();
  for (const std::string name : {"../../victim", "../victim", "/tmp/victim", "a/../../victim", "..",
                                 ".victim", "victim\\u000a", "X`id>PWN`", "a,b"}) {
    test::WriteFile(dir / "victim_seed1" / "keep.txt", "keep");
    test::WriteFile(dir / "bad.toml", ScenarioToml(name));
    const fs::path out = dir / "a" / "b";
    const Proc r = Exec({"experiment", "--config", (dir / "bad.toml").string(), "--out",
                         out.string(), "--seeds", "1", "--no-report"});
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("scenarios[0].name")) << name;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_EQ(test::ReadFile(dir / "victim_seed1" / "keep.txt"), "keep") << name;
    EXPECT_FALSE(fs::exists(out)) << name;
    const Proc check = Exec({"config", "check", (dir / "bad.toml").string()});
    EXPECT_EQ(check.exit_code, 2) << name;
  }
  // `run --scenario` with a path is not a scenario of the configuration: nothing created.
  const Proc run =
      Exec({"run", "--scenario", "../../victim", "--seed", "1", "--out", (dir / "o").string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

// A link planted in a shared output folder (runs -> elsewhere, or the run folder itself)
// never redirects a write or a deletion.
TEST(NamesToPaths, PlantedLinksInTheOutputFolderAreNotFollowed) {
  if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
  const test::TempDir dir_tmp("errors_links");
  const fs::path dir = dir_tmp.path();
  const fs::path victim = dir / "victim";
  test::WriteFile(victim / "S1_seed1" / "keep.txt", "keep");
  test::WriteFile(victim / "keep.txt", "keep");
  ExecOptions o;
  o.env = {"PATH=/nonexistent-noisevsl-path"};  // never gets as far as netconvert
  // 1. DIR/runs is a link to the victim.
  fs::create_directories(dir / "out1");
  fs::create_symlink(victim, dir / "out1" / "runs");
  Proc r = Exec(
      {"run", "--scenario", "S1", "--seed", "1", "--out", (dir / "out1").string(), "--quiet"}, o);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("symbolic link"));
  r = Exec({"experiment", "--out", (dir / "out1").string(), "--seeds", "1", "--scenarios", "S1",
            "--no-report"},
           o);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("symbolic link"));
  // 2. The run folder is a link to the victim: experiment deletes the link, not the victim.
  fs::create_directories(dir / "out2" / "runs");
  fs::create_symlink(victim / "S1_seed1", dir / "out2" / "runs" / "S1_seed1");
  r = Exec({"experiment", "--out", (dir / "out2").string(), "--seeds", "1", "--scenarios", "S1",
            "--no-report"},
           o);
  EXPECT_EQ(test::ReadFile(victim / "S1_seed1" / "keep.txt"), "keep");
  EXPECT_EQ(test::ReadFile(victim / "keep.txt"), "keep");
  // (It stops at the missing netconvert before the plan; the link is left or removed, never
  // followed.)
  EXPECT_TRUE(!fs::is_symlink(dir / "out2" / "runs" / "S1_seed1") ||
              fs::read_symlink(dir / "out2" / "runs" / "S1_seed1") == victim / "S1_seed1");
}

// Text from result files reaches gnuplot only as inert literals: a period name holding a
// backquoted command (control_60s.csv, re-sealed so the folder verifies) is drawn as text
// and runs nothing; a scenario name in summary.json outside the safe pattern is refused.
TEST(NamesToGnuplot, HostileTextInResultFilesRunsNothing) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot not installed";
  const test::TempDir dir_tmp("errors_gnuplot");
  const fs::path dir = dir_tmp.path();
  const fs::path folder = dir / "exp";
  report::testing::WriteSyntheticExperiment(folder);
  const fs::path marker = dir / "PWNED";
  const fs::path run = folder / "runs" / "S1_seed1";
  std::string control = test::ReadFile(run / "control_60s.csv");
  const std::string hostile = "`touch " + marker.string() + "`";
  for (std::size_t at = 0; (at = control.find(",day,", at)) != std::string::npos;
       at += hostile.size()) {
    control.replace(at + 1, 3, hostile);
  }
  test::WriteFile(run / "control_60s.csv", control);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(test::ReadFile(run / "run.json"));
  std::vector<std::pair<std::string, std::string>> files = {
      {"control_60s.csv", control}, {"receiver_10s.csv", test::ReadFile(run / "receiver_10s.csv")}};
  j.erase("files");
  j.erase("digest");
  test::WriteFile(run / "run.json", *results::SealRunJson(j.dump(2), files));
  Proc r = Exec({"report", folder.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(marker)) << "gnuplot ran a command from a result file";
  EXPECT_TRUE(fs::exists(folder / "figures" / "fig3_indicator.svg"));
  EXPECT_THAT(test::ReadFile(folder / "figures" / "data" / "fig3_indicator.gp"),
              Not(HasSubstr("`")));

  std::string summary = test::ReadFile(folder / "summary.json");
  summary.replace(summary.find("\"S3\""), 4, "\"S3`touch " + marker.string() + "`\"");
  test::WriteFile(folder / "summary.json", summary);
  r = Exec({"report", folder.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("scenarios: expected a name of letters"));
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_FALSE(fs::exists(folder / "report.md"));  // the earlier report went first
}

// A run folder changed after the run is refused by the report (was: tables written, then
// a failure half-way, no report.md), naming the file; no report.md is left.
TEST(ResultIntegrity, ReportRefusesAChangedRunFolderAndLeavesNoReport) {
  const test::TempDir dir_tmp("errors_integrity");
  const fs::path dir = dir_tmp.path();
  const fs::path folder = dir / "exp";
  for (const std::string damage : {"truncate", "delete", "edit"}) {
    report::testing::WriteSyntheticExperiment(folder);
    ASSERT_EQ(Exec({"report", "--no-figures", folder.string()}).exit_code, 0);
    ASSERT_TRUE(fs::exists(folder / "report.md"));
    const fs::path run = folder / "runs" / "S2_seed2";
    if (damage == "truncate") fs::resize_file(run / "receiver_10s.csv", 100);
    if (damage == "delete") fs::remove(run / "control_60s.csv");
    if (damage == "edit") {
      std::string j = test::ReadFile(run / "run.json");
      j.replace(j.find("\"ok\": true"), 10, "\"ok\":true ");
      j.replace(j.find("\"wall_time_s\": 10"), 17, "\"wall_time_s\": 90");
      test::WriteFile(run / "run.json", j);
    }
    const Proc r = Exec({"report", "--no-figures", folder.string()});
    EXPECT_EQ(r.exit_code, 2) << damage << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("runs/S2_seed2")) << damage;
    EXPECT_FALSE(fs::exists(folder / "report.md")) << damage;
    EXPECT_FALSE(fs::exists(folder / "report.html")) << damage;
  }
}

// A scenario whose runs all failed appears in the report as failed (was: summary.json held
// null where an object is documented and the report exited 2 without showing it).
TEST(FailedScenario, AppearsInTheReportAsFailed) {
  const test::TempDir dir_tmp("errors_failed");
  const fs::path dir = dir_tmp.path();
  const fs::path folder = dir / "exp";
  report::testing::WriteSyntheticExperiment(folder);
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(test::ReadFile(folder / "summary.json"));
  auto& s3 = s["scenarios"]["S3"];
  for (auto& run : s3["runs"]) {
    run["ok"] = false;
    run["error"] = "external tool failed: teleport storm (150 > 100)";
  }
  for (const char* k : {"leq_dba", "speed_kmh", "stability"})
    s3[k] = nlohmann::ordered_json::object();
  s3.erase("stages");
  test::WriteFile(folder / "summary.json", s.dump(2));
  const Proc r = Exec({"report", "--no-figures", folder.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string md = test::ReadFile(folder / "report.md");
  EXPECT_THAT(
      md,
      HasSubstr("**FAILED scenarios:** S3 (all 3 runs failed; first error: external tool failed: "
                "teleport storm (150 > 100))"));
  // The older form (null statistics) is read the same way.
  for (const char* k : {"leq_dba", "speed_kmh", "stability"}) s3[k] = nullptr;
  test::WriteFile(folder / "summary.json", s.dump(2));
  EXPECT_EQ(Exec({"report", "--no-figures", folder.string()}).exit_code, 0);
}

// The configuration guard with no config_hash.txt (the state after `run` on a cluster, or
// after it was deleted): the runs' own hashes decide (was: another configuration's runs
// deleted without --force). `run` writes the hash too and refuses another configuration.
TEST(ConfigurationGuard, HoldsWithoutConfigHashTxtAndForRun) {
  if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
  const test::TempDir dir_tmp("errors_guard");
  const fs::path dir = dir_tmp.path();
  const fs::path out = dir / "out";
  test::WriteFile(out / "runs" / "S1_seed1" / "run.json",
                  "{\"ok\":true,\"scenario\":\"S1\",\"seed\":1,\"config_hash\":"
                  "\"0123456789abcdef\"}");  // compact:
                                             // parsed,
                                             // not
                                             // searched
  test::WriteFile(out / "runs" / "S1_seed1" / "receiver_10s.csv", "precious\n");
  ExecOptions o;
  o.env = {"PATH=/nonexistent-noisevsl-path"};
  Proc r = Exec(
      {"experiment", "--out", out.string(), "--seeds", "1", "--scenarios", "S1", "--no-report"}, o);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(
      r.err,
      HasSubstr("runs/S1_seed1/run.json: this folder holds the results of another configuration"));
  EXPECT_EQ(test::ReadFile(out / "runs" / "S1_seed1" / "receiver_10s.csv"), "precious\n");
  r = Exec({"run", "--scenario", "S1", "--seed", "1", "--out", out.string(), "--quiet"}, o);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::ReadFile(out / "runs" / "S1_seed1" / "receiver_10s.csv"), "precious\n");

  // `run` claims a new folder (config_hash.txt) and refuses another configuration on it.
  const fs::path out2 = dir / "out2";
  r = Exec({"run", "--scenario", "S1", "--seed", "1", "--out", out2.string(), "--quiet"}, o);
  EXPECT_EQ(r.exit_code, 4) << r.err;  // no netconvert: the run itself fails
  EXPECT_TRUE(fs::exists(out2 / "config_hash.txt"));
  test::WriteFile(dir / "other.toml", "[demand]\nscale = 1.1\n");
  r = Exec({"run", "--config", (dir / "other.toml").string(), "--scenario", "S1", "--seed", "1",
            "--out", out2.string(), "--quiet"},
           o);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err,
              HasSubstr("config_hash.txt: this folder holds the results of another configuration"));
  r = Exec({"run", "--config", (dir / "other.toml").string(), "--scenario", "S1", "--seed", "1",
            "--out", out2.string(), "--quiet", "--force"},
           o);
  EXPECT_EQ(r.exit_code, 4) << r.err;  // past the guard
}

// Bounded inputs: a configuration or an emission case of megabytes is refused with one
// message (was: read whole, whatever its size).
TEST(InputSize, HugeConfigurationAndEmissionCaseAreRefused) {
  const test::TempDir dir_tmp("errors_size");
  const fs::path dir = dir_tmp.path();
  test::WriteFile(dir / "huge.toml", "# " + std::string(17 << 20, 'x') + "\n");
  Proc r = Exec({"config", "check", (dir / "huge.toml").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("longer than 16777216 bytes: not a noisevsl configuration"));
  EXPECT_EQ(Lines(r.err), 1);
  test::WriteFile(dir / "huge.json", "{\"traffic\": [" + std::string(17 << 20, ' ') + "]}");
  r = Exec({"emission", "--input", (dir / "huge.json").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("longer than 16777216 bytes: not an emission case"));
  ExecOptions o;
  o.stdin_path = (dir / "huge.json").string();
  r = Exec({"emission", "--input", "-"}, o);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("<stdin>: longer than 16777216 bytes"));
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace noisevsl::errors_test
