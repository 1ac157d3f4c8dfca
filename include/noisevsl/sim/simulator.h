// Simulator: the narrow interface between the run loop and a microscopic traffic
// simulator (paper §III-A: warm-up, E1 perception/adjustment, E2 evaluation). The run
// loop (run/run_loop.h) needs nothing more than this, so the loop, the receiver and
// the stability metrics are tested without SUMO against ScriptedSimulator; StartSumo
// (sim/sumo_simulator.h) is the libsumo implementation. Units: s, m, m/s, m/s², km/h.
// What is read from SUMO how often: docs/simulation.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/traffic/estimator.h"
#include "noisevsl/traffic/vehicle.h"

namespace noisevsl::sim {

enum class Zone : std::uint8_t { kE1, kE2 };

// Cumulative event counts since the start of the simulation.
struct Counters {
  std::int64_t teleports = 0;         // vehicles that started a teleport
  std::int64_t collisions = 0;        // colliding vehicles, summed over steps
  std::int64_t emergency_brakes = 0;  // vehicles braking harder than their decel, summed
  std::int64_t inserted = 0;          // departed vehicles
  std::int64_t arrived = 0;
  std::int64_t unmapped_classes = 0;  // vehicles whose type maps to no CNOSSOS category
};

// Fixed geometry of the corridor the simulator runs (x along the driving direction).
struct CorridorGeometry {
  double e1_start_m = 1000, e2_start_m = 2000, e2_end_m = 3000;
  double centreline_y_m = 0;  // y of the carriageway centreline
};

// Cumulative sums since the start of the simulation over the vehicles on E1 and E2 (SUMO:
// read with the E2 samples, weighted by the time between them; the fake: every step), from
// the simulator's own emission model (SUMO: HBEFA per vehicle type,
// docs/simulation.md §Emissions): mass emitted (mg) and distance driven (m). All zero when
// the simulator models no emissions.
struct ZoneTotals {
  double co2_mg = 0, nox_mg = 0, pm10_mg = 0;
  double vehicle_m = 0;  // Σ over steps and vehicles of speed × step length
};

// One mainline edge (network::Layout::mainline) at the last step: the vehicles on it, their
// mean speed (m/s; 0 without vehicles) and their CO2 emission rate (mg/s; 0 when the
// simulator models no emissions).
struct EdgeState {
  int vehicles = 0;
  double mean_speed_mps = 0;
  double co2_mg_per_s = 0;
};

class Simulator {
 public:
  virtual ~Simulator() = default;
  // Advances one step.
  virtual Status Step() = 0;
  // Simulation time (s since start) after the last Step.
  [[nodiscard]] virtual double TimeS() const = 0;
  // The gantries the simulator drives, each with its zones E1 and E2 (in driving order;
  // the corridor: one). Every per-zone call below names its gantry, 0 ≤ gantry < this; a
  // gantry beyond it has no vehicles and refuses limits.
  [[nodiscard]] virtual std::size_t gantry_count() const { return 1; }
  // Appends the vehicles that entered the gantry's E1 during the last step(s) since the
  // previous call: time of the step they were first seen on E1, category, speed then (km/h).
  virtual void TakeE1Entries(std::size_t gantry, std::vector<traffic::Observation>* out) = 0;
  // Appends the handles of vehicles that left the gantry's E1 onto its E2 since the
  // previous call.
  virtual void TakeE1Exits(std::size_t gantry, std::vector<int>* out) = 0;
  // Appends the handles of vehicles that left the gantry's zone at the end of E2 during the
  // last step(s) since the previous call (default: none reported).
  virtual void TakeE2Exits(std::size_t gantry, std::vector<int>* out) {
    (void)gantry;
    (void)out;
  }
  // The gantry's E1 + E2 emission and distance sums since the start (default: zero).
  [[nodiscard]] virtual ZoneTotals zone_totals(std::size_t gantry) const {
    (void)gantry;
    return {};
  }
  // Replaces *out with the vehicles now on the gantry's `zone` (reuses its capacity).
  virtual void VehiclesOn(std::size_t gantry, Zone zone,
                          std::vector<traffic::VehicleSample>* out) = 0;
  // Speed limits of the gantry's zone (E1 and E2): passenger group via the lane limit,
  // HGV group via each vehicle's speed factor (docs/simulation.md §Actuation).
  virtual Status SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) = 0;
  // Count sections (network::Layout::counts, in order; the corridor: none): replaces *out
  // with the categories of the vehicles that crossed section `section` since the previous
  // call (default: no sections).
  // Replaces *out with the state of every mainline edge of a road, in driving order
  // (default, and the corridor: none).
  virtual void MainlineState(std::vector<EdgeState>* out) { out->clear(); }
  [[nodiscard]] virtual std::size_t count_sections() const { return 0; }
  virtual void TakePassages(std::size_t section, std::vector<acoustics::Category>* out) {
    (void)section;
    out->clear();
  }
  [[nodiscard]] virtual Counters counters() const = 0;
  // Name of the vehicle behind a handle ("" if unknown); not for hot paths.
  [[nodiscard]] virtual std::string VehicleName(int handle) const = 0;
};

