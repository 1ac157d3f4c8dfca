// Vehicles as the traffic layer sees them: which speed limit a CNOSSOS category follows
// (passenger or HGV group, paper Table II) and one vehicle in a zone at one simulation
// step, as any simulator reports it (sim/simulator.h). Units: m, m/s, m/s².
#pragma once

#include <cstdint>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/traffic/params.h"  // LimitGroup

namespace noisevsl::traffic {

// One vehicle in a zone at the current step. `handle` is a small integer assigned by the
// simulator on the vehicle's entry to E1 (stable for the vehicle's life). Which fields are
// filled depends on the zone: E1 fills speed and acceleration (stability, every step);
// E2 fills the source position and speed (receiver and space-mean speed, every sample).
struct VehicleSample {
  int handle = -1;
  acoustics::Category category = acoustics::Category::k1;
  double x_m = 0, y_m = 0;  // E2 only: source position (vehicle centre), network coords
  double speed_mps = 0;
  double accel_mps2 = 0;  // E1 only
};

}  // namespace noisevsl::traffic
