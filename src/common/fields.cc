// How one line of delimited text splits into fields (common/fields.h).
#include "noisevsl/common/fields.h"

#include <fmt/core.h>

#include <algorithm>

namespace noisevsl {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// A quoted field from line[*j] (a '"'), *j moved past its closing quote.
Status ReadQuoted(std::string_view line, std::size_t* j, std::size_t field_no, std::string* field) {
  const std::size_t open = (*j)++;
  while (*j < line.size()) {
    if (line[*j] == '"') {
      if (*j + 1 < line.size() && line[*j + 1] == '"') {
        *field += '"';
        *j += 2;
        continue;
      }
      ++*j;
      return Status::Ok();
    }
    *field += line[(*j)++];
  }
  return Status::InvalidInput(
      fmt::format("field {}: the quote at column {} does not close", field_no, open + 1));
}

}  // namespace

bool TextLines::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  std::size_t nl = text_.find('\n', pos_);
  if (nl == std::string_view::npos) nl = text_.size();
  *line = text_.substr(pos_, nl - pos_);
  if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
  pos_ = nl + 1;
  ++number_;
  return true;
}

std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && (IsBlank(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (IsBlank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

Result<std::vector<std::string>> SplitQuotedFields(std::string_view line, const FieldRule& rule) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (true) {
    if (out.size() >= rule.max_fields)
      return Status::InvalidInput(fmt::format("more than {} fields", rule.max_fields));
    std::string field;
    std::size_t j = i;
    if (rule.trim) {
      while (j < line.size() && IsBlank(line[j])) ++j;
    }
    if (j < line.size() && line[j] == '"') {
      NOISEVSL_RETURN_IF_ERROR(ReadQuoted(line, &j, out.size() + 1, &field));
      if (rule.trim) {
        while (j < line.size() && IsBlank(line[j])) ++j;
      }
      if (j < line.size() && line[j] != rule.delimiter) {
        return Status::InvalidInput(fmt::format(
            "field {}: text after the closing quote at column {}", out.size() + 1, j + 1));
      }
      i = j;
    } else {
      const std::size_t end = std::min(line.find(rule.delimiter, i), line.size());
      std::string_view text = line.substr(i, end - i);
      if (rule.trim) {
        while (!text.empty() && IsBlank(text.front())) text.remove_prefix(1);
        while (!text.empty() && IsBlank(text.back())) text.remove_suffix(1);
      }
      field.assign(text);
      i = end;
    }
    out.push_back(std::move(field));
    if (i >= line.size()) return out;
    ++i;                     // the delimiter
    if (i == line.size()) {  // a trailing delimiter: one more, empty field
      out.emplace_back();
      return out;
    }
  }
}

void SplitPlainFields(std::string_view line, char delimiter, std::vector<std::string_view>* out,
                      std::size_t max_fields) {
  out->clear();
  std::size_t start = 0;
  while (out->size() <= max_fields) {
    const std::size_t pos = line.find(delimiter, start);
    if (pos == std::string_view::npos) {
      out->push_back(line.substr(start));
      return;
    }
    out->push_back(line.substr(start, pos - start));
    start = pos + 1;
  }
}

}  // namespace noisevsl
