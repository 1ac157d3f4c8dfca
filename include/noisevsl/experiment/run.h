// One simulation run: a (scenario, seed) pair of a Scenario, simulated with SUMO through
// libsumo in THIS process (libsumo allows one simulation per process), with the control
// tick split into explicit phases: sense → estimate → decide → actuate → step → account.
//
// Outputs (docs/outputs.md) go to RunRequest::out_dir; every file is written atomically
// and `run.json` is written LAST, so a folder with a valid run.json whose "ok" is true and
// whose "config_hash" matches is a complete run (the experiment's resume rule).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"

namespace noisevsl::experiment {

struct RunRequest {
  const config::Scenario* scenario = nullptr;
  std::string scenario_name;  // one of scenario->scenarios[].name
  std::uint32_t seed = 1;
  std::string out_dir;        // created if missing
  // L̄_p per period (order of control.target.periods) for controller scenarios; empty =
  // use the configuration's mean_level_dba.
  std::vector<double> period_means_dba;
  // Called now and then with simulated hours done (0..duration_h). May be empty.
  std::function<void(double sim_hours_done)> progress;
};

// Runs one simulation to completion. Errors: kInvalidInput (unknown scenario name, missing
// targets), kExternal (SUMO failed, netconvert failed, teleport storm), kIoError.
Status RunOne(const RunRequest& request);

// The simulated demand as RunOne builds it: veh/h per CNOSSOS category (index
// acoustics::Index) for each simulated hour from evaluation.start_h.
Result<std::vector<std::array<double, 5>>> SimulatedHourlyDemand(const config::Scenario& scenario);

// Experiment-level inputs: DIR/demand_hourly.csv (docs/outputs.md) and the SUMO files of
// the corridor and demand in DIR/sumo/ (open DIR/sumo/corridor.sumocfg in sumo-gui).
Status WriteExperimentInputs(const config::Scenario& scenario, const std::string& dir);

// Name of the folder of one run inside an experiment folder: "S2_seed3".
std::string RunDirName(const std::string& scenario_name, std::uint32_t seed);

}  // namespace noisevsl::experiment
