// RunSweep: the points of a sweep, each an experiment folder, run with the experiment's
// steps; S1 shared within a calibration group (campaign/sweep.h, docs/sweeps.md).
#include "noisevsl/campaign/sweep.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>

#include "noisevsl/campaign/cluster.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/results/experiment_summary.h"
#include "noisevsl/run/cancel.h"

namespace noisevsl::campaign {

using namespace experiment;  // NOLINT: the campaign runs experiments
namespace {

bool Baseline(const config::Scenario& sc) {
  return sc.control.target.calibrate == config::TargetCalibration::kBaseline;
}

// A static scenario (fixed limits) reads no ControllerOnlyKeys: shared within a group. Any
// other kind (the controller, and kinds added later) runs at every point.
bool IsStatic(const config::Scenario& sc, const std::string& name) {
  return config::IsScenarioOfKind(sc, name, config::ScenarioKind::kStatic);
}

bool IsController(const config::Scenario& sc, const std::string& name) {
  return config::IsScenarioOfKind(sc, name, config::ScenarioKind::kController);
}

// Progress over every run of the sweep: the current point's snapshot plus the other points'
// counts; the ETA from the simulated hours done since the sweep started.
class SweepObserver final : public ExperimentObserver {
 public:
  SweepObserver(ExperimentObserver* stream, ExperimentObserver* extra, Env* env)
      : stream_(stream), extra_(extra), env_(env), start_s_(env->NowSeconds()) {}

  // Before point k: the totals of the points before it (finished) and after it (to come).
  void SetOthers(const ProgressSnapshot& before, const ProgressSnapshot& after) {
    before_ = before;
    after_ = after;
  }

  // Run folders in events are named from DIR: "points/p01/runs/S2_seed1".
  void SetPoint(const std::string& folder) { folder_ = folder; }

  void RunStarted(const PlannedRun& r) override {
    const PlannedRun n = Named(r);
    Each([&](auto* o) { o->RunStarted(n); });
  }
  void RunDone(const PlannedRun& r, double w) override {
    const PlannedRun n = Named(r);
    Each([&](auto* o) { o->RunDone(n, w); });
  }
  void RunFailed(const PlannedRun& r, const std::string& e, double w,
                 const std::string& log) override {
    const PlannedRun n = Named(r);
    Each([&](auto* o) { o->RunFailed(n, e, w, log); });
  }
  void RunEnded(const RunRecord& r) override {
    RunRecord n = r;
    n.dir = folder_ + r.dir;
    Each([&](auto* o) { o->RunEnded(n); });
  }
  void Calibrated(const Calibration& c, const std::string& sc, std::size_t n,
                  const std::string& path) override {
    Each([&](auto* o) { o->Calibrated(c, sc, n, path); });
  }
  void Progress(const ProgressSnapshot& s, bool force) override {
    ProgressSnapshot t = s;
    for (const ProgressSnapshot* o : {&before_, &after_}) {
      t.done_h += o->done_h;
      t.total_h += o->total_h;
      t.done += o->done;
      t.failed += o->failed;
      t.waiting += o->waiting;
      t.skipped += o->skipped;
    }
    t.elapsed_s = env_->NowSeconds() - start_s_;
    t.eta_s = -1;
    if (t.done_h > 0 && t.total_h > t.done_h)
      t.eta_s = t.elapsed_s * (t.total_h - t.done_h) / t.done_h;
    if (t.total_h <= t.done_h) t.eta_s = 0;
    Each([&](auto* o) { o->Progress(t, force); });
  }
  void Interrupting(int running, double grace_s) override {
    Each([&](auto* o) { o->Interrupting(running, grace_s); });
  }
  void Interrupted(const std::vector<std::string>& c, std::size_t n) override {
    Each([&](auto* o) { o->Interrupted(c, n); });
  }
  void Summarised(const ExperimentResult& r, std::size_t n, const std::string& dir) override {
    Each([&](auto* o) { o->Summarised(r, n, dir); });
  }

