// A detector stream's lines to records (live/stream.h).
#include "noisevsl/live/stream.h"

#include <fmt/core.h>

#include <string_view>
#include <utility>

namespace noisevsl::live {

StreamLine StreamRecords::Take(const InputLine& line) {
  StreamLine out;
  const bool want_header = format_ == StreamFormat::kCsv && !csv_;
  if (line.too_long) {
    out.kind = want_header ? StreamLine::Kind::kHeaderError : StreamLine::Kind::kTooLong;
    out.error =
        Status::InvalidInput(fmt::format("{}line too long: {} bytes, the limit is {} bytes",
                                         want_header ? "header: " : "", line.bytes, kMaxLineBytes));
    return out;
  }
  std::string_view text = line.text;
  while (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  if (text.find_first_not_of(" \t") == std::string_view::npos) return out;  // blank
  if (want_header) {
    Result<CsvRecordParser> p = CsvRecordParser::Create(text);
    if (!p.ok()) {
      out.kind = StreamLine::Kind::kHeaderError;
      out.error = p.status();
      return out;
    }
    csv_ = std::move(p).value();
    out.kind = StreamLine::Kind::kHeader;
    return out;
  }
  Result<Record> r = csv_ ? csv_->Parse(text, &context_) : ParseRecordLine(text, &context_);
  if (!r.ok()) {
    out.kind = StreamLine::Kind::kMalformed;
    out.error = r.status();
    return out;
  }
  out.kind = StreamLine::Kind::kRecord;
  out.record = std::move(r).value();
  return out;
}

}  // namespace noisevsl::live
