// The manifest's tasks, collect and the job-script emitters (campaign/cluster.h).
#include "noisevsl/campaign/cluster.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>
#include <utility>

#include "noisevsl/common/paths.h"
#include "noisevsl/common/text.h"
#include "noisevsl/experiment/summary.h"
#include "noisevsl/results/calibration.h"
#include "noisevsl/results/run_summary.h"

namespace noisevsl::campaign {

using namespace experiment;  // NOLINT: the campaign runs experiments

namespace fs = std::filesystem;

namespace {

// DIR/<folder> for a row's folder ("" or "points/p03/").
Result<std::string> FolderPath(const std::string& dir, const std::string& folder) {
  if (folder.empty()) return dir;
  return JoinInside(dir, std::string_view(folder).substr(0, folder.size() - 1));
}

// run_dir relative to its folder: "runs/S1_seed1".
std::string InFolder(const results::ManifestRow& row) {
  return row.run_dir.substr(row.Folder().size());
}

bool IsController(const config::Scenario& sc, const std::string& name) {
  return config::IsScenarioOfKind(sc, name, config::ScenarioKind::kController);
}

bool NeedsCalibration(const config::Scenario& sc, const results::ManifestRow& row) {
  return sc.control.target.calibrate == config::TargetCalibration::kBaseline &&
         IsController(sc, row.scenario);
}

// A list of at most five items, then "and N more".
std::string Listed(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < 5; ++i) out += (i ? "; " : "") + items[i];
  if (items.size() > 5) out += fmt::format("; and {} more", items.size() - 5);
  return out;
}

}  // namespace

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
  FillPlan(
      scenario, complete,
      [&](const config::ScenarioSpec& s, std::uint32_t seed) {
        return have.count({s.name, seed}) != 0;
      },
      [](const config::ScenarioSpec&, const PlannedRun&) { return true; }, &plan);
  return plan;
}

Result<results::Manifest> ReadManifest(const std::string& path, Env* env) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) {
    return Status::NotFound(
        fmt::format("{}: cannot read the manifest: {} (noisevsl plan writes it)",
                    QuoteInput(path, 200), ec.message()));
  }
  if (size > results::kMaxManifestBytes) {
    return Status::InvalidInput(fmt::format("{}: larger than {} bytes ({} bytes); not a manifest",
                                            QuoteInput(path, 200), results::kMaxManifestBytes,
                                            size));
  }
  Result<std::string> text = env->ReadFile(path);
  if (!text.ok()) return text.status();
  return results::ParseManifest(*text, path);
}

Result<config::Scenario> LoadRowScenario(const std::string& dir, const results::Manifest& manifest,
                                         const results::ManifestRow& row, Env* env) {
  Result<std::string> folder = FolderPath(dir, row.Folder());
  if (!folder.ok()) return folder.status();
  const std::string config_path = *folder + "/config.toml";
  if (!env->FileExists(config_path)) {
    return Status::InvalidInput(
        fmt::format("{}: missing: this folder was not planned (noisevsl plan --config F --out {})",
                    config_path, dir));
  }
  Result<std::string> text = env->ReadFile(config_path);
  if (!text.ok()) return text.status();
  const std::string base = manifest.config_base.empty() ? *folder : manifest.config_base;
  Result<config::Scenario> sc = config::ParseScenario(*text, config_path, base, env);
  if (!sc.ok()) return sc.status();
  if (sc->hash != row.config_hash) {
    return Status::InvalidInput(fmt::format(
        "manifest row {} is of configuration {}, but {} has hash {}: the folder holds another "
        "configuration (plan it again, or use the manifest written with it)",
        row.index, row.config_hash, config_path, sc->hash));
  }
  const std::string hash_path = *folder + "/config_hash.txt";
  Result<std::string> stored = ReadFolderHash(hash_path, env);
  if (!stored.ok()) return stored.status();
  if (*stored != sc->hash) {
    return Status::InvalidInput(fmt::format(
        "{}: this folder holds the results of another configuration (hash {}), but {} has hash "
        "{}; refused",
        hash_path, QuoteInput(*stored, 40), config_path, sc->hash));
  }
  Result<Plan> plan = PlanFromRows(
      *sc, {row}, [](const PlannedRun&) { return false; }, dir + "/manifest.tsv");
  if (!plan.ok()) return plan.status();
  return sc;
}

