// Output failures and external tools (docs/errors.md §6, §7): an output folder that cannot
// be created (/proc refuses everyone, root included; a file where a folder is expected),
// stdout on a full disk (/dev/full), and SUMO's netconvert missing from PATH. I/O errors
// exit 3, a missing or failing external tool 4; no result file is left looking complete.
// Issue #11 items 6, 7, 9 through the binary: fake netconvert/gnuplot that hang, ignore
// SIGTERM or print escape sequences; signals while a tool hangs; symlinks planted at the
// names noisevsl creates; two processes on one output folder.
#include <signal.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/errors_exec.h"
#include "noisevsl/common/folder_lock.h"
#include "report/synthetic.h"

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
    dir_ = scratch_.emplace("errors_out").path();
  }
  std::optional<test::TempDir> scratch_;
  fs::path dir_;
};

TEST_F(RunOutputErrors, RunIntoProcExitsThree) {
  const Proc r = Exec({"run", "--scenario", "S1", "--seed", "1", "--out", "/proc/nope", "--quiet"});
  ExpectOneMessage(r, 3, "noisevsl run S1 seed 1: I/O error: /proc/nope: cannot create directory");
}

TEST_F(RunOutputErrors, RunIntoAFileExitsThree) {
  test::WriteFile(dir_ / "plain", "not a folder\n");
  const Proc r = Exec(
      {"run", "--scenario", "S1", "--seed", "1", "--out", (dir_ / "plain").string(), "--quiet"});
  ExpectOneMessage(r, 3, "plain: cannot create directory: Not a directory");
  EXPECT_EQ(test::ReadFile(dir_ / "plain"), "not a folder\n");
}

TEST_F(RunOutputErrors, ExperimentIntoProcOrAFileExitsThree) {
  ExpectOneMessage(Exec({"experiment", "--out", "/proc/nope", "--seeds", "1", "--scenarios", "S1",
                         "--no-report"}),
                   3, "noisevsl experiment: /proc/nope: cannot create directory");
  test::WriteFile(dir_ / "plain", "x");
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
  EXPECT_THAT(test::ReadFile(run / "run.json"), HasSubstr("\"ok\": false"));
  EXPECT_THAT(test::ReadFile(run / "run.json"), HasSubstr("\"exit_code\": 4"));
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
  EXPECT_THAT(test::ReadFile(dir_ / "runs" / "S1_seed1" / "run.json"), HasSubstr("\"ok\": false"));
}

// --- Hung tools, signals, planted symlinks, folder locks (issue #11 items 6, 7, 9) -------

// Starts the program without waiting, for the tests that signal it.
struct Started {
  pid_t pid = -1;
  test::TempDir scratch{"errors_async"};
  fs::path tmp = scratch.path();
};

Started StartExec(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  Started st;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, (st.tmp / "out").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, 2, (st.tmp / "err").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<std::string> argv_s = {NOISEVSL_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    if (std::none_of(env.begin(), env.end(),
                     [&](const std::string& r) { return r.substr(0, r.find('=')) == name; })) {
      env_s.push_back(entry);
    }
  }
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  if (posix_spawn(&st.pid, NOISEVSL_BINARY, &fa, nullptr, argv.data(), envp.data()) != 0)
    st.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return st;
}

Proc Finish(const Started& st) {
  Proc r;
  int status = 0;
  while (waitpid(st.pid, &status, 0) < 0) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::ReadFile(st.tmp / "out");
  r.err = test::ReadFile(st.tmp / "err");
  return r;
}

