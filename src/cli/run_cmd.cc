// noisevsl run --scenario S2 --seed 3 --out DIR [--config FILE] [--period-means day=..,...]
// noisevsl run --manifest DIR/manifest.tsv --index N   (a row of `noisevsl plan`; docs/cluster.md)
// One (scenario, seed) into DIR/runs/<scenario>_seed<seed>/, so a cluster scheduler can
// spread runs. Targets of controller scenarios: --period-means, else DIR/calibration.json
// if present, else the configuration's mean_level_dba. Exit 2 bad input, 4 SUMO failure.
// Built without SUMO (NOISEVSL_WITH_SUMO off): exit 2, "this noisevsl was built without SUMO".
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "noisevsl/campaign/cluster.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/folder_lock.h"
#include "noisevsl/common/paths.h"
#include "noisevsl/common/subprocess.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/params.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/experiment/summary.h"
#include "noisevsl/results/manifest.h"
#include "noisevsl/run/cancel.h"
#include "noisevsl/run/run.h"
#if NOISEVSL_WITH_SUMO
#include "noisevsl/sim/sumo_backend.h"
#endif

namespace noisevsl::cli {

namespace {

// Largest seed: SUMO's --seed is a C int; the same range as experiment.seeds
// (docs/configuration.md, docs/running.md).
constexpr std::uint32_t kMaxSeed = 2147483647;

// "day=86.2,evening=85,night=77" → one value per period, in the order of the periods.
// Each value a level in [0, 200] dB(A) (as control.target.periods[].mean_level_dba), each
// period given once.
Result<std::vector<double>> ParsePeriodMeans(const std::string& text,
                                             const control::TargetSpec& target) {
  std::map<std::string, double> given;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      return Status::InvalidInput(
          fmt::format("--period-means: expected NAME=dBA, got {}", QuoteInput(item)));
    }
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !std::isfinite(v)) {
      return Status::InvalidInput(fmt::format("--period-means: {}: expected a number, got {}",
                                              EscapeInput(name), QuoteInput(value)));
    }
    if (!(v >= 0 && v <= 200)) {
      return Status::InvalidInput(
          fmt::format("--period-means: {}: expected a level in [0, 200] dB(A), got {}",
                      EscapeInput(name), QuoteInput(value)));
    }
    if (!given.emplace(name, v).second) {
      return Status::InvalidInput(
          fmt::format("--period-means: period {} given twice", QuoteInput(name)));
    }
    pos = comma + 1;
  }
  std::vector<double> out;
  for (const auto& p : target.periods) {
    auto it = given.find(p.name);
    if (it == given.end())
      return Status::InvalidInput(fmt::format("--period-means: missing period \"{}\"", p.name));
    out.push_back(it->second);
    given.erase(it);
  }
  if (!given.empty()) {
    return Status::InvalidInput(
        fmt::format("--period-means: unknown period {}", QuoteInput(given.begin()->first)));
  }
  return out;
}

bool HasScenario(const config::Scenario& sc, const std::string& name) {
  return config::FindScenario(sc, name) != nullptr;
}

bool IsControllerScenario(const config::Scenario& sc, const std::string& name) {
  return config::IsScenarioOfKind(sc, name, config::ScenarioKind::kController);
}

// RunOne under the watchdog: libsumo steps in this process, so the watchdog enforces
// experiment.run_timeout_s and ends a run that ignores a signal (second signal, or 10 s
// after the first). The caller installs the cancel signal handlers.
Status RunWatched(const run::RunRequest& req, const std::string& label) {
  const double limit_s = req.scenario->experiment.run_timeout_s;
  run::RunWatchdog watchdog(limit_s, 10.0, label);
  Status st = run::RunOne(req);
  if (watchdog.timed_out() && st.code() == StatusCode::kCancelled) {
    st = Status::External(fmt::format(
        "the run exceeded its time limit of {:g} s (experiment.run_timeout_s) and was stopped",
        limit_s));
  }
  return st;
}

