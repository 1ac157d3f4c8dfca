// The daily demand profile from a parsed BASt table (demand/profile.h).
#include "noisevsl/demand/profile.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <span>
#include <tuple>

#include "noisevsl/common/text.h"
#include "noisevsl/control/target.h"

namespace noisevsl::demand {

namespace {

constexpr int Col(BastColumn c) { return static_cast<int>(c); }

bool ParseInt(std::string_view s, int& value) {
  if (s.empty()) return false;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  return ec == std::errc() && ptr == end;
}

constexpr int kShare = -1, kNone = -2, kUnmapped = -3;

}  // namespace

std::string_view DayGroupText(DayGroup g) {
  switch (g) {
    case DayGroup::kDate:
      return "date";
    case DayGroup::kAllDays:
      return "all days";
    case DayGroup::kTueThu:
      return "Tue-Thu working days";
    case DayGroup::kSaturday:
      return "Saturdays (not holidays)";
    case DayGroup::kSundayHoliday:
      return "Sundays and public holidays";
  }
  return "?";
}

namespace {

bool Selected(const BastRow& r, const DemandSpec& spec, int y, int m, int d) {
  switch (spec.day_group) {
    case DayGroup::kDate:
      return r.year == y && r.month == m && r.day == d;
    case DayGroup::kAllDays:
      return true;
    case DayGroup::kTueThu:
      return r.weekday >= 2 && r.weekday <= 4 && (r.day_type == 'w' || r.day_type == 'u');
    case DayGroup::kSaturday:
      return r.weekday == 6 && r.day_type != 's';
    case DayGroup::kSundayHoliday:
      return r.day_type == 's';
  }
  return false;
}

}  // namespace

namespace {

// Where each BASt class's counts go: a CNOSSOS category index, kShare or kNone
// (demand.class_map; kUnmapped for a class it does not name).
Result<std::array<int, kBastClasses>> ClassTargets(const DemandSpec& spec) {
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
  return target;
}

struct Ymd {
  int y = 0, m = 0, d = 0;
};

// demand.day = "YYYY-MM-DD" as numbers (zeros for a day group).
Result<Ymd> SelectedDate(const DemandSpec& spec) {
  Ymd date;
  if (spec.day_group != DayGroup::kDate) return date;
  const std::string& s = spec.date;
  if (s.size() != 10 || s[4] != '-' || s[7] != '-' ||
      !ParseInt(std::string_view(s).substr(0, 4), date.y) ||
      !ParseInt(std::string_view(s).substr(5, 2), date.m) ||
      !ParseInt(std::string_view(s).substr(8, 2), date.d)) {
    return Status::InvalidInput(
        fmt::format("demand.day: expected a date YYYY-MM-DD, got \"{}\"", s));
  }
  return date;
}

// One hour's counts of one direction by CNOSSOS category: "share" classes spread over the
// light and heavy ones in proportion (as light when there are none), unmapped and "none"
// classes dropped (counted in `an`).
std::array<double, acoustics::kCategories> HourByCategory(
    const std::array<BastValue, kBastColumns>& v, const std::array<int, kBastClasses>& target,
    DemandAnomalies& an, std::array<bool, kBastClasses>& unmapped_seen) {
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
  return q;
}

// The flags of one hour of one direction: counted in `an`; under demand.flagged = "fail" an
// error naming the first flagged column; true when the hour is to be skipped ("skip").
Result<bool> SkipFlaggedHour(const BastRow& r, const std::array<BastValue, kBastColumns>& v,
                             const DemandSpec& spec, const std::string& src, DemandAnomalies& an) {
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
  if (flagged == 0) return false;
  if (spec.flagged == FlaggedPolicy::kFail) {
    return Status::InvalidInput(fmt::format(
        "{}:{}: column K_{}_{}: flagged value '{}' (demand.flagged = \"fail\"; use \"use\" or "
        "\"skip\")",
        src, r.line, BastColumnName(static_cast<BastColumn>(first_flagged)), spec.direction,
        EscapeInput(
            Latin1ToUtf8(std::string(1, v[static_cast<std::size_t>(first_flagged)].flag)))));
  }
  if (spec.flagged == FlaggedPolicy::kSkip) {
    ++an.skipped_hours;
    return true;
  }
  return false;
}

}  // namespace

Result<DailyProfile> SelectProfile(const BastTable& table, const DemandSpec& spec,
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
  Result<std::array<int, kBastClasses>> target = ClassTargets(spec);
  if (!target.ok()) return target.status();
  Result<Ymd> date = SelectedDate(spec);
  if (!date.ok()) return date.status();

  std::array<std::array<double, acoustics::kCategories>, 24> sum{};
  std::array<int, 24> n{};
  std::set<std::tuple<int, int, int>> days;
  std::array<bool, kBastClasses> unmapped_seen{};
  const bool aggregates = HasAggregates(table);
  for (const BastRow& r : table.rows) {
    if (!Selected(r, spec, date->y, date->m, date->d)) continue;
    days.emplace(r.year, r.month, r.day);
    const auto& v = r.dir[static_cast<std::size_t>(dir)];
    Result<bool> skip = SkipFlaggedHour(r, v, spec, src, an);
    if (!skip.ok()) return skip.status();
    if (*skip) continue;
    if (aggregates && BreaksBastSums(v)) ++an.identity_failures;
    const std::array<double, acoustics::kCategories> q =
        HourByCategory(v, *target, an, unmapped_seen);
    const auto h = static_cast<std::size_t>(r.hour - 1);
    for (int k = 0; k < acoustics::kCategories; ++k)
      sum[h][static_cast<std::size_t>(k)] += q[static_cast<std::size_t>(k)];
    ++n[h];
  }
  an.unmapped_classes =
      static_cast<int>(std::count(unmapped_seen.begin(), unmapped_seen.end(), true));

  const std::string what = spec.day_group == DayGroup::kDate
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
                        const acoustics::EmissionModel& model, const control::StageSpec& stage,
                        const traffic::LimitGroups& groups) {
  std::array<acoustics::CategoryFlow, acoustics::kCategories> flows{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
    if (!(flow_vph[k] > 0)) continue;
    const double v = groups[k] == traffic::LimitGroup::kHgv ? stage.hgv_kmh : stage.pass_kmh;
    flows[n++] = {acoustics::kAllCategories[k], flow_vph[k], v};
  }
  return model.LineLwATotal(std::span<const acoustics::CategoryFlow>(flows.data(), n));
}

int PeriodOfHour(const control::TargetSpec& periods, int hour) {
  if (periods.periods.empty()) return -1;
  return control::PeriodIndex(periods, (hour + 0.5) * 3600.0);  // the hour's midpoint
}

Result<DailyProfile> CalibrateProfileWith(const DailyProfile& profile,
                                          const control::TargetSpec& periods,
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

Result<DailyProfile> CalibrateProfile(const DailyProfile& profile,
                                      const control::TargetSpec& periods,
                                      const std::map<std::string, double>& targets_dba,
                                      const acoustics::EmissionModel& model,
                                      const control::StageSpec& baseline,
                                      const traffic::LimitGroups& groups) {
  return CalibrateProfileWith(profile, periods, targets_dba,
                              [&](const std::array<double, acoustics::kCategories>& q) {
                                return HourIndicatorDba(q, model, baseline, groups);
                              });
}

DailyProfile WithHeavyShare(const DailyProfile& profile, double share_pct, HeavyShareKeep keep) {
  using acoustics::Category;
  using acoustics::Index;
  const std::size_t c1 = Index(Category::k1), c2 = Index(Category::k2), c3 = Index(Category::k3);
  const std::array<std::size_t, 3> light = {c1, Index(Category::k4a), Index(Category::k4b)};
  const double s = std::clamp(share_pct, 0.0, 95.0) / 100.0;
  double day2 = 0, day3 = 0;
  for (const auto& f : profile.flow_vph) {
    day2 += f[c2];
    day3 += f[c3];
  }
  const double day_share2 = day2 + day3 > 0 ? day2 / (day2 + day3) : 0.0;
  DailyProfile out = profile;
  for (auto& f : out.flow_vph) {
    double l = 0;
    for (std::size_t k : light) l += f[k];
    const double h = f[c2] + f[c3];
    const double total = l + h;
    const double new_l = keep == HeavyShareKeep::kTotal ? (1 - s) * total : l;
    const double new_h = keep == HeavyShareKeep::kTotal ? s * total : s / (1 - s) * l;
    if (l > 0) {
      for (std::size_t k : light) f[k] *= new_l / l;
    } else {
      f[c1] = new_l;
    }
    const double share2 = h > 0 ? f[c2] / h : day_share2;
    f[c2] = new_h * share2;
    f[c3] = new_h * (1 - share2);
  }
  out.description += fmt::format(", heavy share {} % ({} volume kept)", share_pct,
                                 keep == HeavyShareKeep::kTotal ? "total" : "light");
  return out;
}

}  // namespace noisevsl::demand
