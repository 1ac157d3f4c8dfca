// Detector records of the live controller (`noisevsl control`, docs/live.md §1–2): one
// JSON object per line, either a vehicle passage at the E1 entry (paper §II-B), an
// aggregate of one detector interval, or a heartbeat (detector alive, no vehicle).
// Times are ISO-8601 local date-times or seconds since local midnight of day 1; both are
// converted to seconds since local midnight of day 1 (values >= 86400 are later days).
// Speeds km/h, lengths s. Parsing never throws and never allocates per key look-up
// beyond the JSON value itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "noisevsl/common/status.h"
#include "noisevsl/traffic/estimator.h"

namespace noisevsl::live {

enum class RecordKind : std::uint8_t { kPassage, kAggregate, kHeartbeat };

struct Record {
  RecordKind kind = RecordKind::kPassage;
  // Seconds since local midnight of day 1. Passage/heartbeat: its time; aggregate: the
  // interval start (aggregate.start_s is the same value).
  double time_s = 0;
  traffic::Observation passage;  // kPassage (passage.time_s == time_s)
  traffic::Aggregate aggregate;  // kAggregate
  // The time that orders records and assigns them to control intervals: the passage or
  // heartbeat time, or the aggregate's end (start_s + length_s).
  [[nodiscard]] double OrderTime() const {
    return kind == RecordKind::kAggregate ? aggregate.start_s + aggregate.length_s : time_s;
  }
};

// State carried from line to line: the calendar day of the first ISO-8601 time seen,
// which defines day 1.
struct ParseContext {
  std::optional<std::int64_t> day1_days;  // days since 1970-01-01 of day 1
};

// Largest accepted time (s since midnight of day 1): 366 days.
inline constexpr double kMaxRecordTimeS = 366.0 * 86400.0;
// Accepted ranges of the other values (JSON and CSV alike): speeds [0, 400] km/h,
// aggregate lengths [1, 86400] s (so a flow count * 3600 / length_s stays finite and
// below 3.6e9 veh/h), counts [0, 10^6].
inline constexpr double kMaxSpeedKmh = 400.0;
inline constexpr double kMinAggregateLengthS = 1.0;
inline constexpr double kMaxAggregateLengthS = 86400.0;
inline constexpr std::int64_t kMaxAggregateCount = 1000000;
// Longest input line (JSON or CSV, without its line end): 64 KiB. A longer line is
// rejected without being buffered (docs/live.md §5).
inline constexpr std::size_t kMaxLineBytes = std::size_t{64} * 1024;
// Deepest JSON nesting accepted in a record line (a record needs 2 levels).
inline constexpr int kMaxRecordJsonDepth = 16;

// Parses one line. Errors (InvalidInput) name the field and what was expected, e.g.
// `speed_kmh: expected a number >= 0, got -3`; the caller adds the line number.
// An ISO time earlier than day 1 is an error ("before day 1"); so are a key given twice
// in one object (`{"time": 1, "time": 2}`) and nesting deeper than kMaxRecordJsonDepth.
// Input fragments in messages are quoted and escaped (noisevsl::QuoteInput): printable,
// one line, at most 60 characters.
Result<Record> ParseRecordLine(std::string_view line, ParseContext* context);

// Parses a time value text: "2021-06-15T07:00:30" (optionally ".5" fractions; no zone)
// relative to context (setting day 1 if unset). Exposed for tests.
Result<double> ParseIsoLocalTime(std::string_view text, ParseContext* context);

}  // namespace noisevsl::live
