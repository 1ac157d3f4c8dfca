// Facts about the SUMO installation noisevsl is linked against (libsumo).
#pragma once

#include <string>

namespace noisevsl::sim {

// "SUMO 1.15.0" as reported by libsumo (no simulation needs to run).
std::string LinkedSumoVersion();

}  // namespace noisevsl::sim
