// Schedule: the experiment's runs in forked children (experiment/pool.h), the calibration
// between the calibration sources and the runs waiting for it, and interrupts.
#include <fmt/core.h>

#include <algorithm>
#include <csignal>
#include <string>
#include <thread>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/run/cancel.h"

namespace noisevsl::experiment {
namespace {

// The scheduler's state: the plan's runs, their states and the calibration.
class Scheduler {
 public:
  Scheduler(const Plan& plan, ProcessPool& pool, ExperimentObserver& observer,
            const ScheduleContext& ctx)
      : plan_(plan),
        pool_(pool),
        observer_(observer),
        sc_(*ctx.scenario),
        options_(*ctx.options),
        run_fn_(*ctx.run_fn),
        inputs_(ctx.inputs),
        env_(ctx.options->env),
        dir_(ctx.options->out_dir),
        hours_(plan.runs.size(), 0.0),
        started_s_(plan.runs.size(), 0.0),
        pool_id_(plan.runs.size(), -1) {
    result_.states.assign(plan.runs.size(), RunState::kPending);
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      const PlannedRun& p = plan.runs[i];
      RunRecord rec;
      rec.scenario = p.scenario;
      rec.seed = p.seed;
      rec.dir = p.dir;
      rec.ok = p.complete;
      result_.records.push_back(rec);
      if (p.complete) result_.states[i] = RunState::kSkipped;
    }
    calibration_ready_ = !plan.calibrate_from_runs;
  }

