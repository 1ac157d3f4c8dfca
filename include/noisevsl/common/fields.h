// How one line of delimited text splits into fields: the one rule of every CSV and TSV
// reader of the project (result tables, live CSV records, BASt files, station statistics,
// the run manifest). Quoting as RFC 4180 §2 (5)–(7): a field that starts with '"' ends at
// the next lone '"', and "" inside it is one '"'.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl {

struct FieldRule {
  char delimiter = ',';
  // Unquoted fields lose leading and trailing spaces and tabs, and blanks may stand around a
  // quoted field (" \"x\" ,").
  bool trim = false;
  // More fields than this is an error ("more than N fields").
  std::size_t max_fields = std::numeric_limits<std::size_t>::max();
};

// The fields of `line` (no line end) with quotes. A trailing delimiter ends in one more,
// empty, field. InvalidInput ("field N: ...") for a quote that does not close or text after
// a closing quote.
Result<std::vector<std::string>> SplitQuotedFields(std::string_view line, const FieldRule& rule);

// The fields of `line` without quoting, as views into it, into *out (cleared): at most
// max_fields + 1 (one more than allowed tells the caller the line is too wide).
void SplitPlainFields(std::string_view line, char delimiter, std::vector<std::string_view>* out,
                      std::size_t max_fields = std::numeric_limits<std::size_t>::max() - 1);

// The lines of a text one at a time, without their "\n" or "\r\n", numbered from 1.
class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(text) {}
  // The next line into *line; false at the end.
  bool Next(std::string_view* line);
  // The number of the line Next gave last (0 before the first).
  [[nodiscard]] int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

// `s` without leading and trailing spaces, tabs and carriage returns.
std::string_view TrimBlanks(std::string_view s);

}  // namespace noisevsl