// The pid a fake tool wrote to its pid file, waiting for it (bounded); -1 if never.
pid_t WaitForPidFile(const fs::path& pid_file) {
  for (int i = 0; i < 6000; ++i) {
    const std::string text = test::ReadFile(pid_file);
    if (!text.empty() && text.back() == '\n') return static_cast<pid_t>(std::stol(text));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

// Gone, or a zombie nobody reaps (orphans in some containers).
bool ProcessGone(pid_t pid) {
  for (int i = 0; i < 500; ++i) {
    if (::kill(pid, 0) != 0) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string pid_s, comm, state;
    stat >> pid_s >> comm >> state;
    if (state == "Z" || state == "X") return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void WriteScript(const fs::path& p, const std::string& body) {
  test::WriteFile(p, "#!/bin/sh\n" + body);
  fs::permissions(p, fs::perms::owner_all);
}

// A fake gnuplot that answers --version and then hangs on every script, ignoring SIGTERM.
const char* kHangingGnuplot =
    "case \"$1\" in --version) echo 'gnuplot 5.4 patchlevel 4'; exit 0;; esac\n"
    "trap '' TERM\n"
    "echo $$ > \"$0.pid\"\n"
    "exec sleep 1000\n";
// A fake netconvert that hangs, ignoring SIGTERM (and `--version` hangs too).
const char* kHangingNetconvert =
    "trap '' TERM INT\n"
    "echo $$ > \"$0.pid\"\n"
    "exec sleep 1000\n";
// Writes a network of SUMO 1.99 (the run then stops at the version check, before SUMO).
const char* kFakeNetconvert199 =
    "out=\"\"\n"
    "while [ $# -gt 0 ]; do [ \"$1\" = --output-file ] && out=$2; shift; done\n"
    "if [ -n \"$out\" ]; then\n"
    "  printf '<?xml version=\"1.0\"?>\\n<!-- generated on 2026-01-01 by Eclipse SUMO netconvert "
    "Version 1.99.0\\n-->\\n<net/>\\n' > \"$out\"\n"
    "else\n"
    "  echo 'Eclipse SUMO netconvert Version 1.99.0'\n"
    "fi\n";

// configs/paper.toml with extra keys in [experiment].
std::string PaperWithExperimentKeys(const std::string& keys) {
  std::string text = test::ReadFile(fs::path(NOISEVSL_SOURCE_DIR) / "configs" / "paper.toml");
  const std::size_t at = text.find("[experiment]\n");
  if (at == std::string::npos) return text;
  text.insert(at + std::string("[experiment]\n").size(), keys);
  return text;
}

class ToolAndFolderErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = dir_ / "bin";
    fs::create_directories(bin_);
    out_ = dir_ / "out";
  }
  std::string Path() const { return "PATH=" + bin_.string() + ":/usr/bin:/bin"; }
  test::TempDir scratch_{"errors_tools"};
  fs::path dir_ = scratch_.path(), bin_, out_;
};

// A gnuplot that hangs: stopped at --tool-timeout, exit 4 naming the tool and the limit.
TEST_F(ToolAndFolderErrors, HangingGnuplotIsStoppedAtTheToolTimeout) {
  report::testing::WriteSyntheticExperiment(out_);
  WriteScript(bin_ / "gnuplot", kHangingGnuplot);
  const Proc r = Exec({"report", out_.string(), "--gnuplot", (bin_ / "gnuplot").string(),
                       "--tool-timeout", "1", "--require-figures"});
  ExpectOneMessage(r, 4, "gnuplot did not finish within 1 s (--tool-timeout) and was stopped");
  EXPECT_TRUE(ProcessGone(WaitForPidFile(bin_ / "gnuplot.pid"))) << "gnuplot survived";
  // Without --require-figures: the report is written and says at its top that figures are
  // missing; the exit status says so too (issue #12: a report without the figures it was
  // asked for must not look complete).
  const Proc w = Exec(
      {"report", out_.string(), "--gnuplot", (bin_ / "gnuplot").string(), "--tool-timeout", "1"});
  EXPECT_EQ(w.exit_code, 4) << w.err;
  EXPECT_THAT(w.err, HasSubstr("did not finish within 1 s"));
  EXPECT_THAT(w.err, HasSubstr("figures missing; the report is incomplete"));
  EXPECT_THAT(test::ReadFile(out_ / "report.md"),
              HasSubstr("**INCOMPLETE: 6 of 6 figures were asked for but are missing**"));
}

// SIGTERM to `noisevsl report` while gnuplot hangs (ignoring SIGTERM): gnuplot is ended and
// the report exits 130 (interrupted), not 4 (tool failure). Before: the signal was not
// seen while waiting, and a killed tool was reported as a tool failure.
TEST_F(ToolAndFolderErrors, SignalWhileGnuplotHangsEndsItAndExitsInterrupted) {
  report::testing::WriteSyntheticExperiment(out_);
  WriteScript(bin_ / "gnuplot", kHangingGnuplot);
  const Started st = StartExec({"report", out_.string(), "--gnuplot", (bin_ / "gnuplot").string(),
                                "--tool-timeout", "0", "--require-figures"});
  ASSERT_GT(st.pid, 0);
  const pid_t tool = WaitForPidFile(bin_ / "gnuplot.pid");
  ASSERT_GT(tool, 0);
  ::kill(st.pid, SIGTERM);
  const Proc r = Finish(st);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_THAT(r.err, HasSubstr("noisevsl report: interrupted"));
  EXPECT_THAT(r.err, HasSubstr("interrupted by SIGTERM"));
  EXPECT_TRUE(ProcessGone(tool)) << "gnuplot survived";
}

// A gnuplot that prints terminal escape sequences and invalid UTF-8: the message shows
// them escaped on one line; nothing raw reaches the terminal.
TEST_F(ToolAndFolderErrors, ToolOutputInMessagesIsEscaped) {
  report::testing::WriteSyntheticExperiment(out_);
  WriteScript(bin_ / "gnuplot",
              "case \"$1\" in --version) echo 'gnuplot 5.4'; exit 0;; esac\n"
              "printf 'line 3: undefined \\033[2J\\033]0;pwned\\007 \\377\\r\\nsecond\\n' >&2\n"
              "exit 1\n");
  const Proc r = Exec(
      {"report", out_.string(), "--gnuplot", (bin_ / "gnuplot").string(), "--require-figures"});
  ExpectOneMessage(
      r, 4,
      "gnuplot exited with 1: line 3: undefined \\x1B[2J\\x1B]0;pwned\\x07 \\xFF\\r\\nsecond");
  for (char c : r.err) {
    if (c != '\n') {
      EXPECT_GE(static_cast<unsigned char>(c), 0x20) << "raw control byte on stderr";
    }
  }
}

// netconvert that hangs, limited by experiment.tool_timeout_s = 1: `run` exits 4 naming
// the tool and the key, with a failed run.json.
TEST_F(ToolAndFolderErrors, HangingNetconvertIsStoppedAtTheConfiguredLimit) {
  if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
  WriteScript(bin_ / "netconvert", kHangingNetconvert);
  test::WriteFile(dir_ / "c.toml", PaperWithExperimentKeys("tool_timeout_s = 1\n"));
  ExecOptions o;
  o.env = {Path()};
  const Proc r = Exec({"run", "--config", (dir_ / "c.toml").string(), "--scenario", "S1", "--seed",
                       "1", "--out", out_.string(), "--quiet"},
                      o);
  ExpectOneMessage(
      r, 4, "netconvert did not finish within 1 s (experiment.tool_timeout_s) and was stopped");
  EXPECT_THAT(test::ReadFile(out_ / "runs" / "S1_seed1" / "run.json"), HasSubstr("\"ok\": false"));
  EXPECT_TRUE(ProcessGone(WaitForPidFile(bin_ / "netconvert.pid")));
}

// SIGINT to `run` (and SIGTERM to `experiment`) while netconvert hangs: 130, not 4; the
// tool is ended.
TEST_F(ToolAndFolderErrors, SignalWhileNetconvertHangsExitsInterrupted) {
  if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
  WriteScript(bin_ / "netconvert", kHangingNetconvert);
  struct Case {
    std::vector<std::string> args;
    int sig;
  };
  const std::vector<Case> cases = {
      {{"run", "--scenario", "S1", "--seed", "1", "--out", (out_ / "a").string(), "--quiet"},
       SIGINT},
      {{"experiment", "--out", (out_ / "b").string(), "--seeds", "1", "--scenarios", "S1",
        "--no-report"},
       SIGTERM},
  };
  for (const Case& c : cases) {
    fs::remove(bin_ / "netconvert.pid");
    const Started st = StartExec(c.args, {Path()});
    ASSERT_GT(st.pid, 0);
    const pid_t tool = WaitForPidFile(bin_ / "netconvert.pid");
    ASSERT_GT(tool, 0) << c.args[0];
    ::kill(st.pid, c.sig);
    const Proc r = Finish(st);
    EXPECT_EQ(r.exit_code, 130) << c.args[0] << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("netconvert stopped: interrupted")) << c.args[0];
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_TRUE(ProcessGone(tool)) << c.args[0] << ": netconvert survived";
  }
}

// Symlinks planted (by anyone who can write into a shared output folder) at names
// noisevsl creates: netconvert's output (was the fixed corridor.net.xml.netconvert.tmp),
// the experiment's per-run log, a result file. The victim file is untouched.
TEST_F(ToolAndFolderErrors, PlantedSymlinksInTheOutputFolderAreNotWrittenThrough) {
  if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
  WriteScript(bin_ / "netconvert", kFakeNetconvert199);
  const fs::path victim = dir_ / "victim";
  test::WriteFile(victim, "precious\n");
  ExecOptions o;
  o.env = {Path()};
  // run
  fs::create_directories(out_ / "runs" / "S1_seed1" / "sumo");
  fs::create_symlink(victim,
                     out_ / "runs" / "S1_seed1" / "sumo" / "corridor.net.xml.netconvert.tmp");
  fs::create_symlink(victim, out_ / "runs" / "S1_seed1" / "sumo" / "corridor.nod.xml");
  Proc r = Exec({"run", "--scenario", "S1", "--seed", "1", "--out", out_.string(), "--quiet"}, o);
  EXPECT_EQ(r.exit_code, 4) << r.err;  // the fake's SUMO 1.99 is refused after the files are built
  EXPECT_EQ(test::ReadFile(victim), "precious\n");
  // experiment
  const fs::path exp = dir_ / "exp";
  fs::create_directories(exp / "logs");
  fs::create_directories(exp / "sumo");
  fs::create_symlink(victim, exp / "logs" / "S1_seed1.log");
  fs::create_symlink(victim, exp / "sumo" / "corridor.net.xml.netconvert.tmp");
  fs::create_symlink(victim, exp / "config_hash.txt.tmp.1");
  r = Exec(
      {"experiment", "--out", exp.string(), "--seeds", "1", "--scenarios", "S1", "--no-report"}, o);
  // The SUMO files are built once, before any run: the fake's SUMO 1.99 stops the experiment
  // there (exit 4), so no run (and no run log) is started.
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, HasSubstr("netconvert on PATH is SUMO 1.99.0"));
  EXPECT_EQ(test::ReadFile(victim), "precious\n");
}

