#include "noisevsl/experiment/pool.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <string_view>

#include "noisevsl/common/env.h"

namespace noisevsl::experiment {
namespace {

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Writes all of `data` to fd (child side; retries on EINTR and short writes).
void WriteAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    data.remove_prefix(static_cast<size_t>(n));
  }
}

std::string Escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::string Unescape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      out += s[i + 1] == 'n' ? '\n' : s[i + 1];
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

Status FromCode(int code, std::string msg) {
  switch (static_cast<StatusCode>(code)) {
    case StatusCode::kOk:
      return Status::Ok();
    case StatusCode::kInvalidInput:
      return Status::InvalidInput(std::move(msg));
    case StatusCode::kNotFound:
      return Status::NotFound(std::move(msg));
    case StatusCode::kIoError:
      return Status::IoError(std::move(msg));
    case StatusCode::kExternal:
      return Status::External(std::move(msg));
    case StatusCode::kCancelled:
      return Status::Cancelled(std::move(msg));
    case StatusCode::kInternal:
    default:
      return Status::Internal(std::move(msg));
  }
}

[[noreturn]] void ChildMain(const ProcessPool::ChildFn& fn, int fd, pid_t parent,
                            const std::string& log_path) {
  // Die with the parent: a SIGKILLed experiment must not leave simulations running.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(137);
  if (!log_path.empty()) {
    // A fresh file: a symlink or hard link planted at the log's name is unlinked, never
    // written through (env.h CreateFreshFile).
    Result<int> log = CreateFreshFile(log_path);
    if (!log.ok()) {
      WriteAll(fd, fmt::format("X {} {}\n", static_cast<int>(StatusCode::kIoError),
                               Escape("cannot create log file: " + log.status().message())));
      ::_exit(3);
    }
    ::dup2(*log, STDOUT_FILENO);
    ::dup2(*log, STDERR_FILENO);
    ::close(*log);
  }
  const ProcessPool::ProgressFn progress = [fd](double value) {
    char line[64];
    const int n = std::snprintf(line, sizeof line, "P %.6f\n", value);
    if (n > 0) WriteAll(fd, std::string_view(line, static_cast<size_t>(n)));
  };
  Status status;
  try {
    status = fn(progress);
  } catch (const std::exception& e) {
    status = Status::Internal(std::string("uncaught exception: ") + e.what());
  } catch (...) {
    status = Status::Internal("uncaught exception of unknown type");
  }
  std::fflush(nullptr);
  WriteAll(fd, fmt::format("X {} {}\n", static_cast<int>(status.code()), Escape(status.message())));
  ::_exit(status.ExitCode());
}

}  // namespace

ProcessPool::~ProcessPool() {
  for (Child& c : children_) {
    ::kill(c.pid, SIGKILL);
    int ws = 0;
    while (::waitpid(c.pid, &ws, 0) < 0 && errno == EINTR) {
    }
    if (c.fd >= 0) ::close(c.fd);
  }
}

