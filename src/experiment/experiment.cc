#include "noisevsl/experiment/experiment.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <optional>
#include <thread>
#include <tuple>
#include <utility>

#include "noisevsl/common/env.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/experiment/cancel.h"
#include "noisevsl/experiment/pool.h"
#include "noisevsl/results/run_summary.h"

namespace noisevsl::experiment {
namespace {

namespace fs = std::filesystem;

enum class State { kPending, kSkipped, kRunning, kDone, kFailed, kCancelled };

struct Planned {
  RunRecord record;
  State state = State::kPending;
  bool needs_calibration = false;  // controller scenario under "baseline"
  bool is_calibration_source = false;
  double hours = 0;  // simulated hours reported so far
  double started_s = 0;
  int pool_id = -1;
};

std::string Hms(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

// Progress display on a stream: one '\r'-refreshed line on a terminal, else a line every
// interval_s. Event lines (a run ended) are always printed in full.
class ProgressDisplay {
 public:
  ProgressDisplay(std::FILE* out, double interval_s, double start_s)
      : out_(out),
        tty_(out != nullptr && ::isatty(::fileno(out)) == 1),
        interval_s_(tty_ ? 1.0 : interval_s),
        start_s_(start_s),
        last_s_(start_s) {}

  void Event(const std::string& line) {
    if (out_ == nullptr) return;
    if (tty_ && drawn_) std::fputs("\r\x1b[K", out_);
    std::fputs(TerminalSafe(line).c_str(), out_);  // run errors may quote input
    std::fputc('\n', out_);
    drawn_ = false;
    std::fflush(out_);
  }

  void Tick(const std::vector<Planned>& plan, double now_s, bool force) {
    if (out_ == nullptr) return;
    if (!force && now_s - last_s_ < interval_s_ && (!tty_ || drawn_)) return;
    last_s_ = now_s;
    double total = 0, done = 0;
    int n_done = 0, n_failed = 0, n_running = 0, n_waiting = 0, n_skipped = 0;
    for (const Planned& p : plan) {
      switch (p.state) {
        case State::kSkipped:
          ++n_skipped;
          continue;
        case State::kDone:
          ++n_done;
          break;
        case State::kFailed:
        case State::kCancelled:
          ++n_failed;
          break;
        case State::kRunning:
          ++n_running;
          break;
        case State::kPending:
          ++n_waiting;
          break;
      }
      total += run_hours_;
      done += p.state == State::kDone || p.state == State::kFailed ? run_hours_ : p.hours;
    }
    const double elapsed = now_s - start_s_;
    std::string eta = "?";
    if (done > 0 && total > done) eta = Hms(elapsed * (total - done) / done);
    if (total <= done) eta = Hms(0);
    const std::string line = fmt::format(
        "experiment: {:.1f}/{:.1f} sim-h ({:.0f}%) | runs {} done, {} failed, {} running, {} "
        "waiting, {} skipped | {} elapsed, ~{} left",
        done, total, total > 0 ? 100.0 * done / total : 100.0, n_done, n_failed, n_running,
        n_waiting, n_skipped, Hms(elapsed), eta);
    if (tty_) {
      std::fputs("\r\x1b[K", out_);
      std::fputs(line.c_str(), out_);
      drawn_ = true;
    } else {
      std::fputs(line.c_str(), out_);
      std::fputc('\n', out_);
    }
    std::fflush(out_);
  }

  void Finish() {
    if (out_ != nullptr && tty_ && drawn_) std::fputc('\n', out_);
    drawn_ = false;
  }
  void set_run_hours(double h) { run_hours_ = h; }

 private:
  std::FILE* out_;
  bool tty_;
  double interval_s_;
  double start_s_, last_s_;
  bool drawn_ = false;
  double run_hours_ = 0;
};

// Chooses the next run to start: calibration sources first, then runs that waited for
// the calibration (when it is ready), then the rest, each in configuration order.
Planned* NextRun(std::vector<Planned>& plan, bool calibration_ready) {
  for (int pass = 0; pass < 3; ++pass) {
    for (Planned& p : plan) {
      if (p.state != State::kPending) continue;
      if (p.needs_calibration && !calibration_ready) continue;
      if (pass == 0 && p.is_calibration_source) return &p;
      if (pass == 1 && p.needs_calibration) return &p;
      if (pass == 2) return &p;
    }
  }
  return nullptr;
}

}  // namespace

namespace {

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// The configuration hash of the runs in DIR/runs (the first run.json naming one that is
// not `ours`, else `ours` if any names it, else ""), and where it was read.
std::pair<std::string, std::string> RunsHash(const std::string& dir, const std::string& ours) {
  std::error_code ec;
  std::pair<std::string, std::string> found;
  std::vector<fs::path> runs;
  for (fs::directory_iterator it(dir + "/runs", ec), end; !ec && it != end; it.increment(ec))
    runs.push_back(it->path());
  std::sort(runs.begin(), runs.end());
  for (const fs::path& run : runs) {
    const std::string hash = results::RunConfigHash(run.string(), Env::Default());
    if (hash.empty()) continue;
    const std::string where = (run / "run.json").string();
    if (hash != ours) return {hash, where};
    if (found.first.empty()) found = {hash, where};
  }
  return found;
}

}  // namespace

Status ClaimFolder(const std::string& dir, const config::Scenario& scenario,
                   std::string_view config_text, bool force) {
  Env* env = Env::Default();
  NOISEVSL_RETURN_IF_ERROR(env->CreateDirs(dir));
  const std::string hash_path = dir + "/config_hash.txt";
  std::string old_hash, where;
  if (env->FileExists(hash_path)) {
    Result<std::string> old = env->ReadFile(hash_path);
    if (!old.ok()) return old.status();
    old_hash = Trimmed(*old);
    where = hash_path;
  } else {
    std::tie(old_hash, where) = RunsHash(dir, scenario.hash);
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
      NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, name));
    }
  }
  NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/config.toml", config_text));
  return env->WriteFileAtomic(hash_path, scenario.hash + "\n");
}

