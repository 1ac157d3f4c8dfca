#include "cli/commands.h"

#include <fmt/core.h>

namespace noisevsl::cli {

// PLACEHOLDER: replaced by the subsystem's owner.
Action AddEmissionCommand(CLI::App& root) {
  root.add_subcommand("emission", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "noisevsl emission: not implemented yet\n");
    return 70;
  };
}

}  // namespace noisevsl::cli
