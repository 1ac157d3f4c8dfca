#include "noisevsl/live/csv_records.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>

#include "noisevsl/common/fields.h"
#include "noisevsl/common/text.h"

namespace noisevsl::live {
namespace {

// A field as quoted in messages: escaped (control bytes, invalid UTF-8), at most 40
// characters.
std::string Shown(std::string_view s) { return QuoteInput(s, 40); }

Status Bad(std::string_view column, std::string_view expected, std::string_view got) {
  return Status::InvalidInput(fmt::format("{}: expected {}, got {}", column, expected, Shown(got)));
}

// The whole field as a finite double, or nullopt. With `decimal_comma` (';'-delimited
// files) "95,1" reads as 95.1.
std::optional<double> Number(std::string_view s, bool decimal_comma) {
  std::string buf;
  if (decimal_comma && s.find(',') != std::string_view::npos) {
    buf.assign(s);
    for (char& c : buf) {
      if (c == ',') c = '.';
    }
    s = buf;
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::int64_t> Integer(std::string_view s) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

Result<double> Time(std::string_view s, bool decimal_comma, ParseContext* ctx) {
  if (s.empty()) return Status::InvalidInput("time: missing value");
  if (const auto t = Number(s, decimal_comma)) {
    if (*t < 0 || *t > kMaxRecordTimeS)
      return Bad("time", "seconds since local midnight of day 1 in [0, 31622400]", s);
    return *t;
  }
  auto r = ParseIsoLocalTime(s, ctx);
  if (!r.ok()) return r.status().WithContext("time");
  return r;
}

Result<double> Speed(std::string_view column, std::string_view s, bool decimal_comma) {
  const auto v = Number(s, decimal_comma);
  if (!v || *v < 0 || *v > kMaxSpeedKmh) return Bad(column, "a number in [0, 400]", s);
  return *v;
}

}  // namespace

Result<std::vector<std::string>> SplitCsvLine(std::string_view line, char delimiter) {
  FieldRule rule;
  rule.delimiter = delimiter;
  rule.trim = true;
  return SplitQuotedFields(line, rule);
}

Result<CsvRecordParser> CsvRecordParser::Create(std::string_view header) {
  CsvRecordParser p;
  if (header.substr(0, 3) == "\xEF\xBB\xBF")
    header.remove_prefix(3);  // UTF-8 byte order mark (spreadsheet exports)
  const bool has_comma = header.find(',') != std::string_view::npos;
  p.delimiter_ = !has_comma && header.find(';') != std::string_view::npos ? ';' : ',';
  auto names = SplitCsvLine(header, p.delimiter_);
  if (!names.ok()) return names.status().WithContext("header");
  const std::vector<std::string>& header_names = *names;
  p.columns_ = header_names.size();
  p.count_.fill(kNone);
  p.mean_speed_.fill(kNone);
  bool any_count = false;
  for (std::size_t k = 0; k < header_names.size(); ++k) {
    const std::string& n = header_names[k];
    const int col = static_cast<int>(k);
    int* slot = nullptr;
    if (n == "time")
      slot = &p.time_;
    else if (n == "category")
      slot = &p.category_;
    else if (n == "speed_kmh")
      slot = &p.speed_;
    else if (n == "heartbeat")
      slot = &p.heartbeat_;
    else if (n == "length_s")
      slot = &p.length_;
    for (acoustics::Category c : acoustics::kAllCategories) {
      const std::string name(acoustics::CategoryName(c));
      if (n == "count_" + name) slot = &p.count_[acoustics::Index(c)];
      if (n == "mean_speed_kmh_" + name) slot = &p.mean_speed_[acoustics::Index(c)];
    }
    if (slot == nullptr) continue;  // other columns are ignored
    if (*slot != kNone) {
      return Status::InvalidInput(fmt::format("header: column {} appears twice (columns {} and {})",
                                              Shown(n), *slot + 1, col + 1));
    }
    *slot = col;
    if (n.rfind("count_", 0) == 0) any_count = true;
  }
  if (p.time_ == kNone) return Status::InvalidInput("header: no \"time\" column");
  if (any_count && p.category_ != kNone) {
    return Status::InvalidInput(
        "header: both \"category\" (passages) and \"count_<c>\" (aggregates) columns; a stream is "
        "one or the other");
  }
  if (any_count) {
    p.layout_ = RecordKind::kAggregate;
    if (p.length_ == kNone)
      return Status::InvalidInput(
          "header: aggregates (\"count_<c>\" columns) need a \"length_s\" column");
    for (acoustics::Category c : acoustics::kAllCategories) {
      const int i = acoustics::Index(c);
      if (p.mean_speed_[i] != kNone && p.count_[i] == kNone) {
        return Status::InvalidInput(fmt::format(
            "header: \"mean_speed_kmh_{0}\" without \"count_{0}\"", acoustics::CategoryName(c)));
      }
    }
  } else if (p.category_ != kNone) {
    p.layout_ = RecordKind::kPassage;
    if (p.speed_ == kNone)
      return Status::InvalidInput(
          "header: passages (\"category\" column) need a \"speed_kmh\" column");
  } else {
    return Status::InvalidInput(
        "header: expected passage columns \"time,category,speed_kmh\" or aggregate columns "
        "\"time,length_s,count_1,...,mean_speed_kmh_1,...\" (categories 1, 2, 3, 4a, 4b)");
  }
  return p;
}

Result<Record> CsvRecordParser::Parse(std::string_view line, ParseContext* ctx) const {
  auto split = SplitCsvLine(line, delimiter_);
  if (!split.ok()) return split.status();
  const std::vector<std::string>& f = *split;
  if (f.size() != columns_) {
    return Status::InvalidInput(
        fmt::format("expected {} fields as in the header, got {}", columns_, f.size()));
  }
  auto at = [&](int col) -> std::string_view {
    return col == kNone ? std::string_view() : std::string_view(f[col]);
  };
  ParseContext local = *ctx;  // a rejected line must not define day 1
  const bool comma = delimiter_ == ';';
  auto t = Time(at(time_), comma, &local);
  if (!t.ok()) return t.status();
  Record rec;
  rec.time_s = *t;

  if (layout_ == RecordKind::kPassage) {
    const std::string_view hb = at(heartbeat_);
    bool heartbeat = false;
    if (hb == "1" || hb == "true") {
      heartbeat = true;
    } else if (!(hb.empty() || hb == "0" || hb == "false")) {
      return Bad("heartbeat", "1, true, 0, false or empty", hb);
    }
    if (heartbeat) {
      if (!at(category_).empty() || !at(speed_).empty()) {
        return Status::InvalidInput(
            "heartbeat: a heartbeat row has an empty category and speed_kmh");
      }
      rec.kind = RecordKind::kHeartbeat;
    } else {
      const std::string_view cat_text = at(category_);
      if (cat_text.empty()) return Status::InvalidInput("category: missing value");
      const auto cat = acoustics::ParseCategory(cat_text);
      if (!cat) return Bad("category", "a CNOSSOS category 1, 2, 3, 4a or 4b", cat_text);
      if (at(speed_).empty()) return Status::InvalidInput("speed_kmh: missing value");
      auto v = Speed("speed_kmh", at(speed_), comma);
      if (!v.ok()) return v.status();
      rec.kind = RecordKind::kPassage;
      rec.passage = {rec.time_s, *cat, *v};
    }
  } else {
    rec.kind = RecordKind::kAggregate;
    traffic::Aggregate& a = rec.aggregate;
    a.start_s = rec.time_s;
    const auto len = Number(at(length_), comma);
    if (!len || *len < kMinAggregateLengthS || *len > kMaxAggregateLengthS)
      return Bad("length_s", "a number in [1, 86400]", at(length_));
    a.length_s = *len;
    for (acoustics::Category c : acoustics::kAllCategories) {
      const int i = acoustics::Index(c);
      if (count_[i] == kNone) continue;
      const std::string name(acoustics::CategoryName(c));
      const std::string_view count_text = at(count_[i]);
      if (!count_text.empty()) {
        const auto n = Integer(count_text);
        if (!n || *n < 0 || *n > kMaxAggregateCount)
          return Bad("count_" + name, "an integer in [0, 1000000]", count_text);
        a.count[i] = static_cast<int>(*n);
      }
      const std::string_view speed_text = at(mean_speed_[i]);
      if (!speed_text.empty()) {
        auto v = Speed("mean_speed_kmh_" + name, speed_text, comma);
        if (!v.ok()) return v.status();
        a.mean_speed_kmh[i] = *v;
      } else if (a.count[i] > 0) {
        return Status::InvalidInput(fmt::format(
            "mean_speed_kmh_{}: {} (count_{} = {} > 0)", name,
            mean_speed_[i] == kNone ? "no such column" : "missing value", name, a.count[i]));
      }
    }
    NOISEVSL_RETURN_IF_ERROR(traffic::ValidateAggregate(a));
    if (a.start_s + a.length_s > kMaxRecordTimeS) {
      return Status::InvalidInput("time: aggregate ends more than 366 days after day 1");
    }
  }
  *ctx = local;
  return rec;
}

}  // namespace noisevsl::live
