// noisevsl config check FILE | config show [FILE] | config canonical [FILE]
#include <fmt/core.h>

#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"

namespace noisevsl::cli {

Action AddConfigCommand(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("config", "Validate or print a TOML configuration");
  cmd->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  CLI::App* check =
      cmd->add_subcommand("check", "Validate FILE: prints \"ok <hash>\" or every error (exit 2)");
  check->add_option("FILE", *file, "configuration file")->required();
  auto show_file = std::make_shared<std::string>();
  CLI::App* show = cmd->add_subcommand(
      "show",
      "Print the embedded default configuration (configs/paper.toml), or FILE's normalised values");
  show->add_option("FILE", *show_file, "configuration file (default: the embedded paper.toml)");
  auto canon_file = std::make_shared<std::string>();
  CLI::App* canon = cmd->add_subcommand(
      "canonical",
      "Print the canonical key=value text the hash is computed from (default: embedded)");
  canon->add_option("FILE", *canon_file, "configuration file");

  return [=]() -> int {
    if (check->parsed()) {
      auto s = config::LoadScenario(*file, Env::Default());
      if (!s.ok()) {
        std::fflush(stdout);
        fmt::print(stderr, "{}\n", TerminalSafe(s.status().message()));
        return s.status().ExitCode();
      }
      fmt::print("ok {}\n", s->hash);
      return exit_code::kOk;
    }
    if (show->parsed() && show_file->empty()) {
      fmt::print("{}", embedded::PaperConfigToml());
      return exit_code::kOk;
    }
    const std::string& path = show->parsed() ? *show_file : *canon_file;
    auto s = config::LoadScenario(path, Env::Default());
    if (!s.ok()) {
      fmt::print(stderr, "{}\n", TerminalSafe(s.status().message()));
      return s.status().ExitCode();
    }
    fmt::print("# {} hash {}\n{}", s->source_name, s->hash, config::CanonicalText(*s));
    return exit_code::kOk;
  };
}

}  // namespace noisevsl::cli