 private:
  PlannedRun Named(const PlannedRun& r) const {
    PlannedRun n = r;
    n.dir = folder_ + r.dir;
    return n;
  }
  template <typename F>
  void Each(F f) {
    for (ExperimentObserver* o : {stream_, extra_}) {
      if (o != nullptr) f(o);
    }
  }
  ExperimentObserver* stream_;
  ExperimentObserver* extra_;
  Env* env_;
  double start_s_;
  ProgressSnapshot before_, after_;
  std::string folder_;
};

// One point as planned.
struct PointState {
  std::string dir;  // DIR/points/<name>
  std::size_t owner = 0;
  bool baseline = false;
  std::optional<run::RunInputs> inputs;
  Plan plan;
  std::vector<std::size_t> s1_rows;  // manifest rows of this point's S1 runs (owners)
};

ExperimentOptions PointOptions(const SweepOptions& o, const config::SweepSpec& spec,
                               const std::string& dir) {
  ExperimentOptions eo;
  eo.out_dir = dir;
  eo.seeds = spec.seeds;
  eo.jobs = o.jobs;
  eo.force = o.force;
  eo.env = o.env;
  eo.backend = o.backend;
  eo.progress = nullptr;
  eo.cancel_grace_s = o.cancel_grace_s;
  eo.on_run_finished = o.on_run_finished;
  eo.config_base = o.config_base;
  return eo;
}

// The shared calibration of a point that does not run S1: from its owner's S1 runs, with
// the point's own target (ΔL), written to the point's calibration.json. nullopt while an
// owner S1 run is not complete.
Result<std::optional<Calibration>> SharedCalibration(const config::SweepPoint& point,
                                                     const PointState& st,
                                                     const config::SweepPoint& owner,
                                                     const PointState& owner_st, Env* env) {
  std::vector<std::string> sources;
  for (const PlannedRun& p : owner_st.plan.runs) {
    if (p.scenario != owner.scenario.experiment.calibration_scenario) continue;
    if (!IsCompleteRun(owner_st.dir + "/" + p.dir, owner.scenario.hash, p.scenario, p.seed, env))
      return std::optional<Calibration>();
    sources.push_back(p.dir);
  }
  if (sources.empty()) return std::optional<Calibration>();
  Result<Calibration> cal =
      CalibrateFromRuns(point.scenario.control.target, owner_st.dir, sources, env);
  if (!cal.ok()) return cal.status();
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(st.dir + "/calibration.json",
                                                CalibrationJson(*cal, point.scenario.hash)));
  return std::optional<Calibration>(*cal);
}

Status ClaimSweepFolder(const std::string& dir, std::string_view sweep_text, bool force, Env* env) {
  const std::string path = dir + "/sweep.toml";
  if (env->FileExists(path)) {
    Result<std::string> old = env->ReadFile(path);
    if (!old.ok()) return old.status();
    if (*old != sweep_text) {
      if (!force) {
        return Status::InvalidInput(fmt::format(
            "{}: this folder holds another sweep (its sweep.toml differs); use another --out "
            "folder, or --force to delete its points and start anew",
            path));
      }
      for (const char* name : {"points", "manifest.tsv", "sweep.csv"})
        NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, name, env));
    }
  }
  return env->WriteFileAtomic(path, sweep_text);
}

}  // namespace

std::vector<std::size_t> CalibrationOwners(const std::vector<config::SweepPoint>& points) {
  std::vector<std::size_t> owners(points.size());
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < points.size(); ++i)
    owners[i] = first.emplace(points[i].calibration_key, i).first->second;
  return owners;
}

namespace {

// Drops from a point that shares its owner's static scenarios (S1, S3) their runs (deleting
// what an earlier sweep left of them in its folder): they are the owner's.
Status DropSharedRuns(const config::SweepPoint& point, PointState& st, Env* env) {
  std::vector<PlannedRun> kept;
  for (PlannedRun& r : st.plan.runs) {
    if (IsStatic(point.scenario, r.scenario)) {
      NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(st.dir, r.dir, env));
      continue;
    }
    r.calibration_source = false;  // needs_calibration stays: the owner's S1 calibrates
    kept.push_back(std::move(r));
  }
  st.plan.runs = std::move(kept);
  st.plan.scenarios.erase(
      std::remove_if(st.plan.scenarios.begin(), st.plan.scenarios.end(),
                     [&](const std::string& name) { return IsStatic(point.scenario, name); }),
      st.plan.scenarios.end());
  st.plan.calibrate_from_runs = false;
  st.plan.start_order = StartOrder(st.plan.runs);
  return Status::Ok();
}

