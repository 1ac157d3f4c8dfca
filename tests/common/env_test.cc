// Env::WriteFileAtomic of the POSIX Env: atomic replace, errors on an unwritable folder,
// a file where a folder is expected, a full disk (RLIMIT_FSIZE, and ENOSPC injected by
// FaultEnv), and never a temporary file left behind. docs/errors.md.
#include "noisevsl/common/env.h"  // first: the header compiles alone

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "noisevsl/common/fault_env.h"
#include "testing/fixtures.h"

namespace noisevsl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Every entry of dir other than the names given: a leftover temporary file shows up here.
std::vector<std::string> OtherEntries(const fs::path& dir,
                                      const std::vector<std::string>& expected) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(expected.begin(), expected.end(), name) == expected.end()) out.push_back(name);
  }
  return out;
}

TEST(EnvWriteFileAtomic, CreatesAndReplaces) {
  const test::TempDir dir_tmp("env_test_replace");
  const fs::path dir = dir_tmp.path();
  const std::string path = (dir / "a.json").string();
  Env* env = Env::Default();
  ASSERT_TRUE(env->WriteFileAtomic(path, "first\n").ok());
  EXPECT_EQ(test::ReadFile(path), "first\n");
  ASSERT_TRUE(env->WriteFileAtomic(path, "second, longer\n").ok());
  EXPECT_EQ(test::ReadFile(path), "second, longer\n");
  ASSERT_TRUE(env->WriteFileAtomic(path, "").ok());
  EXPECT_EQ(test::ReadFile(path), "");
  auto r = env->ReadFile(path);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, "");
  EXPECT_THAT(OtherEntries(dir, {"a.json"}), ::testing::IsEmpty());
}

// A reader racing the writer only ever sees one complete version, never a prefix or a mix.
TEST(EnvWriteFileAtomic, ConcurrentReaderSeesOnlyCompleteVersions) {
  const test::TempDir dir_tmp("env_test_race");
  const fs::path dir = dir_tmp.path();
  const std::string path = (dir / "big.csv").string();
  const std::string a(256 * 1024, 'a'), b(300 * 1024, 'b');
  ASSERT_TRUE(Env::Default()->WriteFileAtomic(path, a).ok());
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0}, reads{0};
  std::thread reader([&] {
    while (!stop.load()) {
      const std::string got = test::ReadFile(path);
      if (got != a && got != b) bad.fetch_add(1);
      reads.fetch_add(1);
    }
  });
  for (int i = 0; i < 40; ++i)
    ASSERT_TRUE(Env::Default()->WriteFileAtomic(path, i % 2 ? a : b).ok());
  stop = true;
  reader.join();
  EXPECT_EQ(bad.load(), 0) << "of " << reads.load() << " reads";
  EXPECT_THAT(OtherEntries(dir, {"big.csv"}), ::testing::IsEmpty());
}

TEST(EnvWriteFileAtomic, UnwritableFolderIsAnIoErrorNamingThePath) {
  // As root chmod does not stop writes: /proc refuses new files for everyone.
  const Status s = Env::Default()->WriteFileAtomic("/proc/nope/summary.json", "x");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.ExitCode(), 3);
  EXPECT_THAT(s.message(), HasSubstr("/proc/nope/summary.json: cannot create"));
}

TEST(EnvWriteFileAtomic, FileWhereAFolderIsExpected) {
  const test::TempDir dir_tmp("env_test_notdir");
  const fs::path dir = dir_tmp.path();
  std::ofstream(dir / "plain") << "I am a file\n";
  const Status s = Env::Default()->WriteFileAtomic((dir / "plain" / "run.json").string(), "x");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_THAT(s.message(), HasSubstr("plain/run.json: cannot create: Not a directory"));
  EXPECT_EQ(test::ReadFile(dir / "plain"), "I am a file\n");
  const Status d = Env::Default()->CreateDirs((dir / "plain" / "runs").string());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.code(), StatusCode::kIoError);
}

