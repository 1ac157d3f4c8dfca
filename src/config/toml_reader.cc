#include "config/toml_reader.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "noisevsl/common/text.h"

namespace noisevsl::config::internal {
namespace {

std::string FormatNumber(double v) { return fmt::format("{}", v); }

}  // namespace

bool Range::Contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_closed ? v < lo : v <= lo) return false;
  if (hi_closed ? v > hi : v >= hi) return false;
  return true;
}

std::string Range::Describe(std::string_view noun) const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return fmt::format("{} in {}{}, {}{}", noun, lo_closed ? "[" : "(", FormatNumber(lo),
                       FormatNumber(hi), hi_closed ? "]" : ")");
  }
  if (has_lo) return fmt::format("{} {} {}", noun, lo_closed ? ">=" : ">", FormatNumber(lo));
  if (has_hi) return fmt::format("{} {} {}", noun, hi_closed ? "<=" : "<", FormatNumber(hi));
  return std::string(noun);
}

std::string DescribeNode(const toml::node& node) {
  if (auto s = node.as_string()) return QuoteInput(s->get());
  if (auto i = node.as_integer()) return fmt::format("{}", i->get());
  if (auto f = node.as_floating_point()) return FormatNumber(f->get());
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  if (node.is_date()) return "a date";
  if (node.is_time()) return "a time";
  if (node.is_date_time()) return "a date-time";
  return "an unsupported value";
}

std::string KeyText(std::string_view key) { return KeyInPath(key); }

ErrorList::ErrorList(std::string_view source_name)
    : source_name_(EscapeInput(source_name, kMaxPathChars)) {}

int LineOf(const toml::node* node) {
  if (node == nullptr) return 0;
  return static_cast<int>(node->source().begin.line);
}

void ErrorList::Add(int line, std::string_view path, std::string_view message) {
  std::string text = source_name_;
  if (line > 0) text += fmt::format(":{}", line);
  text += ": ";
  if (!path.empty()) text += fmt::format("{}: ", path);
  text += message;
  entries_.push_back({line, std::move(text)});
}

void ErrorList::Add(const toml::node* where, std::string_view path, std::string_view message) {
  Add(LineOf(where), path, message);
}

std::string ErrorList::Join() const {
  std::vector<Entry> sorted = entries_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Entry& a, const Entry& b) { return a.line < b.line; });
  std::string out;
  std::size_t shown = 0;
  for (const auto& e : sorted) {
    if (shown == kMaxErrors) {
      out += fmt::format("\n{}: {} more errors not shown", source_name_, sorted.size() - shown);
      break;
    }
    if (!out.empty()) out += '\n';
    out += e.text;
    ++shown;
  }
  return out;
}

TableReader::TableReader(const toml::table* table, std::string path, ErrorList* errors)
    : table_(table), path_(std::move(path)), errors_(errors) {}

std::string TableReader::KeyPath(std::string_view key) const {
  if (path_.empty()) return KeyText(key);
  return fmt::format("{}.{}", path_, KeyText(key));
}

bool TableReader::Has(std::string_view key) const {
  return table_ != nullptr && table_->get(key) != nullptr;
}

const toml::node* TableReader::Get(std::string_view key) {
  if (table_ == nullptr) return nullptr;
  const toml::node* n = table_->get(key);
  if (n != nullptr) read_.emplace(key);
  return n;
}

int TableReader::LineOfKey(std::string_view key) const {
  if (table_ == nullptr) return 0;
  const toml::node* n = table_->get(key);
  return n != nullptr ? LineOf(n) : LineOf(table_);
}

void TableReader::Error(std::string_view key, std::string_view message) const {
  errors_->Add(LineOfKey(key), key.empty() ? path_ : KeyPath(key), message);
}

void TableReader::ErrorAt(const toml::node* where, std::string_view key,
                          std::string_view message) const {
  errors_->Add(where != nullptr ? LineOf(where) : LineOfKey(key),
               key.empty() ? path_ : KeyPath(key), message);
}

bool TableReader::Number(std::string_view key, double* out, const Range& range) {
  const toml::node* n = Get(key);
  if (n == nullptr) return false;
  std::optional<double> v;
  if (auto i = n->as_integer()) v = static_cast<double>(i->get());
  if (auto f = n->as_floating_point()) v = f->get();
  if (!v || !std::isfinite(*v) || !range.Contains(*v)) {
    ErrorAt(n, key, fmt::format("expected {}, got {}", range.Describe(), DescribeNode(*n)));
    return false;
  }
  *out = *v;
  return true;
}

