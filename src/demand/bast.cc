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
#include "noisevsl/common/text.h"
#include "noisevsl/demand/bast_header.h"

namespace noisevsl::demand {
namespace {

constexpr std::array<std::string_view, kBastColumns> kColumnNames = {
    "Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son", "Sat", "PLZ", "Lkw", "KFZ"};
constexpr std::array<std::string_view, 2> kDirections = {"R1", "R2"};

constexpr int Col(BastColumn c) { return static_cast<int>(c); }

std::string_view Strip(std::string_view s) { return StripBastField(s); }

// Latin-1 bytes → UTF-8, for quoting file contents in messages.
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

std::string BaseName(const std::string& path) {
  const auto pos = path.find_last_of('/');
  return pos == std::string::npos ? path : path.substr(pos + 1);
}

void SplitFields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(';', start);
    if (pos == std::string_view::npos) {
      out.push_back(Strip(line.substr(start)));
      return;
    }
    out.push_back(Strip(line.substr(start, pos - start)));
    start = pos + 1;
  }
}

bool ParseInt(std::string_view s, int& value) {
  if (s.empty()) return false;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  return ec == std::errc() && ptr == end;
}

bool IsRealDataFlag(char flag) { return flag == '-' || flag == 's' || flag == 'u'; }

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

std::map<std::string, std::string> DefaultClassMap() {
  return {{"Pkw", "1"}, {"Lfw", "1"}, {"PmA", "1"},  {"LoA", "2"},
          {"Bus", "2"}, {"Lzg", "3"}, {"Mot", "4b"}, {"Son", "share"}};
}

