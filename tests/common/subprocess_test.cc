// RunTool (common/subprocess.h) with fake tools: small shell scripts that hang, ignore
// SIGTERM, leave grandchildren behind, print escape sequences or megabytes. Outcomes
// only, never durations (a limit of 1 s is configured; the test checks what happened).
// docs/errors.md §7.
#include "noisevsl/common/subprocess.h"  // first: the header compiles alone

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "noisevsl/common/cancel.h"
#include "testing/fixtures.h"

namespace noisevsl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class Subprocess : public ::testing::Test {
 protected:
  void SetUp() override { ResetCancel(); }
  void TearDown() override { ResetCancel(); }
  // An executable script dir_/name with `body` after "#!/bin/sh".
  std::string Script(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "#!/bin/sh\n" << body;
    fs::permissions(p, fs::perms::owner_all);
    return p.string();
  }
  // Waits (bounded) until the fake tool wrote its pid file; returns the pid or -1.
  pid_t WaitForPid(const fs::path& pid_file) {
    for (int i = 0; i < 3000; ++i) {
      const std::string text = test::ReadFile(pid_file);
      if (!text.empty() && text.back() == '\n') return static_cast<pid_t>(std::stol(text));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  // A process that is gone or a zombie (nobody reaps orphans in some containers).
  static bool Gone(pid_t pid) {
    if (::kill(pid, 0) != 0) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string pid_s, comm, state;
    stat >> pid_s >> comm >> state;
    return state == "Z" || state == "X";
  }
  static bool GoneSoon(pid_t pid) {  // SIGKILL is asynchronous for grandchildren
    for (int i = 0; i < 500 && !Gone(pid); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return Gone(pid);
  }
  test::TempDir scratch_{"subprocess_test"};
  fs::path dir_ = scratch_.path();
};

TEST_F(Subprocess, ExitCodeAndBothStreamsAreCaptured) {
  ToolRun run;
  run.argv = {"/bin/sh", "-c", "echo to-out; echo to-err >&2; exit 3"};
  const Result<ToolResult> r = RunTool(run);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->exit_code, 3);
  EXPECT_THAT(r->output, HasSubstr("to-out"));
  EXPECT_THAT(r->output, HasSubstr("to-err"));
}

TEST_F(Subprocess, StdinIsDevNullAndTheWorkingFolderIsSet) {
  ToolRun run;
  run.argv = {"/bin/sh", "-c", "cat; pwd"};  // cat would block on an inherited terminal or pipe
  run.cwd = dir_.string();
  const Result<ToolResult> r = RunTool(run);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->output, fs::canonical(dir_).string() + "\n");
}

TEST_F(Subprocess, DefaultEnvironmentOnlyWhenUnset) {
  ToolRun run;
  run.argv = {"/bin/sh", "-c", "echo \"$NOISEVSL_T1,$HOME\""};
  run.default_env = {"NOISEVSL_T1=given", "HOME=/not-used"};
  const Result<ToolResult> r = RunTool(run);
  ASSERT_TRUE(r.ok());
  EXPECT_THAT(r->output, HasSubstr("given,"));
  EXPECT_THAT(r->output, Not(HasSubstr("/not-used")));
}

TEST_F(Subprocess, MissingOrNotExecutableProgramIsExternalWithTheHint) {
  ToolRun run;
  run.argv = {"noisevsl-no-such-tool"};
  run.not_found_hint = "(is it installed?)";
  Result<ToolResult> r = RunTool(run);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kExternal);
  EXPECT_THAT(
      r.status().message(),
      HasSubstr("cannot run noisevsl-no-such-tool: No such file or directory (is it installed?)"));
  const fs::path plain = dir_ / "plain";
  std::ofstream(plain) << "not a program\n";
  fs::permissions(plain, fs::perms::owner_read | fs::perms::owner_write);
  run.argv = {plain.string()};
  r = RunTool(run);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kExternal);
  EXPECT_THAT(r.status().message(),
              HasSubstr("cannot run " + plain.string() + ": Permission denied"));
}

// A tool that never ends: stopped at the limit, kExternal naming the tool and the limit.
TEST_F(Subprocess, HangingToolIsStoppedAtTheTimeLimit) {
  ToolRun run;
  run.argv = {Script("hang", "echo $$ > \"$0.pid\"\nexec sleep 1000\n")};
  run.timeout_s = 1;
  const Result<ToolResult> r = RunTool(run);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kExternal);
  EXPECT_THAT(r.status().message(), HasSubstr("hang did not finish within 1 s and was stopped"));
  EXPECT_TRUE(GoneSoon(WaitForPid(dir_ / "hang.pid")));
}

