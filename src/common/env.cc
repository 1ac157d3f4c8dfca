#include "noisevsl/common/env.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "noisevsl/common/fault_env.h"

namespace noisevsl {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

// 16 hex digits from getrandom(2) (a counter and the clock if that fails).
std::string RandomSuffix() {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t v = 0;
  if (::getrandom(&v, sizeof v, GRND_NONBLOCK) != static_cast<ssize_t>(sizeof v)) {
    v = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
        (counter.fetch_add(1) * 0x9E3779B97F4A7C15ULL);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

class PosixEnv final : public Env {
 public:
  PosixEnv() = default;
  PosixEnv(EnvFaultHook hook, void* context) : hook_(hook), context_(context) {}

  Result<std::string> ReadFile(const std::string& path) override {
    // An ifstream opens a folder and reads it as empty, and a device such as /dev/zero
    // never ends: accept regular files and pipes only.
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(st))
      return Status::InvalidInput(path + ": is a folder, not a file");
    if (std::filesystem::is_character_file(st) || std::filesystem::is_block_file(st) ||
        std::filesystem::is_socket(st)) {
      return Status::InvalidInput(path + ": is a device or socket, not a data file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      if (!std::filesystem::exists(path)) return Status::NotFound(path + ": no such file");
      return Status::IoError(path + ": cannot open for reading");
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return Status::IoError(path + ": read failed");
    return ss.str();
  }

  Status WriteFileAtomic(const std::string& path, std::string_view contents) override {
    // The folder is opened once and everything happens relative to it (openat/renameat):
    // the temporary file, its rename and the fsync all hit the same folder even if a path
    // component is swapped meanwhile. The temporary name is unpredictable and created with
    // O_EXCL | O_NOFOLLOW, so a symlink or file planted there is never written through.
    NOISEVSL_RETURN_IF_ERROR(CheckNoForeignSymlinks(path));
    const std::filesystem::path fs_path(path);
    const std::string parent = fs_path.parent_path().string();
    const std::string name = fs_path.filename().string();
    if (name.empty() || name == "." || name == "..")
      return Status::IoError(path + ": cannot create: not a file name");
    const int dir_fd =
        ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd < 0) return Status::IoError(path + ": cannot create: " + ErrnoText(errno));
    std::string tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
      tmp = name + ".tmp." + std::to_string(::getpid()) + "." + RandomSuffix();
      fd =
          ::openat(dir_fd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
      if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) {
      const int err = errno;
      ::close(dir_fd);
      return Status::IoError(path + ": cannot create: " + ErrnoText(err));
    }
    const auto fail = [&](const char* what, int err) {
      ::unlinkat(dir_fd, tmp.c_str(), 0);
      ::close(dir_fd);
      return Status::IoError(path + ": " + what + ": " + ErrnoText(err));
    };
    const char* p = contents.data();
    size_t left = contents.size();
    while (left > 0) {
      const int fault = Fault(EnvOp::kWrite);
      const ssize_t n = fault != 0 ? (errno = fault, -1) : ::write(fd, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        return fail("write failed", err);
      }
      p += n;
      left -= static_cast<size_t>(n);
    }
    if (const int fault = Fault(EnvOp::kFsync);
        fault != 0 ? (errno = fault, true) : ::fsync(fd) != 0) {
      const int err = errno;
      ::close(fd);
      return fail("flush failed", err);
    }
    if (::close(fd) != 0) return fail("flush failed", errno);
    // rename replaces a symlink at the final name; it never writes through it.
    if (const int fault = Fault(EnvOp::kRename); fault != 0) return fail("rename failed", fault);
    if (::renameat(dir_fd, tmp.c_str(), dir_fd, name.c_str()) != 0)
      return fail("rename failed", errno);
    // Make the rename itself durable (a power cut right after must not lose the file).
    (void)::fsync(dir_fd);
    ::close(dir_fd);
    return Status::Ok();
  }

  Status CreateDirs(const std::string& path) override {
    NOISEVSL_RETURN_IF_ERROR(CheckNoForeignSymlinks(path));
    if (const int fault = Fault(EnvOp::kCreateDirs); fault != 0)
      return Status::IoError(path + ": cannot create directory: " + ErrnoText(fault));
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec) return Status::IoError(path + ": cannot create directory: " + ec.message());
    return Status::Ok();
  }

  bool FileExists(const std::string& path) override { return std::filesystem::exists(path); }

  Status RemoveFile(const std::string& path) override {
    if (const int fault = Fault(EnvOp::kRemove); fault != 0)
      return Status::IoError(path + ": cannot remove: " + ErrnoText(fault));
    std::error_code ec;
    std::filesystem::remove(path, ec);
    if (ec) return Status::IoError(path + ": cannot remove: " + ec.message());
    return Status::Ok();
  }

  Status RemoveTree(const std::string& path) override {
    if (const int fault = Fault(EnvOp::kRemove); fault != 0)
      return Status::IoError(path + ": cannot remove: " + ErrnoText(fault));
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
    if (ec) return Status::IoError(path + ": cannot remove: " + ec.message());
    return Status::Ok();
  }

  double NowSeconds() override {
    using Clock = std::chrono::steady_clock;
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  }

 private:
  // The errno an injected fault makes the next `op` fail with; 0 = none (common/fault_env.h).
  int Fault(EnvOp op) { return hook_ == nullptr ? 0 : hook_(op, context_); }

  EnvFaultHook hook_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace

Status CheckNoForeignSymlinks(const std::string& path) {
  const uid_t me = ::geteuid();
  std::filesystem::path prefix;
  for (const std::filesystem::path& part : std::filesystem::path(path)) {
    const std::filesystem::path parent = prefix.empty() ? std::filesystem::path(".") : prefix;
    prefix /= part;
    if (part == "/" || part == "." || part == "..") continue;
    struct stat st {};
    if (::lstat(prefix.c_str(), &st) != 0) break;  // the rest does not exist yet
    if (!S_ISLNK(st.st_mode) || st.st_uid == me || st.st_uid == 0) continue;
    // Someone else's link: harmless where only the folder's owner can create entries
    // (a site's /scratch link in /), planted where others may write (a shared output folder).
    struct stat dir {};
    if (::stat(parent.c_str(), &dir) != 0) continue;
    const bool others_write = (dir.st_mode & (S_IWGRP | S_IWOTH)) != 0;
    if (!others_write) continue;
    return Status::IoError(fmt::format(
        "{}: {} is a symbolic link owned by another user (uid {}) in a folder others can write; "
        "refusing to follow it",
        path, prefix.string(), st.st_uid));
  }
  return Status::Ok();
}

Result<int> CreateFreshFile(const std::string& path) {
  NOISEVSL_RETURN_IF_ERROR(CheckNoForeignSymlinks(path));
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    if (errno != EEXIST) return Status::IoError(path + ": cannot create: " + ErrnoText(errno));
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      return Status::IoError(path + ": cannot create: is a folder");
    }
    // An old file, or a symlink / hard link planted at the name: unlink the name only.
    if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
      return Status::IoError(path + ": cannot replace: " + ErrnoText(errno));
    }
  }
  return Status::IoError(path + ": cannot create: the name keeps reappearing");
}

std::unique_ptr<Env> NewPosixEnv(EnvFaultHook hook, void* context) {
  return std::make_unique<PosixEnv>(hook, context);
}

Env* Env::Default() {
  static PosixEnv env;
  return &env;
}

}  // namespace noisevsl
