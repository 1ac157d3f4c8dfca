#include "cli/commands.h"

#include <fmt/core.h>

namespace noisevsl::cli {

// PLACEHOLDER: replaced by the subsystem's owner.
Action AddConfigCommand(CLI::App& root) {
  root.add_subcommand("config", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "noisevsl config: not implemented yet\n");
    return 70;
  };
}

}  // namespace noisevsl::cli