// The rename step fails (a folder holds the name): the temporary file is removed and the
// folder is untouched.
TEST(EnvWriteFileAtomic, FailedRenameLeavesNoTemporaryFile) {
  const test::TempDir dir_tmp("env_test_rename");
  const fs::path dir = dir_tmp.path();
  fs::create_directories(dir / "target" / "inner");
  const Status s = Env::Default()->WriteFileAtomic((dir / "target").string(), "contents");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_THAT(s.message(), HasSubstr("rename failed"));
  EXPECT_TRUE(fs::is_directory(dir / "target" / "inner"));
  EXPECT_THAT(OtherEntries(dir, {"target"}), ::testing::IsEmpty());
}

// Disk full, portable: a file-size limit makes write() fail (EFBIG) after a short write.
// The previous file survives intact and no temporary file is left.
TEST(EnvWriteFileAtomic, WriteFailureKeepsThePreviousFile) {
  const test::TempDir dir_tmp("env_test_fsize");
  const fs::path dir = dir_tmp.path();
  const std::string path = (dir / "summary.json").string();
  ASSERT_TRUE(Env::Default()->WriteFileAtomic(path, "old complete file\n").ok());
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = 16 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const Status s = Env::Default()->WriteFileAtomic(path, std::string(100 * 1024, 'x'));
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_THAT(s.message(), HasSubstr("summary.json: write failed"));
  EXPECT_EQ(test::ReadFile(path), "old complete file\n");
  EXPECT_THAT(OtherEntries(dir, {"summary.json"}), ::testing::IsEmpty());
}

// A full disk (ENOSPC) in the middle of a write, injected by FaultEnv (common/fault_env.h)
// on the real file system: an I/O error naming the cause, the previous file intact and no
// temporary file left. The same for a failing fsync and rename (a full disk or an I/O error
// can hit either); a disk that stays full fails every later write too.
TEST(EnvWriteFileAtomic, FullDiskIsAnIoErrorAndLeavesNoTemporaryFile) {
  for (const EnvOp op : {EnvOp::kWrite, EnvOp::kFsync, EnvOp::kRename}) {
    SCOPED_TRACE(static_cast<int>(op));
    const test::TempDir dir_tmp("env_full");
    const fs::path dir = dir_tmp.path();
    const std::string path = (dir / "receiver_10s.csv").string();
    FaultEnv env({op, 2, ENOSPC, /*sticky=*/true});
    const Status first = env.WriteFileAtomic(path, "old\n");
    const Status s = env.WriteFileAtomic(path, std::string(1024 * 1024, 'x'));
    const Status again = env.WriteFileAtomic(path, "new\n");
    std::string left_over;
    for (const auto& name : OtherEntries(dir, {"receiver_10s.csv"})) left_over += name + " ";
    const std::string contents = test::ReadFile(path);
    ASSERT_TRUE(first.ok()) << first.ToString();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(env.fired());
    EXPECT_EQ(s.code(), StatusCode::kIoError);
    EXPECT_THAT(s.message(), HasSubstr("No space left on device"));
    EXPECT_THAT(s.message(), HasSubstr("receiver_10s.csv"));
    EXPECT_FALSE(again.ok());
    EXPECT_EQ(contents, "old\n");
    EXPECT_EQ(left_over, "");
  }
}

// FaultEnv fails exactly the Nth operation (not sticky), counts across fork(), and
// CreateDirs / RemoveFile faults are I/O errors too.
TEST(FaultEnv, FailsTheNthOperationAndCountsInChildren) {
  const test::TempDir dir_tmp("env_nth");
  const fs::path dir = dir_tmp.path();
  FaultEnv env({EnvOp::kWrite, 3, EIO});
  EXPECT_TRUE(env.WriteFileAtomic((dir / "a").string(), "a").ok());
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(env.WriteFileAtomic((dir / "b").string(), "b").ok() ? 0 : 1);
  int ws = 0;
  ::waitpid(pid, &ws, 0);
  EXPECT_TRUE(WIFEXITED(ws) && WEXITSTATUS(ws) == 0);
  EXPECT_EQ(env.count(EnvOp::kWrite), 2);  // the child's write counted here
  const Status third = env.WriteFileAtomic((dir / "c").string(), "c");
  EXPECT_THAT(third.message(), HasSubstr("Input/output error"));
  EXPECT_TRUE(env.WriteFileAtomic((dir / "d").string(), "d").ok());
  FaultEnv mkdir({EnvOp::kCreateDirs, 1, EACCES});
  EXPECT_EQ(mkdir.CreateDirs((dir / "x").string()).code(), StatusCode::kIoError);
  EXPECT_FALSE(fs::exists(dir / "x"));
  FaultEnv rm({EnvOp::kRemove, 1, EBUSY});
  EXPECT_EQ(rm.RemoveTree(dir.string()).code(), StatusCode::kIoError);
  EXPECT_TRUE(fs::exists(dir / "a"));
  fs::remove_all(dir);
}

