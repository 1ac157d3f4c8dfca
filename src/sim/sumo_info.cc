#include "noisevsl/sim/sumo_info.h"

#include <libsumo/libsumo.h>

namespace noisevsl::sim {

std::string LinkedSumoVersion() { return libsumo::Simulation::getVersion().second; }

}  // namespace noisevsl::sim
