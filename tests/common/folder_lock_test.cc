// FolderLock (common/folder_lock.h): one writer per output folder, stale-safe, no symlink
// or hard link followed, not inherited by exec'd tools. docs/errors.md §7.
#include "noisevsl/common/folder_lock.h"  // first: the header compiles alone

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "noisevsl/common/subprocess.h"
#include "testing/fixtures.h"

namespace noisevsl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Mode = FolderLock::Mode;

class FolderLockTest : public ::testing::Test {
 protected:
  std::string Dir() const { return dir_.string(); }
  test::TempDir scratch_{"folder_lock_test"};
  fs::path dir_ = scratch_.path();
};

// flock treats two opens of one file as two owners, even in one process.
TEST_F(FolderLockTest, SecondExclusiveIsRefusedNamingFolderAndHolderPid) {
  Result<FolderLock> first = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(test::ReadFile(dir_ / ".noisevsl.lock"), std::to_string(::getpid()) + " experiment\n");
  const Result<FolderLock> second = FolderLock::Acquire(Dir(), Mode::kExclusive, "report");
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kInvalidInput);
  EXPECT_EQ(second.status().ExitCode(), 2);
  EXPECT_THAT(second.status().message(),
              HasSubstr(Dir() + ": in use by another noisevsl process (pid " +
                        std::to_string(::getpid()) + ", experiment)"));
  EXPECT_FALSE(FolderLock::Acquire(Dir(), Mode::kShared, "run").ok());
}

TEST_F(FolderLockTest, SharedLocksCoexistAndKeepExclusiveOut) {
  Result<FolderLock> a = FolderLock::Acquire(Dir(), Mode::kShared, "run");
  Result<FolderLock> b = FolderLock::Acquire(Dir(), Mode::kShared, "run");
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_FALSE(FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment").ok());
}

TEST_F(FolderLockTest, ReleasedWhenTheHolderIsDestroyed) {
  {
    Result<FolderLock> a = FolderLock::Acquire(Dir(), Mode::kExclusive, "report");
    ASSERT_TRUE(a.ok());
  }
  EXPECT_TRUE(FolderLock::Acquire(Dir(), Mode::kExclusive, "report").ok());
}

// A lock file left by a process that died (its pid still written in it) never blocks.
TEST_F(FolderLockTest, StaleLockFileOfADeadProcessDoesNotBlock) {
  std::ofstream(dir_ / ".noisevsl.lock") << "999999999 experiment\n";
  Result<FolderLock> a = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(test::ReadFile(dir_ / ".noisevsl.lock"), std::to_string(::getpid()) + " experiment\n");
}

// The holder killed with SIGKILL (no cleanup at all): the kernel released the lock.
TEST_F(FolderLockTest, HolderKilledWithSigkillReleasesTheLock) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    Result<FolderLock> l = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
    (void)!::write(ready[1], l.ok() ? "y" : "n", 1);
    for (;;) ::pause();
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ASSERT_EQ(c, 'y');
  const Result<FolderLock> busy = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
  ASSERT_FALSE(busy.ok());
  EXPECT_THAT(busy.status().message(),
              HasSubstr("(pid " + std::to_string(child) + ", experiment)"));
  ::kill(child, SIGKILL);
  int ws = 0;
  ::waitpid(child, &ws, 0);
  EXPECT_TRUE(FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment").ok());
  ::close(ready[0]);
  ::close(ready[1]);
}

// Documented choice: a forked child (the experiment's run processes) shares the lock, so
// the folder stays locked while it lives even if the parent let go.
TEST_F(FolderLockTest, ForkedChildSharesTheLockUntilItEnds) {
  int go[2];
  ASSERT_EQ(::pipe(go), 0);
  std::optional<FolderLock> lock;
  {
    Result<FolderLock> l = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
    ASSERT_TRUE(l.ok());
    lock.emplace(std::move(*l));
  }
  const pid_t child = ::fork();
  if (child == 0) {
    char c = 0;
    (void)!::read(go[0], &c, 1);
    ::_exit(0);
  }
  lock.reset();  // the parent lets go; the child still holds the open file
  EXPECT_FALSE(FolderLock::Acquire(Dir(), Mode::kExclusive, "report").ok());
  (void)!::write(go[1], "x", 1);
  int ws = 0;
  ::waitpid(child, &ws, 0);
  EXPECT_TRUE(FolderLock::Acquire(Dir(), Mode::kExclusive, "report").ok());
  ::close(go[0]);
  ::close(go[1]);
}

// An attacker with write access plants a symlink at the lock name: refused, the target is
// neither created nor truncated.
TEST_F(FolderLockTest, SymlinkAtTheLockNameIsRefused) {
  const fs::path victim = dir_ / "victim";
  std::ofstream(victim) << "precious\n";
  fs::create_symlink(victim, dir_ / ".noisevsl.lock");
  const Result<FolderLock> l = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.status().code(), StatusCode::kIoError);
  EXPECT_THAT(l.status().message(),
              HasSubstr(".noisevsl.lock: is a symbolic link; refusing to follow it"));
  EXPECT_EQ(test::ReadFile(victim), "precious\n");
  fs::remove(dir_ / ".noisevsl.lock");
  fs::create_symlink(dir_ / "not-there", dir_ / ".noisevsl.lock");  // dangling: not created either
  EXPECT_FALSE(FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment").ok());
  EXPECT_FALSE(fs::exists(dir_ / "not-there"));
}

// A hard link to a victim at the lock name: locking works, the victim keeps its contents.
TEST_F(FolderLockTest, HardLinkAtTheLockNameIsNotWritten) {
  const fs::path victim = dir_ / "victim";
  std::ofstream(victim) << "precious\n";
  fs::create_hard_link(victim, dir_ / ".noisevsl.lock");
  const Result<FolderLock> l = FolderLock::Acquire(Dir(), Mode::kExclusive, "experiment");
  ASSERT_TRUE(l.ok()) << l.status().ToString();
  EXPECT_EQ(test::ReadFile(victim), "precious\n");
}

TEST_F(FolderLockTest, FolderMissingOrAFileOrTheLockNameAFolder) {
  Result<FolderLock> l = FolderLock::Acquire(Dir() + "/nope", Mode::kExclusive, "report");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(l.status().message(), HasSubstr("nope: no such folder"));
  std::ofstream(dir_ / "plain") << "x";
  l = FolderLock::Acquire(Dir() + "/plain", Mode::kExclusive, "report");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.status().code(), StatusCode::kInvalidInput);
  EXPECT_THAT(l.status().message(), HasSubstr("plain: is not a folder"));
  fs::create_directories(dir_ / "sub" / ".noisevsl.lock");
  l = FolderLock::Acquire(Dir() + "/sub", Mode::kExclusive, "report");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.status().code(), StatusCode::kIoError);
}

// Tools started by noisevsl (gnuplot, netconvert) do not get the lock's descriptor.
TEST_F(FolderLockTest, ExternalToolsDoNotInheritTheLock) {
  Result<FolderLock> l = FolderLock::Acquire(Dir(), Mode::kExclusive, "report");
  ASSERT_TRUE(l.ok());
  ToolRun run;
  run.argv = {"/bin/sh", "-c", "ls -l /proc/$$/fd/"};
  const Result<ToolResult> r = RunTool(run);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_THAT(r->output, ::testing::Not(HasSubstr(".noisevsl.lock")));
}

}  // namespace
}  // namespace noisevsl
