// How limits reach SUMO's vehicles ([control.actuation], docs/simulation.md §Actuation), on
// real libsumo runs of the default demand's morning (07:00-07:45, static limits):
// - every vehicle on E1 and E2 carries the speed factor its mode gives it, and drives no
//   faster on E2 than the speed that factor means: lane mode, passenger group by the lane
//   limit and HGVs by sf0 · min(1, hgv/pass) (`factor`) or min(sf0, hgv/pass) (`cap`);
//   gantry mode, the lane limit stays as built and each vehicle's factor is its desired
//   speed under the limits shown at the sign over that lane limit;
// - what the modes are for (paper Fig. 6, docs/results.md): in lane mode cars see the lower
//   limit ahead and enter E1 already slowed, in gantry mode they enter at the approach speed;
//   `cap` HGVs drive faster than `factor` HGVs under a 100/80 km/h limit.
// One libsumo simulation per process: each run happens in a forked child, which writes
// what it saw to a JSON file for the parent.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "noisevsl/config/scenario.h"
#include "noisevsl/sim/simulator.h"
#include "noisevsl/sim/sumo_files.h"
#include "noisevsl/sim/sumo_simulator.h"
#include "testing/fixtures.h"
#include "testing/sumo_loop.h"

namespace noisevsl::sim {
namespace {

struct Case {
  const char* name;
  const char* mode;       // control.actuation.mode
  const char* hgv_limit;  // control.actuation.hgv_limit
  double pass_kmh, hgv_kmh;
};

std::string Toml(const Case& c) {
  return fmt::format(R"(
[control.target]
calibrate = "config"
[control.actuation]
mode = "{}"
hgv_limit = "{}"
[evaluation]
start_h = 7.0
duration_h = 0.75
discard_h = 0.25
[[scenarios]]
name = "SX"
kind = "static"
pass_kmh = {}
hgv_kmh = {}
)",
                     c.mode, c.hgv_limit, c.pass_kmh, c.hgv_kmh);
}

struct Seen {
  int checks = 0;             // (vehicle on E1 or E2, step) pairs checked
  int factor_violations = 0;  // speed factor ≠ the mode's
  int speed_violations = 0;   // on E2 faster than the mode's desired speed
  int lane_violations = 0;    // E1/E2 lane limit ≠ the mode's
  double built_lane_kmh = 0;
  double car_entry_kmh_sum = 0, hgv_e2_kmh_sum = 0;
  int car_entries = 0, hgv_e2 = 0;
  std::string first_violation;
};

class ActuationChecker final : public test::ForwardingSimulator {
 public:
  ActuationChecker(std::unique_ptr<Simulator> inner, const config::Scenario& sc,
                   const SumoFiles& files)
      : ForwardingSimulator(std::move(inner)),
        groups_(sc.control.groups),
        gantry_(sc.control.actuation.mode == control::ActuationMode::kGantry),
        cap_(sc.control.actuation.hgv_limit == control::HgvLimitMode::kCap),
        e1_(files.ids.e1_edge),
        e2_(files.ids.e2_edge) {
    // As built by netconvert from corridor.entry_speed_kmh (rounded to 0.01 m/s).
    seen_.built_lane_kmh = lane_kmh_ = libsumo::Lane::getMaxSpeed(e1_ + "_0") * 3.6;
  }