  Result<ScheduleResult> Run(std::optional<Calibration> initial) {
    result_.calibration = std::move(initial);
    start_s_ = env_->NowSeconds();
    NOISEVSL_RETURN_IF_ERROR(UpdateCalibration());
    int jobs =
        options_.jobs > 0 ? options_.jobs : static_cast<int>(std::thread::hardware_concurrency());
    jobs = std::max(1, jobs);
    ResetCancel();
    InstallCancelSignalHandlers();
    Snapshot(true);
    Status loop_error;
    for (;;) {
      if (CancelRequested()) {
        Cancel();
      } else {
        while (pool_.running() < jobs) {
          const std::size_t next = NextRun();
          if (next == kNone) break;
          if (Status st = StartRun(next); !st.ok()) {
            loop_error = st;
            RequestCancel();
            break;
          }
        }
      }
      if (pool_.running() == 0) break;
      for (const ProcessPool::Event& ev : pool_.Wait(0.25)) {
        if (Status st = OnEvent(ev); !st.ok() && loop_error.ok()) {
          loop_error = st;
          RequestCancel();
        }
      }
      Snapshot(false);
    }
    Snapshot(true);
    result_.cancelled = CancelRequested();
    RestoreCancelSignalHandlers();
    result_.error = loop_error;
    return std::move(result_);
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // The first pending run of the start order that may start now.
  std::size_t NextRun() const {
    for (std::size_t i : plan_.start_order) {
      if (result_.states[i] != RunState::kPending) continue;
      if (plan_.runs[i].needs_calibration && !calibration_ready_) continue;
      return i;
    }
    return kNone;
  }

  std::string LogPath(const PlannedRun& p) const {
    return dir_ + "/logs/" + run::RunDirName(p.scenario, p.seed) + ".log";
  }

  Status StartRun(std::size_t i) {
    const PlannedRun& p = plan_.runs[i];
    run::RunRequest request;
    request.scenario = &sc_;
    request.scenario_name = p.scenario;
    request.seed = p.seed;
    request.out_dir = dir_ + "/" + p.dir;
    request.backend = options_.backend;
    request.env = env_;
    request.inputs = inputs_;
    if (p.needs_calibration && result_.calibration)
      request.period_means_dba = result_.calibration->mean_level_dba;
    const RunFn& run_fn = run_fn_;
    Result<int> id = pool_.Start(
        [&run_fn, request](const ProcessPool::ProgressFn& progress) {
          run::RunRequest r = request;
          r.progress = progress;
          return run_fn(r);
        },
        LogPath(p), options_.run_timeout_s, "experiment.run_timeout_s");
    if (!id.ok()) return id.status();
    result_.states[i] = RunState::kRunning;
    pool_id_[i] = *id;
    started_s_[i] = env_->NowSeconds();
    hours_[i] = 0;
    observer_.RunStarted(p);
    return Status::Ok();
  }

  // Forwards the signal once; kills the children after the grace time or a second signal.
  void Cancel() {
    if (!forwarded_) {
      const int sig = g_cancel_signal.load() != 0 ? g_cancel_signal.load() : SIGTERM;
      pool_.SignalAll(sig);
      forwarded_ = true;
      cancel_s_ = env_->NowSeconds();
      observer_.Interrupting(pool_.running(), options_.cancel_grace_s);
    } else if (!killed_ && (g_cancel_signals.load() >= 2 ||
                            env_->NowSeconds() - cancel_s_ > options_.cancel_grace_s)) {
      pool_.SignalAll(SIGKILL);
      killed_ = true;
    }
  }

  Status OnEvent(const ProcessPool::Event& ev) {
    std::size_t i = 0;
    while (i < plan_.runs.size() &&
           !(result_.states[i] == RunState::kRunning && pool_id_[i] == ev.id))
      ++i;
    if (i == plan_.runs.size()) return Status::Ok();
    const PlannedRun& p = plan_.runs[i];
    RunRecord& rec = result_.records[i];
    if (ev.kind == ProcessPool::Event::Kind::kProgress) {
      hours_[i] = std::clamp(ev.value, 0.0, sc_.evaluation.duration_h);
      return Status::Ok();
    }
    const double wall = env_->NowSeconds() - started_s_[i];
    Status st = ev.status;
    if (st.ok() && !IsCompleteRun(dir_ + "/" + p.dir, sc_.hash, p.scenario, p.seed, env_)) {
      st = Status::Internal("the run reported success but " + p.dir +
                            "/run.json is missing, not ok or of another configuration");
    }
    if (st.ok()) {
      result_.states[i] = RunState::kDone;
      rec.ok = true;
      observer_.RunDone(p, wall);
    } else if (CancelRequested() && st.code() == StatusCode::kCancelled) {
      result_.states[i] = RunState::kCancelled;
      rec.error = "cancelled";
    } else {
      result_.states[i] = RunState::kFailed;
      rec.error = st.ToString();
      observer_.RunFailed(p, rec.error, wall, LogPath(p));
    }
    observer_.RunEnded(rec);
    if (options_.on_run_finished) options_.on_run_finished(rec);
    return CancelRequested() ? Status::Ok() : UpdateCalibration();
  }

  // Calibrates once every source run is complete; on a failed source, fails the runs
  // waiting for it. Returns an I/O error only.
  Status UpdateCalibration() {
    if (calibration_ready_ || calibration_failed_) return Status::Ok();
    std::vector<std::string> sources;
    std::string failed_sources;
    for (std::size_t i = 0; i < plan_.runs.size(); ++i) {
      if (!plan_.runs[i].calibration_source) continue;
      const RunState s = result_.states[i];
      if (s == RunState::kFailed)
        failed_sources += (failed_sources.empty() ? "" : ", ") + plan_.runs[i].dir;
      if (s == RunState::kPending || s == RunState::kRunning) return Status::Ok();
      sources.push_back(plan_.runs[i].dir);
    }
    const std::string& cal_name = plan_.calibration_scenario;
    std::string why;
    if (!failed_sources.empty()) {
      why = fmt::format("not run: the calibration needs every {} run, and {} failed", cal_name,
                        failed_sources);
    } else if (!sources.empty()) {
      Result<Calibration> cal = CalibrateFromRuns(sc_.control.target, dir_, sources, env_);
      if (cal.ok()) {
        NOISEVSL_RETURN_IF_ERROR(
            env_->WriteFileAtomic(dir_ + "/calibration.json", CalibrationJson(*cal, sc_.hash)));
        result_.calibration = *cal;
        calibration_ready_ = true;
        observer_.Calibrated(*cal, cal_name, sources.size(), dir_ + "/calibration.json");
        return Status::Ok();
      }
      why = "not run: calibration failed: " + cal.status().message();
    } else {
      return Status::Ok();  // no source planned: nothing needs it
    }
    calibration_failed_ = true;
    for (std::size_t i = 0; i < plan_.runs.size(); ++i) {
      if (plan_.runs[i].needs_calibration && result_.states[i] == RunState::kPending) {
        result_.states[i] = RunState::kFailed;
        result_.records[i].error = why;
        observer_.RunFailed(plan_.runs[i], why, -1, "");
      }
    }
    return Status::Ok();
  }

  void Snapshot(bool force) {
    ProgressSnapshot s;
    const double run_h = sc_.evaluation.duration_h;
    for (std::size_t i = 0; i < plan_.runs.size(); ++i) {
      switch (result_.states[i]) {
        case RunState::kSkipped:
          ++s.skipped;
          continue;
        case RunState::kDone:
          ++s.done;
          break;
        case RunState::kFailed:
        case RunState::kCancelled:
          ++s.failed;
          break;
        case RunState::kRunning:
          ++s.running;
          break;
        case RunState::kPending:
          ++s.waiting;
          break;
      }
      s.total_h += run_h;
      const RunState st = result_.states[i];
      s.done_h += st == RunState::kDone || st == RunState::kFailed ? run_h : hours_[i];
    }
    s.elapsed_s = env_->NowSeconds() - start_s_;
    if (s.done_h > 0 && s.total_h > s.done_h)
      s.eta_s = s.elapsed_s * (s.total_h - s.done_h) / s.done_h;
    if (s.total_h <= s.done_h) s.eta_s = 0;
    observer_.Progress(s, force);
  }

  const Plan& plan_;
  ProcessPool& pool_;
  ExperimentObserver& observer_;
  const config::Scenario& sc_;
  const ExperimentOptions& options_;
  const RunFn& run_fn_;
  const run::RunInputs* inputs_;
  Env* env_;
  const std::string& dir_;
  ScheduleResult result_;
  std::vector<double> hours_, started_s_;
  std::vector<int> pool_id_;
  bool calibration_ready_ = false, calibration_failed_ = false;
  bool forwarded_ = false, killed_ = false;
  double start_s_ = 0, cancel_s_ = 0;
};

}  // namespace

Result<ScheduleResult> Schedule(const Plan& plan, ProcessPool& pool, ExperimentObserver& observer,
                                const ScheduleContext& context) {
  if (context.scenario == nullptr || context.options == nullptr || context.run_fn == nullptr ||
      context.options->env == nullptr) {
    return Status::Internal("Schedule: incomplete context");
  }
  Scheduler scheduler(plan, pool, observer, context);
  return scheduler.Run(context.calibration);
}

}  // namespace noisevsl::experiment
