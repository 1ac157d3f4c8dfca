#include "noisevsl/common/subprocess.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <utility>

#include "noisevsl/common/cancel.h"
#include "noisevsl/common/text.h"

extern char** environ;

namespace noisevsl {
namespace {

std::mutex g_timeout_mu;
double g_timeout_s = kDefaultToolTimeout_s;
std::string g_timeout_source = "the default tool time limit";

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool IsExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// The file execve will run, searched on PATH as execvp does; errno-style code on failure.
int Resolve(const std::string& name, std::string* path) {
  if (name.empty()) return ENOENT;
  if (name.find('/') != std::string::npos) {
    *path = name;
    return 0;
  }
  const char* env_path = std::getenv("PATH");
  const std::string dirs = env_path != nullptr ? env_path : "/usr/local/bin:/usr/bin:/bin";
  int err = ENOENT;
  std::size_t pos = 0;
  while (pos <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', pos), dirs.size());
    std::string candidate(colon > pos ? std::string_view(dirs).substr(pos, colon - pos)
                                      : std::string_view("."));
    pos = colon + 1;
    candidate.push_back('/');
    candidate += name;
    if (IsExecutableFile(candidate)) {
      *path = candidate;
      return 0;
    }
    if (::access(candidate.c_str(), F_OK) == 0) err = EACCES;
  }
  return err;
}

// First and last half of the output, with a marker of what was cut in between.
class BoundedOutput {
 public:
  explicit BoundedOutput(std::size_t max) : half_(std::max<std::size_t>(max / 2, 1)) {}
  void Append(const char* p, std::size_t n) {
    if (head_.size() < half_) {
      const std::size_t take = std::min(n, half_ - head_.size());
      head_.append(p, take);
      p += take;
      n -= take;
    }
    if (n == 0) return;
    tail_.append(p, n);
    if (tail_.size() > 2 * half_) {
      cut_ += tail_.size() - half_;
      tail_.erase(0, tail_.size() - half_);
    }
  }
  std::string Take() {
    if (tail_.size() > half_) {
      cut_ += tail_.size() - half_;
      tail_.erase(0, tail_.size() - half_);
    }
    if (cut_ == 0) return head_ + tail_;
    return head_ + fmt::format("\n[... {} bytes of output not kept ...]\n", cut_) + tail_;
  }

 private:
  std::size_t half_;
  std::string head_, tail_;
  std::size_t cut_ = 0;
};

std::string SignalName(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", sig);
}

// Installs the cancel handlers for the lifetime of the object if nobody has.
class ScopedCancelHandlers {
 public:
  ScopedCancelHandlers() : installed_here_(!CancelSignalHandlersInstalled()) {
    if (installed_here_) InstallCancelSignalHandlers();
  }
  ~ScopedCancelHandlers() {
    if (installed_here_) RestoreCancelSignalHandlers();
  }
  ScopedCancelHandlers(const ScopedCancelHandlers&) = delete;
  ScopedCancelHandlers& operator=(const ScopedCancelHandlers&) = delete;

 private:
  bool installed_here_;
};

// Child side, between fork and exec: async-signal-safe calls only.
[[noreturn]] void ExecChild(const char* path, char* const* argv, char* const* envp, const char* cwd,
                            int null_fd, int out_fd, int err_pipe, pid_t parent) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  // Any failure (redirection, folder, exec) leaves its errno; execve returns only then.
  const bool redirected = ::dup2(null_fd, STDIN_FILENO) >= 0 &&
                          ::dup2(out_fd, STDOUT_FILENO) >= 0 && ::dup2(out_fd, STDERR_FILENO) >= 0;
  if (redirected && (cwd == nullptr || ::chdir(cwd) == 0)) ::execve(path, argv, envp);
  const int err = errno;
  (void)!::write(err_pipe, &err, sizeof err);
  ::_exit(127);
}

bool Reap(pid_t pid, int* status, bool block) {
  for (;;) {
    const pid_t r = ::waitpid(pid, status, block ? 0 : WNOHANG);
    if (r == pid) return true;
    if (r < 0 && errno == EINTR) continue;
    return false;
  }
}

}  // namespace

void SetToolTimeout(double seconds, std::string source) {
  std::lock_guard<std::mutex> lock(g_timeout_mu);
  g_timeout_s = seconds;
  g_timeout_source = std::move(source);
}

double ToolTimeoutS() {
  std::lock_guard<std::mutex> lock(g_timeout_mu);
  return g_timeout_s;
}

