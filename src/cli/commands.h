// Subcommands of the noisevsl program. Each Add*Command registers its options on the
// root app and returns the action to run when that subcommand was chosen. Actions
// return the process exit code (0 ok, 2 user error; see Status::ExitCode).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/sim/backend.h"

namespace noisevsl::cli {

using Action = std::function<int()>;

Action AddEmissionCommand(CLI::App& root);     // emission_cmd.cc
Action AddPropagationCommand(CLI::App& root);  // propagation_cmd.cc
Action AddControlCommand(CLI::App& root);      // control_cmd.cc
Action AddReportCommand(CLI::App& root);       // report_cmd.cc
Action AddConfigCommand(CLI::App& root);       // config_cmd.cc: check / print the default
Action AddDemandCommand(CLI::App& root);       // demand_cmd.cc: demand stations FILE
// Without SUMO (NOISEVSL_WITH_SUMO off) these two exit 2: built without SUMO.
Action AddRunCommand(CLI::App& root);         // run_cmd.cc: one (scenario, seed)
Action AddExperimentCommand(CLI::App& root);  // experiment_cmd.cc: all runs in parallel
Action AddPlanCommand(CLI::App& root);        // plan_cmd.cc: manifest and job scripts
Action AddCollectCommand(CLI::App& root);     // collect_cmd.cc: calibration, summary, report
Action AddSweepCommand(CLI::App& root);       // sweep_cmd.cc: a grid of configurations
// Prints "noisevsl <command>: <message>" (terminal-safe) to stderr after flushing stdout and
// returns the status's exit code: every command's one way to fail. fail.cc.
int Fail(std::string_view command, const Status& s);

// The options that choose an experiment's runs, shared by `experiment` and `plan`:
// --config, --out, --seeds, --scenarios, --force. fail.cc.
struct RunSelection {
  std::string config;  // "" = the embedded configs/paper.toml
  std::string out;
  int seeds = 0;  // 0 = every seed of experiment.seeds
  std::vector<std::string> scenarios;
  bool force = false;
};
void AddRunSelectionOptions(CLI::App* cmd, RunSelection* s, const std::string& out_help,
                            bool out_required);

// The libsumo backend (sim/sumo_backend.h), or nullptr when built without SUMO (run_cmd.cc).
sim::SimulatorBackend* SumoBackendOrNull();

// The whole text of a JSON case: the file `input`, or stdin for "-" (source_name becomes
// "<stdin>"). More than max_bytes is refused ("longer than N bytes: not <what>") unread
// (file) or at the first excess chunk (stdin). input_cmd.cc.
Result<std::string> ReadCaseInput(const std::string& input, std::size_t max_bytes,
                                  std::string_view what, std::string* source_name);

}  // namespace noisevsl::cli