Result<BastTable> ParseBastCsv(std::string_view contents, const std::string& source_name) {
  const std::string src = EscapeInput(BaseName(source_name), 256);
  BastTable table;
  table.source_name = src;

  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= contents.size()) return false;
    std::size_t nl = contents.find('\n', pos);
    if (nl == std::string_view::npos) nl = contents.size();
    line = contents.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = nl + 1;
    ++line_no;
    return true;
  };

  // The required columns are defined once (bast_header.h), also for `config check`.
  if (std::string problem = BastHeaderProblem(contents, BaseName(source_name)); !problem.empty()) {
    return Status::InvalidInput(std::move(problem));
  }
  std::string_view header_line;
  next_line(header_line);
  std::vector<std::string> header;
  SplitFields(header_line, fields);
  for (auto f : fields) header.emplace_back(f);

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
  table.present.fill(true);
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
        if (layout.value[d][c] < 0) table.present[static_cast<std::size_t>(c)] = false;
      }
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    return Status::InvalidInput(fmt::format(
        "{}:1: missing column(s) {} (expected a BASt hourly file, see docs/demand.md)", src, list));
  }
  const bool aggregates = table.present[Col(BastColumn::kPlz)] &&
                          table.present[Col(BastColumn::kLkw)] &&
                          table.present[Col(BastColumn::kKfz)];

  std::string_view line;
  while (next_line(line)) {
    if (Strip(line).empty()) continue;
    SplitFields(line, fields);
    if (fields.size() < header.size()) {
      return Status::InvalidInput(fmt::format("{}:{}: expected {} ';'-separated fields, got {}",
                                              src, line_no, header.size(), fields.size()));
    }
    for (std::size_t i = header.size(); i < fields.size(); ++i) {
      if (!fields[i].empty()) {
        return Status::InvalidInput(fmt::format("{}:{}: expected {} ';'-separated fields, got {}",
                                                src, line_no, header.size(), fields.size()));
      }
    }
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
    if (aggregates) {
      bool fails = false;
      for (int d = 0; d < 2; ++d) {
        const auto& v = row.dir[d];
        auto n = [&](BastColumn c) {
          return std::int64_t{v[Col(c)].count};
        };  // sums of counts near INT_MAX
        fails |= n(BastColumn::kKfz) != n(BastColumn::kPlz) + n(BastColumn::kLkw) +
                                            n(BastColumn::kPmA) + n(BastColumn::kSon);
        fails |=
            n(BastColumn::kPlz) != n(BastColumn::kPkw) + n(BastColumn::kLfw) + n(BastColumn::kMot);
        fails |=
            n(BastColumn::kLkw) != n(BastColumn::kBus) + n(BastColumn::kLoA) + n(BastColumn::kLzg);
      }
      if (fails) ++table.identity_failures;
    }
    table.rows.push_back(row);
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

namespace {

constexpr int kShare = -1, kNone = -2, kUnmapped = -3;

std::string_view DayGroupText(config::DayGroup g) {
  switch (g) {
    case config::DayGroup::kDate:
      return "date";
    case config::DayGroup::kAllDays:
      return "all days";
    case config::DayGroup::kTueThu:
      return "Tue-Thu working days";
    case config::DayGroup::kSaturday:
      return "Saturdays (not holidays)";
    case config::DayGroup::kSundayHoliday:
      return "Sundays and public holidays";
  }
  return "?";
}

bool Selected(const BastRow& r, const config::DemandSpec& spec, int y, int m, int d) {
  switch (spec.day_group) {
    case config::DayGroup::kDate:
      return r.year == y && r.month == m && r.day == d;
    case config::DayGroup::kAllDays:
      return true;
    case config::DayGroup::kTueThu:
      return r.weekday >= 2 && r.weekday <= 4 && (r.day_type == 'w' || r.day_type == 'u');
    case config::DayGroup::kSaturday:
      return r.weekday == 6 && r.day_type != 's';
    case config::DayGroup::kSundayHoliday:
      return r.day_type == 's';
  }
  return false;
}

}  // namespace

Result<DailyProfile> SelectProfile(const BastTable& table, const config::DemandSpec& spec,
                                   DemandAnomalies* anomalies) {
  DemandAnomalies local;
  DemandAnomalies& an = anomalies ? *anomalies : local;
  an = DemandAnomalies{};
  const std::string& src = table.source_name;

  int dir = -1;
  if (spec.direction == "R1") dir = 0;
  if (spec.direction == "R2") dir = 1;
  if (dir < 0) {
    return Status::InvalidInput(
        fmt::format("demand.direction: expected \"R1\" or \"R2\", got \"{}\"", spec.direction));
  }
  const auto class_map = spec.class_map.empty() ? DefaultClassMap() : spec.class_map;
  std::array<int, kBastClasses> target{};
  target.fill(kUnmapped);
  for (const auto& [name, value] : class_map) {
    const auto cls = ParseBastClass(name);
    if (!cls) {
      return Status::InvalidInput(
          fmt::format("demand.class_map.{}: unknown BASt class (expected Pkw, Lfw, PmA, Mot, Bus, "
                      "LoA, Lzg or Son)",
                      name));
    }
    int t = 0;
    if (value == "share") {
      t = kShare;
    } else if (value == "none") {
      t = kNone;
    } else if (const auto cat = acoustics::ParseCategory(value)) {
      t = acoustics::Index(*cat);
    } else {
      return Status::InvalidInput(
          fmt::format("demand.class_map.{}: expected a CNOSSOS category (1, 2, 3, 4a, 4b), "
                      "\"share\" or \"none\", got \"{}\"",
                      name, value));
    }
    target[Col(*cls)] = t;
  }

  int y = 0, m = 0, d = 0;
  if (spec.day_group == config::DayGroup::kDate) {
    const std::string& s = spec.date;
    if (s.size() != 10 || s[4] != '-' || s[7] != '-' ||
        !ParseInt(std::string_view(s).substr(0, 4), y) ||
        !ParseInt(std::string_view(s).substr(5, 2), m) ||
        !ParseInt(std::string_view(s).substr(8, 2), d)) {
      return Status::InvalidInput(
          fmt::format("demand.day: expected a date YYYY-MM-DD, got \"{}\"", s));
    }
  }

  std::array<std::array<double, acoustics::kCategories>, 24> sum{};
  std::array<int, 24> n{};
  std::set<std::tuple<int, int, int>> days;
  std::array<bool, kBastClasses> unmapped_seen{};
  for (const BastRow& r : table.rows) {
    if (!Selected(r, spec, y, m, d)) continue;
    days.emplace(r.year, r.month, r.day);
    const auto& v = r.dir[static_cast<std::size_t>(dir)];
    int flagged = 0;
    bool clock = false;
    int first_flagged = -1;
    for (int c = 0; c < kBastClasses; ++c) {
      const char f = v[static_cast<std::size_t>(c)].flag;
      if (f == 'z') clock = true;
      if (!IsRealDataFlag(f)) {
        ++flagged;
        if (first_flagged < 0) first_flagged = c;
      }
    }
    an.flagged_values += flagged;
    if (clock) ++an.clock_change_hours;
    if (flagged > 0) {
      if (spec.flagged == config::FlaggedPolicy::kFail) {
        return Status::InvalidInput(fmt::format(
            "{}:{}: column K_{}_{}: flagged value '{}' (demand.flagged = \"fail\"; use \"use\" or "
            "\"skip\")",
            src, r.line, kColumnNames[static_cast<std::size_t>(first_flagged)], spec.direction,
            EscapeInput(
                Latin1ToUtf8(std::string(1, v[static_cast<std::size_t>(first_flagged)].flag)))));
      }
      if (spec.flagged == config::FlaggedPolicy::kSkip) {
        ++an.skipped_hours;
        continue;
      }
    }
    if (table.present[Col(BastColumn::kKfz)] && table.present[Col(BastColumn::kPlz)] &&
        table.present[Col(BastColumn::kLkw)]) {
      auto c = [&](BastColumn col) { return std::int64_t{v[Col(col)].count}; };  // no int overflow
      if (c(BastColumn::kKfz) != c(BastColumn::kPlz) + c(BastColumn::kLkw) + c(BastColumn::kPmA) +
                                     c(BastColumn::kSon) ||
          c(BastColumn::kPlz) != c(BastColumn::kPkw) + c(BastColumn::kLfw) + c(BastColumn::kMot) ||
          c(BastColumn::kLkw) != c(BastColumn::kBus) + c(BastColumn::kLoA) + c(BastColumn::kLzg)) {
        ++an.identity_failures;
      }
    }
    std::array<double, acoustics::kCategories> q{};
    double share = 0;
    for (int c = 0; c < kBastClasses; ++c) {
      const double count = v[static_cast<std::size_t>(c)].count;
      const int t = target[static_cast<std::size_t>(c)];
      if (t >= 0) {
        q[static_cast<std::size_t>(t)] += count;
      } else if (t == kShare) {
        share += count;
      } else {
        an.dropped_vehicles += count;
        if (t == kUnmapped && count > 0) unmapped_seen[static_cast<std::size_t>(c)] = true;
      }
    }
    if (share > 0) {
      const double base = q[0] + q[1] + q[2];
      if (base > 0) {
        const double f = share / base;
        for (int k = 0; k < 3; ++k) q[static_cast<std::size_t>(k)] *= 1.0 + f;
      } else {
        q[0] += share;  // no light/heavy vehicles that hour: count them as light
      }
    }
    const auto h = static_cast<std::size_t>(r.hour - 1);
    for (int k = 0; k < acoustics::kCategories; ++k)
      sum[h][static_cast<std::size_t>(k)] += q[static_cast<std::size_t>(k)];
    ++n[h];
  }
  an.unmapped_classes =
      static_cast<int>(std::count(unmapped_seen.begin(), unmapped_seen.end(), true));

  const std::string what = spec.day_group == config::DayGroup::kDate
                               ? fmt::format("date {}", spec.date)
                               : std::string(DayGroupText(spec.day_group));
  if (days.empty()) {
    return Status::InvalidInput(fmt::format("demand.day: no day in {} matches {}", src, what));
  }
  DailyProfile profile;
  profile.days_used = static_cast<int>(days.size());
  for (std::size_t h = 0; h < 24; ++h) {
    if (n[h] == 0) {
      return Status::InvalidInput(fmt::format(
          "demand.flagged: {}: hour {:02d} (Stunde) has no usable value on the selected days ({})",
          src, h + 1, what));
    }
    for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
      profile.flow_vph[h][k] = sum[h][k] / n[h] * spec.scale;
    }
  }
  profile.description = fmt::format("BASt {} {}, {} ({} day{})", src, spec.direction, what,
                                    profile.days_used, profile.days_used == 1 ? "" : "s");
  if (spec.scale != 1.0) profile.description += fmt::format(", scaled x{}", spec.scale);
  return profile;
}

