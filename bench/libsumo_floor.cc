// The libsumo floors of bench/overhead.sh (docs/performance.md): SUMO driven in-process
// through libsumo exactly as noisevsl drives it — the same start options, one
// Simulation::step() per step to the configuration's end — and nothing else (L), or with
// the reads noisevsl's metrics need and nothing done with them (L+reads, argument
// "reads"): every step the vehicle ids on E1 and each one's speed (stability), every
// 10 s the ids on E2 with position and speed (receiver). What L costs over the `sumo`
// binary is libsumo's own price; L+reads over L is the price of reading SUMO's vehicles
// through the libsumo API; `noisevsl run` over L+reads is noisevsl's own work.
//   noisevsl_libsumo_floor CONFIG.sumocfg SEED STEP_LENGTH_S [reads]
#include <libsumo/libsumo.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const bool reads = argc == 5 && std::strcmp(argv[4], "reads") == 0;
  if (argc != 4 && !reads) {
    std::fprintf(stderr, "usage: %s CONFIG.sumocfg SEED STEP_LENGTH_S [reads]\n", argv[0]);
    return 2;
  }
  try {
    libsumo::Simulation::start({"sumo", "-c", argv[1], "--seed", argv[2], "--step-length", argv[3],
                                "--no-step-log", "true", "--no-warnings", "true",
                                "--duration-log.disable", "true", "--xml-validation", "never"});
    const double end_s = libsumo::Simulation::getEndTime();
    long steps = 0;
    double checksum = 0;  // keeps the reads from being optimised away
    while (libsumo::Simulation::getTime() < end_s - 1e-9) {
      libsumo::Simulation::step();
      ++steps;
      if (!reads) continue;
      for (const std::string& id : libsumo::Edge::getLastStepVehicleIDs("E1")) {
        checksum += libsumo::Vehicle::getSpeed(id);
      }
      if (steps % 10 == 0) {
        for (const std::string& id : libsumo::Edge::getLastStepVehicleIDs("E2")) {
          checksum += libsumo::Vehicle::getPosition(id).x + libsumo::Vehicle::getSpeed(id);
        }
      }
    }
    libsumo::Simulation::close();
    std::printf("%ld steps, checksum %.6g\n", steps, checksum);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
