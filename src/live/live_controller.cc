#include "noisevsl/live/live_controller.h"

#include <cmath>

#include <fmt/core.h>

namespace noisevsl::live {

Result<LiveController> LiveController::Create(const config::AcousticsSpec& acoustics,
                                              const config::ControlSpec& control, Sink sink) {
  std::string missing;
  for (std::size_t p = 0; p < control.target.periods.size(); ++p) {
    if (!control.target.periods[p].mean_level_dba) {
      if (!missing.empty()) missing += '\n';
      missing += fmt::format(
          "control.target.periods[{}].mean_level_dba: required by the live controller (period \"{}\"): "
          "expected a number in dB(A)",
          p, control.target.periods[p].name);
    }
  }
  if (!missing.empty()) return Status::InvalidInput(missing);
  auto model = acoustics::EmissionModel::Create(acoustics.coefficients, acoustics.road);
  if (!model.ok()) return model.status().WithContext("acoustics");
  auto target = control::TargetProfile::Create(control.target, {});
  if (!target.ok()) return target.status();
  auto controller = control::Controller::Create(control, *model, std::move(*target), 0);
  if (!controller.ok()) return controller.status();
  auto estimator = traffic::WindowEstimator::Create(control.window_s);
  if (!estimator.ok()) return estimator.status().WithContext("control.window_s");
  return LiveController(control, std::move(*controller), std::move(*estimator), std::move(sink));
}

double LiveController::IntervalEnd() const {
  return static_cast<double>(current_index_ + 1) * spec_.interval_s;
}

void LiveController::DecideCurrent() {
  const double T = spec_.interval_s;
  IntervalResult out;
  out.start_s = static_cast<double>(current_index_) * T;
  out.end_s = static_cast<double>(current_index_ + 1) * T;
  out.records = current_records_;
  if (current_records_ == 0) {
    out.decision = controller_.DecideNoData(out.end_s);
    ++stats_.missing_intervals;
  } else {
    traffic::TrafficState state;
    if (aggregate_stream_) {
      traffic::Aggregate a = first_;
      if (aggregates_in_interval_ > 1) {  // several: counts summed, count-weighted speeds
        a = sum_;
        for (int m = 0; m < acoustics::kCategories; ++m) {
          a.mean_speed_kmh[m] = a.count[m] > 0 ? speed_sum_[m] / a.count[m] : 0.0;
        }
        a.start_s = out.end_s - a.length_s;
      }
      state = traffic::StateFromAggregate(a);
    } else {
      state = estimator_.Estimate(out.end_s);
    }
    for (int m = 0; m < acoustics::kCategories; ++m) out.counts[m] = state.categories[m].count;
    out.decision = controller_.Decide(state, out.end_s);
  }
  out.period_index = controller_.target().PeriodIndex(out.end_s);
  ++stats_.decisions;
  sink_(out);
  // Reset the per-interval accumulators.
  ++current_index_;
  current_records_ = 0;
  aggregates_in_interval_ = 0;
  sum_ = traffic::Aggregate{};
  sum_.length_s = 0;
  speed_sum_ = {};
}

Status LiveController::Add(const Record& record) {
  const double t = record.OrderTime();
  const bool is_aggregate = record.kind == RecordKind::kAggregate;
  const double T = spec_.interval_s;
  if (!started_) {
    started_ = true;
    aggregate_stream_ = is_aggregate;
    current_index_ = static_cast<std::int64_t>(std::ceil(t / T)) - 1;
    last_time_s_ = t;
    sum_.length_s = 0;
  } else {
    if (is_aggregate != aggregate_stream_) {
      ++stats_.mixed_kind;
      return Status::InvalidInput(fmt::format(
          "{} record in a stream of {} records (the first record decides; do not mix)",
          is_aggregate ? "aggregate" : "passage/heartbeat", aggregate_stream_ ? "aggregate" : "passage"));
    }
    if (t < last_time_s_) {
      ++stats_.backwards;
      return Status::InvalidInput(fmt::format("time goes backwards: {} s is before the previous record's {} s",
                                              t, last_time_s_));
    }
    if (t - last_time_s_ > kMaxJumpS) {
      ++stats_.too_far_ahead;
      return Status::InvalidInput(fmt::format("time jumps {} s ahead of the previous record (more than 7 days)",
                                              t - last_time_s_));
    }
    // Decide every interval that ends before t (those without records are outages).
    while (IntervalEnd() < t) DecideCurrent();
    last_time_s_ = t;
  }
  ++current_records_;
  switch (record.kind) {
    case RecordKind::kPassage:
      ++stats_.passages;
      estimator_.Add(record.passage);
      break;
    case RecordKind::kHeartbeat:
      ++stats_.heartbeats;
      break;
    case RecordKind::kAggregate:
      ++stats_.aggregates;
      if (aggregates_in_interval_++ == 0) first_ = record.aggregate;
      sum_.length_s += record.aggregate.length_s;
      for (int m = 0; m < acoustics::kCategories; ++m) {
        sum_.count[m] += record.aggregate.count[m];
        speed_sum_[m] += record.aggregate.count[m] * record.aggregate.mean_speed_kmh[m];
      }
      break;
  }
  return Status::Ok();
}

void LiveController::Finish() {
  if (started_ && current_records_ > 0) DecideCurrent();
}

}  // namespace noisevsl::live