std::string RowNotReady(const std::string& dir, const results::Manifest& manifest,
                        const results::ManifestRow& row, const config::Scenario& scenario,
                        Env* env) {
  std::vector<std::string> missing;
  std::set<std::string> waited;
  for (std::size_t w : row.waits_for) {
    const results::ManifestRow& r = manifest.rows[w];
    waited.insert(InFolder(r));
    const std::string path = dir + "/" + r.run_dir;
    const std::string why =
        results::IncompleteRunReason(path, r.config_hash, r.scenario, r.seed, env);
    if (!why.empty()) missing.push_back(fmt::format("{} (row {}): {}", r.run_dir, w, why));
  }
  if (!missing.empty()) return "waits for rows not complete: " + Listed(missing);
  if (!NeedsCalibration(scenario, row)) return "";
  Result<std::string> folder = FolderPath(dir, row.Folder());
  if (!folder.ok()) return folder.status().message();
  const std::string path = *folder + "/calibration.json";
  const std::string collect = fmt::format("noisevsl collect {} --calibration", dir);
  if (!env->FileExists(path))
    return fmt::format("{} is missing: `{}` writes it from the rows above", path, collect);
  Result<std::string> text = env->ReadFile(path);
  if (!text.ok()) return text.status().message();
  Result<results::Calibration> cal = results::ParseCalibration(*text, path);
  if (!cal.ok()) return cal.status().message();
  const std::set<std::string> sources(cal->source_runs.begin(), cal->source_runs.end());
  if (cal->config_hash != scenario.hash || sources != waited) {
    return fmt::format(
        "{} was computed from other runs or another configuration; `{}` writes it "
        "anew from the rows this one waits for",
        path, collect);
  }
  return "";
}

Result<std::vector<double>> RowPeriodMeans(const std::string& dir, const results::ManifestRow& row,
                                           const config::Scenario& scenario, Env* env) {
  if (!NeedsCalibration(scenario, row)) return std::vector<double>();
  Result<std::string> folder = FolderPath(dir, row.Folder());
  if (!folder.ok()) return folder.status();
  return LoadCalibration(*folder, scenario.control.target, scenario.hash, env);
}

namespace {

// A folder's calibration from its runs, as the experiment's scheduler computes it, written
// to calibration.json once every calibration source is complete; nullopt before (and then,
// with calibration_only, `out` says what it waits for).
Result<std::optional<Calibration>> CalibrationFromFolder(
    const config::Scenario& sc, const Plan& plan, const std::string& folder,
    const std::string& folder_rel, bool calibration_only, Env* env, CollectOutcome& out) {
  std::vector<std::string> sources, incomplete;
  for (const PlannedRun& p : plan.runs) {
    if (!p.calibration_source) continue;
    sources.push_back(p.dir);
    if (!p.complete) {
      incomplete.push_back(fmt::format(
          "{}{}: {}", folder_rel, p.dir,
          results::IncompleteRunReason(folder + "/" + p.dir, sc.hash, p.scenario, p.seed, env)));
    }
  }
  if (!sources.empty() && incomplete.empty()) {
    Result<Calibration> cal = CalibrateFromRuns(sc.control.target, folder, sources, env);
    if (cal.ok()) {
      NOISEVSL_RETURN_IF_ERROR(
          env->WriteFileAtomic(folder + "/calibration.json", CalibrationJson(*cal, sc.hash)));
      return std::optional<Calibration>(*cal);
    }
    if (calibration_only) return cal.status();
  } else if (!sources.empty() && calibration_only) {
    out.ready = false;
    out.not_ready += (out.not_ready.empty() ? "" : "; ") +
                     fmt::format("the calibration needs every {} run: {}",
                                 plan.calibration_scenario, Listed(incomplete));
  }
  return std::optional<Calibration>();
}

// Every run complete or not, as a schedule that ran nothing would leave them (counted in
// `out`).
ScheduleResult ScheduleAsFound(const config::Scenario& sc, const Plan& plan,
                               const std::string& folder, Env* env, CollectOutcome& out) {
  ScheduleResult schedule;
  for (const PlannedRun& p : plan.runs) {
    RunRecord rec;
    rec.scenario = p.scenario;
    rec.seed = p.seed;
    rec.dir = p.dir;
    rec.ok = p.complete;
    ++out.runs;
    if (p.complete) {
      ++out.complete;
      schedule.states.push_back(RunState::kSkipped);
    } else {
      ++out.incomplete;
      rec.error = "not complete: " + results::IncompleteRunReason(folder + "/" + p.dir, sc.hash,
                                                                  p.scenario, p.seed, env);
      schedule.states.push_back(RunState::kFailed);
    }
    schedule.records.push_back(std::move(rec));
  }
  return schedule;
}

}  // namespace