TEST(EnvReadFile, MissingIsNotFoundUnreadableIsIoError) {
  auto missing = Env::Default()->ReadFile("/nonexistent/noisevsl/x.toml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(missing.status().ExitCode(), 2);
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/noisevsl/x.toml"));
  // A folder cannot be read as a file.
  const test::TempDir dir_tmp("env_test_readdir");
  const fs::path dir = dir_tmp.path();
  auto folder = Env::Default()->ReadFile(dir.string());
  fs::remove_all(dir);
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.status().code(), StatusCode::kOk);
}

// Issue #11 item 7: the temporary name used to be the predictable <path>.tmp.<pid>, opened
// without O_EXCL | O_NOFOLLOW. Someone who can write into a shared output folder plants a
// symlink there (for every likely pid) pointing at a file of ours: the victim must stay
// untouched and the result must be written.
TEST(EnvWriteFileAtomic, SymlinkPlantedAtThePredictableTemporaryNameIsNotFollowed) {
  const test::TempDir dir_tmp("env_test_tmp_symlink");
  const fs::path dir = dir_tmp.path();
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "precious\n";
  const std::string path = (dir / "summary.json").string();
  fs::create_symlink(victim, path + ".tmp." + std::to_string(::getpid()));
  fs::create_symlink(dir / "created-through-link", path + ".tmp." + std::to_string(::getpid() + 1));
  ASSERT_TRUE(Env::Default()->WriteFileAtomic(path, "result\n").ok());
  EXPECT_EQ(test::ReadFile(path), "result\n");
  EXPECT_EQ(test::ReadFile(victim), "precious\n");
  EXPECT_FALSE(fs::exists(dir / "created-through-link"));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path)));
}

