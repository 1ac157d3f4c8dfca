// The libsumo SimulatorBackend: SUMO files by netconvert (sim/sumo_files.h), libsumo
// linked in (sim/sumo_simulator.h), one simulation per process. Only built with SUMO
// (NOISEVSL_WITH_SUMO); src/sim/sumo_backend.cc, sumo_simulator.cc and sumo_info.cc are
// the only files that include libsumo.
#pragma once

#include "noisevsl/sim/backend.h"

namespace noisevsl::sim {

// The process-wide libsumo backend.
SimulatorBackend& SumoBackend();

}  // namespace noisevsl::sim