std::vector<std::array<double, acoustics::kCategories>> HourlyFlows(const DailyProfile& profile,
                                                                    double start_h,
                                                                    double duration_h) {
  std::vector<std::array<double, acoustics::kCategories>> out;
  if (!(duration_h > 0)) return out;
  const auto count = static_cast<std::size_t>(std::ceil(duration_h - 1e-9));
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const int h = ((static_cast<int>(std::floor(start_h + static_cast<double>(i))) % 24) + 24) % 24;
    out.push_back(profile.flow_vph[static_cast<std::size_t>(h)]);
  }
  return out;
}

double HourIndicatorDba(const std::array<double, acoustics::kCategories>& flow_vph,
                        const acoustics::EmissionModel& model, const config::StageSpec& stage,
                        const std::array<config::LimitGroup, acoustics::kCategories>& groups) {
  std::array<acoustics::CategoryFlow, acoustics::kCategories> flows{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
    if (!(flow_vph[k] > 0)) continue;
    const double v = groups[k] == config::LimitGroup::kHgv ? stage.hgv_kmh : stage.pass_kmh;
    flows[n++] = {acoustics::kAllCategories[k], flow_vph[k], v};
  }
  return model.LineLwATotal(std::span<const acoustics::CategoryFlow>(flows.data(), n));
}