// Locks `dir` exclusively, waiting while another process holds it (a second task of the same
// row: it then finds the run complete, or redoes it if the first failed). A signal ends
// the wait (kCancelled).
Result<FolderLock> LockWaiting(const std::string& dir, const std::string& label) {
  bool told = false;
  for (;;) {
    Result<FolderLock> l = FolderLock::Acquire(dir, FolderLock::Mode::kExclusive, "run");
    if (l.ok() || l.status().code() != StatusCode::kInvalidInput) return l;
    if (run::CancelRequested()) return Status::Cancelled("interrupted while waiting");
    if (!told) {
      fmt::print(stderr, "{}: waiting: {}\n", label, TerminalSafe(l.status().message()));
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

// `noisevsl run --manifest M --index N` (docs/cluster.md): row N of the manifest, in the
// folder and with the configuration the manifest names. Idempotent: a complete run is
// skipped (exit 0); a partial one is redone. Refused (exit 2) when the folder holds another
// configuration; exit 75 when a row it waits for (or the calibration) is not complete.
int RunManifestRow(const std::string& manifest_path, std::size_t index, bool quiet) {
  std::string label = fmt::format("noisevsl run --index {}", index);
  const auto fail = [&](const Status& st) {
    std::fflush(stdout);
    fmt::print(stderr, "{}: {}\n", label, TerminalSafe(st.message()));
    return st.ExitCode();
  };
  sim::SimulatorBackend* backend = SumoBackendOrNull();
  if (backend == nullptr) return fail(Status::InvalidInput("this noisevsl was built without SUMO"));
  Env* env = Env::Default();  // the one place that picks the process's Env
  Result<results::Manifest> manifest = campaign::ReadManifest(manifest_path, env);
  if (!manifest.ok()) return fail(manifest.status());
  if (index >= manifest->rows.size()) {
    return fail(Status::InvalidInput(fmt::format("--index {}: {} has rows 0 to {}", index,
                                                 QuoteInput(manifest_path, 200),
                                                 manifest->rows.size() - 1)));
  }
  const results::ManifestRow& row = manifest->rows[index];
  label = fmt::format("noisevsl run --index {} ({} seed {})", index, row.scenario, row.seed);
  std::string dir = std::filesystem::path(manifest_path).parent_path().string();
  if (dir.empty()) dir = ".";
  Result<config::Scenario> scenario = campaign::LoadRowScenario(dir, *manifest, row, env);
  if (!scenario.ok()) return fail(scenario.status());
  SetToolTimeout(scenario->experiment.tool_timeout_s, "experiment.tool_timeout_s");
  const std::string folder_rel = row.Folder();
  Result<std::string> folder =
      folder_rel.empty()
          ? Result<std::string>(dir)
          : JoinInside(dir, std::string_view(folder_rel).substr(0, folder_rel.size() - 1));
  if (!folder.ok()) return fail(folder.status());
  const std::string run_rel = row.run_dir.substr(folder_rel.size());
  const std::string run_path = *folder + "/" + run_rel;

  run::InstallCancelSignalHandlers();
  struct Restore {
    ~Restore() { run::RestoreCancelSignalHandlers(); }
  } restore;
  // DIR shared (the row's siblings run beside it; never with experiment, collect or report),
  // the run folder exclusive (two tasks of one row run it once).
  std::optional<FolderLock> top_lock;  // a sweep point's folder: DIR too (collect locks DIR)
  if (*folder != dir) {
    Result<FolderLock> l = FolderLock::Acquire(dir, FolderLock::Mode::kShared, "run");
    if (!l.ok()) return fail(l.status());
    top_lock.emplace(std::move(*l));
  }
  Result<FolderLock> dir_lock = FolderLock::Acquire(*folder, FolderLock::Mode::kShared, "run");
  if (!dir_lock.ok()) return fail(dir_lock.status());
  if (Status st = CreateDirsInside(*folder, run_rel); !st.ok()) return fail(st);
  Result<FolderLock> run_lock = LockWaiting(run_path, label);
  if (!run_lock.ok()) return fail(run_lock.status());

  if (experiment::IsCompleteRun(run_path, scenario->hash, row.scenario, row.seed, env)) {
    fmt::print("{}: complete, skipped\n", row.run_dir);
    return exit_code::kOk;
  }
  if (std::string why = campaign::RowNotReady(dir, *manifest, row, *scenario, env); !why.empty()) {
    std::fflush(stdout);
    fmt::print(stderr, "{}: cannot start yet: {}\n", label, TerminalSafe(why));
    return campaign::kExitNotReady;
  }
  Result<std::vector<double>> means = campaign::RowPeriodMeans(dir, row, *scenario, env);
  if (!means.ok()) return fail(means.status());

  run::RunRequest req;
  req.scenario = &scenario.value();
  req.scenario_name = row.scenario;
  req.seed = row.seed;
  req.out_dir = run_path;
  req.backend = backend;
  req.env = env;
  req.period_means_dba = *means;
  const double duration_h = scenario->evaluation.duration_h;
  bool progress_shown = false;
  if (!quiet) {
    req.progress = [duration_h, &progress_shown](double h) {
      progress_shown = true;
      fmt::print(stderr, "\r  {:5.2f} / {:.2f} h simulated", h, duration_h);
      std::fflush(stderr);
    };
  }
  const Status st = RunWatched(req, label);
  if (progress_shown) fmt::print(stderr, "\n");
  if (!st.ok()) {
    fmt::print(stderr, "{}: {}\n", label, TerminalSafe(st.ToString()));
    return st.ExitCode();
  }
  fmt::print("{}: done\n", row.run_dir);
  return exit_code::kOk;
}

}  // namespace

sim::SimulatorBackend* SumoBackendOrNull() {
#if NOISEVSL_WITH_SUMO
  return &sim::SumoBackend();
#else
  return nullptr;
#endif
}

namespace {

struct RunOptions {
  std::string scenario, out, config, period_means;
  std::uint32_t seed = 1;
  bool quiet = false;
  bool force = false;
  std::string manifest;
  std::size_t index = 0;
};

// The L̄_p a direct run's controller gets into req->period_means_dba, and where they came
// from: --period-means, else DIR/calibration.json, else the configuration's. A controller
// scenario under calibrate = "baseline" without either is refused: the paper calibrates the
// S2 targets from the S1 runs, and a run does not guess them.
Result<std::string> PeriodMeansOfRun(const RunOptions& o, const config::Scenario& scenario,
                                     Env* env, run::RunRequest* req) {
  const control::TargetSpec& target = scenario.control.target;
  if (!o.period_means.empty()) {
    auto m = ParsePeriodMeans(o.period_means, target);
    if (!m.ok()) return Status::InvalidInput(m.status().message());
    req->period_means_dba = m.value();
    return std::string("--period-means");
  }
  if (env->FileExists(o.out + "/calibration.json")) {
    auto m = experiment::LoadCalibration(o.out, target, scenario.hash, env);
    if (!m.ok()) return m.status();
    req->period_means_dba = m.value();
    return o.out + "/calibration.json";
  }
  if (target.calibrate == control::TargetCalibration::kBaseline &&
      IsControllerScenario(scenario, o.scenario)) {
    return Status::InvalidInput(fmt::format(
        "scenario {} needs targets: control.target.calibrate = \"baseline\" but "
        "{}/calibration.json does not exist; run the calibration scenario first (noisevsl "
        "experiment --scenarios {} --out {}), or pass --period-means",
        o.scenario, o.out, scenario.experiment.calibration_scenario, o.out));
  }
  return std::string("configuration");
}

// The locks of a direct run (common/folder_lock.h): DIR shared (several runs may share it,
// never with an `experiment` or `report` on it), the run folder exclusive (one run of it at
// a time); between them the folder's configuration guard, as for `experiment`. 0 or the
// exit code (the message printed).
int LockRunFolders(const RunOptions& o, const config::LoadedConfig& loaded, Env* env,
                   const std::string& run_dir, std::optional<FolderLock>* dir_lock,
                   std::optional<FolderLock>* run_lock) {
  const auto fail = [&](const Status& st) {
    fmt::print(stderr, "noisevsl run {} seed {}: {}\n", o.scenario, o.seed,
               TerminalSafe(st.ToString()));
    return st.ExitCode();
  };
  if (Status st = env->CreateDirs(o.out); !st.ok()) return fail(st);
  Result<FolderLock> l = FolderLock::Acquire(o.out, FolderLock::Mode::kShared, "run");
  if (!l.ok()) return fail(l.status());
  dir_lock->emplace(std::move(*l));
  if (Status st = experiment::ClaimFolder(o.out, loaded.scenario, loaded.text, o.force, env);
      !st.ok()) {
    return Fail("run", st);
  }
  if (Status st = CreateDirsInside(o.out, "runs/" + run::RunDirName(o.scenario, o.seed));
      !st.ok()) {
    return fail(st);
  }
  l = FolderLock::Acquire(run_dir, FolderLock::Mode::kExclusive, "run");
  if (!l.ok()) return fail(l.status());
  run_lock->emplace(std::move(*l));
  return exit_code::kOk;
}

// `noisevsl run --scenario S --seed N --out DIR` (arguments present and checked by CLI11).
int RunDirect(const RunOptions& o) {
  sim::SimulatorBackend* backend = SumoBackendOrNull();
  if (backend == nullptr) {
    fmt::print(stderr, "noisevsl run: this noisevsl was built without SUMO\n");
    return exit_code::kUsage;
  }
  Env* env = Env::Default();  // the one place that picks the process's Env
  auto loaded = config::LoadConfig(o.config, env);
  if (!loaded.ok()) return Fail("run", loaded.status());
  const config::Scenario* scenario = &loaded->scenario;
  // The scenario name becomes a folder name: only a scenario of the configuration (whose
  // names are safe names, checked at load) gets that far.
  if (!HasScenario(*scenario, o.scenario)) {
    std::string names;
    for (const auto& s : scenario->scenarios) names += (names.empty() ? "" : ", ") + s.name;
    fmt::print(stderr,
               "noisevsl run: --scenario: unknown scenario {} (the configuration has: {})\n",
               QuoteInput(o.scenario), names);
    return exit_code::kUsage;
  }
  run::RunRequest req;
  req.scenario = scenario;
  req.scenario_name = o.scenario;
  req.seed = o.seed;
  req.out_dir = o.out + "/runs/" + run::RunDirName(o.scenario, o.seed);
  req.backend = backend;
  req.env = env;
  SetToolTimeout(scenario->experiment.tool_timeout_s, "experiment.tool_timeout_s");
  Result<std::string> means_source = PeriodMeansOfRun(o, *scenario, env, &req);
  if (!means_source.ok()) return Fail("run", means_source.status());
  const double duration_h = scenario->evaluation.duration_h;
  bool progress_shown = false;  // end the progress line only if one was started
  if (!o.quiet) {
    req.progress = [duration_h, &progress_shown](double h) {
      progress_shown = true;
      fmt::print(stderr, "\r  {:5.2f} / {:.2f} h simulated", h, duration_h);
      std::fflush(stderr);
    };
  }
  // Taken after the arguments are checked (a usage error writes nothing).
  std::optional<FolderLock> dir_lock, run_lock;
  if (int rc = LockRunFolders(o, *loaded, env, req.out_dir, &dir_lock, &run_lock); rc != 0)
    return rc;
  run::InstallCancelSignalHandlers();
  const Status st = RunWatched(req, fmt::format("noisevsl run {} seed {}", o.scenario, o.seed));
  run::RestoreCancelSignalHandlers();
  if (progress_shown) fmt::print(stderr, "\n");
  if (!st.ok()) {
    fmt::print(stderr, "noisevsl run {} seed {}: {}\n", o.scenario, o.seed,
               TerminalSafe(st.ToString()));
    return st.ExitCode();
  }
  fmt::print("{} (period means: {})\n", req.out_dir, *means_source);
  return exit_code::kOk;
}

}  // namespace

Action AddRunCommand(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand(
      "run", "Run one (scenario, seed) with SUMO into DIR/runs/<scenario>_seed<seed>/");
  auto o = std::make_shared<RunOptions>();
  // Either --scenario, --seed and --out, or a manifest row (--manifest, --index).
  CLI::Option* scenario_opt =
      cmd->add_option("--scenario", o->scenario, "scenario name (S1, S2, S3, ...)");
  CLI::Option* seed_opt = cmd->add_option("--seed", o->seed, "SUMO random seed, 0 to 2147483647")
                              ->check(CLI::Range(std::uint32_t{0}, kMaxSeed));
  CLI::Option* out_opt = cmd->add_option("--out", o->out, "experiment folder DIR");
  CLI::Option* manifest_opt =
      cmd->add_option("--manifest", o->manifest,
                      "DIR/manifest.tsv written by noisevsl plan: run its row --index "
                      "(docs/cluster.md; instead of --scenario, --seed and --out)");
  CLI::Option* index_opt =
      cmd->add_option("--index", o->index, "the manifest row to run (0, 1, ...; a task index)")
          ->check(CLI::Range(std::size_t{0}, results::kMaxManifestRows));
  manifest_opt->excludes(scenario_opt)->excludes(seed_opt)->excludes(out_opt)->needs(index_opt);
  index_opt->needs(manifest_opt);
  CLI::Option* config_opt = cmd->add_option(
      "--config", o->config, "configuration TOML (default: the embedded configs/paper.toml)");
  std::string paper_means;  // the paper's L̄_p (control::PaperPeriods) as the example
  for (const control::PeriodSpec& p : control::PaperPeriods()) {
    paper_means += fmt::format("{}{}={:.2f}", paper_means.empty() ? "" : ",", p.name,
                               p.mean_level_dba.value_or(0));
  }
  CLI::Option* period_opt =
      cmd->add_option("--period-means", o->period_means,
                      "L̄_p per period for controller scenarios, e.g. " + paper_means);
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  CLI::Option* force_opt = cmd->add_flag(
      "--force", o->force, "DIR holds another configuration's results: delete them and start anew");
  manifest_opt->excludes(period_opt)->excludes(force_opt)->excludes(config_opt);

  return [o, scenario_opt, seed_opt, out_opt]() -> int {
    if (!o->manifest.empty()) return RunManifestRow(o->manifest, o->index, o->quiet);
    for (const CLI::Option* opt : {scenario_opt, seed_opt, out_opt}) {
      if (opt->count() == 0) {  // as CLI11 says it for a required option
        fmt::print(stderr, "noisevsl: {} is required (or --manifest and --index)\n",
                   opt->get_name());
        return exit_code::kUsage;
      }
    }
    return RunDirect(*o);
  };
}

}  // namespace noisevsl::cli