Result<CollectOutcome> Collect(const std::string& dir, const results::Manifest& manifest,
                               bool calibration_only, Env* env) {
  CollectOutcome out;
  // The rows of each folder, folders in order of their first row.
  std::vector<std::string> folders;
  std::map<std::string, std::vector<results::ManifestRow>> rows_of;
  for (const results::ManifestRow& r : manifest.rows) {
    if (rows_of.count(r.Folder()) == 0) folders.push_back(r.Folder());
    rows_of[r.Folder()].push_back(r);
  }
  for (const std::string& folder_rel : folders) {
    const std::vector<results::ManifestRow>& rows = rows_of[folder_rel];
    Result<config::Scenario> sc = LoadRowScenario(dir, manifest, rows.front(), env);
    if (!sc.ok()) return sc.status();
    for (const results::ManifestRow& r : rows) {
      if (r.config_hash != sc->hash) {
        return Status::InvalidInput(
            fmt::format("{}/manifest.tsv: row {} is of configuration {}, row {} of {} (one "
                        "folder, one configuration)",
                        dir, rows.front().index, sc->hash, r.index, r.config_hash));
      }
    }
    Result<std::string> folder = FolderPath(dir, folder_rel);
    if (!folder.ok()) return folder.status();
    Result<Plan> plan =
        PlanFromRows(*sc, rows, CompleteRunsIn(*folder, *sc, env), dir + "/manifest.tsv");
    if (!plan.ok()) return plan.status();
    // The calibration, as the experiment computes it: from the runs, or the configured means.
    Result<std::optional<Calibration>> calibration =
        plan->calibrate_from_runs
            ? CalibrationFromFolder(*sc, *plan, *folder, folder_rel, calibration_only, env, out)
            : CalibrationBeforeRuns(*sc, *plan, *folder, env);
    if (!calibration.ok()) return calibration.status();
    if (calibration_only) continue;
    ScheduleResult schedule = ScheduleAsFound(*sc, *plan, *folder, env, out);
    schedule.calibration = *calibration;
    ExperimentOptions options;
    options.out_dir = *folder;
    options.env = env;
    ExperimentObserver quiet;
    Result<ExperimentResult> finished = Finish(*sc, *plan, schedule, options, quiet);
    if (!finished.ok()) return finished.status();
    out.summaries.push_back(folder_rel);
  }
  return out;
}

// ---- Emitters ------------------------------------------------------------------------

std::string ShellSingleQuote(std::string_view s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

namespace {

bool Matches(std::string_view s, std::string_view digits_then) {
  // s = one or more digits, then optionally one character of digits_then.
  std::size_t i = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
  if (i == 0 || i > 9) return false;
  if (i == s.size()) return true;
  return i + 1 == s.size() && digits_then.find(s[i]) != std::string_view::npos;
}

// Slurm --time: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS (numbers only).
bool IsSlurmTime(std::string_view s) {
  if (s.empty() || s.size() > 16) return false;
  std::size_t dash = s.find('-');
  std::string_view rest = s;
  if (dash != std::string_view::npos) {
    if (!Matches(s.substr(0, dash), "")) return false;
    rest = s.substr(dash + 1);
  }
  int parts = 0;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t colon = rest.find(':', pos);
    const std::string_view part =
        rest.substr(pos, colon == std::string_view::npos ? rest.npos : colon - pos);
    if (!Matches(part, "")) return false;
    ++parts;
    if (colon == std::string_view::npos) break;
    pos = colon + 1;
  }
  return parts <= 3;
}

Status CheckPath(const std::string& path, const char* option) {
  bool bad = path.empty() || path.front() != '/' || path.size() > 4096;
  for (char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || c == '%') bad = true;
  }
  if (bad || ToValidUtf8(path) != path) {
    return Status::InvalidInput(
        fmt::format("{}: expected an absolute path of printable characters without '%', got {}",
                    option, QuoteInput(path, 200)));
  }
  return Status::Ok();
}

