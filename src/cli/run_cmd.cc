#ifdef NOISEVSL_WITH_SUMO
#include "cli/commands.h"

#include <fmt/core.h>

namespace noisevsl::cli {

// PLACEHOLDER: replaced by the subsystem's owner.
Action AddRunCommand(CLI::App& root) {
  root.add_subcommand("run", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "noisevsl run: not implemented yet\n");
    return 70;
  };
}

}  // namespace noisevsl::cli
#endif  // NOISEVSL_WITH_SUMO