// ---- A scripted fake for tests ------------------------------------------------------

// A scripted vehicle enters E1 (x = e1_start_m) at enter_s and drives along the centreline
// at min(free_speed_mps, its group's current limit) on E1 and E2 (instant speed changes;
// acceleration = Δv/Δt), leaving at e2_end_m.
struct ScriptedVehicle {
  acoustics::Category category = acoustics::Category::k1;
  double enter_s = 0;
  double free_speed_mps = 30;
  double lateral_offset_m = 0;  // y relative to the centreline
};

struct LimitCall {
  double time_s, pass_kmh, hgv_kmh;
};

class ScriptedSimulator final : public Simulator {
 public:
  ScriptedSimulator(CorridorGeometry geometry, std::vector<ScriptedVehicle> vehicles,
                    std::array<traffic::LimitGroup, acoustics::kCategories> groups,
                    double step_length_s);
  Status Step() override;
  [[nodiscard]] double TimeS() const override { return time_s_; }
  void TakeE1Entries(std::size_t gantry, std::vector<traffic::Observation>* out) override;
  void TakeE1Exits(std::size_t gantry, std::vector<int>* out) override;
  void TakeE2Exits(std::size_t gantry, std::vector<int>* out) override;
  [[nodiscard]] ZoneTotals zone_totals(std::size_t gantry) const override {
    return gantry == 0 ? totals_ : ZoneTotals{};
  }
  void VehiclesOn(std::size_t gantry, Zone zone, std::vector<traffic::VehicleSample>* out) override;
  Status SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) override;
  [[nodiscard]] Counters counters() const override { return counters_; }
  [[nodiscard]] std::string VehicleName(int handle) const override;

  [[nodiscard]] const std::vector<LimitCall>& limit_calls() const { return limit_calls_; }
  // As the SUMO adapter's [control.actuation] mode = "gantry": a vehicle takes the limits in
  // force when it enters E1 and keeps them (default: every vehicle follows the current
  // limits, the lane mode). The fake's HGVs always drive min(free speed, HGV limit).
  void set_gantry(bool gantry) { gantry_ = gantry; }
  // Emission rates (mg/s per vehicle on E1 or E2, by CNOSSOS category) the fake reports in
  // zone_totals(); default zero. Distance is always summed.
  struct EmissionRates {
    double co2_mg_s = 0, nox_mg_s = 0, pm10_mg_s = 0;
  };
  void set_emission_rates(std::array<EmissionRates, acoustics::kCategories> rates) {
    rates_ = rates;
  }

 private:
  struct State {
    double x_m = 0, speed_mps = 0, accel_mps2 = 0;
    bool active = false, done = false;
    double pass_kmh = 0, hgv_kmh = 0;  // limits taken at E1 (gantry mode)
  };
  [[nodiscard]] double LimitMps(acoustics::Category c) const;
  [[nodiscard]] double LimitMps(acoustics::Category c, const State& s) const;
  bool gantry_ = false;

  CorridorGeometry geo_;
  std::vector<ScriptedVehicle> vehicles_;  // sorted by enter_s
  std::vector<State> state_;
  std::array<traffic::LimitGroup, acoustics::kCategories> groups_;
  double dt_;
  double time_s_ = 0;
  double pass_kmh_ = 1e9, hgv_kmh_ = 1e9;
  std::vector<traffic::Observation> entries_;
  std::vector<int> exits_;
  std::vector<int> e2_exits_;
  std::array<EmissionRates, acoustics::kCategories> rates_{};
  ZoneTotals totals_;
  std::vector<LimitCall> limit_calls_;
  Counters counters_;
};

}  // namespace noisevsl::sim