bool IsToolTimeout(const Status& status) {
  return status.code() == StatusCode::kExternal &&
         status.message().find(" did not finish within ") != std::string::npos;
}

std::string ToolOutputForMessage(std::string_view output, std::size_t max_chars) {
  while (!output.empty() &&
         (output.back() == '\n' || output.back() == '\r' || output.back() == ' ')) {
    output.remove_suffix(1);
  }
  if (output.size() <= max_chars) return EscapeInput(output, max_chars);
  std::string_view tail = output.substr(output.size() - max_chars);
  while (!tail.empty() && (static_cast<unsigned char>(tail.front()) & 0xC0) == 0x80)
    tail.remove_prefix(1);
  return "..." + EscapeInput(tail, max_chars);
}

namespace {

// Everything the child needs, built before fork (no allocation after it). Filled in place:
// argv and envp point into the stores.
struct ChildImage {
  std::vector<std::string> argv_store, env_store;
  std::vector<char*> argv, envp;
};

void BuildChildImage(const ToolRun& run, ChildImage& image) {
  image.argv_store = run.argv;
  image.argv.reserve(image.argv_store.size() + 1);
  for (std::string& a : image.argv_store) image.argv.push_back(a.data());
  image.argv.push_back(nullptr);
  for (const std::string& e : run.default_env) {
    const std::string var = e.substr(0, e.find('='));
    if (std::getenv(var.c_str()) == nullptr) image.env_store.push_back(e);
  }
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) image.envp.push_back(*e);
  for (std::string& e : image.env_store) image.envp.push_back(e.data());
  image.envp.push_back(nullptr);
}

// /dev/null for the child's stdin, and the output and exec-error pipes (CLOEXEC).
struct ChildFds {
  int null_fd = -1;
  int out[2] = {-1, -1};
  int err[2] = {-1, -1};
  void CloseAll() {
    for (int* fd : {&null_fd, &out[0], &out[1], &err[0], &err[1]}) {
      if (*fd >= 0) ::close(*fd);
      *fd = -1;
    }
  }
};

Status OpenChildFds(const std::string& name, ChildFds& fds) {
  fds.null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fds.null_fd < 0) return Status::IoError(fmt::format("/dev/null: {}", std::strerror(errno)));
  if (::pipe2(fds.out, O_CLOEXEC) != 0 || ::pipe2(fds.err, O_CLOEXEC) != 0) {
    const int err = errno;
    fds.CloseAll();
    return Status::IoError(
        fmt::format("cannot create a pipe for {}: {}", name, std::strerror(err)));
  }
  return Status::Ok();
}

// exec failed? The error pipe closes at exec (CLOEXEC) or carries the errno (0: it ran).
int ExecError(int err_fd) {
  int exec_err = 0;
  for (;;) {
    const ssize_t n = ::read(err_fd, &exec_err, sizeof exec_err);
    if (n < 0 && errno == EINTR) continue;
    if (n != static_cast<ssize_t>(sizeof exec_err)) exec_err = 0;
    break;
  }
  return exec_err;
}

// What is left in the pipe, without waiting for a grandchild that keeps it open.
void DrainOutput(int out_fd, BoundedOutput& output) {
  ::fcntl(out_fd, F_SETFL, ::fcntl(out_fd, F_GETFL) | O_NONBLOCK);
  char buf[4096];
  for (;;) {
    const ssize_t r = ::read(out_fd, buf, sizeof buf);
    if (r > 0) {
      output.Append(buf, static_cast<std::size_t>(r));
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    break;
  }
}

enum class Stop { kNone, kTimeout, kCancel };

// Reads the tool's output until it exits (its wait status in *ws); past timeout_s (> 0) or
// on a cancel request its process group gets SIGTERM, kToolKillGrace_s later SIGKILL.
// Closes out_fd. A signal wins over a time-out that is already being handled.
Stop Supervise(pid_t pid, int out_fd, double timeout_s, BoundedOutput& output, int* ws) {
  const double start = Now();
  Stop stop = Stop::kNone;
  double term_sent_at = 0;
  bool killed = false;
  for (;;) {
    double wait_s = 0.1;
    if (stop == Stop::kNone && timeout_s > 0)
      wait_s = std::min(wait_s, std::max(0.0, start + timeout_s - Now()));
    const int wait_ms = static_cast<int>(wait_s * 1000.0) + 1;
    if (out_fd >= 0) {
      pollfd p{out_fd, POLLIN, 0};
      if (::poll(&p, 1, wait_ms) > 0) {
        char buf[4096];
        const ssize_t r = ::read(out_fd, buf, sizeof buf);
        if (r > 0) {
          output.Append(buf, static_cast<std::size_t>(r));
        } else if (r == 0 || (errno != EINTR && errno != EAGAIN)) {
          ::close(out_fd);
          out_fd = -1;
        }
      }
    } else {
      // Output closed: the tool is exiting. Short naps, so its end is seen at once (a tool
      // is run once per run or figure: no busy loop, no 100 ms added to each).
      ::poll(nullptr, 0, std::min(wait_ms, 2));  // returns early on a signal (EINTR)
    }
    if (Reap(pid, ws, false)) break;
    const Stop want = CancelRequested()                             ? Stop::kCancel
                      : timeout_s > 0 && Now() - start >= timeout_s ? Stop::kTimeout
                                                                    : Stop::kNone;
    if (stop == Stop::kNone && want != Stop::kNone) {
      ::kill(-pid, SIGTERM);
      term_sent_at = Now();
    }
    if (want == Stop::kCancel || stop == Stop::kNone) stop = want;
    if (stop != Stop::kNone && !killed && Now() - term_sent_at >= kToolKillGrace_s) {
      ::kill(-pid, SIGKILL);
      killed = true;
    }
  }
  if (out_fd >= 0) {
    DrainOutput(out_fd, output);
    ::close(out_fd);
  }
  return stop;
}

}  // namespace