// Two processes on one folder (issue #11 item 9). The test holds the lock as the other
// process would; the refused command names the folder and the holder's pid, exits 2 and
// touches nothing (before: the second experiment deleted the first one's runs).
TEST_F(ToolAndFolderErrors, SecondProcessOnALockedFolderIsRefused) {
  report::testing::WriteSyntheticExperiment(out_);
  const std::string pid = std::to_string(::getpid());
  Result<FolderLock> held =
      FolderLock::Acquire(out_.string(), FolderLock::Mode::kExclusive, "experiment");
  ASSERT_TRUE(held.ok()) << held.status().ToString();
  const std::string busy =
      out_.string() + ": in use by another noisevsl process (pid " + pid + ", experiment)";
  ExpectOneMessage(Exec({"report", out_.string(), "--no-figures"}), 2, "noisevsl report: " + busy);
  EXPECT_FALSE(fs::exists(out_ / "report.md"));
  if (HasSubcommand("experiment")) {
    test::WriteFile(out_ / "runs" / "S1_seed1" / "receiver_10s.csv",
                    "a partial run of the other process\n");
    ExpectOneMessage(Exec({"experiment", "--out", out_.string(), "--seeds", "1", "--scenarios",
                           "S1", "--no-report"}),
                     2, "noisevsl experiment: " + busy);
    EXPECT_TRUE(fs::exists(out_ / "runs" / "S1_seed1" / "receiver_10s.csv"))
        << "the other process's files deleted";
    fs::remove(out_ / "calibration.json");  // the synthetic one is not a real calibration
    ExpectOneMessage(
        Exec({"run", "--scenario", "S1", "--seed", "1", "--out", out_.string(), "--quiet"}), 2,
        "noisevsl run S1 seed 1: invalid input: " + busy);
  }
}

