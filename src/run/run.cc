// RunOne: one (scenario, seed) — inputs (demand, simulator files; built once per
// experiment, or here) → the backend's simulator → RunLoop → run folder (docs/outputs.md).
// SUMO-free: the simulator comes from RunRequest::backend. On failure the CSV files are
// removed and a run.json with "ok": false is written, so nothing looks complete.
#include "noisevsl/run/run.h"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/acoustics/receiver.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/profile.h"
#include "noisevsl/demand/station_stats.h"
#include "noisevsl/results/run_tables.h"
#include "noisevsl/run/run_loop.h"
#include "noisevsl/sim/simulator.h"
#include "noisevsl/sim/sumo_files.h"

namespace noisevsl::run {

namespace {

constexpr const char* kRunFiles[] = {"receiver_10s.csv", "control_60s.csv", "stability_e1.csv",
                                     "limits.csv", "spacetime_60s.csv"};

struct Demand {
  std::vector<std::array<double, 5>> hourly;
  demand::DemandAnomalies anomalies;
};

Result<Demand> BuildDemand(const config::Scenario& sc, const acoustics::EmissionModel& model,
                           Env* env) {
  auto table = demand::LoadBast(sc.demand.bast_file, env);
  if (!table.ok()) return table.status();
  Demand d;
  Result<demand::DailyProfile> profile = Status::Internal("no profile");
  if (sc.demand.station.enabled()) {  // station statistics shaped by the hourly file
    auto stats = demand::LoadStationStats(sc.demand.station.file, env);
    if (!stats.ok()) return stats.status();
    auto row = demand::FindStation(*stats, sc.demand.station.number);
    if (!row.ok()) return row.status();
    auto in = demand::StationInputs(*stats, **row, sc.demand.direction);
    if (!in.ok()) return in.status();
    profile = demand::StationProfile(*in, table.value(), sc.demand, &d.anomalies, nullptr);
  } else {
    profile = demand::SelectProfile(table.value(), sc.demand, &d.anomalies);
  }
  if (!profile.ok()) return profile.status();
  demand::DailyProfile p = std::move(profile).value();
  if (sc.demand.heavy_share_pct >= 0)  // before the calibration, which scales whole hours
    p = demand::WithHeavyShare(p, sc.demand.heavy_share_pct, sc.demand.heavy_share_keep);
  if (!sc.demand.calibrate_to_dba.empty()) {
    auto cal = demand::CalibrateProfile(p, sc.control.target, sc.demand.calibrate_to_dba, model,
                                        sc.control.stages.front(), sc.control.groups);
    if (!cal.ok()) return cal.status();
    p = std::move(cal).value();
  }
  for (const auto& h : demand::HourlyFlows(p, sc.evaluation.start_h, sc.evaluation.duration_h)) {
    d.hourly.push_back(h);
  }
  return d;
}

Status Run(const RunRequest& req, const config::ScenarioSpec& spec, Env* env, double wall_start) {
  const config::Scenario& sc = *req.scenario;
  auto model = acoustics::EmissionModel::Create(sc.acoustics.coefficients, sc.acoustics.road);
  if (!model.ok()) return model.status();
  const std::string sim_dir = req.out_dir + "/sumo";
  std::optional<RunInputs> own;
  if (req.inputs == nullptr) {  // `noisevsl run`: its own inputs, into the run folder
    Result<RunInputs> built = BuildRunInputs(sc, *req.backend, sim_dir, env);
    if (!built.ok()) return built.status();
    own = std::move(built).value();
  }
  const RunInputs& inputs = req.inputs != nullptr ? *req.inputs : *own;
  const sim::SumoFiles& files = inputs.files;

  sim::StartRequest start;
  start.scenario = &sc;
  start.files = &files;
  start.seed = req.seed;
  auto simulator = req.backend->Start(start);
  if (!simulator.ok()) return simulator.status();

  LoopSpec loop;
  loop.scenario = &sc;
  loop.run = &spec;
  loop.model = &model.value();
  loop.period_means_dba = req.period_means_dba;
  const sim::CorridorGeometry geo{files.e1_start_m, files.e2_start_m, files.e2_end_m,
                                  files.centreline_y_m};
  loop.receivers = ReceiversOf(sc, geo);
  loop.receiver = loop.receivers.front().position;
  loop.road = RoadSiteOf(sc, geo);
  loop.progress = req.progress;
  auto record = RunLoop(*simulator.value(), loop);
  simulator.value().reset();  // closes SUMO before the files are written
  if (!record.ok()) return record.status();
  std::vector<std::vector<sim::LaneLimitStep>> replay;
  for (const GantryTrack& g : record->gantries) {
    std::vector<sim::LaneLimitStep>& steps = replay.emplace_back();
    steps.reserve(g.limit_changes.size());
    for (const LimitChange& c : g.limit_changes) steps.push_back({c.time_s, c.pass_kmh});
  }
  auto replay_config =
      sim::WriteReplayFiles(files, sim::ReplayZonesOf(sc.layout, std::move(replay)), sim_dir, env);
  if (!replay_config.ok()) return replay_config.status();

  RunMeta meta;
  meta.seed = req.seed;
  meta.config_hash = sc.hash;
  meta.sumo_version = req.backend->Version();
  meta.noisevsl_version = NOISEVSL_VERSION;
  meta.wall_time_s = env->NowSeconds() - wall_start;
  const demand::DemandAnomalies& a = inputs.demand_anomalies;
  meta.demand_gaps = a.skipped_hours;
  meta.extra_anomalies = {{"demand_flagged_values", a.flagged_values},
                          {"demand_unmapped_classes", a.unmapped_classes},
                          {"demand_clock_change_hours", a.clock_change_hours},
                          {"demand_identity_failures", a.identity_failures}};
  return WriteRunOutputs(record.value(), meta, req.out_dir, env);
}

}  // namespace

Result<RunInputs> BuildRunInputs(const config::Scenario& sc, sim::SimulatorBackend& backend,
                                 const std::string& sim_dir, Env* env) {
  auto model = acoustics::EmissionModel::Create(sc.acoustics.coefficients, sc.acoustics.road);
  if (!model.ok()) return model.status();
  auto demand = BuildDemand(sc, model.value(), env);
  if (!demand.ok()) return demand.status();
  RunInputs in;
  in.hourly_vph = std::move(demand->hourly);
  in.demand_anomalies = demand->anomalies;
  auto files = backend.WriteInputs(sc, in.hourly_vph, sim_dir, env);
  if (!files.ok()) return files.status();
  in.files = std::move(files).value();
  NOISEVSL_RETURN_IF_ERROR(backend.CheckTools(in.files));
  return in;
}

Result<std::vector<std::array<double, 5>>> SimulatedHourlyDemand(const config::Scenario& sc,
                                                                 Env* env) {
  auto model = acoustics::EmissionModel::Create(sc.acoustics.coefficients, sc.acoustics.road);
  if (!model.ok()) return model.status();
  auto demand = BuildDemand(sc, model.value(), env);
  if (!demand.ok()) return demand.status();
  return std::move(demand.value().hourly);
}

namespace {

// demand_hourly.csv (results::DemandHourlyCsv, the one writer of the file): hour h of the
// simulation at clock hour (start_h + h) mod 24.
std::string DemandHourlyCsv(const config::Scenario& sc,
                            const std::vector<std::array<double, 5>>& hourly) {
  results::DemandSeries s;
  for (std::size_t h = 0; h < hourly.size(); ++h) {
    const auto& f = hourly[h];
    double total = 0;
    for (double x : f) total += x;
    const double hgv =
        f[acoustics::Index(acoustics::Category::k2)] + f[acoustics::Index(acoustics::Category::k3)];
    s.hour.push_back(static_cast<double>(h));
    s.clock_h.push_back(std::fmod(sc.evaluation.start_h + static_cast<double>(h), 24.0));
    for (std::size_t k = 0; k < f.size(); ++k) s.flow_vph[k].push_back(f[k]);
    s.total_vph.push_back(total);
    s.hgv_share_pct.push_back(total > 0 ? 100.0 * hgv / total : 0.0);
  }
  return results::DemandHourlyCsv(s);
}

}  // namespace

Result<RunInputs> WriteExperimentInputs(const config::Scenario& sc, const std::string& dir,
                                        sim::SimulatorBackend& backend, Env* env) {
  auto inputs = BuildRunInputs(sc, backend, dir + "/sumo", env);
  if (!inputs.ok()) return inputs.status();
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(dir + "/demand_hourly.csv", DemandHourlyCsv(sc, inputs->hourly_vph)));
  return inputs;
}