bool TableReader::RequiredNumber(std::string_view key, double* out, const Range& range) {
  if (!Has(key)) {
    Error(key, fmt::format("required key missing: expected {}", range.Describe()));
    return false;
  }
  return Number(key, out, range);
}

bool TableReader::Integer(std::string_view key, std::int64_t* out, std::int64_t lo,
                          std::int64_t hi) {
  const toml::node* n = Get(key);
  if (n == nullptr) return false;
  auto i = n->as_integer();
  if (i == nullptr || i->get() < lo || i->get() > hi) {
    ErrorAt(n, key,
            fmt::format("expected an integer in [{}, {}], got {}", lo, hi, DescribeNode(*n)));
    return false;
  }
  *out = i->get();
  return true;
}

bool TableReader::Int(std::string_view key, int* out, int lo, int hi) {
  std::int64_t v = 0;
  if (!Integer(key, &v, lo, hi)) return false;
  *out = static_cast<int>(v);
  return true;
}

bool TableReader::Bool(std::string_view key, bool* out) {
  const toml::node* n = Get(key);
  if (n == nullptr) return false;
  auto b = n->as_boolean();
  if (b == nullptr) {
    ErrorAt(n, key, fmt::format("expected true or false, got {}", DescribeNode(*n)));
    return false;
  }
  *out = b->get();
  return true;
}

bool TableReader::String(std::string_view key, std::string* out, bool non_empty) {
  const toml::node* n = Get(key);
  if (n == nullptr) return false;
  auto s = n->as_string();
  if (s == nullptr || (non_empty && s->get().empty())) {
    ErrorAt(n, key,
            fmt::format("expected a {}string, got {}", non_empty ? "non-empty " : "",
                        DescribeNode(*n)));
    return false;
  }
  *out = s->get();
  return true;
}

bool TableReader::RequiredString(std::string_view key, std::string* out) {
  if (!Has(key)) {
    Error(key, "required key missing: expected a non-empty string");
    return false;
  }
  return String(key, out, true);
}

bool TableReader::Choice(std::string_view key, std::string* out,
                         std::span<const std::string_view> choices) {
  const toml::node* n = Get(key);
  if (n == nullptr) return false;
  auto s = n->as_string();
  if (s != nullptr && std::find(choices.begin(), choices.end(), s->get()) != choices.end()) {
    *out = s->get();
    return true;
  }
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) list += i + 1 == choices.size() ? " or " : ", ";
    list += fmt::format("\"{}\"", choices[i]);
  }
  ErrorAt(n, key, fmt::format("expected {}, got {}", list, DescribeNode(*n)));
  return false;
}

TableReader TableReader::Sub(std::string_view key) {
  const toml::node* n = Get(key);
  if (n == nullptr) return TableReader(nullptr, KeyPath(key), errors_);
  if (!n->is_table()) {
    ErrorAt(n, key, fmt::format("expected a table, got {}", DescribeNode(*n)));
    return TableReader(nullptr, KeyPath(key), errors_);
  }
  return TableReader(n->as_table(), KeyPath(key), errors_);
}

bool TableReader::Tables(std::string_view key, const std::function<void(TableReader&, int)>& fn,
                         std::size_t* count) {
  const toml::node* n = Get(key);
  if (n == nullptr) return false;
  const toml::array* arr = n->as_array();
  if (arr == nullptr) {
    ErrorAt(n, key,
            fmt::format("expected an array of tables ([[{}]]), got {}", KeyPath(key),
                        DescribeNode(*n)));
    return false;
  }
  if (count != nullptr) *count = arr->size();
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& el = (*arr)[i];
    const std::string el_path = fmt::format("{}[{}]", KeyPath(key), i);
    if (!el.is_table()) {
      errors_->Add(&el, el_path, fmt::format("expected a table, got {}", DescribeNode(el)));
      continue;
    }
    TableReader r(el.as_table(), el_path, errors_);
    fn(r, static_cast<int>(i));
    r.Finish();
  }
  return true;
}

const toml::array* TableReader::Array(std::string_view key) {
  const toml::node* n = Get(key);
  if (n == nullptr) return nullptr;
  if (!n->is_array()) {
    ErrorAt(n, key, fmt::format("expected an array, got {}", DescribeNode(*n)));
    return nullptr;
  }
  return n->as_array();
}

void TableReader::Finish() {
  if (table_ == nullptr) return;
  for (const auto& [k, v] : *table_) {
    if (read_.find(k.str()) == read_.end()) {
      errors_->Add(&v, KeyPath(k.str()), "unknown key");
    }
  }
}

}  // namespace noisevsl::config::internal
