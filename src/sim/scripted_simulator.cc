// ScriptedSimulator: a deterministic fake traffic simulator for SUMO-free tests.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "noisevsl/sim/simulator.h"

namespace noisevsl::sim {

ScriptedSimulator::ScriptedSimulator(CorridorGeometry geometry,
                                     std::vector<ScriptedVehicle> vehicles,
                                     std::array<traffic::LimitGroup, acoustics::kCategories> groups,
                                     double step_length_s)
    : geo_(geometry), vehicles_(std::move(vehicles)), groups_(groups), dt_(step_length_s) {
  std::stable_sort(
      vehicles_.begin(), vehicles_.end(),
      [](const ScriptedVehicle& a, const ScriptedVehicle& b) { return a.enter_s < b.enter_s; });
  state_.resize(vehicles_.size());
}

double ScriptedSimulator::LimitMps(acoustics::Category c) const {
  const double kmh =
      groups_[acoustics::Index(c)] == traffic::LimitGroup::kHgv ? hgv_kmh_ : pass_kmh_;
  return kmh / 3.6;
}

double ScriptedSimulator::LimitMps(acoustics::Category c, const State& s) const {
  if (!gantry_) return LimitMps(c);
  const double kmh =
      groups_[acoustics::Index(c)] == traffic::LimitGroup::kHgv ? s.hgv_kmh : s.pass_kmh;
  return kmh / 3.6;
}

Status ScriptedSimulator::Step() {
  time_s_ += dt_;
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    const ScriptedVehicle& v = vehicles_[i];
    State& s = state_[i];
    if (s.done) continue;
    if (!s.active) {
      if (v.enter_s > time_s_) continue;
      s.active = true;
      s.pass_kmh = pass_kmh_;  // the sign at the start of E1
      s.hgv_kmh = hgv_kmh_;
      ++counters_.inserted;
      s.x_m = geo_.e1_start_m + (time_s_ - v.enter_s) * v.free_speed_mps;  // free run so far
      s.speed_mps = std::min(v.free_speed_mps, LimitMps(v.category, s));
      s.accel_mps2 = 0;
      entries_.push_back({time_s_, v.category, s.speed_mps * 3.6});
      continue;
    }
    const double speed = std::min(v.free_speed_mps, LimitMps(v.category, s));
    s.accel_mps2 = (speed - s.speed_mps) / dt_;
    s.speed_mps = speed;
    const double before = s.x_m;
    s.x_m += speed * dt_;
    if (before < geo_.e2_start_m && s.x_m >= geo_.e2_start_m && s.x_m < geo_.e2_end_m) {
      exits_.push_back(static_cast<int>(i));
    }
    if (s.x_m >= geo_.e2_end_m) {
      s.done = true;
      s.active = false;
      ++counters_.arrived;
      e2_exits_.push_back(static_cast<int>(i));
    }
  }
  // Zone totals over the vehicles on E1 and E2 after the step (as SUMO's edge sums).
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    const State& s = state_[i];
    if (!s.active || s.x_m < geo_.e1_start_m || s.x_m >= geo_.e2_end_m) continue;
    const EmissionRates& r = rates_[acoustics::Index(vehicles_[i].category)];
    totals_.co2_mg += r.co2_mg_s * dt_;
    totals_.nox_mg += r.nox_mg_s * dt_;
    totals_.pm10_mg += r.pm10_mg_s * dt_;
    totals_.vehicle_m += s.speed_mps * dt_;
  }
  return Status::Ok();
}

void ScriptedSimulator::TakeE2Exits(std::size_t gantry, std::vector<int>* out) {
  if (gantry != 0) return;
  out->insert(out->end(), e2_exits_.begin(), e2_exits_.end());
  e2_exits_.clear();
}

void ScriptedSimulator::TakeE1Entries(std::size_t gantry, std::vector<traffic::Observation>* out) {
  if (gantry != 0) return;
  out->insert(out->end(), entries_.begin(), entries_.end());
  entries_.clear();
}

void ScriptedSimulator::TakeE1Exits(std::size_t gantry, std::vector<int>* out) {
  if (gantry != 0) return;
  out->insert(out->end(), exits_.begin(), exits_.end());
  exits_.clear();
}

void ScriptedSimulator::VehiclesOn(std::size_t gantry, Zone zone,
                                   std::vector<traffic::VehicleSample>* out) {
  out->clear();
  if (gantry != 0) return;
  const double lo = zone == Zone::kE1 ? geo_.e1_start_m : geo_.e2_start_m;
  const double hi = zone == Zone::kE1 ? geo_.e2_start_m : geo_.e2_end_m;
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    const State& s = state_[i];
    if (!s.active || s.x_m < lo || s.x_m >= hi) continue;
    traffic::VehicleSample v;
    v.handle = static_cast<int>(i);
    v.category = vehicles_[i].category;
    v.speed_mps = s.speed_mps;
    if (zone == Zone::kE1) {
      v.accel_mps2 = s.accel_mps2;
    } else {
      v.x_m = s.x_m;
      v.y_m = geo_.centreline_y_m + vehicles_[i].lateral_offset_m;
    }
    out->push_back(v);
  }
}

Status ScriptedSimulator::SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) {
  if (gantry != 0) return Status::InvalidInput(fmt::format("SetLimits: no gantry {}", gantry));
  if (!(pass_kmh > 0) || !(hgv_kmh > 0))
    return Status::InvalidInput("SetLimits: limits must be > 0");
  pass_kmh_ = pass_kmh;
  hgv_kmh_ = hgv_kmh;
  limit_calls_.push_back({time_s_, pass_kmh, hgv_kmh});
  return Status::Ok();
}

std::string ScriptedSimulator::VehicleName(int handle) const { return fmt::format("v{}", handle); }

}  // namespace noisevsl::sim
