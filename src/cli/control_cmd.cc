#include "cli/commands.h"

#include <fmt/core.h>

namespace noisevsl::cli {

// PLACEHOLDER: replaced by the subsystem's owner.
Action AddControlCommand(CLI::App& root) {
  root.add_subcommand("control", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "noisevsl control: not implemented yet\n");
    return 70;
  };
}

}  // namespace noisevsl::cli
