// noisevsl: command-line entry point. Parses the subcommand with CLI11 and runs it.
#include <cstdio>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "cli/commands.h"

int main(int argc, char** argv) {
  using noisevsl::cli::Action;
  CLI::App app{"noisevsl: noise-aware variable speed limit control (CNOSSOS-EU road noise + SUMO)"};
  app.set_version_flag("--version", std::string("noisevsl ") + NOISEVSL_VERSION);
  app.require_subcommand(1);

  std::vector<std::pair<CLI::App*, Action>> commands;
  auto add = [&](Action action) { commands.emplace_back(app.get_subcommands({}).back(), std::move(action)); };
  add(noisevsl::cli::AddEmissionCommand(app));
  add(noisevsl::cli::AddControlCommand(app));
  add(noisevsl::cli::AddReportCommand(app));
  add(noisevsl::cli::AddConfigCommand(app));
#ifdef NOISEVSL_WITH_SUMO
  add(noisevsl::cli::AddRunCommand(app));
  add(noisevsl::cli::AddExperimentCommand(app));
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One clear message, exit code 2 for every usage error.
    std::fflush(stdout);
    fmt::print(stderr, "noisevsl: {}\n", e.what());
    return 2;
  }
  for (auto& [sub, action] : commands) {
    if (sub->parsed()) return action();
  }
  return 2;
}
