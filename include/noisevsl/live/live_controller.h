// LiveController: drives control::Controller (paper §II-D) from a stream of detector
// records in time order and emits one Decision per control interval through a callback
// (docs/live.md §3–4). Intervals are (j·T, (j+1)·T] in seconds since local midnight of
// day 1 (T = control.interval_s); the first is the one holding the first record; an
// interval is decided when a record past its end arrives, or at Finish(). An interval
// without any record is a detector outage (Controller::DecideNoData). Units: s, km/h, dB(A).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "noisevsl/common/status.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/control/controller.h"
#include "noisevsl/live/records.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::live {

// One decided control interval.
struct IntervalResult {
  control::Decision decision;
  double start_s = 0;  // interval (start_s, end_s]; decision.time_s == end_s
  double end_s = 0;
  int records = 0;     // records assigned to the interval (passages, aggregates, heartbeats)
  std::array<int, acoustics::kCategories> counts{};  // vehicles of the traffic state used
  int period_index = 0;  // control::TargetProfile::PeriodIndex(end_s)
};

// Counters reported at the end (docs/live.md §5).
struct LiveStats {
  std::int64_t lines = 0, passages = 0, aggregates = 0, heartbeats = 0;
  std::int64_t malformed = 0, backwards = 0, mixed_kind = 0, too_far_ahead = 0;
  std::int64_t decisions = 0, missing_intervals = 0;
};

class LiveController {
 public:
  using Sink = std::function<void(const IntervalResult&)>;

  // Largest forward jump of the record time accepted in one step (7 days): beyond
  // that a record is rejected rather than deciding millions of empty intervals.
  static constexpr double kMaxJumpS = 7 * 86400.0;

  // Period means from spec.target.periods[].mean_level_dba (all required). Builds the
  // emission model, the target profile and the controller; errors name the config key.
  static Result<LiveController> Create(const config::AcousticsSpec& acoustics,
                                       const config::ControlSpec& control, Sink sink);

  // Feeds one parsed record. Decides (and emits) every interval that ends before the
  // record's time first. InvalidInput (record rejected, counted, state unchanged) when
  // the time goes backwards, jumps more than kMaxJumpS ahead, or the record's kind
  // (passage/heartbeat vs aggregate) differs from the stream's first record.
  Status Add(const Record& record);
  // End of input: decides the interval of the last record (if any).
  void Finish();

  // Counts a malformed line (parse error) in the statistics.
  void CountMalformed() { ++stats_.malformed; }
  void CountLine() { ++stats_.lines; }
  [[nodiscard]] const LiveStats& stats() const { return stats_; }
  [[nodiscard]] const control::Controller& controller() const { return controller_; }
  [[nodiscard]] const config::ControlSpec& spec() const { return spec_; }

 private:
  LiveController(config::ControlSpec spec, control::Controller controller,
                 traffic::WindowEstimator estimator, Sink sink)
      : spec_(std::move(spec)), controller_(std::move(controller)),
        estimator_(std::move(estimator)), sink_(std::move(sink)) {}
  void DecideCurrent();
  [[nodiscard]] double IntervalEnd() const;  // end of the current interval

  config::ControlSpec spec_;
  control::Controller controller_;
  traffic::WindowEstimator estimator_;
  Sink sink_;
  LiveStats stats_;
  bool started_ = false;
  bool aggregate_stream_ = false;
  double last_time_s_ = 0;
  std::int64_t current_index_ = 0;  // current interval (index·T, (index+1)·T]
  int current_records_ = 0;
  // Aggregates ending in the current interval: the first as is (used unchanged when it
  // is the only one) and the sum of all.
  int aggregates_in_interval_ = 0;
  traffic::Aggregate first_{};
  traffic::Aggregate sum_{};
  std::array<double, acoustics::kCategories> speed_sum_{};  // Σ count·speed
};

// Output lines (docs/live.md §4). Numbers are written in their shortest round-trip
// form; indicators of -inf (no vehicle) or NaN (no data) are written as null.
std::string IntervalJson(const IntervalResult& r, const config::ControlSpec& spec);
std::string IntervalCsvHeader(const config::ControlSpec& spec);
std::string IntervalCsv(const IntervalResult& r, const config::ControlSpec& spec);
// "HH:MM:SS" of a time in s since midnight of day 1 (taken mod 86400; fractions truncated).
std::string ClockText(double time_s);

}  // namespace noisevsl::live
