// The HGV limit holds over the whole controlled zone (issue #12, defect 2): an HGV keeps
// its capped speed factor sf0 · min(1, hgv/pass) from E1 through E2, also when a receiver
// sample finds its front on the 0.1 m internal junction edge between E1 and E2 (":n2_0"),
// where it is on neither edge. The run is the one a user makes (demand, SUMO files,
// StartSumo, RunLoop as RunOne builds them); a pass-through Simulator around the adapter
// reads each vehicle's own factor from SUMO when it departs and checks every HGV on E2
// after every step. One libsumo simulation per process: the run happens in a forked child,
// which writes its counts to a JSON file for the parent.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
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

// Morning peak ×1.5, cars 100 and HGVs 60 km/h, the receiver sampled every step (a legal
// configuration that makes the junction instants ten times as frequent as at 10 s).
constexpr const char* kToml = R"(
[control.target]
calibrate = "config"
[evaluation]
start_h = 7.0
duration_h = 1.5
discard_h = 0.25
sample_interval_s = 1.0
[demand]
scale = 1.5
source = "hourly"  # the A 4 study's demand (24 % HGVs), lane actuation: the defect's setting
day = "tue-thu"
[control.actuation]
mode = "lane"
[[scenarios]]
name = "SX"
kind = "static"
pass_kmh = 100.0
hgv_kmh = 60.0
)";

struct Counts {
  int hgv_junction_samples = 0;  // receiver samples with an HGV front on E1→E2's junction
  int hgv_e2_checks = 0;         // (HGV on E2, step) pairs checked
  int factor_violations = 0;     // speed factor on E2 ≠ sf0 · ratio
  int speed_violations = 0;      // speed on E2 > sf0 · hgv limit
  std::string first_violation;
};

// Forwards every call to the adapter and checks SUMO's state after it.
class CheckingSimulator final : public test::ForwardingSimulator {
 public:
  CheckingSimulator(std::unique_ptr<Simulator> inner, const config::Scenario& sc,
                    std::string e2_edge)
      : ForwardingSimulator(std::move(inner)), groups_(sc.control.groups), e2_(std::move(e2_edge)) {
    // The internal edges between E1 and E2 (":n2_0"), from E1's lanes' links.
    for (int lane = 0; lane < libsumo::Edge::getLaneNumber("E1"); ++lane) {
      for (const libsumo::TraCIConnection& link :
           libsumo::Lane::getLinks(fmt::format("E1_{}", lane)))
        if (!link.approachedInternal.empty())
          junction_edges_.insert(libsumo::Lane::getEdgeID(link.approachedInternal));
    }
  }

  Status Step() override {
    NOISEVSL_RETURN_IF_ERROR(ForwardingSimulator::Step());
    try {
      for (const std::string& id : libsumo::Simulation::getDepartedIDList()) {
        const auto c = CategoryFromTypeId(libsumo::Vehicle::getTypeID(id));
        if (c && groups_[acoustics::Index(*c)] == config::LimitGroup::kHgv)
          sf0_[id] = libsumo::Vehicle::getSpeedFactor(id);  // on the warm-up edge: its own
      }
      for (const std::string& id : libsumo::Simulation::getArrivedIDList()) sf0_.erase(id);
      for (const std::string& id : libsumo::Edge::getLastStepVehicleIDs(e2_)) {
        const auto it = sf0_.find(id);
        if (it == sf0_.end()) continue;
        ++counts_.hgv_e2_checks;
        const double factor = libsumo::Vehicle::getSpeedFactor(id);
        const double speed_mps = libsumo::Vehicle::getSpeed(id);
        const double want = it->second * ratio_;
        if (factor != want) {
          ++counts_.factor_violations;
          Note(fmt::format("t = {} s: {} on E2 with speed factor {} instead of {}", TimeS(), id,
                           factor, want));
        }
        if (speed_mps > it->second * hgv_kmh_ / 3.6 * (1 + 1e-9)) {
          ++counts_.speed_violations;
          Note(fmt::format("t = {} s: {} on E2 at {:.2f} km/h above sf0 · limit = {:.2f} km/h",
                           TimeS(), id, speed_mps * 3.6, it->second * hgv_kmh_));
        }
      }
    } catch (const std::exception& e) {
      return Status::External(e.what());
    }
    return Status::Ok();
  }
  void VehiclesOn(std::size_t gantry, Zone zone,
                  std::vector<traffic::VehicleSample>* out) override {
    if (zone == Zone::kE2) {
      for (const std::string& id : libsumo::Vehicle::getIDList()) {
        if (sf0_.count(id) != 0 && junction_edges_.count(libsumo::Vehicle::getRoadID(id)) != 0)
          ++counts_.hgv_junction_samples;
      }
    }
    ForwardingSimulator::VehiclesOn(gantry, zone, out);
  }
  Status SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) override {
    ratio_ = std::min(1.0, hgv_kmh / pass_kmh);
    hgv_kmh_ = hgv_kmh;
    return ForwardingSimulator::SetLimits(gantry, pass_kmh, hgv_kmh);
  }

  [[nodiscard]] const Counts& counts() const { return counts_; }

 private:
  void Note(std::string what) {
    if (counts_.first_violation.empty()) counts_.first_violation = std::move(what);
  }

  std::array<config::LimitGroup, acoustics::kCategories> groups_;
  std::string e2_;
  std::set<std::string> junction_edges_;
  std::unordered_map<std::string, double> sf0_;  // HGV-group vehicles in the network
  double ratio_ = 1, hgv_kmh_ = 1e9;
  Counts counts_;
};

// The run a user makes, with the checking wrapper around the adapter; counts to a file.
Status CheckedRun(const std::string& dir, const std::string& result_file) {
  std::unique_ptr<CheckingSimulator> sim;
  NOISEVSL_RETURN_IF_ERROR(test::RunWithSumo(
      kToml, dir,
      [&sim](std::unique_ptr<Simulator> adapter, const config::Scenario& sc,
             const SumoFiles& files) -> Simulator* {
        sim = std::make_unique<CheckingSimulator>(std::move(adapter), sc, files.ids.e2_edge);
        return sim.get();
      }));
  const Counts& c = sim->counts();
  const nlohmann::json j = {{"hgv_junction_samples", c.hgv_junction_samples},
                            {"hgv_e2_checks", c.hgv_e2_checks},
                            {"factor_violations", c.factor_violations},
                            {"speed_violations", c.speed_violations},
                            {"first_violation", c.first_violation}};
  test::WriteFile(result_file, j.dump());
  return Status::Ok();
}

TEST(HgvLimit, HoldsOnE2AfterAReceiverSampleOnTheJunction) {
  ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
  test::TempDir dir;
  const std::string result_file = dir.path() + "/counts.json";
  ASSERT_TRUE(test::InChild([&] { return CheckedRun(dir.path(), result_file); }));
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(result_file));
  RecordProperty("counts", j.dump());
  // The run must reach the situation of the defect, or it proves nothing.
  EXPECT_GE(j.at("hgv_junction_samples").get<int>(), 1) << j.dump();
  EXPECT_GT(j.at("hgv_e2_checks").get<int>(), 10000) << j.dump();
  EXPECT_EQ(j.at("factor_violations").get<int>(), 0) << j.dump();
  EXPECT_EQ(j.at("speed_violations").get<int>(), 0) << j.dump();
}

}  // namespace
}  // namespace noisevsl::sim
