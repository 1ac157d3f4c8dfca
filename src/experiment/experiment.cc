// RunExperiment in four steps: PlanExperiment (pure), PrepareFolder, Schedule
// (schedule.cc) and Finish. Progress goes to ExperimentObservers (progress.cc).
#include "noisevsl/experiment/experiment.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "noisevsl/common/env.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/experiment/cluster.h"
#include "noisevsl/experiment/pool.h"
#include "noisevsl/results/run_summary.h"

namespace noisevsl::experiment {

namespace fs = std::filesystem;

namespace {

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// The configuration hash of the runs in DIR/runs (the first run.json naming one that is
// not `ours`, else `ours` if any names it, else ""), and where it was read.
std::pair<std::string, std::string> RunsHash(const std::string& dir, const std::string& ours,
                                             Env* env) {
  std::error_code ec;
  std::pair<std::string, std::string> found;
  std::vector<fs::path> runs;
  for (fs::directory_iterator it(dir + "/runs", ec), end; !ec && it != end; it.increment(ec))
    runs.push_back(it->path());
  std::sort(runs.begin(), runs.end());
  for (const fs::path& run : runs) {
    const std::string hash = results::RunConfigHash(run.string(), env);
    if (hash.empty()) continue;
    const std::string where = (run / "run.json").string();
    if (hash != ours) return {hash, where};
    if (found.first.empty()) found = {hash, where};
  }
  return found;
}

}  // namespace

Status ClaimFolder(const std::string& dir, const config::Scenario& scenario,
                   std::string_view config_text, bool force, Env* env) {
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  const std::string hash_path = dir + "/config_hash.txt";
  std::string old_hash, where;
  if (env->FileExists(hash_path)) {
    Result<std::string> old = env->ReadFile(hash_path);
    if (!old.ok()) return old.status();
    old_hash = Trimmed(*old);
    where = hash_path;
  } else {
    std::tie(old_hash, where) = RunsHash(dir, scenario.hash, env);
  }
  if (!old_hash.empty() && old_hash != scenario.hash) {
    if (!force) {
      return Status::InvalidInput(fmt::format(
          "{}: this folder holds the results of another configuration (hash {}), but {} has "
          "hash {}; use another --out folder, or --force to delete its runs and start anew",
          where, EscapeInput(old_hash, 40), scenario.source_name, scenario.hash));
    }
    for (const char* name :
         {"runs", "logs", "calibration.json", "summary.json", "summary_runs.csv"}) {
      NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, name, env));
    }
  }
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/config.toml", config_text));
  return env->WriteFileAtomic(hash_path, scenario.hash + "\n");
}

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

Status CheckCalibrationScenario(const config::Scenario& scenario) {
  const std::string& cal_name = scenario.experiment.calibration_scenario;
  auto it = std::find_if(scenario.scenarios.begin(), scenario.scenarios.end(),
                         [&](const config::ScenarioSpec& s) { return s.name == cal_name; });
  if (it == scenario.scenarios.end()) {
    return Status::InvalidInput(
        fmt::format("experiment.calibration_scenario: \"{}\" is not a scenario of {}", cal_name,
                    scenario.source_name));
  }
  if (it->kind != config::ScenarioKind::kStatic) {
    return Status::InvalidInput(
        fmt::format("experiment.calibration_scenario: \"{}\" must be a static scenario", cal_name));
  }
  return Status::Ok();
}

}  // namespace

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

  for (const config::ScenarioSpec& s : scenario.scenarios) {
    const bool needed_source = baseline && any_needs_cal && s.name == plan.calibration_scenario;
    // Scenarios not selected are not run, but their complete runs are collected, so that
    // summary.json keeps describing every scenario of the folder (`--scenarios S3` after
    // a full experiment must not drop S1 and S2 from it).
    const bool run_it = selected(s) || needed_source;
    bool any = false;
    for (std::uint32_t seed : plan.seeds) {
      PlannedRun p;
      p.scenario = s.name;
      p.seed = seed;
      p.dir = "runs/" + RunDirName(s.name, seed);
      p.needs_calibration = baseline && s.kind == config::ScenarioKind::kController;
      p.calibration_source = baseline && s.name == plan.calibration_scenario;
      p.complete = complete(p);
      if (!p.complete && !run_it) continue;  // not selected and not complete: left as it is
      if (s.kind == config::ScenarioKind::kController) plan.any_controller = true;
      plan.runs.push_back(std::move(p));
      any = true;
    }
    if (any) plan.scenarios.push_back(s.name);
  }
  plan.calibrate_from_runs = baseline;
  plan.start_order = StartOrder(plan.runs);
  return plan;
}

