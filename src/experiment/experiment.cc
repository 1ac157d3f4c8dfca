// RunExperiment in four steps: RunPrologue (the plan, plan.cc; the folder; the calibration
// known before any run; the manifest), Schedule (schedule.cc) and Finish. Progress goes to
// ExperimentObservers (progress.cc). WritePlan is the prologue alone.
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
#include "noisevsl/experiment/pool.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/run/run.h"

namespace noisevsl::experiment {

namespace fs = std::filesystem;

namespace {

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

Result<std::string> ReadFolderHash(const std::string& path, Env* env) {
  Result<std::string> text = env->ReadFile(path);
  if (!text.ok()) return text.status();
  std::string hash = std::move(text).value();
  while (!hash.empty() && (hash.back() == '\n' || hash.back() == '\r' || hash.back() == ' '))
    hash.pop_back();
  return hash;
}

Status ClaimFolder(const std::string& dir, const config::Scenario& scenario,
                   std::string_view config_text, bool force, Env* env) {
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  const std::string hash_path = dir + "/config_hash.txt";
  std::string old_hash, where;
  if (env->FileExists(hash_path)) {
    Result<std::string> old = ReadFolderHash(hash_path, env);
    if (!old.ok()) return old.status();
    old_hash = *old;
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

Result<std::optional<run::RunInputs>> PrepareFolder(const config::Scenario& scenario,
                                                    std::string_view config_text,
                                                    const ExperimentOptions& options) {
  Env* env = options.env;
  const std::string& dir = options.out_dir;
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  if (options.lock_folder) NOISEVSL_RETURN_IF_ERROR(options.lock_folder(dir));
  NOISEVSL_RETURN_IF_ERROR(ClaimFolder(dir, scenario, config_text, options.force, env));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "runs"));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "logs"));
  if (options.backend == nullptr) return std::optional<run::RunInputs>();
  Result<run::RunInputs> inputs = run::WriteExperimentInputs(scenario, dir, *options.backend, env);
  if (!inputs.ok()) return inputs.status();
  return std::optional<run::RunInputs>(std::move(inputs).value());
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
      complete.push_back(run::RunDirName(p.scenario, p.seed));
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
  input.count_points = scenario.network.count_points;
  input.calibration_scenario = scenario.experiment.calibration_scenario;
  input.station_split = scenario.station_split;
  if (Status st = WriteSummary(dir, input, env); !st.ok()) {
    // One of the two may be written: neither may describe runs it does not.
    for (const char* f : {"summary.json", "summary_runs.csv", "calibration_stations.csv"}) {
      if (env->FileExists(dir + "/" + f)) (void)env->RemoveFile(dir + "/" + f);
    }
    return st;
  }
  observer.Summarised(result, plan.runs.size(), dir);
  return result;
}

Status CheckExperimentOptions(const config::Scenario& scenario, const ExperimentOptions& options) {
  if (options.out_dir.empty()) return Status::InvalidInput("--out: an output folder is required");
  if (options.env == nullptr) return Status::Internal("no Env");
  return PlanExperiment(scenario, options, [](const PlannedRun&) { return false; }).status();
}

Result<OpenedFolder> OpenFolder(const config::Scenario& scenario, std::string_view config_text,
                                const ExperimentOptions& options) {
  Result<std::optional<run::RunInputs>> inputs = PrepareFolder(scenario, config_text, options);
  if (!inputs.ok()) return inputs.status();
  Result<Plan> plan =
      PlanExperiment(scenario, options, CompleteRunsIn(options.out_dir, scenario, options.env));
  if (!plan.ok()) return plan.status();
  return OpenedFolder{std::move(plan).value(), std::move(inputs).value()};
}

Result<Prologue> RunPrologue(const config::Scenario& scenario, std::string_view config_text,
                             const ExperimentOptions& options, PartialRuns partial) {
  NOISEVSL_RETURN_IF_ERROR(CheckExperimentOptions(scenario, options));
  Result<OpenedFolder> opened = OpenFolder(scenario, config_text, options);
  if (!opened.ok()) return opened.status();
  Prologue prologue;
  prologue.plan = std::move(opened->plan);
  prologue.inputs = std::move(opened->inputs);
  const std::string& dir = options.out_dir;
  if (partial == PartialRuns::kDelete)
    NOISEVSL_RETURN_IF_ERROR(ClearRunsToRedo(prologue.plan, dir, options.env));
  Result<std::optional<Calibration>> cal =
      CalibrationBeforeRuns(scenario, prologue.plan, dir, options.env);
  if (!cal.ok()) return cal.status();
  prologue.calibration = *cal;
  // The plan as manifest rows: a folder of `noisevsl experiment` can be continued by a
  // scheduler's tasks, and one of `noisevsl plan` by `noisevsl experiment`.
  Result<results::Manifest> manifest = WriteManifest(prologue.plan, scenario, options);
  if (!manifest.ok()) return manifest.status();
  prologue.manifest = std::move(manifest).value();
  return prologue;
}

Result<results::Manifest> WritePlan(const config::Scenario& scenario, std::string_view config_text,
                                    const ExperimentOptions& options) {
  Result<Prologue> prologue = RunPrologue(scenario, config_text, options, PartialRuns::kKeep);
  if (!prologue.ok()) return prologue.status();
  return std::move(prologue->manifest);
}

Result<ExperimentResult> RunExperiment(const config::Scenario& scenario,
                                       std::string_view config_text,
                                       const ExperimentOptions& options, const RunFn& run_fn) {
  Result<Prologue> prologue = RunPrologue(scenario, config_text, options, PartialRuns::kDelete);
  if (!prologue.ok()) return prologue.status();
  ScheduleContext ctx;
  ctx.scenario = &scenario;
  ctx.options = &options;
  ctx.run_fn = &run_fn;
  ctx.inputs = prologue->inputs.has_value() ? &prologue->inputs.value() : nullptr;
  ctx.calibration = prologue->calibration;

  std::unique_ptr<ExperimentObserver> stream =
      NewStreamObserver(options.progress, options.progress_interval_s, options.resume_command);
  std::vector<ExperimentObserver*> all = {stream.get()};
  if (options.observer != nullptr) all.push_back(options.observer);
  Observers observers(all);

  ProcessPool pool;
  Result<ScheduleResult> schedule = Schedule(prologue->plan, pool, observers, ctx);
  if (!schedule.ok()) return schedule.status();
  return Finish(scenario, prologue->plan, *schedule, options, observers);
}

}  // namespace noisevsl::experiment
