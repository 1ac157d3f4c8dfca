// Env: the file-system and clock operations noisevsl performs, behind an interface so
// tests can inject faults (disk full, unwritable folder) without touching the disk.
//
// WriteFileAtomic writes to a temporary sibling, fsyncs it and renames it into place,
// so a reader sees either the previous file or the complete new one, never a prefix.
// The temporary name is <name>.tmp.<pid>.<16 random hex digits>, created with O_EXCL |
// O_NOFOLLOW relative to the opened folder: a symlink or file planted at any name in a
// shared output folder is never written through (a symlink at the final name is replaced,
// not followed). Every file noisevsl creates goes through WriteFileAtomic or
// CreateFreshFile; docs/errors.md §6.
#pragma once

#include <string>
#include <string_view>

#include "noisevsl/common/status.h"

namespace noisevsl {

class Env {
 public:
  virtual ~Env() = default;
  virtual Result<std::string> ReadFile(const std::string& path) = 0;
  virtual Status WriteFileAtomic(const std::string& path, std::string_view contents) = 0;
  virtual Status CreateDirs(const std::string& path) = 0;
  virtual bool FileExists(const std::string& path) = 0;
  virtual Status RemoveFile(const std::string& path) = 0;
  // Deletes `path` and everything below it; absent is fine. Symbolic links inside are
  // removed, never followed (common/paths.h RemoveTreeInside checks the path above).
  virtual Status RemoveTree(const std::string& path) = 0;
  // Wall-clock seconds since an arbitrary epoch (monotonic), for progress and ETA only.
  virtual double NowSeconds() = 0;

  // The process-wide POSIX implementation.
  static Env* Default();
};

// kIoError when a component of `path` that exists is a symbolic link owned by neither the
// effective user nor root, in a folder that group or others may write: such a link in a
// shared output folder (`runs` -> a victim's folder) was planted by someone else and is not
// followed (the idea of fs.protected_symlinks, for every shared folder, not only sticky
// ones). WriteFileAtomic and CreateDirs check it.
Status CheckNoForeignSymlinks(const std::string& path);

// Creates `path` as a new empty file for writing (O_CREAT | O_EXCL | O_NOFOLLOW |
// O_CLOEXEC, 0644) and returns its descriptor; an existing entry of that name (an old
// log, a planted symlink or hard link) is unlinked first, never opened. For files written
// as a stream (a child's log), where WriteFileAtomic does not fit.
Result<int> CreateFreshFile(const std::string& path);

}  // namespace noisevsl
