// A detector stream's lines to records: what `noisevsl control` does with each line of
// stdin, in one place for the CLI and the fuzzer (docs/live.md). A line (live::InputLine,
// from LineSplitter) has its trailing CRs stripped and is skipped when blank; JSON lines
// go to ParseRecordLine, CSV lines to the CsvRecordParser made from the stream's first
// non-blank line (its header). A data line that does not parse is a rejection (the stream
// goes on); a header that does not parse, or is too long, ends the stream.
#pragma once

#include <optional>
#include <string>

#include "noisevsl/common/status.h"
#include "noisevsl/live/csv_records.h"
#include "noisevsl/live/line_reader.h"
#include "noisevsl/live/records.h"

namespace noisevsl::live {

enum class StreamFormat { kJsonLines, kCsv };

struct StreamLine {
  enum class Kind {
    kBlank,        // nothing to do
    kHeader,       // the CSV header, read
    kRecord,       // `record` holds it
    kMalformed,    // `error` says why (InvalidInput); the record is skipped
    kTooLong,      // longer than LineSplitter's limit; skipped (`error` says so)
    kHeaderError,  // the CSV header cannot be read (`error`): the stream ends
  };
  Kind kind = Kind::kBlank;
  Record record;
  Status error;
};

class StreamRecords {
 public:
  explicit StreamRecords(StreamFormat format) : format_(format) {}

  StreamLine Take(const InputLine& line);

  // The CSV parser once the header is read (nullptr before, and for JSON lines).
  [[nodiscard]] const CsvRecordParser* csv() const { return csv_ ? &*csv_ : nullptr; }
  // The day the stream's times count from, once a record set it.
  [[nodiscard]] const ParseContext& context() const { return context_; }

 private:
  StreamFormat format_;
  ParseContext context_;
  std::optional<CsvRecordParser> csv_;
};

}  // namespace noisevsl::live