Result<Plan> PlanFromRows(const config::Scenario& scenario,
                          const std::vector<results::ManifestRow>& rows, const CompleteFn& complete,
                          const std::string& name) {
  const bool baseline = scenario.control.target.calibrate == config::TargetCalibration::kBaseline;
  const std::vector<std::uint32_t>& all_seeds = scenario.experiment.seeds;
  std::set<std::pair<std::string, std::uint32_t>> have;
  bool any_cal = false;
  for (const results::ManifestRow& r : rows) {
    const auto spec =
        std::find_if(scenario.scenarios.begin(), scenario.scenarios.end(),
                     [&](const config::ScenarioSpec& s) { return s.name == r.scenario; });
    if (spec == scenario.scenarios.end()) {
      return Status::InvalidInput(fmt::format("{}: row {}: scenario {} is not one of {}", name,
                                              r.index, QuoteInput(r.scenario),
                                              scenario.source_name));
    }
    if (std::find(all_seeds.begin(), all_seeds.end(), r.seed) == all_seeds.end()) {
      return Status::InvalidInput(
          fmt::format("{}: row {}: seed {} is not in experiment.seeds of {}", name, r.index, r.seed,
                      scenario.source_name));
    }
    if (!have.emplace(r.scenario, r.seed).second) {
      return Status::InvalidInput(
          fmt::format("{}: row {}: a second row of {} seed {}", name, r.index, r.scenario, r.seed));
    }
    if (spec->kind == config::ScenarioKind::kController ||
        r.scenario == scenario.experiment.calibration_scenario)
      any_cal = true;
  }
  if (baseline && any_cal) NOISEVSL_RETURN_IF_ERROR(CheckCalibrationScenario(scenario));
  Plan plan;
  plan.calibration_scenario = scenario.experiment.calibration_scenario;
  for (std::uint32_t seed : all_seeds) {
    const bool used = std::any_of(rows.begin(), rows.end(),
                                  [&](const results::ManifestRow& r) { return r.seed == seed; });
    if (used && std::find(plan.seeds.begin(), plan.seeds.end(), seed) == plan.seeds.end())
      plan.seeds.push_back(seed);
  }
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    bool any = false;
    for (std::uint32_t seed : plan.seeds) {
      if (have.count({s.name, seed}) == 0) continue;
      PlannedRun p;
      p.scenario = s.name;
      p.seed = seed;
      p.dir = "runs/" + RunDirName(s.name, seed);
      p.needs_calibration = baseline && s.kind == config::ScenarioKind::kController;
      p.calibration_source = baseline && s.name == plan.calibration_scenario;
      p.complete = complete(p);
      if (s.kind == config::ScenarioKind::kController) plan.any_controller = true;
      plan.runs.push_back(std::move(p));
      any = true;
    }
    if (any) plan.scenarios.push_back(s.name);
  }
  plan.calibrate_from_runs = baseline;
  plan.start_order = StartOrder(plan.runs);
  return plan;
}

Result<std::optional<RunInputs>> PrepareFolder(const config::Scenario& scenario,
                                               std::string_view config_text,
                                               const ExperimentOptions& options) {
  Env* env = options.env;
  const std::string& dir = options.out_dir;
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  if (options.lock_folder) NOISEVSL_RETURN_IF_ERROR(options.lock_folder(dir));
  NOISEVSL_RETURN_IF_ERROR(ClaimFolder(dir, scenario, config_text, options.force, env));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "runs"));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "logs"));
  if (options.backend == nullptr) return std::optional<RunInputs>();
  Result<RunInputs> inputs = WriteExperimentInputs(scenario, dir, *options.backend, env);
  if (!inputs.ok()) return inputs.status();
  return std::optional<RunInputs>(std::move(inputs).value());
}

namespace {

// Deletes whatever a run to be done left in its folder (a run killed half-way).
Status ClearRunsToRedo(const Plan& plan, const std::string& dir, Env* env) {
  for (const PlannedRun& p : plan.runs) {
    if (!p.complete) NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, p.dir, env));
  }
  return Status::Ok();
}

// Fans every event out to several observers.
class Observers final : public ExperimentObserver {
 public:
  explicit Observers(std::vector<ExperimentObserver*> all) : all_(std::move(all)) {}
  void RunStarted(const PlannedRun& r) override {
    for (auto* o : all_) o->RunStarted(r);
  }
  void RunDone(const PlannedRun& r, double wall_s) override {
    for (auto* o : all_) o->RunDone(r, wall_s);
  }
  void RunFailed(const PlannedRun& r, const std::string& e, double w,
                 const std::string& log) override {
    for (auto* o : all_) o->RunFailed(r, e, w, log);
  }
  void RunEnded(const RunRecord& r) override {
    for (auto* o : all_) o->RunEnded(r);
  }
  void Calibrated(const Calibration& c, const std::string& sc, std::size_t n,
                  const std::string& path) override {
    for (auto* o : all_) o->Calibrated(c, sc, n, path);
  }
  void Progress(const ProgressSnapshot& s, bool force) override {
    for (auto* o : all_) o->Progress(s, force);
  }
  void Interrupting(int running, double grace_s) override {
    for (auto* o : all_) o->Interrupting(running, grace_s);
  }
  void Interrupted(const std::vector<std::string>& c, std::size_t n) override {
    for (auto* o : all_) o->Interrupted(c, n);
  }
  void Summarised(const ExperimentResult& r, std::size_t n, const std::string& dir) override {
    for (auto* o : all_) o->Summarised(r, n, dir);
  }