// Point i's folder opened and planned, its partial runs deleted, its rows appended to
// `manifest` (a controller row of a sharing point waits for its owner's S1 rows).
Status PlanPoint(const config::SweepSpec& spec, const std::vector<config::SweepPoint>& points,
                 std::size_t i, const std::vector<std::size_t>& owners, const SweepOptions& options,
                 std::vector<PointState>& states, results::Manifest& manifest) {
  Env* env = options.env;
  const config::SweepPoint& point = points[i];
  PointState& st = states[i];
  st.dir = options.out_dir + "/points/" + point.name;
  st.owner = owners[i];
  st.baseline = Baseline(point.scenario);
  Result<OpenedFolder> opened =
      OpenFolder(point.scenario, point.config_text, PointOptions(options, spec, st.dir));
  if (!opened.ok()) return opened.status();
  st.inputs = std::move(opened->inputs);
  st.plan = std::move(opened->plan);
  if (st.owner != i) NOISEVSL_RETURN_IF_ERROR(DropSharedRuns(point, st, env));
  for (const PlannedRun& r : st.plan.runs) {
    if (!r.complete) NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(st.dir, r.dir, env));
  }
  const std::size_t first_row = manifest.rows.size();
  NOISEVSL_RETURN_IF_ERROR(
      AppendPlanRows(st.plan, point.scenario, point.name, "points/" + point.name + "/", &manifest));
  const std::string& cal_name = point.scenario.experiment.calibration_scenario;
  for (std::size_t k = first_row; k < manifest.rows.size(); ++k) {
    results::ManifestRow& row = manifest.rows[k];
    if (st.owner == i && row.scenario == cal_name) st.s1_rows.push_back(k);
    if (st.owner != i && st.baseline && IsController(point.scenario, row.scenario))
      row.waits_for = states[st.owner].s1_rows;
  }
  return Status::Ok();
}

// Point i's calibration as far as it can be known now: an owner's configured means (or,
// --plan-only between a scheduler's arrays, its S1 rows' calibration once they are
// complete, as its experiment would compute it); a sharing point's from its owner's S1.
Result<std::optional<Calibration>> PointCalibration(const std::vector<config::SweepPoint>& points,
                                                    const std::vector<PointState>& states,
                                                    std::size_t i, bool plan_only, Env* env) {
  const PointState& st = states[i];
  if (plan_only && st.owner == i && st.baseline)
    return SharedCalibration(points[i], st, points[i], st, env);
  if (st.owner == i || !st.baseline)
    return CalibrationBeforeRuns(points[i].scenario, st.plan, st.dir, env);
  return SharedCalibration(points[i], st, points[st.owner], states[st.owner], env);
}

// The runs and simulated hours still to do and the runs skipped, per point.
std::vector<ProgressSnapshot> WorkPerPoint(const std::vector<config::SweepPoint>& points,
                                           const std::vector<PointState>& states) {
  std::vector<ProgressSnapshot> todo(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (const PlannedRun& r : states[i].plan.runs) {
      if (r.complete) {
        ++todo[i].skipped;
      } else {
        ++todo[i].waiting;
        todo[i].total_h += points[i].scenario.evaluation.duration_h;
      }
    }
  }
  return todo;
}

// A point's schedule back on its whole plan: the runs left out (controller runs of a point
// whose owner's S1 is not complete) failed for want of a calibration.
ScheduleResult OnWholePlan(const ScheduleResult& sched, const std::vector<std::size_t>& in_run,
                           const Plan& plan, const std::string& why_not_run) {
  ScheduleResult merged;
  merged.cancelled = sched.cancelled;
  merged.error = sched.error;
  merged.calibration = sched.calibration;
  merged.states.assign(plan.runs.size(), RunState::kFailed);
  for (const PlannedRun& p : plan.runs) {
    RunRecord rec;
    rec.scenario = p.scenario;
    rec.seed = p.seed;
    rec.dir = p.dir;
    rec.error = why_not_run;
    merged.records.push_back(std::move(rec));
  }
  for (std::size_t k = 0; k < in_run.size(); ++k) {
    merged.states[in_run[k]] = sched.states[k];
    merged.records[in_run[k]] = sched.records[k];
  }
  return merged;
}

