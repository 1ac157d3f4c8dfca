#include "noisevsl/report/results.h"

#include <fmt/core.h>

#include <utility>

#include "noisevsl/common/text.h"

namespace noisevsl::report {

int ScenarioResults::OkRuns() const {
  int n = 0;
  for (const auto& r : runs) n += r.ok ? 1 : 0;
  return n;
}

const RunRecord* ScenarioResults::FindRun(std::uint32_t seed) const {
  for (const auto& r : runs) {
    if (r.seed == seed && r.ok && r.has_run_json) return &r;
  }
  return nullptr;
}

const ScenarioResults* ExperimentResults::Find(std::string_view scenario) const {
  for (const auto& s : scenarios) {
    if (s.name == scenario) return &s;
  }
  return nullptr;
}

namespace {

std::map<std::string, double> ToMap(const results::NamedValues& values) {
  std::map<std::string, double> out;
  for (const auto& [k, v] : values) out[k] = v;
  return out;
}

double CountOrNaN(const std::optional<std::int64_t>& c) {
  return c ? static_cast<double>(*c) : kNaN;
}

}  // namespace

Status ApplyRunSummary(const results::RunSummary& s, const std::string& name, RunRecord* run) {
  if (!s.scenario.empty() && !run->scenario.empty() && s.scenario != run->scenario) {
    return Status::InvalidInput(fmt::format("{}: scenario: expected \"{}\" (summary.json), got {}",
                                            name, run->scenario, QuoteInput(s.scenario)));
  }
  if (s.seed != 0 && s.seed != run->seed) {
    return Status::InvalidInput(
        fmt::format("{}: seed: expected {} (summary.json), got {}", name, run->seed, s.seed));
  }
  if (s.leq_dba.empty()) return Status::InvalidInput(name + ": leq_dba: missing");
  run->sumo_version = s.sumo_version;
  run->noisevsl_version = s.noisevsl_version;
  run->wall_time_s = s.wall_time_s;
  run->leq_dba = ToMap(s.leq_dba);
  run->receiver_model = s.receiver_model;
  run->receivers = s.receivers;
  if (s.leq_paper_dba) run->leq_paper_dba = ToMap(*s.leq_paper_dba);
  for (const results::ClassSpeed& c : s.speed_kmh) {
    auto& m = run->speed_kmh[c.name];
    m = ToMap(c.period_kmh);
    if (c.samples) m["samples"] = static_cast<double>(*c.samples);
  }
  for (const results::ClassStability& c : s.stability) {
    run->stability[c.name] = {{"speed_sd_mps", c.speed_sd_mps},
                              {"max_decel_mps2", c.max_decel_mps2},
                              {"reversals", c.reversals},
                              {"vehicles", static_cast<double>(c.vehicles)}};
  }
  if (s.period_means_dba) run->period_means_dba = ToMap(*s.period_means_dba);
  for (const results::PeriodStages& p : s.stages) {
    run->stage_share[p.period] = p.share;
    run->stage_transitions[p.period] = CountOrNaN(p.transitions);
  }
  for (const auto& [k, v] : s.anomalies) run->anomalies.emplace_back(k, static_cast<double>(v));
  run->vehicles_inserted = CountOrNaN(s.vehicles_inserted);
  run->vehicles_arrived = CountOrNaN(s.vehicles_arrived);
  run->has_run_json = true;
  return Status::Ok();
}

Result<ExperimentResults> LoadExperiment(const std::string& dir, Env* env) {
  ExperimentResults out;
  out.dir = dir;
  const std::string summary_path = dir + "/summary.json";
  auto text = env->ReadFile(summary_path);
  if (!text.ok()) {
    if (text.status().code() == StatusCode::kNotFound) {
      return Status::NotFound(summary_path + ": no such file (is " + dir +
                              " an experiment folder?)");
    }
    return text.status();
  }
  auto summary = results::ParseSummaryJson(*text, summary_path);
  if (!summary.ok()) return summary.status();
  out.config_hash = std::move(summary->config_hash);
  out.noisevsl_version = std::move(summary->noisevsl_version);
  out.sumo_version = std::move(summary->sumo_version);
  out.seeds = std::move(summary->seeds);
  out.periods = std::move(summary->periods);
  out.summary_calibration = std::move(summary->calibration);
  out.anomalies = std::move(summary->anomalies);
  out.failed_runs = std::move(summary->failed_runs);
  out.warnings = std::move(summary->warnings);
  out.setup = std::move(summary->setup);
  for (results::ScenarioSummary& s : summary->scenarios) {
    ScenarioResults sr;
    // The runs first: the statistics move below takes only the base part of `s`.
    for (results::RunEntry& entry : s.runs) {
      RunRecord r;
      static_cast<results::RunEntry&>(r) = std::move(entry);
      sr.runs.push_back(std::move(r));
    }
    static_cast<results::ScenarioStatistics&>(sr) =
        std::move(static_cast<results::ScenarioStatistics&>(s));
    out.scenarios.push_back(std::move(sr));
  }
  for (auto& s : out.scenarios) {
    for (auto& r : s.runs) {
      if (!r.ok) continue;
      const std::string run_dir = dir + "/" + r.dir;
      const std::string path = run_dir + "/run.json";
      auto run_text = env->ReadFile(path);
      if (!run_text.ok()) {
        out.warnings.push_back(fmt::format(
            "{}: summary.json lists {} seed {} as ok but its run.json is unreadable ({})", path,
            s.name, r.seed, run_text.status().message()));
        continue;
      }
      auto run = results::ParseRunSummary(*run_text, path);
      if (!run.ok()) return run.status();
      NOISEVSL_RETURN_IF_ERROR(ApplyRunSummary(*run, path, &r));
      // The files the report reads are the files the run wrote: refuse a changed folder
      // before anything is written (docs/errors.md, resume and report verification).
      const std::string problem = results::RunSealProblem(run_dir, *run, env);
      if (!problem.empty()) {
        return Status::InvalidInput(problem +
                                    "; the run folder changed after the run: run noisevsl "
                                    "experiment on this folder to redo the run, then the report");
      }
    }
  }
  const std::string cal_path = dir + "/calibration.json";
  if (env->FileExists(cal_path)) {
    auto cal_text = env->ReadFile(cal_path);
    if (!cal_text.ok()) return cal_text.status();
    auto cal = results::ParseCalibration(*cal_text, cal_path);
    if (!cal.ok()) return cal.status();
    out.calibration = std::move(*cal);
  }
  const std::string config_path = dir + "/config.toml";
  if (env->FileExists(config_path)) {
    auto config = env->ReadFile(config_path);
    if (!config.ok()) return config.status();
    out.config_toml = std::move(*config);
  } else {
    out.warnings.push_back(config_path + ": missing; the report cannot show the configuration");
  }
  return out;
}

}  // namespace noisevsl::report
