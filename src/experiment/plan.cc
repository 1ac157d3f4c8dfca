// The plan of an experiment (pure: which runs, which are complete, in which order they
// start, what each waits for) and its rows in DIR/manifest.tsv (experiment/experiment.h).
#include <fmt/core.h>

#include <algorithm>
#include <utility>

#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/results/manifest.h"
#include "noisevsl/run/run.h"

namespace noisevsl::experiment {

CompleteFn CompleteRunsIn(const std::string& dir, const config::Scenario& scenario, Env* env) {
  return [dir, hash = scenario.hash, env](const PlannedRun& run) {
    return IsCompleteRun(dir + "/" + run.dir, hash, run.scenario, run.seed, env);
  };
}

namespace {

Status CheckScenarioNames(const config::Scenario& scenario, const ExperimentOptions& options) {
  std::vector<std::string> known;
  for (const config::ScenarioSpec& s : scenario.scenarios) known.push_back(s.name);
  for (const std::string& name : options.scenarios) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      return Status::InvalidInput(fmt::format(
          "--scenarios: unknown scenario \"{}\" (the configuration has {})", name, list));
    }
  }
  // Names become folder names: a name outside the safe pattern never reaches a path.
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    if (!IsSafeName(s.name)) {
      return Status::InvalidInput(
          fmt::format("{}: scenario name: {}", scenario.source_name, SafeNameProblem(s.name)));
    }
  }
  return Status::Ok();
}

}  // namespace

Status CheckCalibrationScenario(const config::Scenario& scenario) {
  const std::string& cal_name = scenario.experiment.calibration_scenario;
  const config::ScenarioSpec* cal = config::FindScenario(scenario, cal_name);
  if (cal == nullptr) {
    return Status::InvalidInput(
        fmt::format("experiment.calibration_scenario: \"{}\" is not a scenario of {}", cal_name,
                    scenario.source_name));
  }
  if (cal->kind != config::ScenarioKind::kStatic) {
    return Status::InvalidInput(
        fmt::format("experiment.calibration_scenario: \"{}\" must be a static scenario", cal_name));
  }
  return Status::Ok();
}

namespace {

// Run `seed` of scenario `s` as the plan holds it.
PlannedRun PlannedRunOf(const config::ScenarioSpec& s, std::uint32_t seed, bool baseline,
                        const std::string& calibration_scenario, const CompleteFn& complete) {
  PlannedRun p;
  p.scenario = s.name;
  p.seed = seed;
  p.dir = "runs/" + run::RunDirName(s.name, seed);
  p.needs_calibration = baseline && s.kind == config::ScenarioKind::kController;
  p.calibration_source = baseline && s.name == calibration_scenario;
  p.complete = complete(p);
  return p;
}

}  // namespace

void FillPlan(const config::Scenario& scenario, const CompleteFn& complete, const WantedFn& wanted,
              const KeepFn& keep, Plan* plan) {
  const bool baseline = scenario.control.target.calibrate == config::TargetCalibration::kBaseline;
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    bool any = false;
    for (std::uint32_t seed : plan->seeds) {
      if (!wanted(s, seed)) continue;
      PlannedRun p = PlannedRunOf(s, seed, baseline, plan->calibration_scenario, complete);
      if (!keep(s, p)) continue;
      if (s.kind == config::ScenarioKind::kController) plan->any_controller = true;
      plan->runs.push_back(std::move(p));
      any = true;
    }
    if (any) plan->scenarios.push_back(s.name);
  }
  plan->calibrate_from_runs = baseline;
  plan->start_order = StartOrder(plan->runs);
}

std::vector<std::size_t> StartOrder(const std::vector<PlannedRun>& runs) {
  std::vector<std::size_t> order;
  for (int pass = 0; pass < 3; ++pass) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const PlannedRun& r = runs[i];
      const int rank = r.calibration_source ? 0 : r.needs_calibration ? 1 : 2;
      if (rank == pass) order.push_back(i);
    }
  }
  return order;
}