// Point i scheduled and finished (its summary written) as an experiment of its own.
Result<ExperimentResult> RunPoint(const config::SweepSpec& spec,
                                  const std::vector<config::SweepPoint>& points, std::size_t i,
                                  const PointState& st, const std::optional<Calibration>& cal,
                                  const SweepOptions& options, const RunFn& run_fn,
                                  ExperimentObserver& observer) {
  const config::SweepPoint& point = points[i];
  ExperimentOptions eo = PointOptions(options, spec, st.dir);
  // A point whose owner's S1 is not complete (a failed S1 run) cannot calibrate: its
  // controller runs fail, the others run.
  const bool no_calibration = st.owner != i && st.baseline && !cal.has_value();
  Plan run_plan = st.plan;
  std::vector<std::size_t> in_run;  // st.plan index of each run_plan run
  run_plan.runs.clear();
  for (std::size_t k = 0; k < st.plan.runs.size(); ++k) {
    if (no_calibration && IsController(point.scenario, st.plan.runs[k].scenario)) continue;
    run_plan.runs.push_back(st.plan.runs[k]);
    in_run.push_back(k);
  }
  run_plan.start_order = StartOrder(run_plan.runs);
  ScheduleContext ctx;
  ctx.scenario = &point.scenario;
  ctx.options = &eo;
  ctx.run_fn = &run_fn;
  ctx.inputs = st.inputs.has_value() ? &*st.inputs : nullptr;
  ctx.calibration = cal;
  ProcessPool pool;
  Result<ScheduleResult> sched = Schedule(run_plan, pool, observer, ctx);
  if (!sched.ok()) return sched.status();
  const std::string why = fmt::format(
      "not run: the {} runs of point {}, which this point's calibration needs, are not all "
      "complete",
      point.scenario.experiment.calibration_scenario, points[st.owner].name);
  InstallCancelSignalHandlers();  // Schedule restored the old ones
  return Finish(point.scenario, st.plan, OnWholePlan(*sched, in_run, st.plan, why), eo, observer);
}

}  // namespace

Result<SweepResult> RunSweep(const config::SweepSpec& spec, std::string_view sweep_text,
                             const std::vector<config::SweepPoint>& points,
                             const SweepOptions& options, const RunFn& run_fn) {
  if (options.out_dir.empty()) return Status::InvalidInput("--out: an output folder is required");
  if (options.env == nullptr) return Status::Internal("RunSweep: no Env");
  if (points.empty()) return Status::InvalidInput("the sweep has no points");
  Env* env = options.env;
  const std::string& dir = options.out_dir;
  // The options of every point first, so that a usage error writes nothing.
  for (const config::SweepPoint& p : points) {
    if (Status st = CheckExperimentOptions(p.scenario, PointOptions(options, spec, dir)); !st.ok())
      return st.WithContext("point " + p.name);
  }
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  if (options.lock_folder) NOISEVSL_RETURN_IF_ERROR(options.lock_folder(dir));
  NOISEVSL_RETURN_IF_ERROR(ClaimSweepFolder(dir, sweep_text, options.force, env));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "points"));

  const std::vector<std::size_t> owners = CalibrationOwners(points);
  std::vector<PointState> states(points.size());
  results::Manifest manifest;
  manifest.config_base = options.config_base;
  for (std::size_t i = 0; i < points.size(); ++i)
    NOISEVSL_RETURN_IF_ERROR(PlanPoint(spec, points, i, owners, options, states, manifest));
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(dir + "/manifest.tsv", results::ManifestTsv(manifest)));

  SweepResult result;
  result.planned_runs = manifest.rows.size();
  // The calibrations computable now (all a --plan-only sweep does besides the folders).
  std::vector<std::optional<Calibration>> calibrations(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    Result<std::optional<Calibration>> cal =
        PointCalibration(points, states, i, options.plan_only, env);
    if (!cal.ok()) return cal.status();
    calibrations[i] = *cal;
  }
  if (options.plan_only) return result;

  std::unique_ptr<ExperimentObserver> stream =
      NewStreamObserver(options.progress, options.progress_interval_s, options.resume_command);
  SweepObserver observer(stream.get(), options.observer, env);
  const std::vector<ProgressSnapshot> todo = WorkPerPoint(points, states);
  ProgressSnapshot before;
  ResetCancel();
  // Between points too (each Schedule installs and restores its own).
  InstallCancelSignalHandlers();
  struct Restore {
    ~Restore() { RestoreCancelSignalHandlers(); }
  } restore;
  for (std::size_t i = 0; i < points.size() && !result.cancelled; ++i) {
    const PointState& st = states[i];
    if (CancelRequested()) {
      result.cancelled = true;
      break;
    }
    ProgressSnapshot after;
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      after.waiting += todo[j].waiting;
      after.skipped += todo[j].skipped;
      after.total_h += todo[j].total_h;
    }
    observer.SetOthers(before, after);
    observer.SetPoint("points/" + points[i].name + "/");
    if (st.owner != i && st.baseline) {  // the owner's S1 has run by now
      Result<std::optional<Calibration>> cal = PointCalibration(points, states, i, false, env);
      if (!cal.ok()) return cal.status();
      calibrations[i] = *cal;
    }
    Result<ExperimentResult> finished =
        RunPoint(spec, points, i, st, calibrations[i], options, run_fn, observer);
    if (!finished.ok()) return finished.status();
    result.completed += finished->completed;
    result.skipped += finished->skipped;
    result.failed += finished->failed;
    result.points.push_back({points[i].name, points[st.owner].name, *finished});
    before.done += finished->completed;
    before.failed += finished->failed;
    before.skipped += finished->skipped;
    before.done_h += todo[i].total_h;
    before.total_h += todo[i].total_h;
    result.cancelled = finished->cancelled;
  }
  if (result.cancelled) return result;
  Result<results::SweepTable> table = SweepTableFromPoints(spec, points, dir, env);
  if (!table.ok()) return table.status();
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/sweep.csv", results::SweepCsv(*table)));
  return result;
}

