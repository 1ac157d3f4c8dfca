// The libsumo implementation of sim::Simulator (SUMO 1.15, in this process; one simulation
// per process). Sensing, actuation and what is read from SUMO how often: docs/simulation.md.
//   - every step: Edge::getLastStepVehicleIDs(E1) and, per vehicle on E1, getSpeed and
//     getAcceleration (stability, E1 entries = first step a vehicle is on E1, with the
//     spot speed then); exits from E1 = vehicles gone from E1 whose road is now E2;
//     Simulation counters (teleports, collisions, emergency stops, departed, arrived) and
//     getArrivedIDList (to forget arrived vehicles).
//   - per vehicle once, on entry to E1: type id (→ CNOSSOS category), speed factor, length.
//   - every receiver sample: Edge::getLastStepVehicleIDs(E2), getPosition, getSpeed.
//   - actuation: Edge::setMaxSpeed(E1, E2) for the passenger limit; HGV-group vehicles in
//     E1 ∪ E2 get Vehicle::setSpeedFactor(sf0 · min(1, v_hgv / v_lane)) on entry and on
//     every limit change (no hard cap; the warm-up edge keeps its baseline limit).
// libsumo exceptions are caught here and returned as Status::External.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/sim/simulator.h"

namespace noisevsl::sim {

// One gantry's zones as SUMO edges (network::GantryLayout): E1's and E2's edges in driving
// order, the junctions between E1's edges (a vehicle on their internal edges is still on
// E1), the junction between E1 and E2, and (roads) the induction loops at the end of E2
// that report its exits (the corridor: none; its routes end at the end of E2).
struct GantryZoneEdges {
  std::vector<std::string> e1, e2;
  std::vector<std::string> e1_junctions;
  std::string gantry_junction;
  std::vector<std::string> end_loops;
};

struct SumoStartOptions {
  std::string config_file;                // the .sumocfg
  std::vector<GantryZoneEdges> gantries;  // in driving order, at least one
  // Count sections in order: each one's induction loops (one per lane, CountLoopIds).
  std::vector<std::vector<std::string>> count_loops;
  std::vector<std::string> mainline;  // a road's mainline edges in order (MainlineState)
  std::uint32_t seed = 1;
  double step_length_s = 1;
  std::array<config::LimitGroup, acoustics::kCategories> groups{};
  // vType id → CNOSSOS category (sim::CategoryFromTypeId); called once per vehicle.
  std::function<std::optional<acoustics::Category>(std::string_view type_id)> category_of;
  std::vector<std::string> extra_args;  // appended to the SUMO command line
  // How limits reach vehicles (control/params.h ActuationSpec, docs/simulation.md).
  control::ActuationSpec actuation;
};

// Starts SUMO (restores std::cout's format state afterwards). Errors: kExternal with
// SUMO's message. The returned simulator closes SUMO when destroyed.
Result<std::unique_ptr<Simulator>> StartSumo(const SumoStartOptions& options);

}  // namespace noisevsl::sim