namespace noisevsl::live {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  return fmt::format("{}", v);
}

std::string CsvNum(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  return fmt::format("{}", v);
}

int DayOf(double time_s) { return static_cast<int>(std::floor(time_s / 86400.0)) + 1; }

}  // namespace

std::string ClockText(double time_s) {
  double tod = std::fmod(time_s, 86400.0);
  if (tod < 0) tod += 86400.0;
  const int s = static_cast<int>(tod);
  return fmt::format("{:02d}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
}

std::string IntervalJson(const IntervalResult& r, const config::ControlSpec& spec) {
  const control::Decision& d = r.decision;
  std::string out = fmt::format("{{\"time\": {}, \"day\": {}, \"clock\": \"{}\", \"period\": \"{}\", ",
                                Num(d.time_s), DayOf(d.time_s), ClockText(d.time_s),
                                spec.target.periods[static_cast<std::size_t>(r.period_index)].name);
  out += "\"indicator_dba\": [";
  for (int k = 0; k < d.num_stages; ++k) {
    if (k > 0) out += ", ";
    out += Num(d.indicator_dba[static_cast<std::size_t>(k)]);
  }
  out += fmt::format(
      "], \"target_dba\": {}, \"desired_stage\": {}, \"active_stage\": {}, \"previous_stage\": {}, "
      "\"persistence_count\": {}, \"limits_kmh\": {{\"pass\": {}, \"hgv\": {}}}, \"data\": \"{}\", "
      "\"reason\": \"{}\", \"core_night\": {}, \"records\": {}, \"counts\": {{",
      Num(d.target_dba), d.desired_stage, d.active_stage, d.previous_stage, d.persistence_count,
      Num(d.limits.pass_kmh), Num(d.limits.hgv_kmh), d.data_ok ? "ok" : "missing",
      control::ReasonName(d.reason), d.core_night ? "true" : "false", r.records);
  for (acoustics::Category c : acoustics::kAllCategories) {
    out += fmt::format("{}\"{}\": {}", c == acoustics::Category::k1 ? "" : ", ", acoustics::CategoryName(c),
                       r.counts[static_cast<std::size_t>(acoustics::Index(c))]);
  }
  out += "}}";
  return out;
}

std::string IntervalCsvHeader(const config::ControlSpec& spec) {
  std::string out =
      "time,day,clock,period,data,reason,desired_stage,active_stage,previous_stage,persistence_count,"
      "pass_kmh,hgv_kmh,target_dba";
  for (std::size_t k = 0; k < spec.stages.size(); ++k) out += fmt::format(",indicator_dba_{}", k);
  out += ",records,count_1,count_2,count_3,count_4a,count_4b";
  return out;
}

std::string IntervalCsv(const IntervalResult& r, const config::ControlSpec& spec) {
  const control::Decision& d = r.decision;
  std::string out = fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}", CsvNum(d.time_s), DayOf(d.time_s),
                                ClockText(d.time_s),
                                spec.target.periods[static_cast<std::size_t>(r.period_index)].name,
                                d.data_ok ? "ok" : "missing", control::ReasonName(d.reason), d.desired_stage,
                                d.active_stage, d.previous_stage, d.persistence_count, CsvNum(d.limits.pass_kmh),
                                CsvNum(d.limits.hgv_kmh), CsvNum(d.target_dba));
  for (int k = 0; k < d.num_stages; ++k) {
    out += ',';
    out += CsvNum(d.indicator_dba[static_cast<std::size_t>(k)]);
  }
  out += fmt::format(",{}", r.records);
  for (int c : r.counts) out += fmt::format(",{}", c);
  return out;
}

}  // namespace noisevsl::live