Result<ExperimentResult> RunExperiment(const config::Scenario& scenario,
                                       std::string_view config_text,
                                       const ExperimentOptions& options, const RunFn& run_fn) {
  Env* env = Env::Default();
  const std::string& dir = options.out_dir;
  if (dir.empty()) return Status::InvalidInput("--out: an output folder is required");

  // Seeds and scenarios.
  const std::vector<std::uint32_t>& all_seeds = scenario.experiment.seeds;
  if (options.seeds < 0 || static_cast<size_t>(options.seeds) > all_seeds.size()) {
    return Status::InvalidInput(
        fmt::format("--seeds {}: expected 1..{} (the number of experiment.seeds of {})",
                    options.seeds, all_seeds.size(), scenario.source_name));
  }
  const std::vector<std::uint32_t> seeds(
      all_seeds.begin(), options.seeds == 0 ? all_seeds.end() : all_seeds.begin() + options.seeds);
  if (seeds.empty()) return Status::InvalidInput("experiment.seeds: no seeds to run");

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
  const bool baseline = scenario.control.target.calibrate == config::TargetCalibration::kBaseline;
  const std::string& cal_name = scenario.experiment.calibration_scenario;
  auto selected = [&](const config::ScenarioSpec& s) {
    if (options.scenarios.empty()) return true;
    if (std::find(options.scenarios.begin(), options.scenarios.end(), s.name) !=
        options.scenarios.end()) {
      return true;
    }
    return false;
  };
  bool any_needs_cal = false, cal_selected = false;
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    if (!selected(s)) continue;
    if (s.kind == config::ScenarioKind::kController && baseline) any_needs_cal = true;
    if (s.name == cal_name) cal_selected = true;
  }
  if (baseline && (any_needs_cal || cal_selected)) {
    auto it = std::find_if(scenario.scenarios.begin(), scenario.scenarios.end(),
                           [&](const config::ScenarioSpec& s) { return s.name == cal_name; });
    if (it == scenario.scenarios.end()) {
      return Status::InvalidInput(
          fmt::format("experiment.calibration_scenario: \"{}\" is not a scenario of {}", cal_name,
                      scenario.source_name));
    }
    if (it->kind != config::ScenarioKind::kStatic) {
      return Status::InvalidInput(fmt::format(
          "experiment.calibration_scenario: \"{}\" must be a static scenario", cal_name));
    }
  }

  // The folder: refuse another configuration's results.
  NOISEVSL_RETURN_IF_ERROR(Env::Default()->CreateDirs(dir));
  if (options.lock_folder) NOISEVSL_RETURN_IF_ERROR(options.lock_folder(dir));
  NOISEVSL_RETURN_IF_ERROR(ClaimFolder(dir, scenario, config_text, options.force));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "runs"));
  NOISEVSL_RETURN_IF_ERROR(CreateDirsInside(dir, "logs"));
  if (options.prepare) NOISEVSL_RETURN_IF_ERROR(options.prepare(dir));

  // The plan, in configuration order; complete runs are skipped, others cleaned.
  std::vector<Planned> plan;
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    const bool needed_source = baseline && any_needs_cal && s.name == cal_name;
    // Scenarios not selected are not run, but their complete runs are collected, so that
    // summary.json keeps describing every scenario of the folder (`--scenarios S3` after
    // a full experiment must not drop S1 and S2 from it).
    const bool run_it = selected(s) || needed_source;
    for (std::uint32_t seed : seeds) {
      Planned p;
      p.record.scenario = s.name;
      p.record.seed = seed;
      p.record.dir = "runs/" + RunDirName(s.name, seed);
      p.needs_calibration = baseline && s.kind == config::ScenarioKind::kController;
      p.is_calibration_source = baseline && s.name == cal_name;
      const std::string run_dir = dir + "/" + p.record.dir;
      if (IsCompleteRun(run_dir, scenario.hash, s.name, seed)) {
        p.state = State::kSkipped;
        p.record.ok = true;
      } else if (!run_it) {
        continue;  // not selected and not complete: left as it is
      } else {
        NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, p.record.dir));
      }
      plan.push_back(std::move(p));
    }
  }

  // Calibration.
  std::optional<Calibration> calibration;
  bool calibration_ready = !baseline;
  bool calibration_failed = false;
  if (!baseline) {
    bool any_controller = false;
    for (const Planned& p : plan) {
      for (const config::ScenarioSpec& s : scenario.scenarios) {
        if (s.name == p.record.scenario && s.kind == config::ScenarioKind::kController)
          any_controller = true;
      }
    }
    Result<Calibration> cal = CalibrationFromConfig(scenario.control.target);
    if (cal.ok()) {
      calibration = *cal;
      NOISEVSL_RETURN_IF_ERROR(
          env->WriteFileAtomic(dir + "/calibration.json", CalibrationJson(*cal, scenario.hash)));
    } else if (any_controller) {
      return cal.status();
    }
  }
  ProgressDisplay display(options.progress, options.progress_interval_s, env->NowSeconds());
  display.set_run_hours(scenario.evaluation.duration_h);
  // Calibrates once every source run is complete; on a failed source, fails the
  // dependent runs. Returns an I/O error only.
  auto update_calibration = [&]() -> Status {
    if (calibration_ready || calibration_failed) return Status::Ok();
    std::vector<std::string> sources;
    std::string failed_sources;
    for (const Planned& p : plan) {
      if (!p.is_calibration_source) continue;
      if (p.state == State::kFailed)
        failed_sources += (failed_sources.empty() ? "" : ", ") + p.record.dir;
      if (p.state == State::kPending || p.state == State::kRunning) return Status::Ok();
      sources.push_back(p.record.dir);
    }
    std::string why;
    if (!failed_sources.empty()) {
      why = fmt::format("not run: the calibration needs every {} run, and {} failed", cal_name,
                        failed_sources);
    } else if (!sources.empty()) {
      Result<Calibration> cal = CalibrateFromRuns(scenario.control.target, dir, sources);
      if (cal.ok()) {
        calibration = *cal;
        calibration_ready = true;
        NOISEVSL_RETURN_IF_ERROR(
            env->WriteFileAtomic(dir + "/calibration.json", CalibrationJson(*cal, scenario.hash)));
        std::string values;
        for (size_t i = 0; i < cal->period_names.size(); ++i) {
          values += fmt::format("{}{} {:.2f} dB(A)", i ? ", " : "", cal->period_names[i],
                                cal->mean_level_dba[i]);
        }
        display.Event(fmt::format("calibration from {} {} runs: {} -> {}/calibration.json",
                                  sources.size(), cal_name, values, dir));
        return Status::Ok();
      }
      why = "not run: calibration failed: " + cal.status().message();
    } else {
      return Status::Ok();  // no source planned: nothing needs it
    }
    calibration_failed = true;
    for (Planned& p : plan) {
      if (p.needs_calibration && p.state == State::kPending) {
        p.state = State::kFailed;
        p.record.error = why;
        display.Event(fmt::format("{} FAILED: {}", p.record.dir, why));
      }
    }
    return Status::Ok();
  };
  NOISEVSL_RETURN_IF_ERROR(update_calibration());

  int jobs =
      options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, jobs);

  ProcessPool pool;
  bool forwarded = false, killed = false;
  double cancel_s = 0;
  const bool restore_handlers = true;
  ResetCancel();
  InstallCancelSignalHandlers();
  display.Tick(plan, env->NowSeconds(), true);
  Status loop_error;
  for (;;) {
    if (CancelRequested()) {
      if (!forwarded) {
        const int sig = g_cancel_signal.load() != 0 ? g_cancel_signal.load() : SIGTERM;
        pool.SignalAll(sig);
        forwarded = true;
        cancel_s = env->NowSeconds();
        display.Event(fmt::format(
            "interrupted: waiting up to {:.0f} s for {} running run(s) to stop (signal again to "
            "kill them now)",
            options.cancel_grace_s, pool.running()));
      } else if (!killed && (g_cancel_signals.load() >= 2 ||
                             env->NowSeconds() - cancel_s > options.cancel_grace_s)) {
        pool.SignalAll(SIGKILL);
        killed = true;
      }
    } else {
      while (pool.running() < jobs) {
        Planned* next = NextRun(plan, calibration_ready);
        if (next == nullptr) break;
        RunRequest request;
        request.scenario = &scenario;
        request.scenario_name = next->record.scenario;
        request.seed = next->record.seed;
        request.out_dir = dir + "/" + next->record.dir;
        if (next->needs_calibration && calibration)
          request.period_means_dba = calibration->mean_level_dba;
        const std::string log =
            dir + "/logs/" + RunDirName(request.scenario_name, request.seed) + ".log";
        Result<int> id = pool.Start(
            [&run_fn, request](const ProcessPool::ProgressFn& progress) {
              RunRequest r = request;
              r.progress = progress;
              return run_fn(r);
            },
            log, options.run_timeout_s, "experiment.run_timeout_s");
        if (!id.ok()) {
          loop_error = id.status();
          RequestCancel();
          break;
        }
        next->state = State::kRunning;
        next->pool_id = *id;
        next->started_s = env->NowSeconds();
        next->hours = 0;
      }
      if (pool.running() == 0) break;
    }
    if (pool.running() == 0) break;

    for (const ProcessPool::Event& ev : pool.Wait(0.25)) {
      auto it = std::find_if(plan.begin(), plan.end(), [&](const Planned& p) {
        return p.state == State::kRunning && p.pool_id == ev.id;
      });
      if (it == plan.end()) continue;
      Planned& p = *it;
      if (ev.kind == ProcessPool::Event::Kind::kProgress) {
        p.hours = std::clamp(ev.value, 0.0, scenario.evaluation.duration_h);
        continue;
      }
      const std::string run_dir = dir + "/" + p.record.dir;
      const double wall = env->NowSeconds() - p.started_s;
      Status st = ev.status;
      if (st.ok() && !IsCompleteRun(run_dir, scenario.hash, p.record.scenario, p.record.seed)) {
        st = Status::Internal("the run reported success but " + p.record.dir +
                              "/run.json is missing, not ok or of another configuration");
      }
      if (st.ok()) {
        p.state = State::kDone;
        p.record.ok = true;
        display.Event(fmt::format("{} done ({} wall)", p.record.dir, Hms(wall)));
      } else if (CancelRequested() && st.code() == StatusCode::kCancelled) {
        p.state = State::kCancelled;
        p.record.error = "cancelled";
      } else {
        p.state = State::kFailed;
        p.record.error = st.ToString();
        display.Event(fmt::format("{} FAILED after {}: {} (log: {}/logs/{}.log)", p.record.dir,
                                  Hms(wall), st.ToString(), dir,
                                  RunDirName(p.record.scenario, p.record.seed)));
      }
      if (options.on_run_finished) options.on_run_finished(p.record);
      if (!CancelRequested()) {
        Status cs = update_calibration();
        if (!cs.ok()) {
          loop_error = cs;
          RequestCancel();
        }
      }
    }
    display.Tick(plan, env->NowSeconds(), false);
  }
  display.Tick(plan, env->NowSeconds(), true);
  display.Finish();
  const bool cancelled = CancelRequested();
  if (restore_handlers) RestoreCancelSignalHandlers();

  ExperimentResult result;
  for (Planned& p : plan) {
    if (p.state == State::kSkipped) ++result.skipped;
    if (p.state == State::kDone) ++result.completed;
    if (p.state == State::kFailed) ++result.failed;
    if (cancelled &&
        (p.state == State::kCancelled || p.state == State::kFailed || p.state == State::kPending)) {
      // An interrupted run is redone on resume: leave no partial folder behind.
      const std::string run_dir = dir + "/" + p.record.dir;
      if (p.state != State::kPending &&
          !IsCompleteRun(run_dir, scenario.hash, p.record.scenario, p.record.seed)) {
        NOISEVSL_RETURN_IF_ERROR(RemoveTreeInside(dir, p.record.dir));
      }
    }
    result.runs.push_back(p.record);
  }
  if (!loop_error.ok()) return loop_error;
  if (cancelled) {
    result.cancelled = true;
    if (options.progress != nullptr) {
      std::string finished;
      int n = 0;
      for (const Planned& p : plan) {
        if (p.state == State::kDone || p.state == State::kSkipped) {
          finished += (finished.empty() ? "" : " ") + RunDirName(p.record.scenario, p.record.seed);
          ++n;
        }
      }
      fmt::print(options.progress, "interrupted: {} of {} runs complete{}{}\n", n, plan.size(),
                 n ? ": " : "", finished);
      if (!options.resume_command.empty()) {
        fmt::print(options.progress, "resume with: {}\n", options.resume_command);
      }
      std::fflush(options.progress);
    }
    return result;
  }

  SummaryInput input;
  input.config_hash = scenario.hash;
  input.seeds = seeds;
  for (const config::ScenarioSpec& s : scenario.scenarios) {
    if (std::any_of(plan.begin(), plan.end(),
                    [&](const Planned& p) { return p.record.scenario == s.name; })) {
      input.scenarios.push_back(s.name);
    }
  }
  input.runs = result.runs;
  input.calibration = calibration;
  NOISEVSL_RETURN_IF_ERROR(WriteSummary(dir, input));
  if (options.progress != nullptr) {
    fmt::print(
        options.progress,
        "experiment: {} runs: {} done now, {} already complete, {} failed; {}/summary.json\n",
        plan.size(), result.completed, result.skipped, result.failed, dir);
    std::fflush(options.progress);
  }
  return result;
}

}  // namespace noisevsl::experiment