// `run`s of different seeds share a folder (docs/running.md); one run folder is exclusive.
TEST_F(ToolAndFolderErrors, RunsShareTheFolderButNotARunFolder) {
  if (!HasSubcommand("run")) GTEST_SKIP() << "built without SUMO";
  fs::create_directories(out_ / "runs" / "S1_seed1");
  Result<FolderLock> shared = FolderLock::Acquire(out_.string(), FolderLock::Mode::kShared, "run");
  ASSERT_TRUE(shared.ok());
  ExecOptions o;
  o.env = {"PATH=/nonexistent-noisevsl-path"};  // gets past the locks, then stops: no netconvert
  ExpectOneMessage(
      Exec({"run", "--scenario", "S1", "--seed", "1", "--out", out_.string(), "--quiet"}, o), 4,
      "cannot run netconvert");
  Result<FolderLock> run = FolderLock::Acquire((out_ / "runs" / "S1_seed1").string(),
                                               FolderLock::Mode::kExclusive, "run");
  ASSERT_TRUE(run.ok());
  ExpectOneMessage(
      Exec({"run", "--scenario", "S1", "--seed", "1", "--out", out_.string(), "--quiet"}, o), 2,
      (out_ / "runs" / "S1_seed1").string() + ": in use by another noisevsl process (pid " +
          std::to_string(::getpid()) + ", run)");
}

// A lock file left by a killed process does not block; a symlink at the lock name is
// refused (exit 3) and its target untouched.
TEST_F(ToolAndFolderErrors, StaleLockFileDoesNotBlockAndASymlinkedOneIsRefused) {
  report::testing::WriteSyntheticExperiment(out_);
  test::WriteFile(out_ / ".noisevsl.lock", "999999999 experiment\n");
  Proc r = Exec({"report", out_.string(), "--no-figures"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  fs::remove(out_ / ".noisevsl.lock");
  test::WriteFile(dir_ / "victim", "precious\n");
  fs::create_symlink(dir_ / "victim", out_ / ".noisevsl.lock");
  r = Exec({"report", out_.string(), "--no-figures"});
  ExpectOneMessage(r, 3, ".noisevsl.lock: is a symbolic link; refusing to follow it");
  EXPECT_EQ(test::ReadFile(dir_ / "victim"), "precious\n");
}

}  // namespace
}  // namespace noisevsl::errors_test
