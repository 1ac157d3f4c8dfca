#include "noisevsl/live/records.h"

#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "noisevsl/common/text.h"

namespace noisevsl::live {
namespace {

using nlohmann::json;

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool Digits(std::string_view s, std::size_t pos, std::size_t n, int* out) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = pos; i < pos + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  *out = v;
  return true;
}

// Most characters of a value shown in a message.
constexpr std::size_t kShownChars = 40;

// A value as shown in a message: strings quoted and escaped (QuoteInput), other values as
// JSON text, escaped; both cut after kShownChars characters.
std::string Describe(const json& v) {
  if (v.is_structured()) {
    for (const auto& e : v) {
      if (e.is_structured())
        return v.is_array() ? "a nested array" : "an object with nested values";
    }
  }
  if (v.is_string()) return QuoteInput(v.get_ref<const std::string&>(), kShownChars);
  // error_handler::replace: never throws on invalid UTF-8 (the parser rejects it anyway).
  return EscapeInput(v.dump(-1, ' ', false, json::error_handler_t::replace), kShownChars);
}

Status Bad(std::string_view field, std::string_view expected, const json& got) {
  return Status::InvalidInput(
      fmt::format("{}: expected {}, got {}", field, expected, Describe(got)));
}

Result<double> ParseTime(const json& v, ParseContext* ctx) {
  if (v.is_number()) {
    const double t = v.get<double>();
    if (!std::isfinite(t) || t < 0 || t > kMaxRecordTimeS) {
      return Bad("time", "seconds since local midnight of day 1 in [0, 31622400]", v);
    }
    return t;
  }
  if (v.is_string()) {
    auto r = ParseIsoLocalTime(v.get_ref<const std::string&>(), ctx);
    if (!r.ok()) return r.status().WithContext("time");
    return r;
  }
  return Bad("time", "an ISO-8601 local time \"YYYY-MM-DDTHH:MM:SS\" or seconds", v);
}

Result<acoustics::Category> ParseCategoryValue(const json& v, std::string_view field) {
  if (v.is_string()) {
    if (auto c = acoustics::ParseCategory(v.get_ref<const std::string&>())) return *c;
  } else if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i >= 1 && i <= 3) return static_cast<acoustics::Category>(i - 1);
  }
  return Bad(field, "a CNOSSOS category \"1\", \"2\", \"3\", \"4a\" or \"4b\"", v);
}

}  // namespace

Result<double> ParseIsoLocalTime(std::string_view s, ParseContext* ctx) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, se = 0;
  const bool shape = s.size() >= 19 && Digits(s, 0, 4, &y) && s[4] == '-' && Digits(s, 5, 2, &mo) &&
                     s[7] == '-' && Digits(s, 8, 2, &d) && (s[10] == 'T' || s[10] == ' ') &&
                     Digits(s, 11, 2, &h) && s[13] == ':' && Digits(s, 14, 2, &mi) &&
                     s[16] == ':' && Digits(s, 17, 2, &se);
  double frac = 0;
  bool tail_ok = shape;
  if (shape && s.size() > 19) {
    if (s[19] != '.' || s.size() == 20) {
      tail_ok = false;
    } else {
      double scale = 0.1;
      for (std::size_t i = 20; i < s.size(); ++i) {
        if (s[i] < '0' || s[i] > '9' || i > 28) {
          tail_ok = false;
          break;
        }
        frac += (s[i] - '0') * scale;
        scale /= 10;
      }
    }
  }
  static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (!tail_ok || mo < 1 || mo > 12 || d < 1 || d > kDays[mo - 1] ||
      (mo == 2 && d == 29 && !leap) || h > 23 || mi > 59 || se > 59) {
    return Status::InvalidInput(fmt::format(
        "expected an ISO-8601 local time \"YYYY-MM-DDTHH:MM:SS[.fff]\" (no time zone), got {}",
        QuoteInput(s, kShownChars)));
  }
  const std::int64_t days = DaysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  if (!ctx->day1_days) ctx->day1_days = days;
  const std::int64_t day_index = days - *ctx->day1_days;
  if (day_index < 0) {
    return Status::InvalidInput(
        fmt::format("{} is before day 1 (the first record's date)", QuoteInput(s, kShownChars)));
  }
  const double t = static_cast<double>(day_index) * 86400.0 + h * 3600.0 + mi * 60.0 + se + frac;
  if (t > kMaxRecordTimeS) {
    return Status::InvalidInput(
        fmt::format("{} is more than 366 days after day 1", QuoteInput(s, kShownChars)));
  }
  return t;
}

