// Shared helpers of the bad-input tests (tests/cli/errors_*_test.cc, catalogue in
// docs/errors.md): run the built program NOISEVSL_BINARY with arguments, stdin text,
// environment changes and a chosen stdout, and check "one clear message, this exit code,
// nothing on stdout".
#pragma once

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "testing/fixtures.h"

extern char** environ;

namespace noisevsl::errors_test {

struct Proc {
  int exit_code = -1;  // exit status, or 128 + signal
  std::string out, err;
};

struct ExecOptions {
  std::string stdin_text;
  std::string stdin_path;        // used instead of stdin_text when set
  std::string stdout_path;       // e.g. /dev/full; empty: captured into Proc::out
  std::vector<std::string> env;  // "NAME=value" entries replacing or adding to the environment
  std::string cwd;               // working directory of the child; empty: inherited
};

inline Proc Exec(const std::vector<std::string>& args, const ExecOptions& o = {}) {
  const test::TempDir scratch("errors_exec");
  const std::filesystem::path tmp = scratch.path();
  const std::string in = o.stdin_path.empty() ? (tmp / "in").string() : o.stdin_path;
  const std::string out = o.stdout_path.empty() ? (tmp / "out").string() : o.stdout_path;
  const std::string err = (tmp / "err").string();
  if (o.stdin_path.empty()) test::WriteFile(in, o.stdin_text);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!o.cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, o.cwd.c_str());
  std::vector<std::string> argv_s = {NOISEVSL_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(o.env.begin(), o.env.end(), [&](const std::string& r) {
      return r.substr(0, r.find('=')) == name;
    });
    if (!replaced) env_s.push_back(entry);
  }
  env_s.insert(env_s.end(), o.env.begin(), o.env.end());
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  Proc r;
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, NOISEVSL_BINARY, &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn " << NOISEVSL_BINARY << " failed: " << rc;
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (o.stdout_path.empty()) r.out = test::ReadFile(out);
  r.err = test::ReadFile(err);
  return r;
}

inline int Lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// The error contract: exit code, nothing on stdout, exactly one stderr line holding `message`.
inline void ExpectOneMessage(const Proc& r, int exit_code, const std::string& message) {
  EXPECT_EQ(r.exit_code, exit_code) << "stderr: " << r.err;
  EXPECT_EQ(r.out, "") << "nothing on stdout";
  EXPECT_THAT(r.err, ::testing::HasSubstr(message));
  EXPECT_EQ(Lines(r.err), 1) << "one message, got:\n" << r.err;
}

// Subcommands built only with SUMO (run, experiment) are absent from a SUMO-less build.
// Whether `noisevsl NAME` works in this build: `experiment` and `run` exist without SUMO
// too, but only say that they were built without it (exit 2).
inline bool HasSubcommand(const std::string& name) {
  if ((name == "experiment" || name == "run") && NOISEVSL_TEST_WITH_SUMO == 0) return false;
  return Exec({name, "--help"}).exit_code == 0;
}

}  // namespace noisevsl::errors_test