 private:
  std::vector<ExperimentObserver*> all_;
};

}  // namespace

// calibrate = "config": the configured means, written to calibration.json before any run
// (an error only if a controller run needs them).
Result<std::optional<Calibration>> CalibrationBeforeRuns(const config::Scenario& scenario,
                                                         const Plan& plan, const std::string& dir,
                                                         Env* env) {
  if (plan.calibrate_from_runs) return std::optional<Calibration>();
  Result<Calibration> cal = CalibrationFromConfig(scenario.control.target);
  if (!cal.ok()) {
    if (plan.any_controller) return cal.status();
    return std::optional<Calibration>();
  }
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(dir + "/calibration.json", CalibrationJson(*cal, scenario.hash)));
  return std::optional<Calibration>(*cal);
}

Result<ExperimentResult> Finish(const config::Scenario& scenario, const Plan& plan,
                                const ScheduleResult& schedule, const ExperimentOptions& options,
                                ExperimentObserver& observer) {
  Env* env = options.env;
  const std::string& dir = options.out_dir;
  ExperimentResult result;
  result.runs = schedule.records;
  result.cancelled = schedule.cancelled;
  std::vector<std::string> complete;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const RunState s = schedule.states[i];
    const PlannedRun& p = plan.runs[i];
    if (s == RunState::kSkipped) ++result.skipped;
    if (s == RunState::kDone) ++result.completed;
    if (s == RunState::kFailed) ++result.failed;
    if (s == RunState::kDone || s == RunState::kSkipped)
      complete.push_back(RunDirName(p.scenario, p.seed));
    // An interrupted run is redone on resume: leave no partial folder behind.
    if (schedule.cancelled && (s == RunState::kCancelled || s == RunState::kFailed) &&
        !IsCompleteRun(dir + "/" + p.dir, scenario.hash, p.scenario, p.seed, env)) {
      NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, p.dir, env));
    }
  }
  if (!schedule.error.ok()) return schedule.error;
  if (schedule.cancelled) {
    observer.Interrupted(complete, plan.runs.size());
    return result;
  }
  SummaryInput input;
  input.config_hash = scenario.hash;
  input.seeds = plan.seeds;
  input.scenarios = plan.scenarios;
  input.runs = result.runs;
  input.calibration = schedule.calibration;
  input.receivers = true;  // every receiver's indicators, the paper's alone by default (#15)
  input.setup = results::SetupOf(scenario);  // what the report states (issue #24)
  if (Status st = WriteSummary(dir, input, env); !st.ok()) {
    // One of the two may be written: neither may describe runs it does not.
    for (const char* f : {"summary.json", "summary_runs.csv"}) {
      if (env->FileExists(dir + "/" + f)) (void)env->RemoveFile(dir + "/" + f);
    }
    return st;
  }
  observer.Summarised(result, plan.runs.size(), dir);
  return result;
}

Result<ExperimentResult> RunExperiment(const config::Scenario& scenario,
                                       std::string_view config_text,
                                       const ExperimentOptions& options, const RunFn& run_fn) {
  if (options.out_dir.empty()) return Status::InvalidInput("--out: an output folder is required");
  if (options.env == nullptr) return Status::Internal("RunExperiment: no Env");
  Env* env = options.env;
  const std::string& dir = options.out_dir;
  // The options first, so that a usage error writes nothing.
  Result<Plan> checked = PlanExperiment(scenario, options, [](const PlannedRun&) { return false; });
  if (!checked.ok()) return checked.status();

  Result<std::optional<RunInputs>> inputs = PrepareFolder(scenario, config_text, options);
  if (!inputs.ok()) return inputs.status();
  Result<Plan> plan = PlanExperiment(scenario, options, CompleteRunsIn(dir, scenario, env));
  if (!plan.ok()) return plan.status();
  NOISEVSL_RETURN_IF_ERROR(ClearRunsToRedo(*plan, dir, env));
  // The plan as the manifest `noisevsl plan` writes (experiment/cluster.h): the same rows,
  // so the folder can be continued by a scheduler's tasks.
  if (Result<results::Manifest> m = WriteManifest(*plan, scenario, options); !m.ok())
    return m.status();

  ScheduleContext ctx;
  ctx.scenario = &scenario;
  ctx.options = &options;
  ctx.run_fn = &run_fn;
  ctx.inputs = inputs->has_value() ? &inputs->value() : nullptr;
  Result<std::optional<Calibration>> cal = CalibrationBeforeRuns(scenario, *plan, dir, env);
  if (!cal.ok()) return cal.status();
  ctx.calibration = *cal;

  std::unique_ptr<ExperimentObserver> stream =
      NewStreamObserver(options.progress, options.progress_interval_s, options.resume_command);
  std::vector<ExperimentObserver*> all = {stream.get()};
  if (options.observer != nullptr) all.push_back(options.observer);
  Observers observers(all);

  ProcessPool pool;
  Result<ScheduleResult> schedule = Schedule(*plan, pool, observers, ctx);
  if (!schedule.ok()) return schedule.status();
  return Finish(scenario, *plan, *schedule, options, observers);
}

}  // namespace noisevsl::experiment