namespace {

// The line as JSON, refusing what nlohmann would take silently: a repeated key (it keeps the
// last of two equal keys) and nesting deeper than kMaxRecordJsonDepth.
Result<json> ParseRecordJson(std::string_view line) {
  // The keys of every open object (by depth), as the emission parser does.
  std::vector<std::set<std::string>> keys;
  std::optional<std::string> duplicate;
  bool too_deep = false;
  auto cb = [&](int depth, json::parse_event_t ev, json& parsed) {
    if (depth > kMaxRecordJsonDepth) {
      too_deep = true;
      return false;  // discarded: nothing deeper is kept
    }
    const auto d = static_cast<std::size_t>(depth);
    if (ev == json::parse_event_t::object_start) {
      if (keys.size() <= d) keys.resize(d + 1);
      keys[d].clear();
    } else if (ev == json::parse_event_t::key && d >= 1 && d - 1 < keys.size()) {
      std::string k = parsed.get<std::string>();
      if (!keys[d - 1].insert(k).second && !duplicate) duplicate = std::move(k);
    }
    return true;
  };
  json j = json::parse(line.begin(), line.end(), cb, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::InvalidInput("not a JSON object (syntax error)");
  if (too_deep) {
    return Status::InvalidInput(
        fmt::format("record: JSON nested deeper than {} levels", kMaxRecordJsonDepth));
  }
  if (duplicate) {
    return Status::InvalidInput(fmt::format("{}: duplicate key (a key may appear once per object)",
                                            QuoteInput(*duplicate, kShownChars)));
  }
  return j;
}

// An aggregate record's length, counts and mean speeds ("counts" present).
Status ReadAggregate(const json& j, const json& counts, Record* rec) {
  rec->kind = RecordKind::kAggregate;
  traffic::Aggregate& a = rec->aggregate;
  a.start_s = rec->time_s;
  auto len = j.find("length_s");
  if (len == j.end()) return Status::InvalidInput("length_s: missing key");
  if (!len->is_number() || !std::isfinite(len->get<double>()) ||
      len->get<double>() < kMinAggregateLengthS || len->get<double>() > kMaxAggregateLengthS) {
    return Bad("length_s", "a number in [1, 86400]", *len);
  }
  a.length_s = len->get<double>();
  if (!counts.is_object()) return Bad("counts", "an object {\"<category>\": count}", counts);
  for (const auto& [key, value] : counts.items()) {
    auto cat = acoustics::ParseCategory(key);
    if (!cat) {
      return Status::InvalidInput(fmt::format(
          "counts: unknown category {} (expected 1, 2, 3, 4a, 4b)", QuoteInput(key, kShownChars)));
    }
    if (!value.is_number_integer() || value.get<std::int64_t>() < 0 ||
        value.get<std::int64_t>() > kMaxAggregateCount) {
      return Bad(fmt::format("counts.{}", acoustics::CategoryName(*cat)),
                 "an integer in [0, 1000000]", value);
    }
    a.count[acoustics::Index(*cat)] = static_cast<int>(value.get<std::int64_t>());
  }
  auto speeds = j.find("mean_speed_kmh");
  if (speeds != j.end()) {
    if (!speeds->is_object())
      return Bad("mean_speed_kmh", "an object {\"<category>\": km/h}", *speeds);
    for (const auto& [key, value] : speeds->items()) {
      auto cat = acoustics::ParseCategory(key);
      if (!cat) {
        return Status::InvalidInput(
            fmt::format("mean_speed_kmh: unknown category {} (expected 1, 2, 3, 4a, 4b)",
                        QuoteInput(key, kShownChars)));
      }
      if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0 ||
          value.get<double>() > kMaxSpeedKmh) {
        return Bad(fmt::format("mean_speed_kmh.{}", acoustics::CategoryName(*cat)),
                   "a number in [0, 400]", value);
      }
      a.mean_speed_kmh[acoustics::Index(*cat)] = value.get<double>();
    }
  }
  for (acoustics::Category c : acoustics::kAllCategories) {
    const int i = acoustics::Index(c);
    if (a.count[i] > 0 &&
        (speeds == j.end() || !speeds->contains(std::string(acoustics::CategoryName(c))))) {
      return Status::InvalidInput(fmt::format("mean_speed_kmh.{}: missing key (counts.{} = {} > 0)",
                                              acoustics::CategoryName(c),
                                              acoustics::CategoryName(c), a.count[i]));
    }
  }
  NOISEVSL_RETURN_IF_ERROR(traffic::ValidateAggregate(a));
  if (a.start_s + a.length_s > kMaxRecordTimeS) {
    return Status::InvalidInput("time: aggregate ends more than 366 days after day 1");
  }
  return Status::Ok();
}

// A passage record's category and speed.
Status ReadPassage(const json& j, Record* rec) {
  rec->kind = RecordKind::kPassage;
  auto cat_it = j.find("category");
  if (cat_it == j.end()) return Status::InvalidInput("category: missing key");
  auto cat = ParseCategoryValue(*cat_it, "category");
  if (!cat.ok()) return cat.status();
  auto sp = j.find("speed_kmh");
  if (sp == j.end()) return Status::InvalidInput("speed_kmh: missing key");
  if (!sp->is_number() || !std::isfinite(sp->get<double>()) || sp->get<double>() < 0 ||
      sp->get<double>() > kMaxSpeedKmh) {
    return Bad("speed_kmh", "a number in [0, 400]", *sp);
  }
  rec->passage = {rec->time_s, *cat, sp->get<double>()};
  return Status::Ok();
}

}  // namespace

Result<Record> ParseRecordLine(std::string_view line, ParseContext* ctx) {
  Result<json> parsed = ParseRecordJson(line);
  if (!parsed.ok()) return parsed.status();
  const json& j = *parsed;
  if (!j.is_object()) return Bad("record", "a JSON object", j);
  auto time_it = j.find("time");
  if (time_it == j.end()) return Status::InvalidInput("time: missing key");
  // Parse with a copy of the context: a record rejected later must not define day 1.
  ParseContext local = *ctx;
  auto t = ParseTime(*time_it, &local);
  if (!t.ok()) return t.status();
  Record rec;
  rec.time_s = *t;
  if (auto hb = j.find("heartbeat"); hb != j.end()) {
    if (!hb->is_boolean() || !hb->get<bool>()) return Bad("heartbeat", "true", *hb);
    if (j.contains("category") || j.contains("counts")) {
      return Status::InvalidInput("heartbeat: a heartbeat record has no category or counts");
    }
    rec.kind = RecordKind::kHeartbeat;
  } else if (auto counts = j.find("counts"); counts != j.end()) {
    NOISEVSL_RETURN_IF_ERROR(ReadAggregate(j, *counts, &rec));
  } else {
    NOISEVSL_RETURN_IF_ERROR(ReadPassage(j, &rec));
  }
  *ctx = local;
  return rec;
}

}  // namespace noisevsl::live
