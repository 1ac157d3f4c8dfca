#include "report/csv.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/core.h>

namespace noisevsl::report {
namespace {

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

}  // namespace

Result<CsvTable> CsvTable::Parse(std::string_view text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  t.text_ = std::make_shared<const std::string>(text);
  std::string_view all(*t.text_);
  std::size_t pos = 0;
  int line_no = 0;
  bool header_done = false;
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    auto fields = Split(line);
    if (!header_done) {
      for (auto f : fields) t.header_.emplace_back(f);
      header_done = true;
      continue;
    }
    if (fields.size() != t.header_.size()) {
      return Status::InvalidInput(
          fmt::format("{}:{}: expected {} fields (as the header), got {}", name, line_no, t.header_.size(), fields.size()));
    }
    t.rows_.push_back(std::move(fields));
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

Status CsvTable::NumberColumn(std::string_view column, std::vector<double>* out, bool allow_empty) const {
  const int idx = Index(column);
  if (idx < 0) return Status::InvalidInput(fmt::format("{}:1: missing column \"{}\"", name_, column));
  out->clear();
  out->reserve(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    std::string_view f = rows_[r][static_cast<std::size_t>(idx)];
    if (f.empty()) {
      if (!allow_empty) {
        return Status::InvalidInput(fmt::format("{}:{}: {}: expected a number, got an empty field", name_, line_[r], column));
      }
      out->push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    double v = 0;
    const char* first = f.data();
    if (*first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
    if (ec != std::errc() || ptr != f.data() + f.size()) {
      return Status::InvalidInput(fmt::format("{}:{}: {}: expected a number, got \"{}\"", name_, line_[r], column, f));
    }
    if (std::isinf(v) && v < 0 && allow_empty) v = std::numeric_limits<double>::quiet_NaN();  // "-inf" = silence
    out->push_back(v);
  }
  return Status::Ok();
}

Status CsvTable::StringColumn(std::string_view column, std::vector<std::string>* out) const {
  const int idx = Index(column);
  if (idx < 0) return Status::InvalidInput(fmt::format("{}:1: missing column \"{}\"", name_, column));
  out->clear();
  out->reserve(rows_.size());
  for (const auto& row : rows_) out->emplace_back(row[static_cast<std::size_t>(idx)]);
  return Status::Ok();
}

}  // namespace noisevsl::report
