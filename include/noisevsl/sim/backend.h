// SimulatorBackend: how a run gets its simulator, injected so that the run loop, the
// runs and the experiment (experiment/) never include SUMO. sim/sumo_backend.h is the
// libsumo backend (the CLI passes it); tests pass a scripted one (ScriptedSimulator).
//
// A backend builds the simulator's input files once (per experiment, or per `noisevsl
// run`), checks the tools that built them, and starts one simulation per run process.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/sim/simulator.h"
#include "noisevsl/sim/sumo_files.h"

namespace noisevsl::sim {

struct StartRequest {
  const config::Scenario* scenario = nullptr;
  const SumoFiles* files = nullptr;  // as WriteInputs built them
  std::uint32_t seed = 1;
};

class SimulatorBackend {
 public:
  virtual ~SimulatorBackend() = default;
  // The simulator and its release, for run.json ("SUMO 1.15.0").
  virtual std::string Version() = 0;
  // Writes the input files of the corridor, fleet and hourly demand (veh/h per category,
  // index acoustics::Index) into `dir` (created if missing). Errors as WriteSumoFiles.
  virtual Result<SumoFiles> WriteInputs(const config::Scenario& scenario,
                                        const std::vector<std::array<double, 5>>& hourly_vph,
                                        const std::string& dir, Env* env) = 0;
  // Checks that the tools that built `files` fit the simulator (kExternal otherwise).
  virtual Status CheckTools(const SumoFiles& files) = 0;
  // Starts one simulation in this process. Errors: kExternal.
  virtual Result<std::unique_ptr<Simulator>> Start(const StartRequest& request) = 0;
};

}  // namespace noisevsl::sim