Result<Plan> PlanExperiment(const config::Scenario& scenario, const ExperimentOptions& options,
                            const CompleteFn& complete) {
  const std::vector<std::uint32_t>& all_seeds = scenario.experiment.seeds;
  if (options.seeds < 0 || static_cast<size_t>(options.seeds) > all_seeds.size()) {
    return Status::InvalidInput(
        fmt::format("--seeds {}: expected 1..{} (the number of experiment.seeds of {})",
                    options.seeds, all_seeds.size(), scenario.source_name));
  }
  Plan plan;
  plan.seeds.assign(all_seeds.begin(),
                    options.seeds == 0 ? all_seeds.end() : all_seeds.begin() + options.seeds);
  if (plan.seeds.empty()) return Status::InvalidInput("experiment.seeds: no seeds to run");
  NOISEVSL_RETURN_IF_ERROR(CheckScenarioNames(scenario, options));

  const bool baseline = scenario.control.target.calibrate == config::TargetCalibration::kBaseline;
  plan.calibration_scenario = scenario.experiment.calibration_scenario;
  auto selected = [&](const config::ScenarioSpec& s) {
    return options.scenarios.empty() ||
           std::find(options.scenarios.begin(), options.scenarios.end(), s.name) !=
               options.scenarios.end();
  };
  bool any_needs_cal = false, cal_selected = false;
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    if (!selected(s)) continue;
    if (s.kind == config::ScenarioKind::kController && baseline) any_needs_cal = true;
    if (s.name == plan.calibration_scenario) cal_selected = true;
  }
  if (baseline && (any_needs_cal || cal_selected))
    NOISEVSL_RETURN_IF_ERROR(CheckCalibrationScenario(scenario));

  // Scenarios not selected are not run, but their complete runs are collected, so that
  // summary.json keeps describing every scenario of the folder (`--scenarios S3` after a
  // full experiment must not drop S1 and S2 from it).
  const auto run_it = [&](const config::ScenarioSpec& s) {
    return selected(s) || (baseline && any_needs_cal && s.name == plan.calibration_scenario);
  };
  FillPlan(
      scenario, complete, [](const config::ScenarioSpec&, std::uint32_t) { return true; },
      [&](const config::ScenarioSpec& s, const PlannedRun& p) { return p.complete || run_it(s); },
      &plan);
  return plan;
}

Status AppendPlanRows(const Plan& plan, const config::Scenario& scenario,
                      std::string_view sweep_point, std::string_view folder,
                      results::Manifest* manifest) {
  if (!sweep_point.empty() && !IsSafeName(sweep_point))
    return Status::InvalidInput("sweep point: " + SafeNameProblem(sweep_point));
  if (!folder.empty()) {
    if (folder.back() != '/')
      return Status::InvalidInput(fmt::format("folder {}: must end in '/'", QuoteInput(folder)));
    if (std::string p = RelativePathProblem(folder.substr(0, folder.size() - 1)); !p.empty())
      return Status::InvalidInput("folder: " + p);
  }
  const std::size_t base = manifest->rows.size();
  std::vector<std::size_t> sources;  // manifest indices of the calibration sources
  for (std::size_t k = 0; k < plan.start_order.size(); ++k) {
    if (plan.runs[plan.start_order[k]].calibration_source) sources.push_back(base + k);
  }
  for (std::size_t k = 0; k < plan.start_order.size(); ++k) {
    const PlannedRun& p = plan.runs[plan.start_order[k]];
    results::ManifestRow row;
    row.index = base + k;
    row.scenario = p.scenario;
    row.seed = p.seed;
    row.sweep_point = std::string(sweep_point);
    row.run_dir = std::string(folder) + p.dir;
    if (p.needs_calibration) row.waits_for = sources;
    row.config_hash = scenario.hash;
    manifest->rows.push_back(std::move(row));
  }
  return Status::Ok();
}

Result<results::Manifest> WriteManifest(const Plan& plan, const config::Scenario& scenario,
                                        const ExperimentOptions& options) {
  if (!options.config_base.empty() && options.config_base.front() != '/')
    return Status::Internal("WriteManifest: config_base is not absolute");
  results::Manifest manifest;
  manifest.config_base = options.config_base;
  NOISEVSL_RETURN_IF_ERROR(AppendPlanRows(plan, scenario, "", "", &manifest));
  NOISEVSL_RETURN_IF_ERROR(options.env->WriteFileAtomic(options.out_dir + "/manifest.tsv",
                                                        results::ManifestTsv(manifest)));
  return manifest;
}

}  // namespace noisevsl::experiment
