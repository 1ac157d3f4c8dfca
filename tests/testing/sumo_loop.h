// Test helpers for checks of the libsumo adapter inside a real run: RunWithSumo does what
// RunOne does (src/run/run.cc: demand, SUMO files, StartSumo, RunLoop) for the last
// scenario of a TOML text, with a caller's checking Simulator around the adapter;
// ForwardingSimulator forwards every call so a check overrides only what it inspects;
// InChild runs a body in a forked child (libsumo holds one simulation per process).
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/run/run.h"
#include "noisevsl/run/run_loop.h"
#include "noisevsl/sim/simulator.h"
#include "noisevsl/sim/sumo_files.h"
#include "noisevsl/sim/sumo_simulator.h"

namespace noisevsl::test {

class ForwardingSimulator : public sim::Simulator {
 public:
  explicit ForwardingSimulator(std::unique_ptr<sim::Simulator> inner) : inner_(std::move(inner)) {}
  Status Step() override { return inner_->Step(); }
  [[nodiscard]] double TimeS() const override { return inner_->TimeS(); }
  [[nodiscard]] std::size_t gantry_count() const override { return inner_->gantry_count(); }
  void TakeE1Entries(std::size_t gantry, std::vector<traffic::Observation>* out) override {
    inner_->TakeE1Entries(gantry, out);
  }
  void TakeE1Exits(std::size_t gantry, std::vector<int>* out) override {
    inner_->TakeE1Exits(gantry, out);
  }
  void TakeE2Exits(std::size_t gantry, std::vector<int>* out) override {
    inner_->TakeE2Exits(gantry, out);
  }
  [[nodiscard]] sim::ZoneTotals zone_totals(std::size_t gantry) const override {
    return inner_->zone_totals(gantry);
  }
  void VehiclesOn(std::size_t gantry, sim::Zone zone,
                  std::vector<traffic::VehicleSample>* out) override {
    inner_->VehiclesOn(gantry, zone, out);
  }
  Status SetLimits(std::size_t gantry, double pass_kmh, double hgv_kmh) override {
    return inner_->SetLimits(gantry, pass_kmh, hgv_kmh);
  }
  [[nodiscard]] sim::Counters counters() const override { return inner_->counters(); }
  [[nodiscard]] std::string VehicleName(int handle) const override {
    return inner_->VehicleName(handle);
  }

 private:
  std::unique_ptr<sim::Simulator> inner_;
};

// Builds the checking simulator around the started adapter; the caller owns it.
using WrapAdapter =
    std::function<sim::Simulator*(std::unique_ptr<sim::Simulator> adapter,
                                  const config::Scenario& scenario, const sim::SumoFiles& files)>;

inline Status RunWithSumo(const std::string& toml, const std::string& dir,
                          const WrapAdapter& wrap) {
  auto sc = config::ParseScenario(toml, "sumo_loop_test.toml", NOISEVSL_SOURCE_DIR, Env::Default());
  if (!sc.ok()) return sc.status();
  auto model = acoustics::EmissionModel::Create(sc->acoustics.coefficients, sc->acoustics.road);
  if (!model.ok()) return model.status();
  auto hourly = run::SimulatedHourlyDemand(sc.value(), Env::Default());
  if (!hourly.ok()) return hourly.status();
  auto files = sim::WriteSumoFiles(sc.value(), hourly.value(), dir + "/sumo", Env::Default());
  if (!files.ok()) return files.status();
  sim::SumoStartOptions opts;
  opts.config_file = files->config_file;
  opts.gantries = {{{files->ids.e1_edge}, {files->ids.e2_edge}, {}, "n2", {}}};
  opts.seed = 1;
  opts.step_length_s = sc->evaluation.step_length_s;
  opts.groups = sc->control.groups;
  opts.category_of = [](std::string_view id) { return sim::CategoryFromTypeId(id); };
  opts.actuation = sc->control.actuation;
  auto adapter = sim::StartSumo(opts);
  if (!adapter.ok()) return adapter.status();
  sim::Simulator* checked = wrap(std::move(adapter).value(), sc.value(), files.value());

  run::LoopSpec loop;
  loop.scenario = &sc.value();
  loop.run = &sc->scenarios.back();
  loop.model = &model.value();
  const sim::CorridorGeometry geo{files->e1_start_m, files->e2_start_m, files->e2_end_m,
                                  files->centreline_y_m};
  loop.receiver = run::ReceiverAtE2Midpoint(geo, sc->evaluation.receiver_offset_m,
                                            sc->evaluation.receiver_height_m);
  auto record = run::RunLoop(*checked, loop);
  return record.ok() ? Status::Ok() : record.status();
}

// Runs body in a forked child; true when it returned Ok (its error goes to stderr).
inline bool InChild(const std::function<Status()>& body) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const Status st = body();
    if (!st.ok()) std::fprintf(stderr, "%s\n", st.ToString().c_str());
    std::fflush(nullptr);
    ::_exit(st.ok() ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace noisevsl::test
