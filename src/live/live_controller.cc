#include "noisevsl/live/live_controller.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace noisevsl::live {

Result<LiveController> LiveController::Create(const acoustics::AcousticsSpec& acoustics,
                                              const control::ControlSpec& control, Sink sink,
                                              LiveOptions options) {
  std::string missing;
  for (std::size_t p = 0; p < control.target.periods.size(); ++p) {
    if (!control.target.periods[p].mean_level_dba) {
      if (!missing.empty()) missing += '\n';
      missing += fmt::format(
          "control.target.periods[{}].mean_level_dba: required by the live controller (period "
          "\"{}\"): "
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
  return LiveController(control, std::move(*controller), std::move(*estimator), std::move(sink),
                        options);
}

double LiveController::IntervalEnd() const {
  return static_cast<double>(current_index_ + 1) * spec_.interval_s;
}
double LiveController::IntervalStart() const {
  return static_cast<double>(current_index_) * spec_.interval_s;
}

double LiveController::decided_until_s() const {
  return decided_any_ ? IntervalStart() : -std::numeric_limits<double>::infinity();
}

std::int64_t LiveController::IndexOf(double t) const {
  return static_cast<std::int64_t>(std::ceil(t / spec_.interval_s)) - 1;
}

bool LiveController::Spread(const Record& r) const {
  return r.kind == RecordKind::kAggregate && r.aggregate.length_s > spec_.interval_s;
}

double LiveController::DataStart(const Record& r) const {
  return Spread(r) ? r.aggregate.start_s : r.OrderTime();
}

double LiveController::Bound(const Record& reference) const {
  double b = 2 * spec_.interval_s;
  if (reference.kind == RecordKind::kAggregate) b = std::max(b, 2 * reference.aggregate.length_s);
  return b;
}

Record LiveController::LastReference() const {
  Record last;  // order time last_time_s_; an aggregate with the last accepted one's length
  last.kind = reference_length_s_ > 0 ? RecordKind::kAggregate : RecordKind::kPassage;
  last.time_s = last_time_s_;
  if (reference_length_s_ > 0) {
    last.time_s = last_time_s_ - reference_length_s_;
    last.aggregate.start_s = last.time_s;
    last.aggregate.length_s = reference_length_s_;
  }
  return last;
}

bool LiveController::Follows(const Record& held, const Record& next) const {
  const double t = next.OrderTime();
  const std::int64_t k = IndexOf(held.OrderTime());
  return IndexOf(t) >= k && t - held.OrderTime() <= Bound(held) &&
         DataStart(next) <= static_cast<double>(k + 2) * spec_.interval_s;
}

void LiveController::DecideCurrent() {
  const double T = spec_.interval_s;
  IntervalResult out;
  out.start_s = static_cast<double>(current_index_) * T;
  out.end_s = static_cast<double>(current_index_ + 1) * T;
  out.records = current_records_;
  bool have_state = current_records_ > 0;
  traffic::TrafficState state;
  if (have_state) {
    if (!*aggregate_stream_) {
      state = estimator_.Estimate(out.end_s);
    } else if (whole_aggregates_ == 1 && spread_parts_ == 0) {
      state = traffic::StateFromAggregate(first_);  // one aggregate: used as is
    } else {  // several, or parts: vehicles summed, count-weighted speeds, lengths summed
      state.window_s = covered_s_;
      state.time_s = (out.end_s - covered_s_) + covered_s_;
      for (int m = 0; m < acoustics::kCategories; ++m) {
        traffic::CategoryState& c = state.categories[static_cast<std::size_t>(m)];
        const double v = vehicles_[static_cast<std::size_t>(m)];
        c.count = static_cast<int>(std::llround(v));
        c.flow_vph = v * 3600.0 / covered_s_;
        c.mean_speed_kmh = v > 0 ? speed_sum_[static_cast<std::size_t>(m)] / v : 0.0;
        state.total_count += c.count;
      }
    }
    // A traffic state that is not finite (an infinite flow would read as silence, -inf
    // dB(A), and pick the least restrictive stage) is never used: no data.
    for (const traffic::CategoryState& c : state.categories) {
      if (!std::isfinite(c.flow_vph) || !std::isfinite(c.mean_speed_kmh) || c.flow_vph < 0)
        have_state = false;
    }
    if (!have_state) ++stats_.non_finite;
  }
  if (!have_state) {
    out.decision = controller_.DecideNoData(out.end_s);
    ++stats_.missing_intervals;
  } else {
    for (int m = 0; m < acoustics::kCategories; ++m) out.counts[m] = state.categories[m].count;
    out.decision = controller_.Decide(state, out.end_s);
  }
  out.period_index = controller_.target().PeriodIndex(out.end_s);
  ++stats_.decisions;
  decided_any_ = true;
  sink_(out);
  // Reset the per-interval accumulators.
  ++current_index_;
  current_records_ = 0;
  whole_aggregates_ = 0;
  spread_parts_ = 0;
  vehicles_ = {};
  speed_sum_ = {};
  covered_s_ = 0;
}

void LiveController::AddAggregateWhole(const traffic::Aggregate& a) {
  if (whole_aggregates_++ == 0 && spread_parts_ == 0) first_ = a;
  ++current_records_;
  covered_s_ += a.length_s;
  for (std::size_t m = 0; m < acoustics::kCategories; ++m) {
    vehicles_[m] += a.count[m];
    speed_sum_[m] += a.count[m] * a.mean_speed_kmh[m];
  }
}

void LiveController::AddAggregatePart(const traffic::Aggregate& a) {
  const double overlap =
      std::min(a.start_s + a.length_s, IntervalEnd()) - std::max(a.start_s, IntervalStart());
  if (!(overlap > 0)) return;
  const double f = overlap / a.length_s;
  ++spread_parts_;
  ++current_records_;
  covered_s_ += overlap;
  for (std::size_t m = 0; m < acoustics::kCategories; ++m) {
    vehicles_[m] += f * a.count[m];
    speed_sum_[m] += f * a.count[m] * a.mean_speed_kmh[m];
  }
}

void LiveController::Start(const Record& first) {
  started_ = true;
  current_index_ = IndexOf(first.OrderTime());
  last_time_s_ = first.OrderTime();
  (void)Accept(first);  // in the current interval: cannot go backwards
}

Status LiveController::Accept(const Record& record) {
  const double t = record.OrderTime();
  if (IndexOf(t) < current_index_) {
    ++stats_.backwards;
    return Status::InvalidInput(
        fmt::format("time goes backwards: {} s is in an interval already decided (up to {} s; the "
                    "latest record is at {} s)",
                    t, IntervalStart(), last_time_s_));
  }
  const bool spread = Spread(record);
  // Decide every interval that ends before t (those without records are outages).
  while (IntervalEnd() < t) {
    if (spread) AddAggregatePart(record.aggregate);
    DecideCurrent();
  }
  last_time_s_ = std::max(last_time_s_, t);
  switch (record.kind) {
    case RecordKind::kPassage:
      ++stats_.passages;
      ++current_records_;
      estimator_.Add(record.passage);
      break;
    case RecordKind::kHeartbeat:
      ++stats_.heartbeats;
      ++current_records_;
      break;
    case RecordKind::kAggregate:
      ++stats_.aggregates;
      reference_length_s_ = record.aggregate.length_s;
      if (spread) {
        AddAggregatePart(record.aggregate);
      } else {
        AddAggregateWhole(record.aggregate);
      }
      break;
  }
  return Status::Ok();
}

Rejection LiveController::Reject(const Held& outlier, const Record& reference,
                                 std::string_view why) {
  const double t = outlier.record.OrderTime();
  const double ref = reference.OrderTime();
  if (t < ref) {
    ++stats_.backwards;
    return {outlier.line, Status::InvalidInput(fmt::format(
                              "time goes backwards: {} s is before {} s{}", t, ref, why))};
  }
  ++stats_.too_far_ahead;
  return {outlier.line,
          Status::InvalidInput(fmt::format(
              "time jumps {} s ahead of {} s (more than {} s, or past the next interval){}",
              t - ref, ref, Bound(reference), why))};
}

void LiveController::AddToRunningStream(const Record& record, std::int64_t line,
                                        std::vector<Rejection>* out) {
  const double t = record.OrderTime();
  // A jump (more than Bound ahead, or leaving an interval without records): the next
  // record must confirm it. A record in an interval already decided: Accept rejects it.
  // The stream clock: the latest order time, or the watchdog's decisions past it.
  const double clock_s = std::max(last_time_s_, IntervalStart());
  if (IndexOf(t) >= current_index_ && (t - clock_s > Bound(LastReference()) ||
                                       DataStart(record) > IntervalEnd() + spec_.interval_s)) {
    held_.push_back({record, line});
    return;
  }
  if (Status st = Accept(record); !st.ok()) out->push_back({line, std::move(st)});
}

std::vector<Rejection> LiveController::Add(const Record& record, std::int64_t line) {
  std::vector<Rejection> out;
  const bool is_aggregate = record.kind == RecordKind::kAggregate;
  if (!aggregate_stream_) aggregate_stream_ = is_aggregate;
  if (is_aggregate != *aggregate_stream_) {
    ++stats_.mixed_kind;
    out.push_back(
        {line, Status::InvalidInput(fmt::format(
                   "{} record in a stream of {} records (the first record decides; do not mix)",
                   is_aggregate ? "aggregate" : "passage/heartbeat",
                   *aggregate_stream_ ? "aggregate" : "passage"))});
    return out;
  }
  const Held next{record, line};
  if (started_) {
    if (!held_.empty()) {  // a jump is held: does this record confirm it?
      const Held jump = held_.front();
      held_.clear();
      if (Follows(jump.record, record)) {
        if (Status st = Accept(jump.record); !st.ok()) out.push_back({jump.line, std::move(st)});
        if (Status st = Accept(record); !st.ok()) out.push_back({line, std::move(st)});
        return out;
      }
      out.push_back(Reject(jump, LastReference(),
                           fmt::format(" and the next record (line {}) does not follow it", line)));
      if (options_.strict) return out;
    }
    AddToRunningStream(record, line, &out);
    return out;
  }
  // Not started: the first record needs a record following it.
  if (held_.empty()) {
    held_.push_back(next);
  } else if (held_.size() == 1) {
    if (Follows(held_[0].record, record)) {
      const Record first = held_[0].record;
      held_.clear();
      Start(first);
      if (Status st = Accept(record); !st.ok()) out.push_back({line, std::move(st)});
    } else {
      held_.push_back(next);  // two records contradict each other: the third decides
    }
  } else {
    const Held a = held_[0], b = held_[1];
    held_.clear();
    const std::string why = fmt::format(" (the record on line {} follows line {} instead)", line,
                                        Follows(a.record, record) ? a.line : b.line);
    if (Follows(a.record, record)) {
      out.push_back(Reject(b, a.record, why));
      if (options_.strict) return out;
      Start(a.record);
      if (Status st = Accept(record); !st.ok()) out.push_back({line, std::move(st)});
    } else if (Follows(b.record, record)) {
      out.push_back(Reject(a, b.record, why));
      if (options_.strict) return out;
      Start(b.record);
      if (Status st = Accept(record); !st.ok()) out.push_back({line, std::move(st)});
    } else {
      out.push_back(Reject(a, b.record, fmt::format(" (no record follows line {})", a.line)));
      if (options_.strict) return out;
      held_ = {b, next};
    }
  }
  return out;
}

std::vector<Rejection> LiveController::Finish() {
  std::vector<Rejection> out;
  if (!started_ && !held_.empty()) {  // a lone first record, or two contradicting ones
    const Held a = held_[0];
    if (held_.size() == 2) {
      out.push_back(
          Reject(held_[1], a.record, " (end of input before a record decided between them)"));
    }
    held_.clear();
    if (options_.strict && !out.empty()) return out;
    Start(a.record);
  } else if (!held_.empty()) {  // a jump nothing confirmed
    out.push_back(Reject(held_[0], LastReference(), " and no record follows it (end of input)"));
    held_.clear();
    if (options_.strict) return out;
  }
  if (started_ && current_records_ > 0) DecideCurrent();
  return out;
}

int LiveController::AdvanceTo(double stream_time_s) {
  if (!started_) return 0;
  int n = 0;
  while (IntervalEnd() <= stream_time_s) {
    DecideCurrent();
    ++n;
  }
  stats_.watchdog_decisions += n;
  return n;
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

std::string IntervalJson(const IntervalResult& r, const control::ControlSpec& spec) {
  const control::Decision& d = r.decision;
  std::string out =
      fmt::format("{{\"time\": {}, \"day\": {}, \"clock\": \"{}\", \"period\": \"{}\", ",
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
    out += fmt::format("{}\"{}\": {}", c == acoustics::Category::k1 ? "" : ", ",
                       acoustics::CategoryName(c),
                       r.counts[static_cast<std::size_t>(acoustics::Index(c))]);
  }
  out += "}}";
  return out;
}

std::string IntervalCsvHeader(const control::ControlSpec& spec) {
  std::string out =
      "time,day,clock,period,data,reason,desired_stage,active_stage,previous_stage,persistence_"
      "count,"
      "pass_kmh,hgv_kmh,target_dba";
  for (std::size_t k = 0; k < spec.stages.size(); ++k) out += fmt::format(",indicator_dba_{}", k);
  out += ",records,count_1,count_2,count_3,count_4a,count_4b";
  return out;
}

std::string IntervalCsv(const IntervalResult& r, const control::ControlSpec& spec) {
  const control::Decision& d = r.decision;
  std::string out = fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{}", CsvNum(d.time_s), DayOf(d.time_s),
      ClockText(d.time_s), spec.target.periods[static_cast<std::size_t>(r.period_index)].name,
      d.data_ok ? "ok" : "missing", control::ReasonName(d.reason), d.desired_stage, d.active_stage,
      d.previous_stage, d.persistence_count, CsvNum(d.limits.pass_kmh), CsvNum(d.limits.hgv_kmh),
      CsvNum(d.target_dba));
  for (int k = 0; k < d.num_stages; ++k) {
    out += ',';
    out += CsvNum(d.indicator_dba[static_cast<std::size_t>(k)]);
  }
  out += fmt::format(",{}", r.records);
  for (int c : r.counts) out += fmt::format(",{}", c);
  return out;
}

}  // namespace noisevsl::live
