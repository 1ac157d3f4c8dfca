// A SimulatorBackend without SUMO for the experiment tests: its "input files" are one text
// file, its simulator a ScriptedSimulator whose traffic follows the seed (a car every
// 3–4 s, an HGV every 20 s), so RunOne and RunExperiment run end to end without SUMO.
#pragma once

#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "noisevsl/sim/backend.h"
#include "noisevsl/sim/simulator.h"

namespace noisevsl::testing {

class ScriptedBackend final : public sim::SimulatorBackend {
 public:
  std::string Version() override { return "scripted 1.0"; }

  Result<sim::SumoFiles> WriteInputs(const config::Scenario& sc,
                                     const std::vector<std::array<double, 5>>& hourly_vph,
                                     const std::string& dir, Env* env) override {
    ++inputs_written;
    NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(
        dir + "/scripted.txt", fmt::format("{} simulated hours\n", hourly_vph.size())));
    sim::SumoFiles f;
    f.dir = dir;
    f.e1_start_m = sc.corridor.warmup_m;
    f.e2_start_m = sc.corridor.warmup_m + sc.corridor.e1_m;
    f.e2_end_m = f.e2_start_m + sc.corridor.e2_m;
    f.lanes = sc.corridor.lanes;
    f.centreline_y_m = -0.5 * sc.corridor.lanes * sc.corridor.lane_width_m;
    f.end_s = sc.evaluation.duration_h * 3600;
    f.step_length_s = sc.evaluation.step_length_s;
    return f;
  }

  Status CheckTools(const sim::SumoFiles& /*files*/) override { return Status::Ok(); }

  Result<std::unique_ptr<sim::Simulator>> Start(const sim::StartRequest& r) override {
    const sim::SumoFiles& f = *r.files;
    std::vector<sim::ScriptedVehicle> v;
    const double car_every_s = 3.0 + 0.25 * static_cast<double>(r.seed % 4);
    for (double t = 0; t < f.end_s; t += car_every_s)
      v.push_back({acoustics::Category::k1, t, 38, f.centreline_y_m - 1.75});
    for (double t = 2; t < f.end_s; t += 20)
      v.push_back({acoustics::Category::k3, t, 25, f.centreline_y_m + 1.75});
    const sim::CorridorGeometry geo{f.e1_start_m, f.e2_start_m, f.e2_end_m, f.centreline_y_m};
    auto sim = std::make_unique<sim::ScriptedSimulator>(
        geo, std::move(v), r.scenario->control.groups, r.scenario->evaluation.step_length_s);
    sim->set_gantry(r.scenario->control.actuation.mode == control::ActuationMode::kGantry);
    return std::unique_ptr<sim::Simulator>(std::move(sim));
  }

  int inputs_written = 0;  // in this process
};

// The paper's configuration on a short window: 07:00–08:00, S1/S2/S3, S2 calibrated from
// S1 ("baseline"; evening and night keep their configured means).
inline constexpr const char* kScriptedToml = R"(
[evaluation]
start_h = 7.0
duration_h = 1.0
discard_h = 0.25
)";

}  // namespace noisevsl::testing