Result<ToolResult> RunTool(const ToolRun& run) {
  if (run.argv.empty()) return Status::Internal("RunTool: no program");
  const std::string& name = run.argv[0];
  double timeout_s = run.timeout_s;
  std::string timeout_source;
  if (timeout_s < 0) {
    std::lock_guard<std::mutex> lock(g_timeout_mu);
    timeout_s = g_timeout_s;
    timeout_source = g_timeout_source;
  }
  const auto cannot_run = [&](int err) {
    std::string msg = fmt::format("cannot run {}: {}", name, std::strerror(err));
    if (!run.not_found_hint.empty()) msg += " " + run.not_found_hint;
    return Status::External(std::move(msg));
  };
  std::string path;
  if (const int err = Resolve(name, &path); err != 0) return cannot_run(err);
  ChildImage image;
  BuildChildImage(run, image);
  ChildFds fds;
  NOISEVSL_RETURN_IF_ERROR(OpenChildFds(name, fds));
  ScopedCancelHandlers handlers;
  if (CancelRequested()) {
    fds.CloseAll();
    return Status::Cancelled(fmt::format("{} not started: interrupted", name));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ExecChild(path.c_str(), image.argv.data(), image.envp.data(),
              run.cwd.empty() ? nullptr : run.cwd.c_str(), fds.null_fd, fds.out[1], fds.err[1],
              parent);
  }
  const int fork_err = errno;
  const int out_fd = fds.out[0], err_fd = fds.err[0];
  fds.out[0] = fds.err[0] = -1;
  fds.CloseAll();  // the child's ends
  if (pid < 0) {
    ::close(out_fd);
    ::close(err_fd);
    return Status::IoError(fmt::format("cannot start {}: fork: {}", name, std::strerror(fork_err)));
  }
  ::setpgid(pid, pid);  // also in the child: whichever runs first
  const int exec_err = ExecError(err_fd);
  ::close(err_fd);
  if (exec_err != 0) {
    int ws = 0;
    (void)Reap(pid, &ws, true);
    ::close(out_fd);
    return cannot_run(exec_err);
  }

  BoundedOutput output(run.max_output_bytes);
  int ws = 0;
  const Stop stop = Supervise(pid, out_fd, timeout_s, output, &ws);
  ::kill(-pid, SIGKILL);  // nothing of the tool outlives it
  if (stop == Stop::kCancel) {
    const int sig = g_cancel_signal.load();
    return Status::Cancelled(fmt::format("{} stopped: interrupted{}", name,
                                         sig != 0 ? " by " + SignalName(sig) : std::string()));
  }
  if (stop == Stop::kTimeout) {
    return Status::External(
        fmt::format("{} did not finish within {:g} s{} and was stopped", name, timeout_s,
                    timeout_source.empty() ? std::string() : " (" + timeout_source + ")"));
  }
  ToolResult result;
  if (WIFEXITED(ws)) {
    result.exit_code = WEXITSTATUS(ws);
  } else if (WIFSIGNALED(ws)) {
    result.term_signal = WTERMSIG(ws);
    result.exit_code = 128 + result.term_signal;
  }
  result.output = output.Take();
  return result;
}

}  // namespace noisevsl
