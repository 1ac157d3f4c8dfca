#include "noisevsl/experiment/summary.h"

#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <string_view>

#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"
#include "noisevsl/control/target.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/results/run_tables.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::experiment {
namespace {

// The run.json of every ok run of `input`, parallel to input.runs.
Result<std::vector<results::RunSummary>> ReadRunSummaries(const std::string& dir,
                                                          const SummaryInput& input, Env* env) {
  std::vector<results::RunSummary> out(input.runs.size());
  for (std::size_t i = 0; i < input.runs.size(); ++i) {
    if (!input.runs[i].ok) continue;
    Result<results::RunSummary> run = results::ReadRunSummary(dir + "/" + input.runs[i].dir, env);
    if (!run.ok()) return run.status();
    out[i] = std::move(*run);
  }
  return out;
}

// The calibration scenario's ok runs against the count points.
results::StationCalibration StationsOf(const SummaryInput& input,
                                       const std::vector<results::RunSummary>& runs) {
  std::vector<const results::RunSummary*> cal;
  for (std::size_t i = 0; i < input.runs.size() && i < runs.size(); ++i)
    if (input.runs[i].ok && input.runs[i].scenario == input.calibration_scenario)
      cal.push_back(&runs[i]);
  return results::CalibrateStations(input.count_points, cal, input.calibration_scenario,
                                    input.setup->start_h, input.setup->discard_h,
                                    input.setup->duration_h);
}

results::SummaryInput ResultsInput(const SummaryInput& input,
                                   const std::vector<results::RunSummary>& runs) {
  results::SummaryInput out;
  if (!input.count_points.empty() && input.setup) out.stations = StationsOf(input, runs);
  out.station_split = input.station_split;
  out.config_hash = input.config_hash;
  out.seeds = input.seeds;
  out.scenarios = input.scenarios;
  out.runs = input.runs;
  out.receivers = input.receivers;
  out.setup = input.setup;
  if (input.calibration) out.calibration = CalibrationFile(*input.calibration, input.config_hash);
  return out;
}

// control_60s.csv of a run folder: clock_s and indicator_obs_dba (an empty field is -inf,
// a window without vehicles).
Status ReadIndicatorSeries(const std::string& run_dir, std::vector<double>* clock_s,
                           std::vector<double>* indicator_dba, Env* env) {
  const std::string path = run_dir + "/control_60s.csv";
  Result<std::string> text = env->ReadFile(path);
  if (!text.ok()) return text.status();
  auto series = results::ParseControlCsv(*text, path, {"clock_s", "indicator_obs_dba"});
  if (!series.ok()) return series.status();
  *clock_s = std::move(series->clock_s);
  *indicator_dba = std::move(series->indicator_obs_dba);
  for (double& v : *indicator_dba) {
    if (std::isnan(v)) v = -std::numeric_limits<double>::infinity();
  }
  return Status::Ok();
}

}  // namespace

bool IsCompleteRun(const std::string& run_dir, const std::string& config_hash,
                   const std::string& scenario, std::uint32_t seed, Env* env) {
  return results::IncompleteRunReason(run_dir, config_hash, scenario, seed, env).empty();
}

Result<Calibration> CalibrateFromRuns(const control::TargetSpec& spec, const std::string& dir,
                                      const std::vector<std::string>& source_runs, Env* env) {
  if (source_runs.empty()) return Status::InvalidInput("calibration: no source runs");
  Calibration cal;
  cal.method = "baseline";
  cal.delta_l_db = spec.delta_l_db;
  cal.source_runs = source_runs;
  const size_t np = spec.periods.size();
  for (const control::PeriodSpec& p : spec.periods) cal.period_names.push_back(p.name);
  cal.per_run_dba.assign(np, {});
  cal.period_source.assign(np, "baseline");
  std::vector<double> clock, ind;
  for (const std::string& run : source_runs) {
    NOISEVSL_RETURN_IF_ERROR(
        ReadIndicatorSeries(fmt::format("{}/{}", dir, run), &clock, &ind, env));
    // Periods the series never reaches keep their configured mean: one placeholder sample
    // at the period start makes CalibratePeriodMeans accept the series, and that period's
    // result is replaced by the configured value below.
    std::vector<bool> seen(np, false);
    for (size_t i = 0; i < clock.size(); ++i) {
      if (std::isfinite(ind[i]))
        seen[static_cast<std::size_t>(control::PeriodIndex(spec, clock[i]))] = true;
    }
    for (size_t p = 0; p < np; ++p) {
      if (seen[p]) continue;
      if (!spec.periods[p].mean_level_dba) {
        return Status::InvalidInput(fmt::format(
            "calibration: {}/control_60s.csv has no indicator sample in period \"{}\" and "
            "control.target.periods[{}].mean_level_dba is not set",
            run, spec.periods[p].name, p));
      }
      clock.push_back(spec.periods[p].start_h * 3600.0);
      ind.push_back(*spec.periods[p].mean_level_dba);
      cal.period_source[p] = "config";
    }
    Result<std::vector<double>> means = control::CalibratePeriodMeans(spec, clock, ind);
    if (!means.ok()) return means.status().WithContext(run + "/control_60s.csv");
    if (means->size() != np) return Status::Internal("CalibratePeriodMeans: wrong period count");
    for (size_t p = 0; p < np; ++p) {
      cal.per_run_dba[p].push_back(seen[p] ? (*means)[p] : *spec.periods[p].mean_level_dba);
    }
  }
  for (size_t p = 0; p < np; ++p) {
    const results::MeanSd stat = results::ComputeMeanSd(cal.per_run_dba[p]);
    cal.mean_level_dba.push_back(stat.mean);
    cal.sd_over_runs_dba.push_back(stat.n > 1 ? stat.sd : 0.0);
  }
  return cal;
}

