#include "noisevsl/common/folder_lock.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "noisevsl/common/text.h"

namespace noisevsl {
namespace {

// "pid 123, experiment" from the lock file, or "" when it holds nothing readable.
std::string Holder(int fd) {
  char buf[128];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return {};
  std::string_view text(buf, static_cast<std::size_t>(n));
  text = text.substr(0, text.find('\n'));
  const std::size_t sp = text.find(' ');
  const std::string_view pid = text.substr(0, sp);
  if (pid.empty() || pid.find_first_not_of("0123456789") != std::string_view::npos) return {};
  std::string out = "pid " + std::string(pid);
  if (sp != std::string_view::npos) out += ", " + EscapeInput(text.substr(sp + 1), 20);
  return out;
}

}  // namespace

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

Result<FolderLock> FolderLock::Acquire(const std::string& dir, Mode mode,
                                       std::string_view command) {
  const std::string path = (dir.empty() ? std::string(".") : dir) + "/" + kLockFileName;
  bool writable = true;
  int fd =
      ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY, 0644);
  if (fd < 0 &&
      (errno == EACCES || errno == EROFS)) {  // another user's lock file, a read-only folder
    fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    writable = false;
  }
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) {
      struct stat st {};
      if (::stat(dir.c_str(), &st) != 0) return Status::NotFound(dir + ": no such folder");
      if (!S_ISDIR(st.st_mode)) return Status::InvalidInput(dir + ": is not a folder");
    }
    if (err == ELOOP)
      return Status::IoError(path + ": is a symbolic link; refusing to follow it (remove it)");
    return Status::IoError(
        fmt::format("{}: cannot open the folder lock: {}", path, std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::IoError(
        path + ": is not a regular file; refusing to use it as the folder lock (remove it)");
  }
  const int op = (mode == Mode::kExclusive ? LOCK_EX : LOCK_SH) | LOCK_NB;
  while (::flock(fd, op) != 0) {
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EWOULDBLOCK) {
      const std::string holder = Holder(fd);
      ::close(fd);
      return Status::InvalidInput(
          fmt::format("{}: in use by another noisevsl process{}; wait for it to end, or use "
                      "another folder (lock: {})",
                      dir, holder.empty() ? std::string() : " (" + holder + ")", path));
    }
    ::close(fd);
    return Status::IoError(fmt::format("{}: cannot lock: {}", path, std::strerror(err)));
  }
  // Record the holder, but only in our own file with no other name: a hard link planted
  // to a victim file must not be truncated.
  if (writable && st.st_uid == ::geteuid() && st.st_nlink == 1) {
    const std::string text = fmt::format("{} {}\n", ::getpid(), command);
    if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, text.data(), text.size(), 0);
  }
  return FolderLock(fd);
}

}  // namespace noisevsl
