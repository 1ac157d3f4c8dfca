// An advisory lock on an output folder, so two noisevsl processes never write one folder
// at the same time (docs/errors.md §7).
//
// The lock is flock(2) on DIR/.noisevsl.lock, opened O_NOFOLLOW | O_CLOEXEC (a symlink
// planted there is refused, not followed). The kernel drops it when the holder dies, so a
// lock file left behind by a killed process never blocks anyone (stale-safe by
// construction); the file itself stays (removing it would let two processes lock two
// different files). The holder writes "<pid> <command>\n" into it, named in the message
// of a process that finds the folder busy.
//
// Who takes what: `experiment` and `report` exclusive on DIR; `run` shared on DIR (several
// `run`s of different seeds may share DIR, docs/running.md) plus exclusive on its run
// folder DIR/runs/<scenario>_seed<seed>. Children forked by the experiment's process pool
// share the parent's lock (flock locks belong to the open file, which fork shares): the
// folder stays locked while any process that may still write into it lives, and the
// children die with the parent (PR_SET_PDEATHSIG). Tools started with exec (netconvert,
// gnuplot) do not get the descriptor (O_CLOEXEC).
#pragma once

#include <string>
#include <string_view>

#include "noisevsl/common/status.h"

namespace noisevsl {

inline constexpr const char* kLockFileName = ".noisevsl.lock";

class FolderLock {
 public:
  enum class Mode { kExclusive, kShared };

  // Locks the existing folder `dir` without waiting. `command` ("experiment") goes into the
  // lock file. Errors: kInvalidInput (exit 2) when another process holds a conflicting
  // lock: "<dir>: in use by another noisevsl process (pid 123, experiment); ...";
  // kNotFound when dir does not exist; kIoError when the lock file cannot be opened (a
  // symlink, not a regular file, no permission).
  static Result<FolderLock> Acquire(const std::string& dir, Mode mode, std::string_view command);

  FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();  // releases the lock

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace noisevsl
