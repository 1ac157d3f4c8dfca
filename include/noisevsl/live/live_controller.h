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
#include <string_view>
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
  int records = 0;  // records assigned to the interval (passages, aggregates, heartbeats)
  std::array<int, acoustics::kCategories> counts{};  // vehicles of the traffic state used
  int period_index = 0;                              // control::TargetProfile::PeriodIndex(end_s)
};

// Counters reported at the end (docs/live.md §5). `lines` counts the record lines read
// (rejected ones too); `too_long` lines over kMaxLineBytes; `backwards` records falling
// in an interval already decided; `too_far_ahead` jumps no record confirmed;
// `non_finite` intervals whose traffic state was not finite (decided as without data;
// also counted in missing_intervals); `watchdog_decisions` intervals decided by AdvanceTo.
struct LiveStats {
  std::int64_t lines = 0, passages = 0, aggregates = 0, heartbeats = 0;
  std::int64_t malformed = 0, too_long = 0, backwards = 0, mixed_kind = 0, too_far_ahead = 0;
  std::int64_t decisions = 0, missing_intervals = 0, non_finite = 0, watchdog_decisions = 0;
  [[nodiscard]] std::int64_t rejected() const {
    return malformed + too_long + backwards + mixed_kind + too_far_ahead;
  }
};

// Options of the live stream.
struct LiveOptions {
  // Add and Finish return at the first rejection, without using the record that revealed
  // it (`noisevsl control --strict`).
  bool strict = false;
};

// A record rejected by Add or Finish: the input line it came from (as passed to Add) and
// why (InvalidInput).
struct Rejection {
  std::int64_t line = 0;
  Status status;
};

class LiveController {
 public:
  using Sink = std::function<void(const IntervalResult&)>;

  // Period means from spec.target.periods[].mean_level_dba (all required). Builds the
  // emission model, the target profile and the controller; errors name the config key.
  static Result<LiveController> Create(const acoustics::AcousticsSpec& acoustics,
                                       const control::ControlSpec& control, Sink sink,
                                       LiveOptions options = {});

  // Feeds one parsed record read from input line `line`. Decides (and emits) every
  // interval that ends before the record's order time first. Returns the records this
  // call rejected (counted; the stream state is as if they had never been read): this
  // one (order time in an interval already decided: "backwards"; kind differing from the
  // stream's first record), or an earlier held record this one did not confirm. Records
  // may arrive in any order within the current interval. Jump policy (docs/live.md §2),
  // with B = max(2 x control.interval_s, 2 x length_s of the reference aggregate): a
  // record is held (nothing returned, nothing decided) when it is
  //   - the first record of a stream, or
  //   - a jump: more than B after the latest accepted order time, or its data starting
  //     after the end of the interval following the current one (it would leave an
  //     interval without records),
  // until the next record confirms it by following it (in the held record's interval or
  // later, at most B after it, its data starting at most one interval after the held
  // record's interval). Confirmed, both are used (a real gap: its intervals are
  // outages); otherwise the held record is rejected ("too far ahead" or "backwards") and
  // the stream clock never moved. Two first records contradicting each other are both
  // held and the third decides.
  // An aggregate longer than control.interval_s is spread over the intervals it
  // overlaps, in proportion to the overlap (the parts on intervals already decided are
  // dropped); a shorter one belongs to the interval holding its end.
  std::vector<Rejection> Add(const Record& record, std::int64_t line = 0);
  // End of input: settles held records (a lone first record or the first of two
  // contradicting ones is used; a record held for a jump is rejected: nothing confirmed
  // it), then decides the interval of the last record (if any).
  std::vector<Rejection> Finish();
  // Stall watchdog (docs/live.md §3): decides every interval ending at or before
  // `stream_time_s` (the current one with its records, later ones as outages). Records
  // later found to fall in those intervals are rejected as backwards. No-op before the
  // stream has started. Returns the number of intervals decided.
  int AdvanceTo(double stream_time_s);