  Status Step() override {
    NOISEVSL_RETURN_IF_ERROR(ForwardingSimulator::Step());
    if (pass_kmh_ <= 0) return Status::Ok();  // no limits shown yet
    try {
      for (const std::string& id : libsumo::Simulation::getDepartedIDList()) {
        const auto c = CategoryFromTypeId(libsumo::Vehicle::getTypeID(id));
        if (!c) continue;
        vehicles_[id] = {libsumo::Vehicle::getSpeedFactor(id),
                         groups_[acoustics::Index(*c)] == config::LimitGroup::kHgv};
      }
      for (const std::string& id : libsumo::Simulation::getArrivedIDList()) vehicles_.erase(id);
      const double want_lane_mps = (gantry_ ? lane_kmh_ : pass_kmh_) / 3.6;
      for (const std::string* edge : {&e1_, &e2_}) {
        const double lane_mps = libsumo::Lane::getMaxSpeed(*edge + "_0");
        if (std::abs(lane_mps - want_lane_mps) > 1e-9) {
          ++seen_.lane_violations;
          Note(fmt::format("t = {} s: {} lane limit {} km/h", TimeS(), *edge, lane_mps * 3.6));
        }
        for (const std::string& id : libsumo::Edge::getLastStepVehicleIDs(*edge)) {
          const auto it = vehicles_.find(id);
          if (it == vehicles_.end()) continue;  // departed before the limits were shown
          Check(id, it->second, *edge == e2_);
        }
      }
    } catch (const std::exception& e) {
      return Status::External(e.what());
    }
    return Status::Ok();
  }
  void TakeE1Entries(std::size_t gantry, std::vector<traffic::Observation>* out) override {
    const std::size_t from = out->size();
    ForwardingSimulator::TakeE1Entries(gantry, out);
    for (std::size_t i = from; i < out->size(); ++i) {
      if (groups_[acoustics::Index((*out)[i].category)] == config::LimitGroup::kHgv) continue;
      seen_.car_entry_kmh_sum += (*out)[i].speed_kmh;
      ++seen_.car_entries;
    }
  }
  Status SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) override {
    pass_kmh_ = pass_kmh;
    hgv_kmh_ = hgv_kmh;
    return ForwardingSimulator::SetLimits(gantry, pass_kmh, hgv_kmh);
  }

  [[nodiscard]] const Seen& seen() const { return seen_; }

 private:
  struct Vehicle {
    double sf0 = 1;
    bool hgv = false;
  };

  // The speed (km/h) a vehicle of own factor sf0 wants in the zone, and the factor SUMO must
  // hold for it: lane mode against the current lane limit, gantry mode against the lane limit
  // as built.
  [[nodiscard]] double DesiredKmh(const Vehicle& v) const {
    if (!v.hgv) return v.sf0 * pass_kmh_;
    return cap_ ? std::min(v.sf0 * pass_kmh_, hgv_kmh_) : v.sf0 * std::min(pass_kmh_, hgv_kmh_);
  }

  void Check(const std::string& id, const Vehicle& v, bool on_e2) {
    ++seen_.checks;
    const double want_factor = DesiredKmh(v) / (gantry_ ? lane_kmh_ : pass_kmh_);
    const double factor = libsumo::Vehicle::getSpeedFactor(id);
    if (std::abs(factor - want_factor) > 1e-12 * want_factor) {
      ++seen_.factor_violations;
      Note(fmt::format("t = {} s: {} speed factor {} instead of {}", TimeS(), id, factor,
                       want_factor));
    }
    if (!on_e2) return;
    const double kmh = libsumo::Vehicle::getSpeed(id) * 3.6;
    if (kmh > DesiredKmh(v) * (1 + 1e-9)) {
      ++seen_.speed_violations;
      Note(fmt::format("t = {} s: {} on E2 at {:.2f} km/h above {:.2f}", TimeS(), id, kmh,
                       DesiredKmh(v)));
    }
    if (v.hgv) {
      seen_.hgv_e2_kmh_sum += kmh;
      ++seen_.hgv_e2;
    }
  }
  void Note(std::string what) {
    if (seen_.first_violation.empty()) seen_.first_violation = std::move(what);
  }

  std::array<config::LimitGroup, acoustics::kCategories> groups_;
  bool gantry_, cap_;
  std::string e1_, e2_;
  double lane_kmh_ = 0;
  double pass_kmh_ = -1, hgv_kmh_ = -1;
  std::unordered_map<std::string, Vehicle> vehicles_;  // departed after the limits were shown
  Seen seen_;
};

