// noisevsl: command-line entry point. Parses the subcommand with CLI11 and runs it.
#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "noisevsl/common/text.h"

namespace {

int Main(int argc, char** argv) {
  using noisevsl::cli::Action;
  CLI::App app{"noisevsl: noise-aware variable speed limit control (CNOSSOS-EU road noise + SUMO)"};
  app.set_version_flag("--version", std::string("noisevsl ") + NOISEVSL_VERSION);
  app.require_subcommand(1);

  std::vector<std::pair<CLI::App*, Action>> commands;
  auto add = [&](Action action) {
    commands.emplace_back(app.get_subcommands({}).back(), std::move(action));
  };
  add(noisevsl::cli::AddEmissionCommand(app));
  add(noisevsl::cli::AddPropagationCommand(app));
  add(noisevsl::cli::AddControlCommand(app));
  add(noisevsl::cli::AddReportCommand(app));
  add(noisevsl::cli::AddConfigCommand(app));
  add(noisevsl::cli::AddDemandCommand(app));
  add(noisevsl::cli::AddRunCommand(app));
  add(noisevsl::cli::AddExperimentCommand(app));
  add(noisevsl::cli::AddPlanCommand(app));
  add(noisevsl::cli::AddCollectCommand(app));
  add(noisevsl::cli::AddSweepCommand(app));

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
    // CLI11 says only "A subcommand is required" for a misspelt one: name it.
    CLI::App* cur = &app;
    for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
      const auto subs = cur->get_subcommands({});
      if (subs.empty()) break;
      const auto it = std::find_if(subs.begin(), subs.end(),
                                   [&](CLI::App* s) { return s->get_name() == argv[i]; });
      if (it != subs.end()) {
        cur = *it;
        continue;
      }
      std::string names;
      for (const CLI::App* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
      fmt::print(
          stderr,
          "noisevsl: unknown subcommand \"{}\" (expected one of: {}; see noisevsl {}--help)\n",
          noisevsl::EscapeInput(argv[i]), names, cur == &app ? "" : cur->get_name() + " ");
      return noisevsl::exit_code::kUsage;
    }
    fmt::print(stderr, "noisevsl: {}\n",
               noisevsl::EscapeInput(e.what(), 500));  // CLI11 echoes argv raw
    return noisevsl::exit_code::kUsage;
  }
  for (auto& [sub, action] : commands) {
    if (!sub->parsed()) continue;
    // stdout on a full disk (or closed): fmt::print throws, or the buffered bytes fail at
    // the final flush. Either way: one message and exit 3, never a silent exit 0.
    int rc = 0;
    try {
      rc = action();
    } catch (const std::system_error& e) {  // fmt::print on a failing stdout
      if (!std::ferror(stdout)) throw;
      std::clearerr(stdout);
      fmt::print(stderr, "noisevsl: cannot write to stdout: {}\n", e.code().message());
      return noisevsl::exit_code::kIo;
    }
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      // An earlier failed write leaves only the error flag: errno is 0 then ("Success").
      const int err = errno != 0 ? errno : EIO;
      if (rc == 0) {
        fmt::print(stderr, "noisevsl: cannot write to stdout: {}\n", std::strerror(err));
        rc = 3;
      }
    }
    return rc;
  }
  return noisevsl::exit_code::kUsage;
}

}  // namespace

// Nothing escapes main: an exception no command handled is an internal error (exit 70,
// docs/errors.md), reported once and escaped.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "noisevsl: internal error: %s\n",
                 noisevsl::EscapeInput(e.what(), 500).c_str());
  } catch (...) {
    std::fprintf(stderr, "noisevsl: internal error: unknown exception\n");
  }
  return noisevsl::exit_code::kInternal;
}