  // Counts a malformed line (parse error), a line over kMaxLineBytes, a line read.
  void CountMalformed() { ++stats_.malformed; }
  void CountTooLong() { ++stats_.too_long; }
  void CountLine() { ++stats_.lines; }
  [[nodiscard]] const LiveStats& stats() const { return stats_; }
  [[nodiscard]] const control::Controller& controller() const { return controller_; }
  [[nodiscard]] const control::ControlSpec& spec() const { return spec_; }
  [[nodiscard]] bool started() const { return started_; }
  // Order time of the last accepted record (s since midnight of day 1); 0 before start.
  [[nodiscard]] double last_time_s() const { return last_time_s_; }
  // End of the last decided interval; -inf before the first decision.
  [[nodiscard]] double decided_until_s() const;

 private:
  struct Held {
    Record record;
    std::int64_t line = 0;
  };
  LiveController(control::ControlSpec spec, control::Controller controller,
                 traffic::WindowEstimator estimator, Sink sink, LiveOptions options)
      : spec_(std::move(spec)),
        controller_(std::move(controller)),
        estimator_(std::move(estimator)),
        sink_(std::move(sink)),
        options_(options) {}
  void DecideCurrent();
  [[nodiscard]] double IntervalEnd() const;  // end of the current interval
  [[nodiscard]] double IntervalStart() const;
  [[nodiscard]] double Bound(const Record& reference) const;
  // The last accepted record as a jump reference (its order time and aggregate length).
  [[nodiscard]] Record LastReference() const;
  // True if `next` confirms `held` (see Add).
  [[nodiscard]] bool Follows(const Record& held, const Record& next) const;
  [[nodiscard]] std::int64_t IndexOf(double t) const;     // interval (j·T, (j+1)·T] holding t
  [[nodiscard]] bool Spread(const Record& r) const;       // an aggregate longer than T
  [[nodiscard]] double DataStart(const Record& r) const;  // Spread: its start; else order time
  // Starts the stream with `first` (its interval becomes the current one) and uses it.
  void Start(const Record& first);
  // Uses a record whose time was checked; InvalidInput if it falls in a decided interval.
  Status Accept(const Record& record);
  void AddAggregatePart(const traffic::Aggregate& a);  // spread aggregates
  void AddAggregateWhole(const traffic::Aggregate& a);
  // Rejection of `outlier`, judged against `reference` (backwards or too far ahead).
  Rejection Reject(const Held& outlier, const Record& reference, std::string_view why);
  // Add's logic once the stream has started and nothing is held.
  void AddToRunningStream(const Record& record, std::int64_t line, std::vector<Rejection>* out);

  control::ControlSpec spec_;
  control::Controller controller_;
  traffic::WindowEstimator estimator_;
  Sink sink_;
  LiveOptions options_;
  LiveStats stats_;
  bool started_ = false;
  std::optional<bool> aggregate_stream_;  // set by the first record seen
  double last_time_s_ = 0;
  bool decided_any_ = false;
  std::vector<Held> held_;          // at most 2 (before start) or 1 (a jump)
  double reference_length_s_ = 0;   // length_s of the last accepted aggregate
  std::int64_t current_index_ = 0;  // current interval (index·T, (index+1)·T]
  int current_records_ = 0;
  // Aggregates in the current interval: the first as is (used unchanged when it is the
  // only one, whole) and the sums over all (whole ones and spread parts): vehicles,
  // Σ vehicles·speed, seconds covered.
  int whole_aggregates_ = 0;
  int spread_parts_ = 0;
  traffic::Aggregate first_{};
  std::array<double, acoustics::kCategories> vehicles_{};
  std::array<double, acoustics::kCategories> speed_sum_{};
  double covered_s_ = 0;
};

// Output lines (docs/live.md §4). Numbers are written in their shortest round-trip
// form; indicators of -inf (no vehicle) or NaN (no data) are written as null.
std::string IntervalJson(const IntervalResult& r, const control::ControlSpec& spec);
std::string IntervalCsvHeader(const control::ControlSpec& spec);
std::string IntervalCsv(const IntervalResult& r, const control::ControlSpec& spec);
// "HH:MM:SS" of a time in s since midnight of day 1 (taken mod 86400; fractions truncated).
std::string ClockText(double time_s);

}  // namespace noisevsl::live