std::string RunDirName(const std::string& scenario_name, std::uint32_t seed) {
  return fmt::format("{}_seed{}", scenario_name, seed);
}

Status RunOne(const RunRequest& req) {
  if (req.scenario == nullptr) return Status::InvalidInput("RunOne: no scenario");
  const config::ScenarioSpec* spec = nullptr;
  std::string names;
  for (const auto& s : req.scenario->scenarios) {
    if (s.name == req.scenario_name) spec = &s;
    names += names.empty() ? s.name : fmt::format(", {}", s.name);
  }
  if (spec == nullptr) {
    return Status::InvalidInput(fmt::format("unknown scenario \"{}\" (the configuration has: {})",
                                            req.scenario_name, names));
  }
  if (req.out_dir.empty()) return Status::InvalidInput("RunOne: empty output folder");
  if (req.backend == nullptr || req.env == nullptr)
    return Status::Internal("RunOne: no simulator backend or no Env");
  if (!IsSafeName(req.scenario_name))
    return Status::InvalidInput("scenario name: " + SafeNameProblem(req.scenario_name));
  Env* env = req.env;
  const double wall_start = env->NowSeconds();
  {  // The run folder itself must be a real folder, not a link planted in a shared folder.
    const std::filesystem::path run_path(req.out_dir);
    NOISEVSL_RETURN_IF_ERROR(
        CreateDirsInside(run_path.parent_path().string(), run_path.filename().string()));
  }
  // A stale run.json must not survive a new attempt.
  if (env->FileExists(req.out_dir + "/run.json"))
    NOISEVSL_RETURN_IF_ERROR(env->RemoveFile(req.out_dir + "/run.json"));
  Status st = Run(req, *spec, env, wall_start);
  if (!st.ok()) {
    for (const char* f : kRunFiles) {
      const std::string path = req.out_dir + "/" + f;
      if (env->FileExists(path)) (void)env->RemoveFile(path);
    }
    (void)env->WriteFileAtomic(req.out_dir + "/run.json",
                               FailedRunJson(req.scenario_name, req.seed, req.scenario->hash, st));
  }
  return st;
}

}  // namespace noisevsl::run
