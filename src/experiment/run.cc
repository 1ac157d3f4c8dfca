// RunOne: one (scenario, seed) with SUMO through libsumo — demand → SUMO files → libsumo →
// RunLoop → run folder (docs/outputs.md). On failure the CSV files are removed and a
// run.json with "ok": false is written, so nothing looks complete.
#include "noisevsl/experiment/run.h"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/demand/bast.h"
#include "noisevsl/demand/profile.h"
#include "noisevsl/experiment/receiver.h"
#include "noisevsl/experiment/run_loop.h"
#include "noisevsl/sim/simulator.h"
#include "noisevsl/sim/sumo_files.h"
#include "noisevsl/sim/sumo_info.h"
#include "noisevsl/sim/sumo_simulator.h"

namespace noisevsl::experiment {

namespace {

constexpr const char* kRunFiles[] = {"receiver_10s.csv", "control_60s.csv", "stability_e1.csv",
                                     "limits.csv"};

struct Demand {
  std::vector<std::array<double, 5>> hourly;
  demand::DemandAnomalies anomalies;
};

Result<Demand> BuildDemand(const config::Scenario& sc, const acoustics::EmissionModel& model) {
  auto table = demand::LoadBast(sc.demand.bast_file);
  if (!table.ok()) return table.status();
  Demand d;
  auto profile = demand::SelectProfile(table.value(), sc.demand, &d.anomalies);
  if (!profile.ok()) return profile.status();
  demand::DailyProfile p = std::move(profile).value();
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

// libsumo (linked in) and netconvert (a child process) must be the same SUMO release, and
// at least 1.15 (the version the adapter is written and measured against). `netconvert`:
// the version the network file names (asked with `netconvert --version` if empty).
Status CheckSumoVersions(const std::string& netconvert) {
  const std::string linked = sim::LinkedSumoVersion();  // "SUMO 1.15.0"
  const std::string linked_number = linked.substr(
      linked.find_first_of("0123456789") == std::string::npos ? linked.size()
                                                              : linked.find_first_of("0123456789"));
  int major = 0, minor = 0;
  if (std::sscanf(linked_number.c_str(), "%d.%d", &major, &minor) != 2 || major < 1 ||
      (major == 1 && minor < 15)) {
    return Status::External(
        fmt::format("noisevsl needs SUMO 1.15 or newer, but is linked against {}", linked));
  }
  auto tool =
      netconvert.empty() ? sim::SumoToolVersion("netconvert") : Result<std::string>(netconvert);
  if (!tool.ok()) return tool.status();
  if (tool.value() != linked_number) {
    return Status::External(
        fmt::format("netconvert on PATH is SUMO {}, but noisevsl is linked against libsumo {}: "
                    "install one SUMO release "
                    "(Debian: apt-get install sumo) or put the matching netconvert first on PATH",
                    tool.value(), linked_number));
  }
  return Status::Ok();
}

Status Run(const RunRequest& req, const config::ScenarioSpec& spec, Env* env, double wall_start) {
  const config::Scenario& sc = *req.scenario;
  auto model = acoustics::EmissionModel::Create(sc.acoustics.coefficients, sc.acoustics.road);
  if (!model.ok()) return model.status();
  auto demand = BuildDemand(sc, model.value());
  if (!demand.ok()) return demand.status();
  const std::string sumo_dir = req.out_dir + "/sumo";
  auto files = sim::WriteSumoFiles(sc, demand->hourly, sumo_dir);
  if (!files.ok()) return files.status();
  NOISEVSL_RETURN_IF_ERROR(CheckSumoVersions(files->netconvert_version));

  sim::SumoStartOptions opts;
  opts.config_file = files->config_file;
  opts.e1_edge = files->ids.e1_edge;
  opts.e2_edge = files->ids.e2_edge;
  opts.seed = req.seed;
  opts.step_length_s = sc.evaluation.step_length_s;
  opts.groups = sc.control.groups;
  opts.category_of = [](std::string_view id) { return sim::CategoryFromTypeId(id); };
  auto simulator = sim::StartSumo(opts);
  if (!simulator.ok()) return simulator.status();

  LoopSpec loop;
  loop.scenario = &sc;
  loop.run = &spec;
  loop.model = &model.value();
  loop.period_means_dba = req.period_means_dba;
  const sim::CorridorGeometry geo{files->e1_start_m, files->e2_start_m, files->e2_end_m,
                                  files->centreline_y_m};
  loop.receiver =
      ReceiverAtE2Midpoint(geo, sc.evaluation.receiver_offset_m, sc.evaluation.receiver_height_m);
  loop.progress = req.progress;
  auto record = RunLoop(*simulator.value(), loop);
  simulator.value().reset();  // closes SUMO before the files are written
  if (!record.ok()) return record.status();
  std::vector<sim::LaneLimitStep> replay;
  replay.reserve(record->limit_changes.size());
  for (const LimitChange& c : record->limit_changes) replay.push_back({c.time_s, c.pass_kmh});
  auto replay_config = sim::WriteReplayFiles(files.value(), replay);
  if (!replay_config.ok()) return replay_config.status();

  RunMeta meta;
  meta.seed = req.seed;
  meta.config_hash = sc.hash;
  meta.sumo_version = sim::LinkedSumoVersion();
  meta.noisevsl_version = NOISEVSL_VERSION;
  meta.wall_time_s = env->NowSeconds() - wall_start;
  const demand::DemandAnomalies& a = demand->anomalies;
  meta.demand_gaps = a.skipped_hours;
  meta.extra_anomalies = {{"demand_flagged_values", a.flagged_values},
                          {"demand_unmapped_classes", a.unmapped_classes},
                          {"demand_clock_change_hours", a.clock_change_hours},
                          {"demand_identity_failures", a.identity_failures}};
  return WriteRunOutputs(record.value(), meta, req.out_dir, env);
}

}  // namespace

Result<std::vector<std::array<double, 5>>> SimulatedHourlyDemand(const config::Scenario& sc) {
  auto model = acoustics::EmissionModel::Create(sc.acoustics.coefficients, sc.acoustics.road);
  if (!model.ok()) return model.status();
  auto demand = BuildDemand(sc, model.value());
  if (!demand.ok()) return demand.status();
  return std::move(demand.value().hourly);
}

Status WriteExperimentInputs(const config::Scenario& sc, const std::string& dir) {
  auto hourly = SimulatedHourlyDemand(sc);
  if (!hourly.ok()) return hourly.status();
  std::string csv =
      "hour,clock_h,flow_1_vph,flow_2_vph,flow_3_vph,flow_4a_vph,flow_4b_vph,total_vph,hgv_share_"
      "pct\n";
  for (std::size_t h = 0; h < hourly->size(); ++h) {
    const auto& f = (*hourly)[h];
    double total = 0;
    for (double x : f) total += x;
    const double hgv =
        f[acoustics::Index(acoustics::Category::k2)] + f[acoustics::Index(acoustics::Category::k3)];
    const double clock_h = std::fmod(sc.evaluation.start_h + static_cast<double>(h), 24.0);
    csv += fmt::format("{},{:.0f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", h, clock_h,
                       f[0], f[1], f[2], f[3], f[4], total, total > 0 ? 100.0 * hgv / total : 0.0);
  }
  NOISEVSL_RETURN_IF_ERROR(Env::Default()->WriteFileAtomic(dir + "/demand_hourly.csv", csv));
  auto files = sim::WriteSumoFiles(sc, hourly.value(), dir + "/sumo");
  return files.ok() ? Status::Ok() : files.status();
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
  if (!IsSafeName(req.scenario_name))
    return Status::InvalidInput("scenario name: " + SafeNameProblem(req.scenario_name));
  Env* env = Env::Default();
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

}  // namespace noisevsl::experiment
