// BASt annual station statistics (Jawe<year>.csv) and the demand built from them
// (demand/station_stats.h, docs/demand.md §Station statistics).
#include "noisevsl/demand/station_stats.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "noisevsl/common/clock.h"
#include "noisevsl/common/embedded.h"
#include "noisevsl/common/fields.h"
#include "noisevsl/common/text.h"
#include "noisevsl/demand/bast_header.h"

namespace noisevsl::demand {
namespace {

std::string BaseName(const std::string& path) {
  const auto pos = path.find_last_of('/');
  return pos == std::string::npos ? path : path.substr(pos + 1);
}

std::string_view Strip(std::string_view s) { return StripBastField(s); }

// Splits at ';' into at most kMaxStationFields + 1 fields (one more than allowed tells the
// caller the line is too wide).
void SplitFields(std::string_view line, std::vector<std::string_view>& out) {
  SplitPlainFields(line, ';', &out, kMaxStationFields);
  for (std::string_view& f : out) f = Strip(f);
}

// The numeric columns read, in StationRow order.
enum NumCol : int {
  kLanes,
  kDtvKfzQ,
  kDtvKfzRi1,
  kDtvKfzRi2,
  kDtvSvQ,
  kDtvSvRi1,
  kDtvSvRi2,
  kPsvQ,
  kQFirst,  // 12 Q columns, period-major: Q_P_D, Q_L1_D, ..., Q_K_N
  kNumCols = kQFirst + kStationPeriods * kStationGroups,
};

std::string NumColName(int c) {
  static constexpr std::array<std::string_view, kQFirst> kNames = {
      "Anz_Fs_Q",         "DTV_Kfz_MobisSo_Q",  "DTV_Kfz_MobisSo_Ri1", "DTV_Kfz_MobisSo_Ri2",
      "DTV_SV_MobisSo_Q", "DTV_SV_MobisSo_Ri1", "DTV_SV_MobisSo_Ri2",  "pSV_MobisSo_Q"};
  if (c < kQFirst) return std::string(kNames[static_cast<std::size_t>(c)]);
  const int i = c - kQFirst;
  return fmt::format("Q_{}_{}", kStationGroupNames[static_cast<std::size_t>(i % kStationGroups)],
                     kStationPeriodNames[static_cast<std::size_t>(i / kStationGroups)]);
}

StationValue* NumField(StationRow& r, int c) {
  switch (c) {
    case kLanes:
      return &r.lanes;
    case kDtvKfzQ:
      return &r.dtv_kfz_q;
    case kDtvKfzRi1:
      return &r.dtv_kfz_ri1;
    case kDtvKfzRi2:
      return &r.dtv_kfz_ri2;
    case kDtvSvQ:
      return &r.dtv_sv_q;
    case kDtvSvRi1:
      return &r.dtv_sv_ri1;
    case kDtvSvRi2:
      return &r.dtv_sv_ri2;
    case kPsvQ:
      return &r.psv_q;
    default: {
      const int i = c - kQFirst;
      return &r.q[static_cast<std::size_t>(i / kStationGroups)]
                 [static_cast<std::size_t>(i % kStationGroups)];
    }
  }
}

const StationValue* NumField(const StationRow& r, int c) {
  return NumField(const_cast<StationRow&>(r), c);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
}

}  // namespace

std::optional<double> ParseGermanNumber(std::string_view s) {
  // [-]d{1,3}(.ddd)* or [-]d+ , then optionally ,d+ ; at most 30 characters.
  if (s.empty() || s.size() > 30) return std::nullopt;
  std::string plain;
  std::size_t i = 0;
  if (s[0] == '-') {
    plain.push_back('-');
    i = 1;
  }
  const std::size_t int_begin = i;
  while (i < s.size() && s[i] != ',') ++i;
  const std::string_view int_part = s.substr(int_begin, i - int_begin);
  if (int_part.empty()) return std::nullopt;
  if (int_part.find('.') != std::string_view::npos) {
    // Thousands groups: first group 1..3 digits, every other group exactly 3.
    std::size_t start = 0;
    bool first = true;
    while (true) {
      const std::size_t dot = int_part.find('.', start);
      const std::string_view g = int_part.substr(
          start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
      if (g.empty() || (first && g.size() > 3) || (!first && g.size() != 3)) return std::nullopt;
      for (const char c : g) {
        if (c < '0' || c > '9') return std::nullopt;
      }
      plain.append(g);
      if (dot == std::string_view::npos) break;
      start = dot + 1;
      first = false;
    }
  } else {
    for (const char c : int_part) {
      if (c < '0' || c > '9') return std::nullopt;
    }
    plain.append(int_part);
  }
  if (i < s.size()) {  // s[i] == ','
    const std::string_view frac = s.substr(i + 1);
    if (frac.empty()) return std::nullopt;
    for (const char c : frac) {
      if (c < '0' || c > '9') return std::nullopt;
    }
    plain.push_back('.');
    plain.append(frac);
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(plain.data(), plain.data() + plain.size(), v);
  if (ec != std::errc() || ptr != plain.data() + plain.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

namespace {

// The header line: the columns by name (DZ_Nr, DZ_Name and the numeric ones required; the
// road and destinations optional), and how many of them are named (trailing empty fields
// beyond the header are allowed: the file ends every line with ';').
struct StationHeader {
  std::vector<std::string> names;
  std::size_t named = 0;
  int nr = -1, name = -1, km = -1, str_kl = -1, str_nr = -1, fern1 = -1, fern2 = -1;
  std::array<int, kNumCols> num{};
};

Result<StationHeader> ReadStationHeader(std::string_view line, const std::string& src) {
  if (line.size() > kMaxStationLineBytes) {
    return Status::InvalidInput(
        fmt::format("{}:1: line longer than {} bytes", src, kMaxStationLineBytes));
  }
  if (line.find(';') == std::string_view::npos) {
    const char* hint = line.find(',') != std::string_view::npos ? " (found ',': wrong separator?)"
                       : line.find('\t') != std::string_view::npos
                           ? " (found tabs: wrong separator?)"
                           : "";
    return Status::InvalidInput(
        fmt::format("{}:1: expected a ';'-separated BASt annual statistics header{}", src, hint));
  }
  std::vector<std::string_view> fields;
  SplitFields(line, fields);
  if (fields.size() > kMaxStationFields) {
    return Status::InvalidInput(
        fmt::format("{}:1: more than {} ';'-separated fields", src, kMaxStationFields));
  }
  StationHeader h;
  h.names.assign(fields.begin(), fields.end());
  auto find = [&](std::string_view name) {
    const auto it = std::find(h.names.begin(), h.names.end(), name);
    return it == h.names.end() ? -1 : static_cast<int>(it - h.names.begin());
  };
  std::string missing;
  auto require = [&](const std::string& name) {
    const int i = find(name);
    if (i < 0) missing += (missing.empty() ? "" : ", ") + name;
    return i;
  };
  h.nr = require("DZ_Nr");
  h.name = require("DZ_Name");
  for (int c = 0; c < kNumCols; ++c) h.num[static_cast<std::size_t>(c)] = require(NumColName(c));
  h.km = find("Betriebs_km");
  h.str_kl = find("Str_Kl");
  h.str_nr = find("Str_Nr");
  h.fern1 = find("Fernziel_Ri1");
  h.fern2 = find("Fernziel_Ri2");
  if (!missing.empty()) {
    return Status::InvalidInput(fmt::format(
        "{}:1: missing column(s) {} (expected a BASt annual statistics file Jawe<year>.csv, see "
        "docs/demand.md)",
        src, missing));
  }
  h.named = h.names.size();
  while (h.named > 0 && h.names[h.named - 1].empty()) --h.named;
  return h;
}

// One station line's fields (already split) as a row.
Result<StationRow> ParseStationRow(const std::vector<std::string_view>& fields,
                                   const StationHeader& h, const std::string& src, int line_no) {
  bool extra = fields.size() > kMaxStationFields;
  for (std::size_t i = h.names.size(); !extra && i < fields.size(); ++i) {
    extra = !fields[i].empty();
  }
  if (fields.size() < h.named || extra) {
    return Status::InvalidInput(fmt::format(
        "{}:{}: expected {} ';'-separated fields, got {}{}", src, line_no, h.names.size(),
        std::min(fields.size(), kMaxStationFields), extra ? " or more" : ""));
  }
  auto field = [&](int c) {
    return c >= 0 && static_cast<std::size_t>(c) < fields.size()
               ? fields[static_cast<std::size_t>(c)]
               : std::string_view{};
  };
  auto bad = [&](int c, std::string_view what) {
    return Status::InvalidInput(fmt::format("{}:{}: column {}: expected {}, got {}", src, line_no,
                                            EscapeInput(h.names[static_cast<std::size_t>(c)]), what,
                                            QuoteInput(field(c))));
  };
  StationRow row;
  row.line = line_no;
  const std::string_view nr = field(h.nr);
  const auto [ptr, ec] = std::from_chars(nr.data(), nr.data() + nr.size(), row.number);
  if (nr.empty() || ec != std::errc() || ptr != nr.data() + nr.size() || row.number <= 0) {
    return bad(h.nr, "a station number (positive integer)");
  }
  row.name = std::string(field(h.name).substr(0, 200));
  row.road = std::string(field(h.str_kl).substr(0, 8)) + std::string(field(h.str_nr).substr(0, 8));
  row.towards_ri1 = std::string(field(h.fern1).substr(0, 200));
  row.towards_ri2 = std::string(field(h.fern2).substr(0, 200));
  for (int c = 0; c < kNumCols; ++c) {
    const int col = h.num[static_cast<std::size_t>(c)];
    const std::string_view f = field(col);
    if (f.empty()) continue;  // absent: an error only when this station is used
    const std::optional<double> v = ParseGermanNumber(f);
    if (!v) return bad(col, "a number (decimal comma, '.' as thousands separator)");
    if (*v < 0) return bad(col, "a number >= 0");
    *NumField(row, c) = *v;
  }
  if (row.psv_q && *row.psv_q > 100) return bad(h.num[kPsvQ], "a share in % (0..100)");
  if (const std::string_view f = field(h.km); !f.empty()) {
    row.km = ParseGermanNumber(f);
    if (!row.km || *row.km < 0 || *row.km > 10000)
      return bad(h.km, "a chainage in km (0..10000, decimal comma)");
  }
  return row;
}

}  // namespace

Result<StationTable> ParseStationStatsCsv(std::string_view contents,
                                          const std::string& source_name) {
  const std::string src = EscapeInput(BaseName(source_name), 256);
  if (contents.size() > kMaxStationFileBytes) {
    return Status::InvalidInput(
        fmt::format("{}: {} bytes, more than {} MB: not a BASt annual statistics file", src,
                    contents.size(), kMaxStationFileBytes >> 20));
  }
  if (contents.substr(0, 3) == "\xEF\xBB\xBF") contents.remove_prefix(3);
  StationTable table;
  table.source_name = src;
  TextLines lines(contents);
  std::string_view line;
  if (!lines.Next(&line) || Strip(line).empty()) {
    return Status::InvalidInput(
        fmt::format("{}: empty file, expected a BASt annual statistics header line", src));
  }
  Result<StationHeader> header = ReadStationHeader(line, src);
  if (!header.ok()) return header.status();
  std::vector<std::string_view> fields;
  while (lines.Next(&line)) {
    const int line_no = lines.number();
    if (line.size() > kMaxStationLineBytes) {
      return Status::InvalidInput(
          fmt::format("{}:{}: line longer than {} bytes", src, line_no, kMaxStationLineBytes));
    }
    if (Strip(line).empty()) continue;
    if (table.rows.size() >= kMaxStationRows) {
      return Status::InvalidInput(
          fmt::format("{}:{}: more than {} stations", src, line_no, kMaxStationRows));
    }
    SplitFields(line, fields);
    Result<StationRow> row = ParseStationRow(fields, *header, src, line_no);
    if (!row.ok()) return row.status();
    for (const StationRow& other : table.rows) {
      if (other.number == row->number) {
        return Status::InvalidInput(
            fmt::format("{}:{}: column DZ_Nr: station {} again (first on line {})", src, line_no,
                        row->number, other.line));
      }
    }
    table.rows.push_back(std::move(row).value());
  }
  if (table.rows.empty()) {
    return Status::InvalidInput(fmt::format("{}: no station lines after the header", src));
  }
  return table;
}

Result<StationTable> LoadStationStats(const std::string& path_or_builtin, Env* env) {
  if (path_or_builtin == embedded::kStationsA66Name) {
    return ParseStationStatsCsv(embedded::StationsA66Csv(),
                                std::string(embedded::kStationsA66Name.substr(8)));
  }
  auto contents = env->ReadFile(path_or_builtin);
  if (!contents.ok()) return contents.status();
  return ParseStationStatsCsv(*contents, path_or_builtin);
}

Result<const StationRow*> FindStation(const StationTable& table, std::int64_t number) {
  for (const StationRow& r : table.rows) {
    if (r.number == number) return &r;
  }
  return Status::InvalidInput(
      fmt::format("{}: no station {} (column DZ_Nr; {} stations in the file)", table.source_name,
                  number, table.rows.size()));
}

double StationDailyFromPeriods(
    const std::array<std::array<double, kStationGroups>, kStationPeriods>& q_vph) {
  double total = 0;
  for (std::size_t p = 0; p < kStationPeriods; ++p) {
    double sum = 0;
    for (const double q : q_vph[p]) sum += q;
    total += kStationPeriodHours[p] * sum;
  }
  return total;
}

Result<StationDemandInputs> StationInputs(const StationTable& table, const StationRow& row,
                                          std::string_view direction) {
  const bool r1 = direction == "R1";
  if (!r1 && direction != "R2") {
    return Status::InvalidInput(
        fmt::format("demand.direction: expected \"R1\" or \"R2\", got {}", QuoteInput(direction)));
  }
  std::vector<int> needed = {kDtvKfzQ, kDtvSvQ, r1 ? kDtvKfzRi1 : kDtvKfzRi2,
                             r1 ? kDtvSvRi1 : kDtvSvRi2};
  for (int c = kQFirst; c < kNumCols; ++c) needed.push_back(c);
  std::string empty;
  for (const int c : needed) {
    if (!NumField(row, c)->has_value()) empty += (empty.empty() ? "" : ", ") + NumColName(c);
  }
  const std::string who = fmt::format("station {} ({})", row.number, EscapeInput(row.name, 80));
  if (!empty.empty()) {
    return Status::InvalidInput(fmt::format(
        "{}:{}: {} has no value in column(s) {} (BASt publishes no such values for stations with "
        "data problems; choose another station, see `noisevsl demand stations`)",
        table.source_name, row.line, who, empty));
  }
  StationDemandInputs in;
  in.number = row.number;
  in.label = fmt::format("{} {} (BASt Jahresauswertung, {})", row.number, EscapeInput(row.name, 80),
                         table.source_name);
  for (std::size_t p = 0; p < kStationPeriods; ++p) {
    for (std::size_t g = 0; g < kStationGroups; ++g) in.q_vph[p][g] = *row.q[p][g];
  }
  const double kfz_q = *row.dtv_kfz_q, sv_q = *row.dtv_sv_q;
  const double kfz_ri = r1 ? *row.dtv_kfz_ri1 : *row.dtv_kfz_ri2;
  const double sv_ri = r1 ? *row.dtv_sv_ri1 : *row.dtv_sv_ri2;
  if (!(kfz_q > sv_q) || kfz_ri < sv_ri || kfz_ri > kfz_q || sv_ri > sv_q) {
    return Status::InvalidInput(fmt::format(
        "{}:{}: {}: inconsistent DTV: DTV_Kfz_MobisSo_Q {} must exceed DTV_SV_MobisSo_Q {}, and "
        "each direction's value must lie between 0 and both directions' value",
        table.source_name, row.line, who, kfz_q, sv_q));
  }
  in.light_share = (kfz_ri - sv_ri) / (kfz_q - sv_q);
  in.heavy_share = sv_q > 0 ? sv_ri / sv_q : 0.5;
  if (!(in.light_share >= 0 && in.light_share <= 1)) in.light_share = kfz_ri / kfz_q;
  in.dtv_q = kfz_q;
  in.identity_rel = (StationDailyFromPeriods(in.q_vph) - kfz_q) / kfz_q;
  return in;
}

int StationPeriodOfHour(const StationSpec& spec, int hour) {
  const std::array<double, 3> start_h = {static_cast<double>(spec.day_start_h),
                                         static_cast<double>(spec.evening_start_h),
                                         static_cast<double>(spec.night_start_h)};
  return static_cast<int>(DailyIntervalOfHour(start_h, hour));
}

std::map<std::string, std::string> StationShapeClassMap() {
  return {{"Pkw", "1"}, {"Lfw", "1"}, {"PmA", "1"}, {"Son", "share"},
          {"Bus", "2"}, {"LoA", "2"}, {"Lzg", "3"}, {"Mot", "4b"}};
}

Result<DailyProfile> StationProfile(const StationDemandInputs& inputs, const BastTable& shape,
                                    const DemandSpec& spec, DemandAnomalies* anomalies,
                                    StationProfileInfo* info) {
  StationProfileInfo local_info;
  StationProfileInfo& inf = info ? *info : local_info;
  inf = StationProfileInfo{};
  // The shape: the hourly file grouped into the four Q groups (slots 1, 2, 3, 4b), unscaled.
  DemandSpec shape_spec = spec;
  shape_spec.class_map = StationShapeClassMap();
  shape_spec.scale = 1.0;
  shape_spec.calibrate_to_dba.clear();
  auto s = SelectProfile(shape, shape_spec, anomalies);
  if (!s.ok()) return s.status();
  static constexpr std::array<std::size_t, kStationGroups> kSlot = {
      static_cast<std::size_t>(acoustics::Index(acoustics::Category::k1)),
      static_cast<std::size_t>(acoustics::Index(acoustics::Category::k2)),
      static_cast<std::size_t>(acoustics::Index(acoustics::Category::k3)),
      static_cast<std::size_t>(acoustics::Index(acoustics::Category::k4b))};
  // Group → CNOSSOS category index, or -1 (none).
  const auto class_map =
      spec.station.class_map.empty() ? DefaultStationClassMap() : spec.station.class_map;
  std::array<int, kStationGroups> target{};
  for (std::size_t g = 0; g < kStationGroups; ++g) {
    const auto it = class_map.find(std::string(kStationGroupNames[g]));
    if (it == class_map.end()) {
      return Status::InvalidInput(
          fmt::format("demand.station.class_map: missing group \"{}\" (map all of P, L1, L2, K)",
                      kStationGroupNames[g]));
    }
    if (it->second == "none") {
      target[g] = -1;
    } else if (const auto cat = acoustics::ParseCategory(it->second)) {
      target[g] = acoustics::Index(*cat);
    } else {
      return Status::InvalidInput(fmt::format(
          "demand.station.class_map.{}: expected a CNOSSOS category (1, 2, 3, 4a, 4b) or \"none\", "
          "got {}",
          kStationGroupNames[g], QuoteInput(it->second)));
    }
  }
  std::array<int, 24> period{};
  for (int h = 0; h < 24; ++h)
    period[static_cast<std::size_t>(h)] = StationPeriodOfHour(spec.station, h);
  DailyProfile out;
  out.days_used = s->days_used;
  double dropped = 0;
  for (std::size_t p = 0; p < kStationPeriods; ++p) {
    int hours = 0;
    for (const int q : period) hours += q == static_cast<int>(p) ? 1 : 0;
    if (hours == 0) continue;
    for (std::size_t g = 0; g < kStationGroups; ++g) {
      double mean = 0;
      for (std::size_t h = 0; h < 24; ++h) {
        if (period[h] == static_cast<int>(p)) mean += s->flow_vph[h][kSlot[g]];
      }
      mean /= hours;
      const double share = g == 1 || g == 2 ? inputs.heavy_share : inputs.light_share;
      const double q = inputs.q_vph[p][g] * share * spec.scale;
      const bool flat = spec.station.flat_shape || !(mean > 0);
      if (!spec.station.flat_shape && flat && q > 0) ++inf.flat_periods;
      for (std::size_t h = 0; h < 24; ++h) {
        if (period[h] != static_cast<int>(p)) continue;
        const double f = flat ? q : q * s->flow_vph[h][kSlot[g]] / mean;
        if (target[g] < 0) {
          dropped += f;
        } else {
          out.flow_vph[h][static_cast<std::size_t>(target[g])] += f;
        }
      }
    }
  }
  if (anomalies != nullptr) anomalies->dropped_vehicles += dropped;
  out.description = fmt::format(
      "BASt station {}, {} within-period hourly shape {}; D/E/N from {:02d}/{:02d}/{:02d} h",
      inputs.label, spec.direction,
      spec.station.flat_shape ? std::string("flat (every hour the period mean)")
                              : "of " + s->description,
      spec.station.day_start_h, spec.station.evening_start_h, spec.station.night_start_h);
  if (spec.scale != 1.0) out.description += fmt::format(", scaled x{}", spec.scale);
  return out;
}

Result<std::vector<StationSummary>> SummariseStations(
    const StationTable& table, const BastTable& shape, const DemandSpec& spec,
    const control::TargetSpec& periods, const acoustics::EmissionModel& model,
    const control::StageSpec& speeds, const traffic::LimitGroups& groups) {
  std::vector<StationSummary> out;
  out.reserve(table.rows.size());
  for (const StationRow& row : table.rows) {
    StationSummary sum;
    sum.number = row.number;
    sum.name = EscapeInput(row.name, 80);
    sum.lanes = row.lanes;
    sum.dtv_q = row.dtv_kfz_q;
    sum.psv_q = row.psv_q;
    auto in = StationInputs(table, row, spec.direction);
    if (!in.ok()) {
      sum.problem = "incomplete values (see `demand.station.number`)";
      out.push_back(std::move(sum));
      continue;
    }
    sum.identity_rel = in->identity_rel;
    DemandAnomalies an;
    auto profile = StationProfile(*in, shape, spec, &an, nullptr);
    if (!profile.ok()) return profile.status();  // a problem of the shape or the maps
    double all = 0, hgv = 0, dens_all = 0, dens_hgv = 0;
    for (const auto& hour : profile->flow_vph) {
      for (std::size_t k = 0; k < acoustics::kCategories; ++k) {
        const bool heavy = groups[k] == traffic::LimitGroup::kHgv;
        const double v = heavy ? speeds.hgv_kmh : speeds.pass_kmh;
        all += hour[k];
        dens_all += hour[k] / v;
        if (heavy) {
          hgv += hour[k];
          dens_hgv += hour[k] / v;
        }
      }
    }
    sum.direction_dtv = all;
    sum.hgv_share = all > 0 ? hgv / all : 0;
    sum.hgv_density_share = dens_all > 0 ? dens_hgv / dens_all : 0;
    for (std::size_t p = 0; p < periods.periods.size(); ++p) {
      double total = 0;
      int hours = 0;
      for (int h = 0; h < 24; ++h) {
        if (PeriodOfHour(periods, h) != static_cast<int>(p)) continue;
        total +=
            HourIndicatorDba(profile->flow_vph[static_cast<std::size_t>(h)], model, speeds, groups);
        ++hours;
      }
      sum.period_mean_dba.push_back(hours > 0 ? total / hours : std::nan(""));
    }
    out.push_back(std::move(sum));
  }
  return out;
}

}  // namespace noisevsl::demand
