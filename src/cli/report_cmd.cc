#include "cli/commands.h"

#include <fmt/core.h>

namespace noisevsl::cli {

// PLACEHOLDER: replaced by the subsystem's owner.
Action AddReportCommand(CLI::App& root) {
  root.add_subcommand("report", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "noisevsl report: not implemented yet\n");
    return 70;
  };
}

}  // namespace noisevsl::cli
