// The CLI's shared failure path and run-selection options (commands.h).
#include <fmt/core.h>

#include <cstdio>

#include "cli/commands.h"
#include "noisevsl/common/text.h"

namespace noisevsl::cli {

int Fail(std::string_view command, const Status& s) {
  std::fflush(stdout);
  fmt::print(stderr, "noisevsl {}: {}\n", command, TerminalSafe(s.message()));
  return s.ExitCode();
}

void AddRunSelectionOptions(CLI::App* cmd, RunSelection* s, const std::string& out_help,
                            bool out_required) {
  cmd->add_option("--config", s->config,
                  "Configuration TOML (default: the embedded configs/paper.toml)");
  CLI::Option* out = cmd->add_option("--out", s->out, out_help);
  if (out_required) out->required();
  cmd->add_option("--seeds", s->seeds, "Use only the first N seeds of experiment.seeds")
      ->check(CLI::Range(1, 1000000));  // PositiveNumber's message shows a 300-digit bound
  cmd->add_option("--scenarios", s->scenarios,
                  "Only these scenarios (comma-separated; a controller scenario pulls in the "
                  "calibration scenario)")
      ->delimiter(',');
  cmd->add_flag("--force", s->force,
                "If DIR holds another configuration's results, delete its runs and start anew");
}

}  // namespace noisevsl::cli
