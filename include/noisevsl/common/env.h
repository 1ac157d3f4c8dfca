// Env: the file-system and clock operations noisevsl performs, behind an interface so
// tests can inject faults (disk full, unwritable folder) without touching the disk.
//
// WriteFileAtomic writes to a temporary sibling, fsyncs it and renames it into place,
// so a reader sees either the previous file or the complete new one, never a prefix.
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
  // Wall-clock seconds since an arbitrary epoch (monotonic), for progress and ETA only.
  virtual double NowSeconds() = 0;

  // The process-wide POSIX implementation.
  static Env* Default();
};

}  // namespace noisevsl
