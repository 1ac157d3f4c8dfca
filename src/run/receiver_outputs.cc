// The receivers' series files and their run.json entries (run_loop.h, docs/indicators.md).
#include <fmt/core.h>

#include <string>
#include <vector>

#include "noisevsl/acoustics/indicators.h"
#include "noisevsl/results/run_tables.h"
#include "noisevsl/run/run_loop.h"

namespace noisevsl::run {
namespace {

const std::vector<ReceiverRow>& RowsOf(const RunResult& r, std::size_t i) {
  return r.receivers[i].rows;
}

results::NamedValues PeriodLeqs(const RunResult& r,
                                const std::vector<acoustics::EnergyAccumulator>& leq) {
  const std::size_t P = r.period_names.size();
  results::NamedValues out;
  out.emplace_back("24h", leq[P].LeqDb());
  for (std::size_t p = 0; p < P; ++p) out.emplace_back(r.period_names[p], leq[p].LeqDb());
  return out;
}

}  // namespace

std::string ReceiverSeriesName(const RunResult& r, std::size_t i) {
  return i == 0 ? std::string("receiver_10s.csv")
                : fmt::format("receiver_{}.csv", r.receiver_specs[i].name);
}

std::string ReceiverSeriesCsv(const RunResult& r, std::size_t i) {
  results::ReceiverSeries s;
  for (const ReceiverRow& row : RowsOf(r, i)) {
    s.time_s.push_back(row.time_s);
    s.clock_s.push_back(row.clock_s);
    s.lp_dba.push_back(row.lp_dba);
    s.leq60_dba.push_back(row.leq_dba);
    s.vehicles_e2.push_back(row.vehicles);
  }
  return results::ReceiverCsv(s);
}

std::vector<results::ReceiverSummary> ReceiverSummaries(const RunResult& r) {
  std::vector<results::ReceiverSummary> out;
  std::vector<double> clock, level;
  for (std::size_t i = 0; i < r.receiver_specs.size(); ++i) {
    const config::ReceiverSpec& spec = r.receiver_specs[i];
    results::ReceiverSummary s;
    s.name = spec.name;
    s.series = ReceiverSeriesName(r, i);
    s.along_m = spec.along_m.value_or(results::kNaN);
    s.offset_m = spec.offset_m;
    s.side = spec.left ? "left" : "right";
    s.height_m = spec.height_m;
    s.leq_dba = PeriodLeqs(r, r.receivers[i].leq);
    if (r.receiver_model != acoustics::ReceiverModel::kPaper) {
      s.leq_paper_dba = PeriodLeqs(r, r.receivers[i].leq_paper);
    }
    clock.clear();
    level.clear();
    for (const ReceiverRow& row : RowsOf(r, i)) {
      clock.push_back(row.clock_s);
      level.push_back(results::WrittenLevel(row.lp_dba));
    }
    const acoustics::DayIndicators d =
        acoustics::ComputeIndicators(clock, level, r.sample_interval_s, r.indicators);
    s.levels = {{"leq_24h_dba", d.leq_24h_dba},   {"lday_dba", d.lday_dba},
                {"levening_dba", d.levening_dba}, {"lnight_dba", d.lnight_dba},
                {"lden_dba", d.lden_dba},         {"lr_day_dba", d.lr_day_dba},
                {"lr_night_dba", d.lr_night_dba}, {"lafmax_dba", d.lafmax_dba},
                {"la10_dba", d.la10_dba},         {"la50_dba", d.la50_dba},
                {"la90_dba", d.la90_dba},         {"ir_pct", d.ir_pct},
                {"ir_night_pct", d.ir_night_pct}};
    s.night_events = d.night_events;
    results::NamedValues leq, lmax, l10, l50, l90, n;
    for (int h = 0; h < 24; ++h) {
      const acoustics::HourIndicators& hi = d.hour[static_cast<std::size_t>(h)];
      const std::string k = results::HourKey(h);
      leq.emplace_back(k, hi.leq_dba);
      lmax.emplace_back(k, hi.lafmax_dba);
      l10.emplace_back(k, hi.la10_dba);
      l50.emplace_back(k, hi.la50_dba);
      l90.emplace_back(k, hi.la90_dba);
      n.emplace_back(k, static_cast<double>(hi.samples));
    }
    s.hourly = {{"leq_dba", leq},  {"lafmax_dba", lmax}, {"la10_dba", l10},
                {"la50_dba", l50}, {"la90_dba", l90},    {"samples", n}};
    out.push_back(std::move(s));
  }
  return out;
}

results::NamedValues IndicatorSettings(const RunResult& r) {
  const acoustics::IndicatorSpec& x = r.indicators;
  return {{"day_start_h", x.day_start_h},
          {"evening_start_h", x.evening_start_h},
          {"night_start_h", x.night_start_h},
          {"bimschv_day_start_h", acoustics::kBImSchVDayStartH},
          {"bimschv_night_start_h", acoustics::kBImSchVNightStartH},
          {"event_threshold_dba", x.event_threshold_dba},
          {"event_separation_s", x.event_separation_s},
          {"ir_k_db", x.ir_k_db},
          {"sample_interval_s", r.sample_interval_s}};
}

}  // namespace noisevsl::run