Status CheckedRun(const Case& c, const std::string& dir, const std::string& result_file) {
  std::unique_ptr<ActuationChecker> sim;
  NOISEVSL_RETURN_IF_ERROR(
      test::RunWithSumo(Toml(c), dir,
                        [&sim](std::unique_ptr<Simulator> adapter, const config::Scenario& sc,
                               const SumoFiles& files) -> Simulator* {
                          sim = std::make_unique<ActuationChecker>(std::move(adapter), sc, files);
                          return sim.get();
                        }));
  const Seen& s = sim->seen();
  const nlohmann::json j = {
      {"checks", s.checks},
      {"factor_violations", s.factor_violations},
      {"speed_violations", s.speed_violations},
      {"lane_violations", s.lane_violations},
      {"built_lane_kmh", s.built_lane_kmh},
      {"car_entry_kmh", s.car_entries > 0 ? s.car_entry_kmh_sum / s.car_entries : 0.0},
      {"hgv_e2_kmh", s.hgv_e2 > 0 ? s.hgv_e2_kmh_sum / s.hgv_e2 : 0.0},
      {"first_violation", s.first_violation}};
  test::WriteFile(result_file, j.dump());
  return Status::Ok();
}

nlohmann::json RunCase(const Case& c) {
  ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
  test::TempDir dir;
  const std::string result_file = dir.path() + "/seen.json";
  if (!test::InChild([&] { return CheckedRun(c, dir.path(), result_file); })) return nullptr;
  return nlohmann::json::parse(test::ReadFile(result_file));
}

void ExpectConsistent(const Case& c, const nlohmann::json& j) {
  ASSERT_FALSE(j.is_null()) << c.name << ": the run failed";
  EXPECT_GT(j.at("checks").get<int>(), 10000) << c.name << ' ' << j.dump();
  EXPECT_EQ(j.at("factor_violations").get<int>(), 0) << c.name << ' ' << j.dump();
  EXPECT_EQ(j.at("speed_violations").get<int>(), 0) << c.name << ' ' << j.dump();
  EXPECT_EQ(j.at("lane_violations").get<int>(), 0) << c.name << ' ' << j.dump();
  EXPECT_NEAR(j.at("built_lane_kmh").get<double>(), 100.0, 0.02) << c.name;  // entry_speed_kmh
}

TEST(Actuation, LaneDriversBrakeBeforeTheZoneGantryDriversInIt) {
  const Case lane{"lane", "lane", "factor", 80, 60};
  const Case gantry{"gantry", "gantry", "factor", 80, 60};
  const Case gantry_cap{"gantry cap", "gantry", "cap", 80, 60};
  const nlohmann::json jl = RunCase(lane), jg = RunCase(gantry), jgc = RunCase(gantry_cap);
  ExpectConsistent(lane, jl);
  ExpectConsistent(gantry, jg);
  ExpectConsistent(gantry_cap, jgc);
  if (HasFailure()) return;
  RecordProperty("lane", jl.dump());
  RecordProperty("gantry", jg.dump());
  // The approach is signed 100 km/h: a car that reacts at the sign enters E1 near sf0 · 100,
  // one that sees the 80 km/h lane ahead near sf0 · 80 (the means differ by about 20 · sf0
  // in free flow; denser traffic narrows it).
  const double lane_kmh = jl.at("car_entry_kmh").get<double>();
  const double gantry_kmh = jg.at("car_entry_kmh").get<double>();
  EXPECT_GT(gantry_kmh, lane_kmh + 5) << "lane " << lane_kmh << ", gantry " << gantry_kmh;
}

TEST(Actuation, CappedHgvsDriveTheLimitFactorHgvsAFractionOfIt) {
  const Case factor{"factor", "lane", "factor", 100, 80};
  const Case cap{"cap", "lane", "cap", 100, 80};
  const nlohmann::json jf = RunCase(factor), jc = RunCase(cap);
  ExpectConsistent(factor, jf);
  ExpectConsistent(cap, jc);
  if (HasFailure()) return;
  RecordProperty("factor", jf.dump());
  RecordProperty("cap", jc.dump());
  // factor: sf0 · 80 (a conservative 0.95 driver at 76); cap: min(sf0 · 100, 80), 80 for
  // every HGV with sf0 >= 0.8.
  const double factor_kmh = jf.at("hgv_e2_kmh").get<double>();
  const double cap_kmh = jc.at("hgv_e2_kmh").get<double>();
  EXPECT_GT(cap_kmh, factor_kmh + 1) << "factor " << factor_kmh << ", cap " << cap_kmh;
  EXPECT_LE(cap_kmh, 80.0);
}

}  // namespace
}  // namespace noisevsl::sim