std::string Header(const std::string& what) {
  return fmt::format("#!/bin/sh\n# noisevsl: {} (written by noisevsl plan; docs/cluster.md)\n",
                     what);
}

std::string SbatchLines(const EmitOptions& o, const std::string& job_name, bool cpus_per_task) {
  std::string s = fmt::format("#SBATCH --job-name={}\n", job_name);
  if (cpus_per_task) s += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus);
  s += fmt::format("#SBATCH --ntasks=1\n#SBATCH --mem={}\n#SBATCH --time={}\n", o.mem, o.time);
  s += "#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) s += fmt::format("#SBATCH --account={}\n", o.account);
  return s;
}

std::string Vars(const EmitOptions& o) {
  std::string s = fmt::format("set -eu\nNOISEVSL={}\nDIR={}\n", ShellSingleQuote(o.noisevsl),
                              ShellSingleQuote(o.dir));
  if (!o.sweep_file.empty()) s += fmt::format("SWEEP={}\n", ShellSingleQuote(o.sweep_file));
  return s;
}

// The step between the two arrays, and the last step (without "exec ").
std::string CalibrateStep(const EmitOptions& o) {
  return o.sweep_file.empty()
             ? "\"$NOISEVSL\" collect \"$DIR\" --calibration\n"
             : "\"$NOISEVSL\" sweep --config \"$SWEEP\" --out \"$DIR\" --plan-only\n";
}
std::string CollectStep(const EmitOptions& o) {
  return o.sweep_file.empty() ? "\"$NOISEVSL\" collect \"$DIR\"\n"
                              : "\"$NOISEVSL\" sweep --config \"$SWEEP\" --out \"$DIR\" --jobs 1\n";
}

// Rows other rows wait for (the calibration sources), and the rest.
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> Phases(const results::Manifest& m) {
  std::set<std::size_t> waited;
  for (const results::ManifestRow& r : m.rows)
    waited.insert(r.waits_for.begin(), r.waits_for.end());
  std::vector<std::size_t> first, second;
  for (const results::ManifestRow& r : m.rows)
    (waited.count(r.index) ? first : second).push_back(r.index);
  return {first, second};
}

}  // namespace

Status CheckEmitOptions(const EmitOptions& o) {
  NOISEVSL_RETURN_IF_ERROR(CheckPath(o.noisevsl, "--noisevsl"));
  NOISEVSL_RETURN_IF_ERROR(CheckPath(o.dir, "--out"));
  if (!o.sweep_file.empty()) NOISEVSL_RETURN_IF_ERROR(CheckPath(o.sweep_file, "--config"));
  if (o.cpus < 1 || o.cpus > 4096)
    return Status::InvalidInput(fmt::format("--slurm-cpus: expected 1..4096, got {}", o.cpus));
  if (!Matches(o.mem, "KMGT")) {
    return Status::InvalidInput(fmt::format(
        "--slurm-mem: expected a number with an optional unit K, M, G or T (\"2G\"), got {}",
        QuoteInput(o.mem)));
  }
  if (!IsSlurmTime(o.time)) {
    return Status::InvalidInput(
        fmt::format("--slurm-time: expected minutes, HH:MM:SS or D-HH:MM:SS (\"4:00:00\"), got {}",
                    QuoteInput(o.time)));
  }
  if (!o.partition.empty() && !IsSafeName(o.partition))
    return Status::InvalidInput("--slurm-partition: " + SafeNameProblem(o.partition));
  if (!o.account.empty() && !IsSafeName(o.account))
    return Status::InvalidInput("--slurm-account: " + SafeNameProblem(o.account));
  if (o.parallel_jobs < 0 || o.parallel_jobs > 4096) {
    return Status::InvalidInput(
        fmt::format("--parallel-jobs: expected 0..4096, got {}", o.parallel_jobs));
  }
  return Status::Ok();
}

