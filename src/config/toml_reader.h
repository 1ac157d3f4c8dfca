// TableReader: a key-path-aware reader over one toml++ table. It remembers which keys
// were read so that Finish() can report every unknown key, checks types and ranges,
// and collects ALL errors in an ErrorList (one line each, "file:line: key.path: what")
// instead of stopping at the first. Internal to src/config (toml++ stays out of the
// public headers).
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace noisevsl::config::internal {

// A numeric interval; infinite ends are unbounded.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true;
  bool hi_closed = true;

  static Range Any() { return {}; }
  static Range Positive() { return {0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range NonNegative() { return {0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range Closed(double a, double b) { return {a, b, true, true}; }
  static Range OpenClosed(double a, double b) { return {a, b, false, true}; }
  static Range ClosedOpen(double a, double b) { return {a, b, true, false}; }
  [[nodiscard]] bool Contains(double v) const;
  // "a number in (0, 200]", "a number > 0", "a number".
  [[nodiscard]] std::string Describe(std::string_view noun = "a number") const;
};

// How a TOML value reads in a message: "fast" (quoted and escaped, common/text.h), 42,
// 1.5, true, a table, an array.
std::string DescribeNode(const toml::node& node);
// A key of the input as it reads in a key path: a TOML bare key (letters, digits, '_',
// '-'; at most kMaxQuotedChars) as is, anything else quoted and escaped like a TOML quoted
// key: control.windo_s, demand.calibrate_to_dba."a\nb". A key path never holds a raw
// input byte, so a key cannot forge a line or reach the terminal.
std::string KeyText(std::string_view key);
// Most characters of a file name or path shown in a message.
inline constexpr std::size_t kMaxPathChars = 256;

class ErrorList {
 public:
  // `source_name` (a file name given by the user) is escaped once here.
  explicit ErrorList(std::string_view source_name);
  // `line` 0 = unknown. `path` may be empty (file-level error); it is built from KeyText
  // pieces. `message` must already quote every input fragment it holds (DescribeNode).
  void Add(int line, std::string_view path, std::string_view message);
  void Add(const toml::node* where, std::string_view path, std::string_view message);
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  // Most errors listed by Join (a file of a million unknown keys gives one screen).
  static constexpr std::size_t kMaxErrors = 100;
  // All errors, sorted by line (stable), one per line, no trailing newline; after
  // kMaxErrors of them one line "<file>: N more errors not shown".
  [[nodiscard]] std::string Join() const;
  [[nodiscard]] const std::string& source_name() const { return source_name_; }

 private:
  struct Entry {
    int line;
    std::string text;
  };
  std::string source_name_;
  std::vector<Entry> entries_;
};

int LineOf(const toml::node* node);

class TableReader {
 public:
  // `table` may be null (an absent section): every read then leaves the default.
  TableReader(const toml::table* table, std::string path, ErrorList* errors);

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string KeyPath(std::string_view key) const;
  [[nodiscard]] const toml::table* table() const { return table_; }
  [[nodiscard]] bool Has(std::string_view key) const;
  // The node of `key` (marks it as read), or null.
  const toml::node* Get(std::string_view key);
  [[nodiscard]] int Line() const { return LineOf(table_); }
  [[nodiscard]] int LineOfKey(std::string_view key) const;

  // Optional values: an absent key leaves *out unchanged and returns false; a present
  // key with a wrong type or range adds an error and returns false; true = *out set.
  bool Number(std::string_view key, double* out, const Range& range);
  bool Integer(std::string_view key, std::int64_t* out, std::int64_t lo, std::int64_t hi);
  bool Int(std::string_view key, int* out, int lo, int hi);
  bool Bool(std::string_view key, bool* out);
  bool String(std::string_view key, std::string* out, bool non_empty = false);
  bool Choice(std::string_view key, std::string* out, std::span<const std::string_view> choices);
  // Like the above but the key is required: a missing key is an error.
  bool RequiredNumber(std::string_view key, double* out, const Range& range);
  bool RequiredString(std::string_view key, std::string* out);

  // A sub-table (absent: a reader over null). Wrong type: error, reader over null.
  TableReader Sub(std::string_view key);
  // An array of tables; calls fn(reader of element i, i). Returns false if absent or
  // not an array (error added). Elements that are not tables are errors.
  bool Tables(std::string_view key, const std::function<void(TableReader&, int)>& fn,
              std::size_t* count = nullptr);
  // Plain array (absent: null; wrong type: error + null).
  const toml::array* Array(std::string_view key);

  // Reports every key of the table that was never read.
  void Finish();

  void Error(std::string_view key, std::string_view message) const;
  void ErrorAt(const toml::node* where, std::string_view key, std::string_view message) const;
  [[nodiscard]] ErrorList* errors() const { return errors_; }

 private:
  const toml::table* table_;
  std::string path_;
  ErrorList* errors_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace noisevsl::config::internal
