// The libsumo floor of bench/overhead.sh (docs/performance.md): SUMO driven in-process
// through libsumo exactly as noisevsl drives it — the same start options, one
// Simulation::step() per step to the configuration's end — and nothing else: no reads,
// no control, no outputs. What this costs over the `sumo` binary is libsumo's own price;
// what `noisevsl run` costs over this is noisevsl's.
//   noisevsl_libsumo_floor CONFIG.sumocfg SEED STEP_LENGTH_S
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <libsumo/libsumo.h>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s CONFIG.sumocfg SEED STEP_LENGTH_S\n", argv[0]);
    return 2;
  }
  try {
    libsumo::Simulation::start({"sumo", "-c", argv[1], "--seed", argv[2], "--step-length", argv[3], "--no-step-log",
                                "true", "--no-warnings", "true", "--duration-log.disable", "true",
                                "--xml-validation", "never"});
    const double end_s = libsumo::Simulation::getEndTime();
    long steps = 0;
    while (libsumo::Simulation::getTime() < end_s - 1e-9) {
      libsumo::Simulation::step();
      ++steps;
    }
    libsumo::Simulation::close();
    std::printf("%ld steps\n", steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
