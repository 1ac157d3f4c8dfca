// Output failures and external tools (docs/errors.md §6, §7): an output folder that cannot
// be created (/proc refuses everyone, root included; a file where a folder is expected),
// stdout on a full disk (/dev/full), and SUMO's netconvert missing from PATH. I/O errors
// exit 3, a missing or failing external tool 4; no result file is left looking complete.
#include <string>
#include <vector>

#include "cli/errors_exec.h"

namespace noisevsl::errors_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* kCase = R"({"traffic": [{"category": "1", "flow_vph": 1000, "speed_kmh": 70}]})";

// Everything a command prints on stdout, written to a full disk: one message, exit 3,
// never a silent success.
TEST(OutputErrors, FullDiskOnStdoutExitsThree) {
  struct Cmd {
    std::vector<std::string> args;
    std::string stdin_text;
  };
  const std::vector<Cmd> cmds = {
      {{"emission", "--input", "-"}, kCase},
      {{"emission", "--category", "1", "--speed", "80"}, ""},
      {{"config", "show"}, ""},  // large: fails inside the print
      {{"config", "check", std::string(NOISEVSL_SOURCE_DIR) + "/configs/short.toml"},
       ""},  // small: fails at the flush
      {{"config", "canonical"}, ""},
  };
  for (const Cmd& c : cmds) {
    ExecOptions o;
    o.stdin_text = c.stdin_text;
    o.stdout_path = "/dev/full";
    const Proc r = Exec(c.args, o);
    EXPECT_EQ(r.exit_code, 3) << c.args[0] << " " << c.args[1] << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot write to stdout: No space left on device")) << c.args[0];
    EXPECT_EQ(Lines(r.err), 1) << r.err;
  }
}

// An error message goes to stderr even when stdout is a full disk: the user error wins.
TEST(OutputErrors, UserErrorWithFullStdoutKeepsExitTwo) {
  ExecOptions o;
  o.stdin_text = "{not json";
  o.stdout_path = "/dev/full";
  const Proc r = Exec({"emission", "--input", "-"}, o);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("<stdin>:1:"));
}

class RunOutputErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
    dir_ = FreshDir("out");
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(RunOutputErrors, RunIntoProcExitsThree) {
  const Proc r = Exec({"run", "--scenario", "S1", "--seed", "1", "--out", "/proc/nope", "--quiet"});
  ExpectOneMessage(r, 3, "noisevsl run: /proc/nope: cannot create directory");
}

TEST_F(RunOutputErrors, RunIntoAFileExitsThree) {
  WriteText(dir_ / "plain", "not a folder\n");
  const Proc r = Exec(
      {"run", "--scenario", "S1", "--seed", "1", "--out", (dir_ / "plain").string(), "--quiet"});
  ExpectOneMessage(r, 3, "plain: cannot create directory: Not a directory");
  EXPECT_EQ(Slurp(dir_ / "plain"), "not a folder\n");
}

TEST_F(RunOutputErrors, ExperimentIntoProcOrAFileExitsThree) {
  ExpectOneMessage(Exec({"experiment", "--out", "/proc/nope", "--seeds", "1", "--scenarios", "S1",
                         "--no-report"}),
                   3, "noisevsl experiment: /proc/nope: cannot create directory");
  WriteText(dir_ / "plain", "x");
  ExpectOneMessage(Exec({"experiment", "--out", (dir_ / "plain").string(), "--seeds", "1",
                         "--scenarios", "S1", "--no-report"}),
                   3, "plain: cannot create directory: Not a directory");
}

TEST_F(RunOutputErrors, ReportOfAMissingFolderIsAClearError) {
  const Proc r = Exec({"report", "/proc/nope"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/proc/nope"));
  EXPECT_EQ(r.out, "");
}

// SUMO's netconvert is a child process found on PATH: without it the run ends with exit 4,
// a message saying what is missing, and a run folder that does not look complete.
TEST_F(RunOutputErrors, NetconvertNotOnPathExitsFour) {
  ExecOptions o;
  o.env = {"PATH=/nonexistent-noisevsl-path"};
  const Proc r =
      Exec({"run", "--scenario", "S1", "--seed", "1", "--out", dir_.string(), "--quiet"}, o);
  ExpectOneMessage(r, 4, "noisevsl run S1 seed 1: external tool failed: cannot run netconvert");
  EXPECT_THAT(r.err, HasSubstr("(is SUMO installed and on PATH?)"));
  const fs::path run = dir_ / "runs" / "S1_seed1";
  EXPECT_THAT(Slurp(run / "run.json"), HasSubstr("\"ok\": false"));
  EXPECT_THAT(Slurp(run / "run.json"), HasSubstr("\"exit_code\": 4"));
  for (const char* f : {"receiver_10s.csv", "control_60s.csv", "stability_e1.csv"})
    EXPECT_FALSE(fs::exists(run / f)) << f;
}

// A netconvert of another SUMO release than the linked libsumo: refused before any
// simulation, exit 4, with both versions named. The release is read from the header
// comment of the network it writes (as netconvert writes it), or from --version.
TEST_F(RunOutputErrors, NetconvertOfAnotherSumoVersionExitsFour) {
  const fs::path bin = dir_ / "fakebin";
  fs::create_directories(bin);
  {
    std::ofstream f(bin / "netconvert");
    f << "#!/bin/sh\n"
         "out=\"\"\n"
         "while [ $# -gt 0 ]; do [ \"$1\" = --output-file ] && out=$2; shift; done\n"
         "if [ -n \"$out\" ]; then\n"
         "  printf '<?xml version=\"1.0\"?>\\n\\n<!-- generated on 2026-01-01 by Eclipse SUMO "
         "netconvert Version 1.99.0\\n-->\\n<net/>\\n' > \"$out\"\n"
         "else\n"
         "  echo 'Eclipse SUMO netconvert Version 1.99.0'\n"
         "fi\n";
  }
  fs::permissions(bin / "netconvert", fs::perms::owner_all);
  ExecOptions o;
  o.env = {"PATH=" + bin.string() + ":/usr/bin:/bin"};
  const Proc r =
      Exec({"run", "--scenario", "S1", "--seed", "1", "--out", dir_.string(), "--quiet"}, o);
  ExpectOneMessage(
      r, 4, "netconvert on PATH is SUMO 1.99.0, but noisevsl is linked against libsumo 1.15");
  EXPECT_THAT(Slurp(dir_ / "runs" / "S1_seed1" / "run.json"), HasSubstr("\"ok\": false"));
}

}  // namespace
}  // namespace noisevsl::errors_test
