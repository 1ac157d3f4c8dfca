// ProcessPool: runs functions in forked child processes, one process per task, because
// libsumo allows only one simulation per process. The parent is a single-threaded event
// loop: Start() forks a child, Wait() multiplexes the children's report pipes with
// poll(2) and reaps them with waitpid(2).
//
// Child side: the child gets a progress callback that writes "P <hours>\n" lines to a
// pipe (never to the shared stdout), its stdout/stderr are redirected to a log file,
// it dies with the parent (PR_SET_PDEATHSIG = SIGKILL, so a SIGKILLed experiment leaves
// no orphaned simulations behind), and it ends with "X <code> <message>\n" and
// _exit(status.ExitCode()). A child that crashes (signal) or exits without that frame
// is reported as an internal error naming the signal or exit code. A child past its time
// limit is killed by the parent (libsumo runs in the child and cannot be interrupted
// cooperatively when a step hangs).
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl::experiment {

class ProcessPool {
 public:
  using ProgressFn = std::function<void(double value)>;
  using ChildFn = std::function<Status(const ProgressFn& progress)>;

  struct Event {
    enum class Kind { kProgress, kExited };
    Kind kind = Kind::kProgress;
    int id = 0;        // as returned by Start()
    double value = 0;  // kProgress: the last reported value
    Status status;     // kExited: the child's result
  };

  ProcessPool() = default;
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;
  // Kills (SIGKILL) and reaps children still running.
  ~ProcessPool();

  // Forks a child that runs fn. stdout/stderr of the child go to log_path (a fresh file,
  // env.h CreateFreshFile; empty = inherited). A child still running time_limit_s (> 0)
  // after Start is killed (SIGKILL) by Wait() and reported as kExternal "ran longer than
  // its time limit of N s (<limit_name>) and was killed". Returns the task id (0, 1, 2,
  // ...). Errors: kIoError (pipe, fork, log file).
  Result<int> Start(const ChildFn& fn, const std::string& log_path, double time_limit_s = 0,
                    std::string_view limit_name = {});

  // Waits up to timeout_s (returns early on events or EINTR) and returns the events:
  // at most one kProgress per child (its latest value) and one kExited per finished child.
  std::vector<Event> Wait(double timeout_s);

  // Sends sig to every running child. Children killed by a SIGKILL sent this way are
  // reported as kCancelled instead of crashed.
  void SignalAll(int sig);
  [[nodiscard]] int running() const { return static_cast<int>(children_.size()); }

 private:
  struct Child {
    int id = 0;
    pid_t pid = -1;
    int fd = -1;  // read end of the report pipe, -1 once closed
    std::string buffer;
    bool has_result = false;
    Status result;
    bool has_progress = false;
    double progress = 0;
    double time_limit_s = 0;
    std::string limit_name;
    double deadline_s = 0;   // steady clock; 0 = none
    bool timed_out = false;  // killed by Wait() at the deadline
  };
  void ReadFrom(Child& child);
  void ParseLines(Child& child);
  Status ExitStatus(const Child& child, int wait_status) const;

  std::vector<Child> children_;
  int next_id_ = 0;
  bool killed_ = false;  // SignalAll(SIGKILL) was used
};

}  // namespace noisevsl::experiment
