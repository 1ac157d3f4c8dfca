// One simulation run: a (scenario, seed) pair of a Scenario, simulated in THIS process by
// the simulator a sim::SimulatorBackend starts (libsumo: one simulation per process; tests:
// a scripted one), with the control tick split into explicit phases: sense → estimate →
// decide → actuate → step → account. SUMO-free: the backend is injected.
//
// Inputs (demand, simulator files) are built once per experiment (BuildRunInputs, DIR/sumo/)
// and shared by its runs; a run without them (`noisevsl run`) builds its own.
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

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/profile.h"
#include "noisevsl/sim/backend.h"
#include "noisevsl/sim/sumo_files.h"

namespace noisevsl::run {

// What the runs of an experiment share, built once before they start.
struct RunInputs {
  std::vector<std::array<double, 5>> hourly_vph;  // SimulatedHourlyDemand
  demand::DemandAnomalies demand_anomalies;       // reported in every run.json
  sim::SumoFiles files;                           // the simulator's input files
};

// Builds the demand and the backend's input files into `sim_dir` (created if missing),
// then checks the backend's tools (CheckTools). Errors as BuildDemand, WriteInputs.
Result<RunInputs> BuildRunInputs(const config::Scenario& scenario, sim::SimulatorBackend& backend,
                                 const std::string& sim_dir, Env* env);

struct RunRequest {
  const config::Scenario* scenario = nullptr;
  std::string scenario_name;  // one of scenario->scenarios[].name
  std::uint32_t seed = 1;
  std::string out_dir;  // created if missing
  // L̄_p per period (order of control.target.periods) for controller scenarios; empty =
  // use the configuration's mean_level_dba.
  std::vector<double> period_means_dba;
  // Called now and then with simulated hours done (0..duration_h). May be empty.
  std::function<void(double sim_hours_done)> progress;
  sim::SimulatorBackend* backend = nullptr;  // required
  Env* env = nullptr;                        // required: every file goes through it
  // Built once for all runs (BuildRunInputs); nullptr = this run builds its own into
  // out_dir/sumo/. A run's replay files go to out_dir/sumo/ either way.
  const RunInputs* inputs = nullptr;
};

// Runs one simulation to completion. Errors: kInvalidInput (unknown scenario name, missing
// targets), kExternal (SUMO failed, netconvert failed, teleport storm), kIoError.
Status RunOne(const RunRequest& request);

// The simulated demand as RunOne builds it: veh/h per CNOSSOS category (index
// acoustics::Index) for each simulated hour from evaluation.start_h.
Result<std::vector<std::array<double, 5>>> SimulatedHourlyDemand(const config::Scenario& scenario,
                                                                 Env* env);

// Experiment-level inputs, once per experiment: DIR/demand_hourly.csv (docs/outputs.md) and
// the simulator's files of the corridor and demand in DIR/sumo/ (open
// DIR/sumo/corridor.sumocfg in sumo-gui), which every run of the experiment uses.
Result<RunInputs> WriteExperimentInputs(const config::Scenario& scenario, const std::string& dir,
                                        sim::SimulatorBackend& backend, Env* env);

// Name of the folder of one run inside an experiment folder: "S2_seed3".
std::string RunDirName(const std::string& scenario_name, std::uint32_t seed);

}  // namespace noisevsl::run