Result<int> ProcessPool::Start(const ChildFn& fn, const std::string& log_path, double time_limit_s,
                               std::string_view limit_name) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Status::IoError(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  // Nothing buffered may be written twice (once by the parent, once by the child).
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Status::IoError(std::string("cannot fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    for (const Child& c : children_) {
      if (c.fd >= 0) ::close(c.fd);
    }
    ChildMain(fn, fds[1], parent, log_path);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  Child child;
  child.id = next_id_++;
  child.pid = pid;
  child.fd = fds[0];
  child.time_limit_s = time_limit_s;
  child.limit_name = std::string(limit_name);
  child.deadline_s = time_limit_s > 0 ? NowS() + time_limit_s : 0;
  children_.push_back(std::move(child));
  return children_.back().id;
}

void ProcessPool::ReadFrom(Child& child) {
  char buf[4096];
  while (child.fd >= 0) {
    const ssize_t n = ::read(child.fd, buf, sizeof buf);
    if (n > 0) {
      child.buffer.append(buf, static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    ::close(child.fd);  // EOF or error
    child.fd = -1;
  }
  ParseLines(child);
}

void ProcessPool::ParseLines(Child& child) {
  size_t start = 0;
  for (size_t nl = child.buffer.find('\n'); nl != std::string::npos;
       nl = child.buffer.find('\n', start)) {
    const std::string_view line(child.buffer.data() + start, nl - start);
    start = nl + 1;
    if (line.size() >= 2 && line[0] == 'P' && line[1] == ' ') {
      child.progress = std::strtod(std::string(line.substr(2)).c_str(), nullptr);
      child.has_progress = true;
    } else if (line.size() >= 2 && line[0] == 'X' && line[1] == ' ') {
      const std::string_view rest = line.substr(2);
      const size_t sp = rest.find(' ');
      const int code = std::atoi(std::string(rest.substr(0, sp)).c_str());
      const std::string msg = sp == std::string_view::npos ? "" : Unescape(rest.substr(sp + 1));
      child.result = FromCode(code, msg);
      child.has_result = true;
    }
  }
  child.buffer.erase(0, start);
}

Status ProcessPool::ExitStatus(const Child& child, int ws) const {
  if (WIFSIGNALED(ws)) {
    const int sig = WTERMSIG(ws);
    if (sig == SIGKILL && child.timed_out && !killed_) {
      return Status::External(fmt::format(
          "ran longer than its time limit of {:g} s{} and was killed", child.time_limit_s,
          child.limit_name.empty() ? "" : " (" + child.limit_name + ")"));
    }
    if (sig == SIGKILL && killed_) return Status::Cancelled("killed after interrupt");
    return Status::Internal(
        fmt::format("crashed: killed by signal {} ({})", sig, ::strsignal(sig)));
  }
  const int code = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  if (child.has_result) {
    if (child.result.ok() && code != 0) {
      return Status::Internal(fmt::format("reported success but exited with code {}", code));
    }
    return child.result;
  }
  return Status::Internal(fmt::format("exited with code {} without reporting a result", code));
}

std::vector<ProcessPool::Event> ProcessPool::Wait(double timeout_s) {
  std::vector<Event> events;
  std::vector<pollfd> pfds;
  std::vector<size_t> index;
  bool waiting_for_reap = false;
  for (size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].fd >= 0) {
      pfds.push_back({children_[i].fd, POLLIN, 0});
      index.push_back(i);
    } else {
      waiting_for_reap = true;
    }
  }
  // Children past their time limit are killed; poll no longer than the nearest deadline.
  const double now = NowS();
  for (Child& c : children_) {
    if (c.deadline_s <= 0 || c.timed_out) continue;
    if (now >= c.deadline_s) {
      ::kill(c.pid, SIGKILL);
      c.timed_out = true;
    } else {
      timeout_s = std::min(timeout_s, c.deadline_s - now);
    }
  }
  int timeout_ms = static_cast<int>(timeout_s * 1000.0) + (timeout_s > 0 ? 1 : 0);
  if (waiting_for_reap && timeout_ms > 10) timeout_ms = 10;
  if (timeout_ms < 0) timeout_ms = 0;
  const int n = ::poll(pfds.data(), pfds.size(), timeout_ms);
  if (n > 0) {
    for (size_t k = 0; k < pfds.size(); ++k) {
      if (pfds[k].revents != 0) ReadFrom(children_[index[k]]);
    }
  }
  for (size_t i = 0; i < children_.size();) {
    Child& c = children_[i];
    int ws = 0;
    const pid_t r = ::waitpid(c.pid, &ws, WNOHANG);
    if (r == c.pid) {
      ReadFrom(c);      // what the child wrote just before exiting
      if (c.fd >= 0) {  // a grandchild may still hold the pipe; do not wait for it
        ::close(c.fd);
        c.fd = -1;
      }
      if (c.has_progress) events.push_back({Event::Kind::kProgress, c.id, c.progress, {}});
      events.push_back({Event::Kind::kExited, c.id, 0, ExitStatus(c, ws)});
      children_.erase(children_.begin() + static_cast<std::ptrdiff_t>(i));
      continue;
    }
    if (c.has_progress) {
      events.push_back({Event::Kind::kProgress, c.id, c.progress, {}});
      c.has_progress = false;
    }
    ++i;
  }
  return events;
}

void ProcessPool::SignalAll(int sig) {
  if (sig == SIGKILL) killed_ = true;
  for (const Child& c : children_) ::kill(c.pid, sig);
}

}  // namespace noisevsl::experiment