Result<Calibration> CalibrationFromConfig(const control::TargetSpec& spec) {
  Calibration cal;
  cal.method = "config";
  cal.delta_l_db = spec.delta_l_db;
  for (size_t p = 0; p < spec.periods.size(); ++p) {
    const control::PeriodSpec& period = spec.periods[p];
    if (!period.mean_level_dba) {
      return Status::InvalidInput(fmt::format(
          "control.target.periods[{}].mean_level_dba: required when control.target.calibrate = "
          "\"config\"",
          p));
    }
    cal.period_names.push_back(period.name);
    cal.mean_level_dba.push_back(*period.mean_level_dba);
  }
  return cal;
}

results::Calibration CalibrationFile(const Calibration& cal, const std::string& config_hash) {
  results::Calibration out;
  out.present = true;
  out.method = cal.method;
  out.config_hash = config_hash;
  out.delta_l_db = cal.delta_l_db;
  out.source_runs = cal.source_runs;
  const bool baseline = cal.method == "baseline";
  for (size_t p = 0; p < cal.period_names.size(); ++p) {
    results::CalibrationPeriod e;
    e.name = cal.period_names[p];
    e.mean_level_dba = cal.mean_level_dba[p];
    e.target_dba = cal.mean_level_dba[p] - cal.delta_l_db;
    e.paper_mean_level_dba = PaperMeanLevelDba(cal.period_names[p]).value_or(results::kNaN);
    if (baseline) {
      e.source = cal.period_source[p];
      e.sd_over_runs_dba = cal.sd_over_runs_dba[p];
      e.per_run_dba = cal.per_run_dba[p];
    }
    out.periods.push_back(std::move(e));
  }
  return out;
}

std::string CalibrationJson(const Calibration& cal, const std::string& config_hash) {
  return results::CalibrationJson(CalibrationFile(cal, config_hash));
}

Result<std::vector<double>> LoadCalibration(const std::string& dir, const control::TargetSpec& spec,
                                            const std::string& config_hash, Env* env) {
  const std::string path = dir + "/calibration.json";
  Result<std::string> text = env->ReadFile(path);
  if (!text.ok()) return text.status();
  Result<results::Calibration> cal = results::ParseCalibration(*text, path);
  if (!cal.ok()) return cal.status();
  if (cal->config_hash != config_hash) {
    return Status::InvalidInput(path + ": config_hash " + EscapeInput(cal->config_hash, 40) +
                                " is not this configuration's (" + config_hash + ")");
  }
  if (cal->periods.size() != spec.periods.size()) {
    return Status::InvalidInput(fmt::format("{}: periods: expected {} entries, got {}", path,
                                            spec.periods.size(), cal->periods.size()));
  }
  std::vector<double> means;
  for (size_t p = 0; p < spec.periods.size(); ++p) {
    if (cal->periods[p].name != spec.periods[p].name) {
      return Status::InvalidInput(fmt::format("{}: periods[{}].name: expected \"{}\", got {}", path,
                                              p, spec.periods[p].name,
                                              QuoteInput(cal->periods[p].name)));
    }
    means.push_back(cal->periods[p].mean_level_dba);
  }
  return means;
}

Result<std::string> SummaryJson(const std::string& dir, const SummaryInput& input, Env* env) {
  auto runs = ReadRunSummaries(dir, input, env);
  if (!runs.ok()) return runs.status();
  return results::SummaryJson(ResultsInput(input, *runs), *runs);
}

Result<std::string> SummaryRunsCsv(const std::string& dir, const SummaryInput& input, Env* env) {
  auto runs = ReadRunSummaries(dir, input, env);
  if (!runs.ok()) return runs.status();
  return results::SummaryRunsCsv(ResultsInput(input, *runs), *runs);
}

Status WriteSummary(const std::string& dir, const SummaryInput& input, Env* env) {
  auto runs = ReadRunSummaries(dir, input, env);
  if (!runs.ok()) return runs.status();
  const results::SummaryInput in = ResultsInput(input, *runs);
  if (in.stations) {
    NOISEVSL_RETURN_IF_ERROR(env->WriteFileAtomic(dir + "/calibration_stations.csv",
                                                  results::CalibrationStationsCsv(*in.stations)));
  }
  NOISEVSL_RETURN_IF_ERROR(
      env->WriteFileAtomic(dir + "/summary.json", results::SummaryJson(in, *runs)));
  return env->WriteFileAtomic(dir + "/summary_runs.csv", results::SummaryRunsCsv(in, *runs));
}

}  // namespace noisevsl::experiment
