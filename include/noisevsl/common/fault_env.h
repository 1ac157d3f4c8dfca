// FaultEnv: the POSIX Env (env.h) with one kind of operation made to fail, for tests of
// what a failing disk leaves behind (docs/errors.md §6), and for the fuzz/bench programs.
//
// Faults are injected at the system calls, on the real file system: the Nth write(2),
// fsync(2) or rename(2) of WriteFileAtomic, the Nth CreateDirs, or the Nth RemoveFile /
// RemoveTree fails with a chosen errno (ENOSPC by default), so the real error path and
// cleanup of the POSIX Env run (no temporary file is left, the previous file stays). The
// counts live in shared memory: children forked after the FaultEnv was made (the runs of
// an experiment) count with their parent, so with one run at a time N walks through the
// experiment's operations in a fixed order.
#pragma once

#include <cerrno>
#include <memory>
#include <string>
#include <string_view>

#include "noisevsl/common/env.h"

namespace noisevsl {

enum class EnvOp { kWrite, kFsync, kRename, kCreateDirs, kRemove };
inline constexpr int kEnvOps = 5;

// The POSIX Env that calls hook(op, context) before each operation above; a non-zero
// return is the errno that operation fails with. For FaultEnv.
using EnvFaultHook = int (*)(EnvOp op, void* context);
std::unique_ptr<Env> NewPosixEnv(EnvFaultHook hook, void* context);

class FaultEnv final : public Env {
 public:
  struct Fault {
    EnvOp op = EnvOp::kWrite;
    int nth = 1;          // 1 = the first such operation; 0 = never
    int err = ENOSPC;     // the errno it fails with
    bool sticky = false;  // every later one fails too (a disk that stays full)
  };
  explicit FaultEnv(Fault fault);
  ~FaultEnv() override;
  FaultEnv(const FaultEnv&) = delete;
  FaultEnv& operator=(const FaultEnv&) = delete;

  Result<std::string> ReadFile(const std::string& path) override;
  Status WriteFileAtomic(const std::string& path, std::string_view contents) override;
  Status CreateDirs(const std::string& path) override;
  bool FileExists(const std::string& path) override;
  Status RemoveFile(const std::string& path) override;
  Status RemoveTree(const std::string& path) override;
  double NowSeconds() override;

  // Operations of that kind so far (this process and its children).
  [[nodiscard]] int count(EnvOp op) const;
  // Whether the fault has been injected (at least once).
  [[nodiscard]] bool fired() const;

 private:
  struct Shared;
  static int Hook(EnvOp op, void* context);

  Fault fault_;
  Shared* shared_ = nullptr;  // MAP_SHARED page
  std::unique_ptr<Env> posix_;
};

}  // namespace noisevsl
