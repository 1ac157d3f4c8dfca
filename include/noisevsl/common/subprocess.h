// External tools (netconvert, gnuplot, `netconvert --version`): one way to run them.
//
// RunTool forks and execs the program in its own process group with stdin /dev/null and
// stdout+stderr captured through a pipe into a bounded buffer (never a file in the output
// folder), and waits with a wall-clock limit:
//  - past the limit the whole group gets SIGTERM, then SIGKILL after kToolKillGrace_s,
//    and the result is kExternal naming the tool and the limit;
//  - a SIGINT/SIGTERM received by noisevsl meanwhile (common/cancel.h) ends the group the
//    same way and the result is kCancelled (exit 130), never a tool failure. If no cancel
//    handlers are installed, RunTool installs them for the wait and restores them after;
//  - the tool dies with noisevsl (PR_SET_PDEATHSIG = SIGKILL), and anything it left in
//    its group is killed when it exits.
// The tool gets no descriptor of noisevsl except 0, 1, 2 (everything noisevsl opens is
// O_CLOEXEC), so it cannot hold a folder lock (common/folder_lock.h).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl {

// Between SIGTERM and SIGKILL to a tool's group.
inline constexpr double kToolKillGrace_s = 2.0;
// The tool time limit when nothing set another one.
inline constexpr double kDefaultToolTimeout_s = 600.0;

struct ToolRun {
  std::vector<std::string> argv;         // argv[0]: a path (with '/') or a name searched on PATH
  std::string cwd;                       // working directory; empty = inherited
  std::vector<std::string> default_env;  // "NAME=value", added only when NAME is not set
  double timeout_s = -1;                 // < 0: ToolTimeoutS(); 0: no limit
  std::size_t max_output_bytes =
      std::size_t{64} * 1024;  // kept of stdout+stderr (first and last half)
  std::string not_found_hint;  // appended to "cannot run X: ...", e.g. "(is SUMO installed?)"
};

struct ToolResult {
  int exit_code = 0;    // the exit status, or 128 + signal number
  int term_signal = 0;  // the signal that ended it, 0 if it exited
  std::string output;   // stdout and stderr interleaved, bounded as above (raw bytes)
};

// Errors: kExternal "cannot run X: <errno text> <hint>" (not found, not executable),
// kExternal "X did not finish within N s (<source>) and was stopped", kCancelled
// "X stopped: interrupted by SIGINT", kIoError for pipe/fork failures. A tool that ran
// and exited non-zero is NOT an error: see exit_code.
Result<ToolResult> RunTool(const ToolRun& run);

// True for RunTool's time-out error (kExternal "... did not finish within ...").
bool IsToolTimeout(const Status& status);

// The process-wide default limit and where it came from ("experiment.tool_timeout_s",
// "--tool-timeout"), named in time-out messages. 0 = no limit.
void SetToolTimeout(double seconds, std::string source);
double ToolTimeoutS();

// A tool's output for a one-line message: escaped (noisevsl::EscapeInput: no ESC, no
// control character, no newline), the last `max_chars` characters when longer.
std::string ToolOutputForMessage(std::string_view output, std::size_t max_chars = 400);

}  // namespace noisevsl
