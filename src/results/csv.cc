#include "noisevsl/results/csv.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "noisevsl/common/fields.h"
#include "noisevsl/common/text.h"

namespace noisevsl::results {
namespace {

// Splits one line (no line break) into fields; a field that starts with '"' is quoted.
Result<std::vector<std::string>> SplitLine(std::string_view line) {
  FieldRule rule;
  rule.max_fields = kMaxCsvColumns;
  return SplitQuotedFields(line, rule);
}

}  // namespace

Result<CsvTable> CsvTable::Parse(std::string_view text, const std::string& name) {
  if (text.size() > kMaxCsvBytes) {
    return Status::InvalidInput(fmt::format(
        "{}: {} bytes, more than the {} a result table may have", name, text.size(), kMaxCsvBytes));
  }
  CsvTable t;
  t.name_ = name;
  std::size_t pos = 0;
  int line_no = 0;
  bool header_done = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    auto fields = SplitLine(line);
    if (!fields.ok()) return fields.status().WithContext(fmt::format("{}:{}", name, line_no));
    if (!header_done) {
      for (const std::string& f : *fields) {
        if (t.HasColumn(f)) {
          return Status::InvalidInput(
              fmt::format("{}:{}: column {} appears twice", name, line_no, QuoteInput(f)));
        }
        t.header_.push_back(f);
      }
      header_done = true;
      continue;
    }
    if (fields->size() != t.header_.size()) {
      return Status::InvalidInput(fmt::format("{}:{}: expected {} fields (as the header), got {}",
                                              name, line_no, t.header_.size(), fields->size()));
    }
    t.rows_.push_back(std::move(*fields));
    t.line_.push_back(line_no);
  }
  if (!header_done) return Status::InvalidInput(name + ": empty file (expected a header line)");
  return t;
}

int CsvTable::Index(std::string_view column) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == column) return static_cast<int>(i);
  }
  return -1;
}

Status CsvTable::MissingColumn(std::string_view column) const {
  return Status::InvalidInput(fmt::format("{}:1: missing column \"{}\"", name_, column));
}

Status CsvTable::NumberColumn(std::string_view column, std::vector<double>* out,
                              bool allow_empty) const {
  const int idx = Index(column);
  if (idx < 0) return MissingColumn(column);
  out->clear();
  out->reserve(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const std::string& f = rows_[r][static_cast<std::size_t>(idx)];
    if (f.empty()) {
      if (!allow_empty) {
        return Status::InvalidInput(fmt::format("{}:{}: {}: expected a number, got an empty field",
                                                name_, line_[r], column));
      }
      out->push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    double v = 0;
    const char* first = f.data();
    const char* last = f.data() + f.size();
    if (*first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last) {
      return Status::InvalidInput(fmt::format("{}:{}: {}: expected a number, got {}", name_,
                                              line_[r], column, QuoteInput(f)));
    }
    if (std::isinf(v) && v < 0 && allow_empty) v = std::numeric_limits<double>::quiet_NaN();
    out->push_back(v);
  }
  return Status::Ok();
}

Status CsvTable::StringColumn(std::string_view column, std::vector<std::string>* out) const {
  const int idx = Index(column);
  if (idx < 0) return MissingColumn(column);
  out->clear();
  out->reserve(rows_.size());
  for (const auto& row : rows_) out->push_back(row[static_cast<std::size_t>(idx)]);
  return Status::Ok();
}

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

}  // namespace noisevsl::results