namespace {

results::MeanSd TravelTimeOfAll(const results::ScenarioSummary& sc) {
  const auto p = sc.mobility.find("24h");
  if (p == sc.mobility.end()) return {};
  const auto c = p->second.find("all");
  if (c == p->second.end()) return {};
  const auto m = c->second.find("travel_time_mean_s");
  return m == c->second.end() ? results::MeanSd{} : m->second;
}
}  // namespace

namespace {

// The metrics of a sweep table: the union over the points' summaries, in a fixed order.
struct SweepMetrics {
  std::set<std::string> periods, classes, transition_periods;
  bool travel_time = false;  // some point's summary has travel times (issue #15)
};

SweepMetrics MetricsOf(const std::vector<results::ExperimentSummary>& summaries) {
  SweepMetrics m;
  for (const results::ExperimentSummary& s : summaries) {
    for (const results::ScenarioSummary& sc : s.scenarios) {
      for (const auto& [period, v] : sc.leq_dba) m.periods.insert(period);
      for (const auto& [cls, by_period] : sc.speed_kmh) {
        if (by_period.count("24h") != 0) m.classes.insert(cls);
      }
      for (const auto& [period, v] : sc.transitions) m.transition_periods.insert(period);
      m.travel_time = m.travel_time || TravelTimeOfAll(sc).n > 0;
    }
  }
  return m;
}

std::vector<std::string> MetricNames(const SweepMetrics& m) {
  std::vector<std::string> names;
  for (const std::string& p : m.periods) names.push_back("leq_" + p + "_dba");
  for (const std::string& c : m.classes) names.push_back("speed_" + c + "_24h_kmh");
  for (const std::string& p : m.transition_periods) names.push_back("transitions_" + p);
  if (!m.transition_periods.empty()) names.emplace_back("transitions_total");
  for (const std::string& p : m.periods) names.push_back("delta_leq_" + p + "_db");
  for (const std::string& c : m.classes) names.push_back("delta_speed_" + c + "_24h_kmh");
  if (m.travel_time) names.emplace_back("travel_time_all_24h_s");
  return names;
}

// A scenario's values of the levels, speeds and transitions metrics (the deltas and travel
// time are added by the caller).
std::vector<results::MeanSd> MetricValues(const SweepMetrics& m,
                                          const results::ScenarioSummary& sc) {
  const auto& periods = m.periods;
  const auto& classes = m.classes;
  const auto& transition_periods = m.transition_periods;
  std::vector<results::MeanSd> v;
  for (const std::string& p : periods) {
    auto it = sc.leq_dba.find(p);
    v.push_back(it == sc.leq_dba.end() ? results::MeanSd{} : it->second);
  }
  for (const std::string& c : classes) {
    results::MeanSd m;
    if (auto it = sc.speed_kmh.find(c); it != sc.speed_kmh.end()) {
      if (auto jt = it->second.find("24h"); jt != it->second.end()) m = jt->second;
    }
    v.push_back(m);
  }
  results::MeanSd total;  // the sum of the periods' means (the mean of the runs' sums)
  for (const std::string& p : transition_periods) {
    auto it = sc.transitions.find(p);
    v.push_back(it == sc.transitions.end() ? results::MeanSd{} : it->second);
    if (it != sc.transitions.end() && std::isfinite(it->second.mean)) {
      total.mean = (std::isfinite(total.mean) ? total.mean : 0.0) + it->second.mean;
      total.n = it->second.n;
    }
  }
  if (!transition_periods.empty()) v.push_back(total);
  return v;
}

Result<std::vector<results::ExperimentSummary>> PointSummaries(
    const std::vector<config::SweepPoint>& points, const std::string& dir, Env* env) {
  std::vector<results::ExperimentSummary> summaries;
  for (const config::SweepPoint& p : points) {
    const std::string path = dir + "/points/" + p.name + "/summary.json";
    Result<std::string> text = env->ReadFile(path);
    if (!text.ok()) return text.status();
    Result<results::ExperimentSummary> s = results::ParseSummaryJson(*text, path);
    if (!s.ok()) return s.status();
    summaries.push_back(std::move(*s));
  }
  return summaries;
}

}  // namespace