// The same with SIGTERM ignored, by the script and by its own child: SIGKILL to the group.
TEST_F(Subprocess, ToolIgnoringSigtermAndItsChildrenAreKilled) {
  ToolRun run;
  run.argv = {
      Script("stubborn", "trap '' TERM\nsleep 1000 &\necho $! > \"$0.pid\"\nwait\nsleep 1000\n")};
  SetToolTimeout(1, "experiment.tool_timeout_s");  // the process-wide default names its source
  run.timeout_s = -1;
  const Result<ToolResult> r = RunTool(run);
  SetToolTimeout(kDefaultToolTimeout_s, "the default tool time limit");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kExternal);
  EXPECT_THAT(r.status().message(),
              HasSubstr("did not finish within 1 s (experiment.tool_timeout_s)"));
  EXPECT_TRUE(GoneSoon(WaitForPid(dir_ / "stubborn.pid"))) << "the grandchild survived";
}

// A tool that exits but leaves a background process holding its output pipe: RunTool
// returns with the exit code instead of waiting for the pipe, and the leftover is killed.
TEST_F(Subprocess, LeftoverGrandchildDoesNotKeepUsWaiting) {
  ToolRun run;
  run.argv = {Script("leaver", "sleep 1000 &\necho $! > \"$0.pid\"\necho bye\nexit 0\n")};
  run.timeout_s = 60;  // a hang would end as a time-out error, not as exit 0
  const Result<ToolResult> r = RunTool(run);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->exit_code, 0);
  EXPECT_TRUE(GoneSoon(WaitForPid(dir_ / "leaver.pid")));
}

// SIGTERM to noisevsl while a tool hangs: the tool group ends, the result is kCancelled
// (exit 130), not a tool failure. No handlers were installed: RunTool installs them for
// the wait and restores the previous disposition afterwards.
TEST_F(Subprocess, SignalToUsEndsTheToolAsCancelled) {
  ASSERT_FALSE(CancelSignalHandlersInstalled());
  ToolRun run;
  run.argv = {
      Script("hang", "trap '' TERM INT\necho $$ > \"$0.pid\"\nwhile :; do sleep 1; done\n")};
  run.timeout_s = 0;  // no limit: only the signal can end it
  std::thread signaller([this] {
    if (WaitForPid(dir_ / "hang.pid") > 0) ::kill(::getpid(), SIGTERM);
  });
  const Result<ToolResult> r = RunTool(run);
  signaller.join();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(r.status().ExitCode(), 130);
  EXPECT_THAT(r.status().message(), HasSubstr("hang stopped: interrupted by SIGTERM"));
  EXPECT_FALSE(CancelSignalHandlersInstalled());
  struct sigaction now {};
  sigaction(SIGTERM, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
  EXPECT_TRUE(GoneSoon(WaitForPid(dir_ / "hang.pid")));
}

// The flag set by someone else (the experiment's handlers) ends the tool the same way; a
// flag already set means the tool is not started at all.
TEST_F(Subprocess, CancelFlagEndsOrPreventsTheTool) {
  ToolRun run;
  run.argv = {Script("hang", "echo $$ > \"$0.pid\"\nexec sleep 1000\n")};
  run.timeout_s = 0;
  std::thread canceller([this] {
    if (WaitForPid(dir_ / "hang.pid") > 0) RequestCancel();
  });
  Result<ToolResult> r = RunTool(run);
  canceller.join();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  fs::remove(dir_ / "hang.pid");
  r = RunTool(run);  // still cancelled
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_FALSE(fs::exists(dir_ / "hang.pid"));
}

TEST_F(Subprocess, OutputIsBoundedKeepingHeadAndTail) {
  ToolRun run;
  run.argv = {"/bin/sh", "-c",
              "echo FIRST; head -c 3000000 /dev/zero | tr '\\0' x; echo; echo LAST"};
  run.max_output_bytes = 4096;
  const Result<ToolResult> r = RunTool(run);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_LT(r->output.size(), 4096u + 100u);
  EXPECT_THAT(r->output, HasSubstr("FIRST"));
  EXPECT_THAT(r->output, HasSubstr("LAST"));
  EXPECT_THAT(r->output, HasSubstr("bytes of output not kept"));
}

TEST_F(Subprocess, ToolOutputForAMessageIsOneEscapedBoundedLine) {
  const std::string nasty =
      "ok\n\x1b[2J\x1b]0;title\x07\r\xff\xfe" + std::string(5000, 'y') + "\nthe error\n";
  const std::string m = ToolOutputForMessage(nasty, 100);
  EXPECT_LT(m.size(), 200u);
  EXPECT_THAT(m, HasSubstr("the error"));
  for (char c : m) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << "control byte in " << m;
  const std::string short_one = ToolOutputForMessage("line1\n\x1b[31mred\n");
  EXPECT_EQ(short_one.find('\x1b'), std::string::npos);
  EXPECT_THAT(short_one, HasSubstr("line1\\n"));
}

}  // namespace
}  // namespace noisevsl
