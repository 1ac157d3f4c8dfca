#include "noisevsl/demand/bast.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <span>
#include <tuple>

#include "noisevsl/common/embedded.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/fields.h"
#include "noisevsl/common/text.h"
#include "noisevsl/demand/bast_header.h"

namespace noisevsl::demand {
namespace {

constexpr std::array<std::string_view, kBastColumns> kColumnNames = {
    "Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son", "Sat", "PLZ", "Lkw", "KFZ"};
constexpr std::array<std::string_view, 2> kDirections = {"R1", "R2"};

constexpr int Col(BastColumn c) { return static_cast<int>(c); }

std::string_view Strip(std::string_view s) { return StripBastField(s); }

}  // namespace

std::string Latin1ToUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto b = static_cast<unsigned char>(ch);
    if (b < 0x80) {
      out.push_back(ch);
    } else {
      out.push_back(static_cast<char>(0xC0 | (b >> 6)));
      out.push_back(static_cast<char>(0x80 | (b & 0x3F)));
    }
  }
  return out;
}

bool IsRealDataFlag(char flag) { return flag == '-' || flag == 's' || flag == 'u'; }

namespace {

std::string BaseName(const std::string& path) {
  const auto pos = path.find_last_of('/');
  return pos == std::string::npos ? path : path.substr(pos + 1);
}

void SplitFields(std::string_view line, std::vector<std::string_view>& out) {
  SplitPlainFields(line, ';', &out);
  for (std::string_view& f : out) f = Strip(f);
}

bool ParseInt(std::string_view s, int& value) {
  if (s.empty()) return false;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  return ec == std::errc() && ptr == end;
}

struct Layout {
  int datum = -1, wotag = -1, fahrtzw = -1, stunde = -1;
  std::array<std::array<int, kBastColumns>, 2> value{};  // -1 absent
  std::array<std::array<int, kBastColumns>, 2> flag{};
};

}  // namespace

std::string_view BastColumnName(BastColumn c) { return kColumnNames[static_cast<std::size_t>(c)]; }

std::optional<BastColumn> ParseBastClass(std::string_view name) {
  for (int i = 0; i < kBastClasses; ++i) {
    if (kColumnNames[static_cast<std::size_t>(i)] == name) return static_cast<BastColumn>(i);
  }
  return std::nullopt;
}