// A symlink at the final name is replaced by the new file, never written through.
TEST(EnvWriteFileAtomic, SymlinkAtTheFinalNameIsReplacedNotFollowed) {
  const test::TempDir dir_tmp("env_test_final_symlink");
  const fs::path dir = dir_tmp.path();
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "precious\n";
  const fs::path path = dir / "run.json";
  fs::create_symlink(victim, path);
  ASSERT_TRUE(Env::Default()->WriteFileAtomic(path.string(), "{}\n").ok());
  EXPECT_EQ(test::ReadFile(victim), "precious\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path)));
  EXPECT_EQ(test::ReadFile(path), "{}\n");
  EXPECT_THAT(OtherEntries(dir, {"victim.txt", "run.json"}), ::testing::IsEmpty());
}

// Threads of one process writing the same file: each gets its own temporary (the old pid
// suffix was shared, so they truncated each other's temporary file). Every write succeeds
// and the file is one complete version.
TEST(EnvWriteFileAtomic, ConcurrentWritersInOneProcessDoNotShareATemporary) {
  const test::TempDir dir_tmp("env_test_threads");
  const fs::path dir = dir_tmp.path();
  const std::string path = (dir / "f.txt").string();
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      const std::string contents(50000, static_cast<char>('a' + t));
      for (int i = 0; i < 20; ++i) {
        if (!Env::Default()->WriteFileAtomic(path, contents).ok()) ++failures;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  const std::string got = test::ReadFile(path);
  ASSERT_EQ(got.size(), 50000u);
  EXPECT_EQ(std::count(got.begin(), got.end(), got[0]), 50000);
  EXPECT_THAT(OtherEntries(dir, {"f.txt"}), ::testing::IsEmpty());
}

// A folder symlink planted by another user (runs -> the victim's folder) is not followed
// by WriteFileAtomic or CreateDirs; our own symlinks (and root's) are. Needs root to
// create a symlink owned by someone else.
TEST(EnvWriteFileAtomic, SymlinkedFolderOfAnotherUserIsNotFollowed) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to make a symlink owned by another user";
  const test::TempDir dir_tmp("env_test_foreign_dir");
  const fs::path dir = dir_tmp.path();
  fs::permissions(dir, fs::perms::all);  // a shared output folder: everyone may write
  fs::create_directories(dir / "victim_home");
  std::ofstream(dir / "victim_home" / "run.json") << "precious\n";
  fs::create_symlink(dir / "victim_home", dir / "runs");
  ASSERT_EQ(::lchown((dir / "runs").c_str(), 65534, 65534), 0);
  Status s = Env::Default()->WriteFileAtomic((dir / "runs" / "run.json").string(), "{}\n");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_THAT(
      s.message(),
      HasSubstr(
          "is a symbolic link owned by another user (uid 65534) in a folder others can write; "
          "refusing to follow it"));
  EXPECT_EQ(test::ReadFile(dir / "victim_home" / "run.json"), "precious\n");
  s = Env::Default()->CreateDirs((dir / "runs" / "S1_seed1").string());
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(fs::exists(dir / "victim_home" / "S1_seed1"));
  fs::permissions(dir, fs::perms::owner_all);  // only we may write there: followed
  EXPECT_TRUE(Env::Default()->WriteFileAtomic((dir / "runs" / "other.json").string(), "{}\n").ok());
  fs::permissions(dir, fs::perms::all);
  ASSERT_EQ(::lchown((dir / "runs").c_str(), 0, 0), 0);  // our own (root's) link: followed
  EXPECT_TRUE(
      Env::Default()->WriteFileAtomic((dir / "runs" / "other2.json").string(), "{}\n").ok());
}

// CreateFreshFile (the experiment's per-run logs): a planted symlink or hard link at the
// name is unlinked and replaced, its target untouched; an old file is replaced by an empty one.
TEST(EnvCreateFreshFile, PlantedLinksAreReplacedNotWrittenThrough) {
  const test::TempDir dir_tmp("env_test_fresh");
  const fs::path dir = dir_tmp.path();
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "precious\n";
  for (const char* kind : {"symlink", "hardlink", "old"}) {
    const fs::path log = dir / (std::string(kind) + ".log");
    if (std::string(kind) == "symlink") fs::create_symlink(victim, log);
    if (std::string(kind) == "hardlink") fs::create_hard_link(victim, log);
    if (std::string(kind) == "old") std::ofstream(log) << "old log\n";
    Result<int> fd = CreateFreshFile(log.string());
    ASSERT_TRUE(fd.ok()) << kind << ": " << fd.status().ToString();
    ASSERT_EQ(::write(*fd, "new\n", 4), 4);
    ::close(*fd);
    EXPECT_EQ(test::ReadFile(log), "new\n") << kind;
    EXPECT_EQ(test::ReadFile(victim), "precious\n") << kind;
  }
  fs::create_directories(dir / "a_folder.log");
  EXPECT_FALSE(CreateFreshFile((dir / "a_folder.log").string()).ok());
}

TEST(StatusExitCode, FollowsTheConvention) {
  EXPECT_EQ(Status::Ok().ExitCode(), 0);
  EXPECT_EQ(Status::InvalidInput("x").ExitCode(), 2);
  EXPECT_EQ(Status::NotFound("x").ExitCode(), 2);
  EXPECT_EQ(Status::IoError("x").ExitCode(), 3);
  EXPECT_EQ(Status::External("x").ExitCode(), 4);
  EXPECT_EQ(Status::Internal("x").ExitCode(), 70);
  EXPECT_EQ(Status::Cancelled("x").ExitCode(), 130);
  EXPECT_EQ(Status::IoError("disk full").WithContext("run.json").message(), "run.json: disk full");
}

}  // namespace
}  // namespace noisevsl