int PeriodOfHour(const config::TargetSpec& periods, int hour) {
  const auto& p = periods.periods;
  if (p.empty()) return -1;
  const double mid = hour + 0.5;
  int found = static_cast<int>(p.size()) - 1;  // before the first start: the last period (cyclic)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].start_h <= mid) found = static_cast<int>(i);
  }
  return found;
}

Result<DailyProfile> CalibrateProfileWith(const DailyProfile& profile,
                                          const config::TargetSpec& periods,
                                          const std::map<std::string, double>& targets_dba,
                                          const HourIndicator& indicator) {
  DailyProfile out = profile;
  std::string applied;
  for (const auto& [name, target] : targets_dba) {
    int idx = -1;
    for (std::size_t i = 0; i < periods.periods.size(); ++i) {
      if (periods.periods[i].name == name) idx = static_cast<int>(i);
    }
    if (idx < 0) {
      return Status::InvalidInput(fmt::format(
          "demand.calibrate_to_dba.{}: no period of that name in control.target.periods", name));
    }
    double total = 0;
    int hours = 0;
    for (int h = 0; h < 24; ++h) {
      if (PeriodOfHour(periods, h) != idx) continue;
      const double l = indicator(profile.flow_vph[static_cast<std::size_t>(h)]);
      if (!std::isfinite(l)) {
        return Status::InvalidInput(fmt::format(
            "demand.calibrate_to_dba.{}: hour {:02d}-{:02d} has no traffic, cannot calibrate", name,
            h, h + 1));
      }
      total += l;
      ++hours;
    }
    if (hours == 0) {
      return Status::InvalidInput(
          fmt::format("demand.calibrate_to_dba.{}: the period contains no whole hour", name));
    }
    const double s = std::pow(10.0, (target - total / hours) / 10.0);
    for (int h = 0; h < 24; ++h) {
      if (PeriodOfHour(periods, h) != idx) continue;
      for (auto& q : out.flow_vph[static_cast<std::size_t>(h)]) q *= s;
    }
    applied +=
        fmt::format("{}{} {:.2f} dB(A) (x{:.4f})", applied.empty() ? "" : ", ", name, target, s);
  }
  if (!applied.empty()) out.description += "; calibrated to " + applied;
  return out;
}

Result<DailyProfile> CalibrateProfile(
    const DailyProfile& profile, const config::TargetSpec& periods,
    const std::map<std::string, double>& targets_dba, const acoustics::EmissionModel& model,
    const config::StageSpec& baseline,
    const std::array<config::LimitGroup, acoustics::kCategories>& groups) {
  return CalibrateProfileWith(profile, periods, targets_dba,
                              [&](const std::array<double, acoustics::kCategories>& q) {
                                return HourIndicatorDba(q, model, baseline, groups);
                              });
}

}  // namespace noisevsl::demand