Result<results::SweepTable> SweepTableFromPoints(const config::SweepSpec& spec,
                                                 const std::vector<config::SweepPoint>& points,
                                                 const std::string& dir, Env* env) {
  Result<std::vector<results::ExperimentSummary>> loaded = PointSummaries(points, dir, env);
  if (!loaded.ok()) return loaded.status();
  const std::vector<results::ExperimentSummary>& summaries = *loaded;
  const SweepMetrics metrics = MetricsOf(summaries);
  results::SweepTable table;
  for (const config::SweepAxis& a : spec.axes) table.axes.push_back(a.key);
  table.metrics = MetricNames(metrics);
  const auto values = [&](const results::ScenarioSummary& sc) { return MetricValues(metrics, sc); };
  const auto& periods = metrics.periods;
  const auto& classes = metrics.classes;
  const bool travel_time = metrics.travel_time;
  const std::vector<std::size_t> owners = CalibrationOwners(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string& cal_name = points[i].scenario.experiment.calibration_scenario;
    const results::ExperimentSummary& own = summaries[owners[i]];
    const results::ScenarioSummary* ref = nullptr;
    for (const results::ScenarioSummary& sc : own.scenarios) {
      if (sc.name == cal_name) ref = &sc;
    }
    // Configuration order; a static scenario of a point that does not run it is its owner's.
    std::vector<const results::ScenarioSummary*> rows;
    for (const config::ScenarioSpec& spec_sc : points[i].scenario.scenarios) {
      const results::ExperimentSummary& from =
          spec_sc.kind == config::ScenarioKind::kStatic ? own : summaries[i];
      for (const results::ScenarioSummary& sc : from.scenarios) {
        if (sc.name == spec_sc.name) rows.push_back(&sc);
      }
    }
    const std::vector<results::MeanSd> ref_values =
        ref != nullptr ? values(*ref) : std::vector<results::MeanSd>();
    for (const results::ScenarioSummary* sc : rows) {
      results::SweepRow row;
      row.point = points[i].name;
      row.scenario = sc->name;
      row.static_from = points[owners[i]].name;
      row.axis_values = points[i].labels;
      row.n_ok = sc->OkRuns();
      row.metrics = values(*sc);
      const std::size_t level_and_speed = periods.size() + classes.size();
      for (std::size_t k = 0; k < level_and_speed; ++k) {
        results::MeanSd d;
        if (!ref_values.empty()) {
          d.mean = row.metrics[k].mean - ref_values[k].mean;
          d.n = std::min(row.metrics[k].n, ref_values[k].n);
        }
        row.metrics.push_back(d);
      }
      if (travel_time) row.metrics.push_back(TravelTimeOfAll(*sc));
      table.rows.push_back(std::move(row));
    }
  }
  return table;
}

}  // namespace noisevsl::campaign