std::vector<EmittedFile> EmitSlurm(const results::Manifest& m, const EmitOptions& o) {
  const auto [first, second] = Phases(m);
  std::vector<EmittedFile> files;
  const std::string task =
      "exec \"$NOISEVSL\" run --manifest \"$DIR/manifest.tsv\" --index \"$SLURM_ARRAY_TASK_ID\" "
      "--quiet\n";
  const auto array = [&](const std::string& name, const std::vector<std::size_t>& rows,
                         const std::string& what) {
    files.push_back({"slurm/" + name + ".sbatch",
                     Header(what) + SbatchLines(o, "noisevsl-" + name, true) +
                         fmt::format("#SBATCH --array={}\n", results::IndexRanges(rows)) + Vars(o) +
                         task});
  };
  if (!first.empty())
    array("runs-1", first, "the runs the others wait for (the calibration scenario), one per task");
  if (!first.empty()) {
    files.push_back({"slurm/calibrate.sbatch", Header("calibration.json from the runs of runs-1") +
                                                   SbatchLines(o, "noisevsl-calibrate", false) +
                                                   Vars(o) + "exec " + CalibrateStep(o)});
  }
  if (!second.empty()) array("runs-2", second, "the other runs, one per task");
  files.push_back(
      {"slurm/collect.sbatch",
       Header(o.sweep_file.empty() ? "summary.json, summary_runs.csv and the report"
                                   : "the points' summaries, sweep.csv and the report") +
           SbatchLines(o, "noisevsl-collect", false) + Vars(o) + "exec " + CollectStep(o)});

  std::string submit = Header("submits the jobs of DIR chained with afterok; prints their ids");
  submit += fmt::format("set -eu\nDIR={}\n", ShellSingleQuote(o.dir));
  submit +=
      "S=\"$DIR/slurm\"\n"
      "# sbatch --parsable prints \"id\" or \"id;cluster\"\n"
      "submit() { id=$(sbatch --parsable \"$@\"); echo \"${id%%;*}\"; }\n";
  std::string after, ids;
  const auto job = [&](const std::string& var, const std::string& name, bool is_array) {
    submit += fmt::format("{}=$(submit{} --output=\"$DIR/logs/slurm-{}\" \"$S/{}.sbatch\")\n", var,
                          after.empty() ? "" : " --dependency=afterok:" + after,
                          is_array ? name + "-%A_%a.out" : name + "-%j.out", name);
    after = "$" + var;
    ids += fmt::format(" {}=${}", name, var);
  };
  if (!first.empty()) {
    job("j1", "runs-1", true);
    job("j2", "calibrate", false);
  }
  if (!second.empty()) job("j3", "runs-2", true);
  job("j4", "collect", false);
  submit += fmt::format("echo \"noisevsl: submitted{}\"\n", ids);
  files.push_back({"slurm/submit.sh", submit});
  return files;
}

std::vector<EmittedFile> EmitParallel(const results::Manifest& m, const EmitOptions& o) {
  const auto [first, second] = Phases(m);
  std::string s = Header("every run of DIR with GNU parallel, then the summary");
  s += Vars(o);
  s += o.parallel_jobs > 0 ? fmt::format("JOBS=\"${{NOISEVSL_JOBS:-{}}}\"\n", o.parallel_jobs)
                           : "JOBS=\"${NOISEVSL_JOBS:-100%}\"\n";
  s += "# -q: every word is passed as is (no shell); --halt soon,fail=1: no new run after a "
       "failure\n";
  const auto rows = [&](const std::vector<std::size_t>& v) {
    std::string list;
    for (std::size_t i : v) list += fmt::format(" {}", i);
    return "parallel --will-cite -q --halt soon,fail=1 -j \"$JOBS\" --joblog "
           "\"+$DIR/logs/parallel.joblog\" \"$NOISEVSL\" run --manifest \"$DIR/manifest.tsv\" "
           "--index {} --quiet :::" +
           list + "\n";
  };
  if (!first.empty()) {
    s += rows(first);
    s += CalibrateStep(o);
  }
  if (!second.empty()) s += rows(second);
  s += CollectStep(o);
  return {{"parallel.sh", s}};
}

}  // namespace noisevsl::campaign
