// Detector records as CSV (`noisevsl control --input csv`, docs/live.md §1b): the same
// passages, heartbeats and aggregates as the JSON lines of records.h, as a header line
// naming the columns and one record per line. The header decides the layout:
//   - passages:   time, category, speed_kmh [, heartbeat]
//   - aggregates: time, length_s, count_<c>... [, mean_speed_kmh_<c>...], c in 1 2 3 4a 4b
// Other columns are ignored; column order is free. The delimiter is ',' or ';' (the one the
// header uses); fields may be double-quoted (RFC 4180, "" for a quote, no line breaks
// inside). Decimal point '.', or ',' in ';'-delimited files. A UTF-8 byte order mark
// before the header is skipped. Times, units and ranges as in records.h: time is ISO-8601
// local or seconds since local midnight of day 1, speeds km/h, lengths s.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/acoustics/cnossos.h"
#include "noisevsl/common/status.h"
#include "noisevsl/live/records.h"

namespace noisevsl::live {

class CsvRecordParser {
 public:
  // Reads the header line. InvalidInput names what is wrong: no `time` column, neither
  // `category` nor any `count_<c>` column (or both), a duplicate column, a passage
  // layout without `speed_kmh`, an aggregate layout without `length_s`.
  static Result<CsvRecordParser> Create(std::string_view header);

  // Parses one data line (without its line end). Errors (InvalidInput) name the column and
  // what was expected, e.g. `speed_kmh: expected a number in [0, 400], got "-3"`; the
  // caller adds the line number. Like ParseRecordLine, a rejected line leaves `context`
  // unchanged.
  Result<Record> Parse(std::string_view line, ParseContext* context) const;

  // kPassage (passages and heartbeats) or kAggregate.
  [[nodiscard]] RecordKind layout() const { return layout_; }
  [[nodiscard]] char delimiter() const { return delimiter_; }

 private:
  CsvRecordParser() = default;

  static constexpr int kNone = -1;
  RecordKind layout_ = RecordKind::kPassage;
  char delimiter_ = ',';
  std::size_t columns_ = 0;
  int time_ = kNone, category_ = kNone, speed_ = kNone, heartbeat_ = kNone, length_ = kNone;
  std::array<int, acoustics::kCategories> count_{}, mean_speed_{};
};

// Splits one CSV line into fields (quotes removed, "" → ", unquoted fields trimmed of
// spaces and tabs). InvalidInput for a quote that does not close or text after a closing
// quote. Exposed for tests.
Result<std::vector<std::string>> SplitCsvLine(std::string_view line, char delimiter);

}  // namespace noisevsl::live
