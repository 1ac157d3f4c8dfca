#include "noisevsl/common/env.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace noisevsl {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

class PosixEnv final : public Env {
 public:
  Result<std::string> ReadFile(const std::string& path) override {
    // An ifstream opens a folder and reads it as empty, and a device such as /dev/zero
    // never ends: accept regular files and pipes only.
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(st)) return Status::InvalidInput(path + ": is a folder, not a file");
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
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return Status::IoError(path + ": cannot create: " + ErrnoText(errno));
    const char* p = contents.data();
    size_t left = contents.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        ::unlink(tmp.c_str());
        return Status::IoError(path + ": write failed: " + ErrnoText(err));
      }
      p += n;
      left -= static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      return Status::IoError(path + ": flush failed: " + ErrnoText(err));
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      return Status::IoError(path + ": rename failed: " + ErrnoText(err));
    }
    // Make the rename itself durable (a power cut right after must not lose the file).
    const std::string parent = std::filesystem::path(path).parent_path().string();
    const int dir_fd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd >= 0) {
      (void)::fsync(dir_fd);
      ::close(dir_fd);
    }
    return Status::Ok();
  }

  Status CreateDirs(const std::string& path) override {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec) return Status::IoError(path + ": cannot create directory: " + ec.message());
    return Status::Ok();
  }

  bool FileExists(const std::string& path) override { return std::filesystem::exists(path); }

  Status RemoveFile(const std::string& path) override {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    if (ec) return Status::IoError(path + ": cannot remove: " + ec.message());
    return Status::Ok();
  }

  double NowSeconds() override {
    using Clock = std::chrono::steady_clock;
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  }
};

}  // namespace

Env* Env::Default() {
  static PosixEnv env;
  return &env;
}

}  // namespace noisevsl