namespace {

// The columns of the header: date, weekday, day type, hour, and per direction each class's
// count and quality flag (the classes required, the aggregates optional: table->present).
Result<Layout> ReadLayout(const std::vector<std::string>& header, const std::string& src,
                          BastTable* table) {
  Layout layout;
  for (auto& d : layout.value) d.fill(-1);
  for (auto& d : layout.flag) d.fill(-1);
  auto find = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  std::vector<std::string> missing;
  auto require = [&](const std::string& name) {
    const int i = find(name);
    if (i < 0) missing.push_back(name);
    return i;
  };
  layout.datum = require("Datum");
  layout.wotag = require("Wotag");
  layout.fahrtzw = require("Fahrtzw");
  layout.stunde = require("Stunde");
  table->present.fill(true);
  for (int d = 0; d < 2; ++d) {
    for (int c = 0; c < kBastColumns; ++c) {
      const std::string name = fmt::format("{}_{}", kColumnNames[static_cast<std::size_t>(c)],
                                           kDirections[static_cast<std::size_t>(d)]);
      if (c < kBastClasses) {
        layout.value[d][c] = require(name);
        layout.flag[d][c] = require("K_" + name);
      } else {
        layout.value[d][c] = find(name);
        layout.flag[d][c] = find("K_" + name);
        if (layout.value[d][c] < 0) table->present[static_cast<std::size_t>(c)] = false;
      }
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    return Status::InvalidInput(fmt::format(
        "{}:1: missing column(s) {} (expected a BASt hourly file, see docs/demand.md)", src, list));
  }
  return layout;
}

// One data line's fields as a row; an error names the line and the column.
Result<BastRow> ParseRow(const std::vector<std::string_view>& fields,
                         const std::vector<std::string>& header, const Layout& layout,
                         const std::string& src, int line_no) {
  auto bad = [&](int column, std::string_view what) {
    return Status::InvalidInput(
        fmt::format("{}:{}: column {}: expected {}, got {}", src, line_no,
                    EscapeInput(Latin1ToUtf8(header[static_cast<std::size_t>(column)])), what,
                    QuoteInput(Latin1ToUtf8(fields[static_cast<std::size_t>(column)]))));
  };
  BastRow row;
  row.line = line_no;
  const std::string_view datum = fields[static_cast<std::size_t>(layout.datum)];
  int yymmdd = 0;
  if (datum.size() != 6 || !ParseInt(datum, yymmdd)) return bad(layout.datum, "a date YYMMDD");
  row.year = 2000 + yymmdd / 10000;
  row.month = yymmdd / 100 % 100;
  row.day = yymmdd % 100;
  if (row.month < 1 || row.month > 12 || row.day < 1 || row.day > 31) {
    return bad(layout.datum, "a date YYMMDD");
  }
  if (!ParseInt(fields[static_cast<std::size_t>(layout.wotag)], row.weekday) || row.weekday < 1 ||
      row.weekday > 7) {
    return bad(layout.wotag, "a weekday 1..7");
  }
  const std::string_view fz = fields[static_cast<std::size_t>(layout.fahrtzw)];
  if (fz.size() != 1 || (fz[0] != 'w' && fz[0] != 'u' && fz[0] != 's')) {
    return bad(layout.fahrtzw, "a day type w, u or s");
  }
  row.day_type = fz[0];
  if (!ParseInt(fields[static_cast<std::size_t>(layout.stunde)], row.hour) || row.hour < 1 ||
      row.hour > 24) {
    return bad(layout.stunde, "an hour 01..24");
  }
  for (int d = 0; d < 2; ++d) {
    for (int c = 0; c < kBastColumns; ++c) {
      const int vi = layout.value[d][c];
      if (vi < 0) continue;
      int count = 0;
      if (!ParseInt(fields[static_cast<std::size_t>(vi)], count) || count < 0) {
        return bad(vi, "an integer count");
      }
      row.dir[d][c].count = count;
      const int fi = layout.flag[d][c];
      if (fi >= 0) {
        const std::string_view f = fields[static_cast<std::size_t>(fi)];
        if (f.size() != 1) return bad(fi, "a one-character quality flag");
        row.dir[d][c].flag = f[0];
      }
    }
  }
  return row;
}

}  // namespace

bool BreaksBastSums(const std::array<BastValue, kBastColumns>& v) {
  auto n = [&](BastColumn c) { return std::int64_t{v[static_cast<std::size_t>(Col(c))].count}; };
  return n(BastColumn::kKfz) != n(BastColumn::kPlz) + n(BastColumn::kLkw) + n(BastColumn::kPmA) +
                                    n(BastColumn::kSon) ||
         n(BastColumn::kPlz) != n(BastColumn::kPkw) + n(BastColumn::kLfw) + n(BastColumn::kMot) ||
         n(BastColumn::kLkw) != n(BastColumn::kBus) + n(BastColumn::kLoA) + n(BastColumn::kLzg);
}

bool HasAggregates(const BastTable& table) {
  return table.present[Col(BastColumn::kPlz)] && table.present[Col(BastColumn::kLkw)] &&
         table.present[Col(BastColumn::kKfz)];
}

Result<BastTable> ParseBastCsv(std::string_view contents, const std::string& source_name) {
  const std::string src = EscapeInput(BaseName(source_name), 256);
  BastTable table;
  table.source_name = src;

  std::vector<std::string_view> fields;
  TextLines lines(contents);

  // The required columns are defined once (bast_header.h), also for `config check`.
  if (std::string problem = BastHeaderProblem(contents, BaseName(source_name)); !problem.empty()) {
    return Status::InvalidInput(std::move(problem));
  }
  std::string_view header_line;
  lines.Next(&header_line);
  std::vector<std::string> header;
  SplitFields(header_line, fields);
  header.reserve(fields.size());
  for (auto f : fields) header.emplace_back(f);
  Result<Layout> layout = ReadLayout(header, src, &table);
  if (!layout.ok()) return layout.status();
  const bool aggregates = HasAggregates(table);

  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.number();
    if (Strip(line).empty()) continue;
    SplitFields(line, fields);
    bool width_ok = fields.size() >= header.size();
    for (std::size_t i = header.size(); width_ok && i < fields.size(); ++i)
      width_ok = fields[i].empty();
    if (!width_ok) {
      return Status::InvalidInput(fmt::format("{}:{}: expected {} ';'-separated fields, got {}",
                                              src, line_no, header.size(), fields.size()));
    }
    Result<BastRow> row = ParseRow(fields, header, *layout, src, line_no);
    if (!row.ok()) return row.status();
    if (aggregates && (BreaksBastSums(row->dir[0]) || BreaksBastSums(row->dir[1])))
      ++table.identity_failures;
    table.rows.push_back(*row);
  }
  if (table.rows.empty()) {
    return Status::InvalidInput(fmt::format("{}: no data lines after the header", src));
  }
  return table;
}

Result<BastTable> LoadBast(const std::string& path_or_builtin, Env* env) {
  if (path_or_builtin == embedded::kBastDefaultName) {
    return ParseBastCsv(embedded::BastDefaultCsv(),
                        std::string(embedded::kBastDefaultName.substr(8)));
  }
  auto contents = env->ReadFile(path_or_builtin);
  if (!contents.ok()) return contents.status();
  return ParseBastCsv(*contents, path_or_builtin);
}

}  // namespace noisevsl::demand
