#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "noisevsl/control/controller.h"
#include "noisevsl/live/csv_records.h"
#include "noisevsl/live/line_reader.h"
#include "noisevsl/live/live_controller.h"
#include "noisevsl/live/records.h"
#include "testing/fixtures.h"

namespace noisevsl::live {
namespace {

using ::testing::HasSubstr;

// ---------------------------------------------------------------- records
Result<Record> P(std::string_view line) {
  ParseContext ctx;
  return ParseRecordLine(line, &ctx);
}

std::string Err(std::string_view line) {
  auto r = P(line);
  EXPECT_FALSE(r.ok()) << line;
  return r.ok() ? "" : r.status().message();
}

TEST(Records, Passage) {
  auto r = P(R"({"time": 25230.5, "category": "1", "speed_kmh": 97.2})");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->kind, RecordKind::kPassage);
  EXPECT_EQ(r->time_s, 25230.5);
  EXPECT_EQ(r->passage.category, acoustics::Category::k1);
  EXPECT_EQ(r->passage.speed_kmh, 97.2);
  auto r2 =
      P(R"({"time": 10, "category": "4b", "speed_kmh": 0, "lane": 2})");  // extra keys ignored
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2->passage.category, acoustics::Category::k4b);
}

TEST(Records, IsoTimesFirstDateIsDayOne) {
  ParseContext ctx;
  auto a =
      ParseRecordLine(R"({"time": "2021-06-15T07:00:30", "category": 2, "speed_kmh": 80})", &ctx);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->time_s, 7 * 3600 + 30);
  auto b = ParseRecordLine(R"({"time": "2021-06-16T00:00:01.5", "category": "1", "speed_kmh": 90})",
                           &ctx);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->time_s, 86400 + 1.5);
  auto c =
      ParseRecordLine(R"({"time": "2021-07-01T00:00:00", "category": "1", "speed_kmh": 90})", &ctx);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->time_s, 16 * 86400.0);
  auto d =
      ParseRecordLine(R"({"time": "2021-06-14T23:59:59", "category": "1", "speed_kmh": 90})", &ctx);
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.status().message(), HasSubstr("before day 1"));
  // Leap day / invalid calendar date.
  ParseContext ctx2;
  EXPECT_TRUE(ParseIsoLocalTime("2024-02-29T00:00:00", &ctx2).ok());
  ParseContext ctx3;
  EXPECT_FALSE(ParseIsoLocalTime("2021-02-29T00:00:00", &ctx3).ok());
  EXPECT_FALSE(ctx3.day1_days.has_value());
  ParseContext ctx4;
  EXPECT_FALSE(ParseIsoLocalTime("2021-06-15T07:00:30Z", &ctx4).ok());
  EXPECT_FALSE(ParseIsoLocalTime("2021-06-15T24:00:00", &ctx4).ok());
}

TEST(Records, RejectedRecordDoesNotDefineDayOne) {
  ParseContext ctx;
  EXPECT_FALSE(
      ParseRecordLine(R"({"time": "2021-06-10T07:00:00", "category": "x", "speed_kmh": 1})", &ctx)
          .ok());
  EXPECT_FALSE(ctx.day1_days.has_value());
}

TEST(Records, Aggregate) {
  auto r = P(
      R"({"time": 25200, "length_s": 60, "counts": {"1": 30, "2": 2, "4b": 0}, "mean_speed_kmh": {"1": 95.1, "2": 81.0}})");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->kind, RecordKind::kAggregate);
  EXPECT_EQ(r->aggregate.start_s, 25200);
  EXPECT_EQ(r->aggregate.count[0], 30);
  EXPECT_EQ(r->aggregate.count[1], 2);
  EXPECT_EQ(r->aggregate.mean_speed_kmh[1], 81.0);
  EXPECT_EQ(r->OrderTime(), 25260);
}

TEST(Records, Heartbeat) {
  auto r = P(R"({"time": 100, "heartbeat": true})");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kind, RecordKind::kHeartbeat);
}

TEST(Records, MalformedNameTheField) {
  EXPECT_THAT(Err("garbage"), HasSubstr("not a JSON object"));
  EXPECT_THAT(Err("[1, 2]"), HasSubstr("record: expected a JSON object"));
  EXPECT_THAT(Err(R"({"time": NaN, "category": "1", "speed_kmh": 1})"),
              HasSubstr("not a JSON object"));
  EXPECT_THAT(Err(R"({"category": "1", "speed_kmh": 1})"), HasSubstr("time: missing key"));
  EXPECT_THAT(Err(R"({"time": -1, "category": "1", "speed_kmh": 1})"),
              HasSubstr("time: expected seconds"));
  EXPECT_THAT(Err(R"({"time": 1, "speed_kmh": 1})"), HasSubstr("category: missing key"));
  EXPECT_THAT(Err(R"({"time": 1, "category": "5", "speed_kmh": 1})"),
              HasSubstr("category: expected a CNOSSOS category"));
  EXPECT_THAT(Err(R"({"time": 1, "category": "1"})"), HasSubstr("speed_kmh: missing key"));
  EXPECT_THAT(Err(R"({"time": 1, "category": "1", "speed_kmh": -3})"),
              HasSubstr("speed_kmh: expected a number in [0, 400], got -3"));
  EXPECT_THAT(Err(R"({"time": 1, "category": "1", "speed_kmh": null})"),
              HasSubstr("speed_kmh: expected a number"));
  EXPECT_THAT(Err(R"({"time": 1, "counts": {"1": 3}, "mean_speed_kmh": {"1": 90}})"),
              HasSubstr("length_s: missing key"));
  EXPECT_THAT(Err(R"({"time": 1, "length_s": 60, "counts": {"1": -3}})"),
              HasSubstr("counts.1: expected an integer in [0, 1000000], got -3"));
  EXPECT_THAT(Err(R"({"time": 1, "length_s": 60, "counts": {"7": 3}})"),
              HasSubstr("counts: unknown category \"7\""));
  EXPECT_THAT(Err(R"({"time": 1, "length_s": 60, "counts": {"1": 3}})"),
              HasSubstr("mean_speed_kmh.1: missing key"));
  EXPECT_THAT(
      Err(R"({"time": 1, "length_s": 60, "counts": {"1": 3}, "mean_speed_kmh": {"1": -5}})"),
      HasSubstr("mean_speed_kmh.1: expected a number in [0, 400]"));
  EXPECT_THAT(Err(R"({"time": 1, "length_s": 0, "counts": {}})"),
              HasSubstr("length_s: expected a number in [1, 86400]"));
  EXPECT_THAT(Err(R"({"time": 1, "heartbeat": false})"), HasSubstr("heartbeat: expected true"));
}

// Issue #11.3: nlohmann keeps the last of two equal keys; the live parser rejects them
// at every depth (the emission parser does too).
TEST(Records, DuplicateKeysRejectedAtEveryDepth) {
  EXPECT_THAT(Err(R"({"time": 1, "time": 2, "category": "1", "speed_kmh": 90})"),
              HasSubstr("\"time\": duplicate key"));
  EXPECT_THAT(Err(R"({"time": 1, "category": "1", "speed_kmh": 90, "speed_kmh": 400})"),
              HasSubstr("\"speed_kmh\": duplicate key"));
  EXPECT_THAT(
      Err(R"({"time": 1, "length_s": 60, "counts": {"1": 3, "1": 300}, "mean_speed_kmh": {"1": 90}})"),
      HasSubstr("\"1\": duplicate key"));
  EXPECT_THAT(
      Err(R"({"time": 1, "length_s": 60, "counts": {"1": 3}, "mean_speed_kmh": {"1": 90, "1": 9}})"),
      HasSubstr("\"1\": duplicate key"));
  // The same key in two sibling objects is fine.
  EXPECT_TRUE(
      P(R"({"time": 1, "length_s": 60, "counts": {"1": 3}, "mean_speed_kmh": {"1": 90}})").ok());
  EXPECT_THAT(Err(R"({"time": 1, "x": [[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]})"),
              HasSubstr("nested deeper than 16"));
}

// Issue #11.13: an aggregate needs length_s >= 1 s, so a flow stays finite.
TEST(Records, AggregateLengthBelowOneSecondRejected) {
  for (const char* len : {"1e-300", "0.5", "5e-324", "-0", "0.999"}) {
    EXPECT_THAT(
        Err(fmt::format(
            R"({{"time": 1, "length_s": {}, "counts": {{"1": 1000000}}, "mean_speed_kmh": {{"1": 90}}}})",
            len)),
        HasSubstr("length_s: expected a number in [1, 86400]"))
        << len;
  }
  EXPECT_TRUE(
      P(R"({"time": 1, "length_s": 1, "counts": {"1": 1000000}, "mean_speed_kmh": {"1": 90}})")
          .ok());
}

// Issue #11.8: echoed input is quoted, escaped and cut: no line break, ESC, NUL or
// invalid UTF-8 reaches the message, and a long key gives a short message.
TEST(Records, EchoedInputIsEscapedAndTruncated) {
  const std::string nl =
      Err(R"({"time": 1, "length_s": 60, "counts": {"x\nnoisevsl control: forged": 1}})");
  EXPECT_EQ(nl.find('\n'), std::string::npos) << nl;
  EXPECT_THAT(nl, HasSubstr(R"("x\nnoisevsl control: forged")"));
  const std::string esc = Err(R"({"time": 1, "category": "\u001b[31mred", "speed_kmh": 90})");
  EXPECT_EQ(esc.find('\x1b'), std::string::npos) << esc;
  EXPECT_THAT(esc, HasSubstr(R"(\x1B[31mred)"));
  const std::string nul =
      Err(R"({"time": "2021-06-15T07:00:00\u0000", "category": "1", "speed_kmh": 90})");
  EXPECT_EQ(nul.find('\0'), std::string::npos);
  EXPECT_THAT(nul, HasSubstr(R"(\x00)"));
  const std::string long_key =
      Err(R"({"time": 1, "length_s": 60, "counts": {")" + std::string(60000, 'k') + R"(": 1}})");
  EXPECT_LT(long_key.size(), 300u) << long_key.substr(0, 300);
  EXPECT_THAT(long_key, HasSubstr("bytes)"));
  // CSV fields: NUL and invalid UTF-8 bytes are shown as \xHH.
  auto csv = CsvRecordParser::Create("time,category,speed_kmh");
  ASSERT_TRUE(csv.ok());
  ParseContext ctx;
  auto bad = csv->Parse(std::string("1,1,9\0\xff\x1b[2J", 11), &ctx);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr(R"("9\x00\xFF\x1B[2J")"));
  auto dup = CsvRecordParser::Create("time,category,speed_kmh,\"time\"");
  ASSERT_FALSE(dup.ok());
  EXPECT_THAT(dup.status().message(), HasSubstr("column \"time\" appears twice"));
}

// ---------------------------------------------------------------- LiveController
config::Scenario Paper() {
  auto s = config::LoadScenario("", Env::Default());
  EXPECT_TRUE(s.ok()) << s.status().message();
  return *s;
}

struct Harness {
  config::Scenario scenario = Paper();
  std::vector<IntervalResult> out;
  std::optional<LiveController> lc;
  std::vector<Rejection> rejected;
  explicit Harness(double timeout_s = 600, double interval_s = 60) {
    scenario.control.outage.timeout_s = timeout_s;
    scenario.control.interval_s = interval_s;
    auto r = LiveController::Create(scenario.acoustics, scenario.control,
                                    [this](const IntervalResult& x) { out.push_back(x); });
    EXPECT_TRUE(r.ok()) << r.status().message();
    lc.emplace(std::move(*r));
  }
  Status Passage(double t, acoustics::Category c = acoustics::Category::k1, double v = 100) {
    Record r;
    r.kind = RecordKind::kPassage;
    r.time_s = t;
    r.passage = {t, c, v};
    return Feed(r);
  }
  // Feeds a record; the status of the first record rejected by this call (this one or a
  // held one), OK if none.
  Status Feed(const Record& r) {
    auto rej = lc->Add(r, ++line);
    rejected.insert(rejected.end(), rej.begin(), rej.end());
    return rej.empty() ? Status::Ok() : rej.front().status;
  }
  Status Finish() {
    auto rej = lc->Finish();
    rejected.insert(rejected.end(), rej.begin(), rej.end());
    return rej.empty() ? Status::Ok() : rej.front().status;
  }
  std::int64_t line = 0;
  Status Aggregate(double start, int cars, int hgv, double len = 60) {
    Record r;
    r.kind = RecordKind::kAggregate;
    r.time_s = start;
    r.aggregate.start_s = start;
    r.aggregate.length_s = len;
    r.aggregate.count[0] = cars;
    r.aggregate.count[2] = hgv;
    r.aggregate.mean_speed_kmh[0] = 110;
    r.aggregate.mean_speed_kmh[2] = 85;
    return Feed(r);
  }
};

TEST(LiveController, IntervalsAlignedToMidnightDecidedWhenARecordPassesTheirEnd) {
  Harness h;
  ASSERT_TRUE(h.Passage(25230.5).ok());  // interval (25200, 25260]
  ASSERT_TRUE(h.Passage(25260).ok());    // exactly at the end: same interval
  EXPECT_TRUE(h.out.empty());
  ASSERT_TRUE(h.Passage(25260.25).ok());  // next interval: decides the first
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_EQ(h.out[0].end_s, 25260);
  EXPECT_EQ(h.out[0].start_s, 25200);
  EXPECT_EQ(h.out[0].decision.time_s, 25260);
  EXPECT_EQ(h.out[0].records, 2);
  EXPECT_EQ(h.out[0].counts[0], 2);
  EXPECT_TRUE(h.out[0].decision.data_ok);
  h.lc->Finish();  // last partial interval is decided at its nominal end
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_EQ(h.out[1].end_s, 25320);
  EXPECT_EQ(h.lc->stats().decisions, 2);
}

TEST(LiveController, GapsAreOutagesHoldThenFailsafeThenRecover) {
  Harness h(/*timeout_s=*/180);
  // Dense HGV-heavy traffic at noon so the controller steps down from stage 0.
  double t = 12 * 3600;
  for (int i = 0; i < 12 * 60; ++i, t += 1)
    ASSERT_TRUE(
        h.Passage(t + 0.5, i % 3 == 0 ? acoustics::Category::k3 : acoustics::Category::k1, 110)
            .ok());
  const int active_before = h.out.back().decision.active_stage;
  const std::size_t n_before = h.out.size();
  // 5 intervals without any record, then data again: the first record after the gap is
  // held until the next one confirms the jump.
  ASSERT_TRUE(h.Passage(t + 5 * 60 + 0.5).ok());
  ASSERT_EQ(h.out.size(), n_before);
  ASSERT_TRUE(h.Passage(t + 5 * 60 + 1.5).ok());
  ASSERT_EQ(h.out.size(), n_before + 6);  // the last data interval + 5 missing
  std::vector<const IntervalResult*> missing;
  for (std::size_t i = n_before + 1; i < h.out.size(); ++i) missing.push_back(&h.out[i]);
  for (const auto* m : missing) EXPECT_FALSE(m->decision.data_ok);
  EXPECT_EQ(missing[0]->decision.reason, control::Reason::kNoDataHold);
  EXPECT_EQ(missing[1]->decision.reason, control::Reason::kNoDataHold);
  EXPECT_EQ(missing[0]->decision.active_stage, h.out[n_before].decision.active_stage);
  EXPECT_EQ(missing.back()->decision.reason, control::Reason::kFailsafe);
  EXPECT_EQ(missing.back()->decision.active_stage, h.scenario.control.outage.failsafe_stage);
  h.lc->Finish();
  EXPECT_TRUE(h.out.back().decision.data_ok);
  EXPECT_EQ(h.out.back().decision.reason, control::Reason::kRecovered);
  EXPECT_EQ(h.lc->stats().missing_intervals, 5);
  (void)active_before;
}

TEST(LiveController, BackwardsTimeRejectedStateUnchanged) {
  Harness h;
  ASSERT_TRUE(h.Passage(1000).ok());
  ASSERT_TRUE(h.Passage(1030).ok());  // interval (1020, 1080]: decides (960, 1020]
  ASSERT_EQ(h.out.size(), 1u);
  Status st = h.Passage(1019);  // in the decided interval
  EXPECT_FALSE(st.ok());
  EXPECT_THAT(st.message(),
              HasSubstr("time goes backwards: 1019 s is in an interval already decided"));
  EXPECT_EQ(h.lc->stats().backwards, 1);
  EXPECT_EQ(h.lc->stats().passages, 2);
  EXPECT_TRUE(h.Passage(1021).ok())
      << "earlier than the latest record but in the open interval: fine";
  ASSERT_TRUE(h.Finish().ok());
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_EQ(h.out[0].records, 1);
  EXPECT_EQ(h.out[1].records, 2);
}

TEST(LiveController, MixedKindsRejected) {
  Harness h;
  ASSERT_TRUE(h.Passage(1000).ok());
  EXPECT_THAT(h.Aggregate(1000, 3, 1).message(), HasSubstr("do not mix"));
  EXPECT_EQ(h.lc->stats().mixed_kind, 1);
  EXPECT_TRUE(h.out.empty());
}

// Issue #11.3: one record far ahead must cost that record only — not thousands of outage
// decisions and then every real record rejected as "time goes backwards". The decisions
// with the bad record are exactly those without it, wherever it sits in the stream.
struct BadTime {
  const char* name;
  double offset_s;  // added to the time of the record it replaces
  int position;     // index in the stream (0: first, -1: last)
};

class OneBadTimestamp : public ::testing::TestWithParam<BadTime> {};

std::vector<IntervalResult> RunPassages(const std::vector<double>& times, Harness* h) {
  for (double t : times) (void)h->Passage(t);
  (void)h->Finish();
  return h->out;
}

TEST_P(OneBadTimestamp, CostsOnlyThatRecord) {
  std::vector<double> good;
  for (double t = 25205; t < 25205 + 900; t += 10) good.push_back(t);
  std::vector<double> bad = good;
  const std::size_t pos =
      GetParam().position < 0 ? bad.size() : static_cast<std::size_t>(GetParam().position);
  bad.insert(bad.begin() + static_cast<std::ptrdiff_t>(pos),
             (pos < good.size() ? good[pos] : good.back()) + GetParam().offset_s);
  Harness ref, h;
  const auto want = RunPassages(good, &ref);
  const auto got = RunPassages(bad, &h);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[i].end_s, want[i].end_s);
    EXPECT_EQ(got[i].records, want[i].records);
    EXPECT_EQ(got[i].decision.active_stage, want[i].decision.active_stage);
    EXPECT_EQ(got[i].decision.data_ok, want[i].decision.data_ok);
  }
  EXPECT_EQ(h.lc->stats().passages, static_cast<std::int64_t>(good.size()));
  EXPECT_EQ(h.lc->stats().too_far_ahead + h.lc->stats().backwards, 1);
  ASSERT_EQ(h.rejected.size(), 1u);
  EXPECT_EQ(h.rejected[0].line, static_cast<std::int64_t>(pos) + 1)
      << "the message names the bad line";
  EXPECT_EQ(h.lc->stats().missing_intervals, 0);
}

INSTANTIATE_TEST_SUITE_P(LiveController, OneBadTimestamp,
                         ::testing::Values(BadTime{"SixDaysAheadMidStream", 6 * 86400.0, 40},
                                           BadTime{"TwoHoursAhead", 7200, 40},
                                           BadTime{"PastTheNextInterval", 125, 40},
                                           BadTime{"SixDaysAheadFirst", 6 * 86400.0, 0},
                                           BadTime{"SixHoursBehindFirst", -6 * 3600.0, 0},
                                           BadTime{"SixDaysAheadLast", 6 * 86400.0, -1},
                                           BadTime{"SecondRecordAhead", 86400, 1}),
                         [](const ::testing::TestParamInfo<BadTime>& info) {
                           return std::string(info.param.name);
                         });

// A real gap: the record after it is held until the next one confirms it, then the
// intervals of the gap are outages (hold, then failsafe) and the stream goes on.
TEST(LiveController, ConfirmedJumpIsAnOutage) {
  Harness h(/*timeout_s=*/180);
  ASSERT_TRUE(h.Passage(25230).ok());
  ASSERT_TRUE(h.Passage(25240).ok());
  ASSERT_TRUE(h.Passage(25240 + 3 * 86400.0).ok());  // held: nothing decided yet
  EXPECT_TRUE(h.out.empty());
  ASSERT_TRUE(h.Passage(25250 + 3 * 86400.0).ok());  // confirms it
  ASSERT_EQ(h.out.size(), 3u * 1440u);
  EXPECT_TRUE(h.out[0].decision.data_ok);
  EXPECT_FALSE(h.out[1].decision.data_ok);
  EXPECT_EQ(h.lc->stats().too_far_ahead, 0);
  EXPECT_EQ(h.lc->stats().passages, 4);
  ASSERT_TRUE(h.Finish().ok());
  EXPECT_EQ(h.out.back().decision.reason, control::Reason::kRecovered);
}

// A record that would jump is held; if nothing follows it the end of input rejects it.
TEST(LiveController, UnconfirmedJumpAtEndOfInputIsRejected) {
  Harness h;
  ASSERT_TRUE(h.Passage(25230).ok());
  ASSERT_TRUE(h.Passage(25240).ok());
  ASSERT_TRUE(h.Passage(30000).ok());
  const Status st = h.Finish();
  EXPECT_THAT(st.message(), HasSubstr("time jumps 4760 s ahead of 25240 s"));
  EXPECT_THAT(st.message(), HasSubstr("no record follows it (end of input)"));
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_EQ(h.out[0].end_s, 25260);
}

// Issue #11.13: hourly aggregates with 60 s intervals fill every interval they cover
// (flow = the hourly rate), so the controller never counts them as outages.
TEST(LiveController, LongAggregatesAreSpreadOverTheIntervalsTheyCover) {
  Harness h;
  for (int hour = 7; hour < 10; ++hour)
    ASSERT_TRUE(h.Aggregate(hour * 3600.0, 3000, 120, 3600).ok());
  ASSERT_TRUE(h.Finish().ok());
  ASSERT_EQ(h.out.size(), 121u);  // (07:59, 08:00] .. (09:59, 10:00]
  EXPECT_EQ(h.lc->stats().missing_intervals, 0);
  for (const auto& r : h.out) {
    EXPECT_TRUE(r.decision.data_ok);
    EXPECT_EQ(r.counts[0], 50);  // 3000 per hour = 50 per minute
    EXPECT_EQ(r.counts[2], 2);
  }
  EXPECT_NE(h.out.back().decision.reason, control::Reason::kFailsafe);
}

TEST(LiveController, AggregatesOfOneAndAHalfIntervalsArePro_Rata) {
  Harness h;
  // [0, 90) and [90, 180): (60, 120] gets a third of each, (120, 180] two thirds of the second.
  ASSERT_TRUE(h.Aggregate(0, 90, 0, 90).ok());
  ASSERT_TRUE(h.Aggregate(90, 180, 0, 90).ok());
  ASSERT_TRUE(h.Finish().ok());
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_EQ(h.out[0].end_s, 120);
  EXPECT_EQ(h.out[0].counts[0], 30 + 60);
  EXPECT_EQ(h.out[0].records, 2);
  EXPECT_EQ(h.out[1].counts[0], 120);
}

// A traffic state that is not finite (an aggregate of 10^6 vehicles in 1e-300 s built
// past the parser, whose bound is 1 s) must never pick a less restrictive stage: the
// interval is decided as without data (the active stage is held).
TEST(LiveController, NonFiniteFlowIsNoDataNeverTheLeastRestrictiveStage) {
  Harness h;
  for (int m = 0; m < 30; ++m) ASSERT_TRUE(h.Aggregate(12 * 3600.0 + m * 60, 60, 30).ok());
  const int active = h.out.back().decision.active_stage;
  ASSERT_GT(active, 0) << "dense traffic: the controller is restrictive";
  Record r;
  r.kind = RecordKind::kAggregate;
  r.time_s = r.aggregate.start_s = 12 * 3600.0 + 30 * 60 + 60 - 1e-300;
  r.aggregate.length_s = 1e-300;
  r.aggregate.count[0] = 1000000;
  r.aggregate.mean_speed_kmh[0] = 100;
  ASSERT_TRUE(h.Feed(r).ok());
  ASSERT_TRUE(h.Aggregate(12 * 3600.0 + 31 * 60, 60, 30).ok());
  const IntervalResult& x = h.out.back();
  EXPECT_FALSE(x.decision.data_ok);
  EXPECT_GE(x.decision.active_stage, active);
  EXPECT_EQ(h.lc->stats().non_finite, 1);
}

// The stall watchdog (AdvanceTo) decides the intervals up to the given stream time; a
// record that then falls in them is rejected as backwards; later ones go on.
TEST(LiveController, AdvanceToDecidesOutagesAndRejectsRecordsForThem) {
  Harness h(/*timeout_s=*/120);
  EXPECT_EQ(h.lc->AdvanceTo(99999), 0) << "no stream yet";
  ASSERT_TRUE(h.Passage(25230).ok());
  ASSERT_TRUE(h.Passage(25240).ok());
  EXPECT_EQ(h.lc->AdvanceTo(25230 + 200), 3);  // (25200,25260] with data, 2 missing
  ASSERT_EQ(h.out.size(), 3u);
  EXPECT_TRUE(h.out[0].decision.data_ok);
  EXPECT_EQ(h.out[2].decision.reason, control::Reason::kFailsafe);
  EXPECT_THAT(h.Passage(25300).message(), HasSubstr("already decided (up to 25380 s"));
  EXPECT_TRUE(h.Passage(25390).ok());
  ASSERT_TRUE(h.Finish().ok());
  EXPECT_EQ(h.out.back().decision.reason, control::Reason::kRecovered);
  EXPECT_EQ(h.lc->stats().watchdog_decisions, 3);
}

// ---------------------------------------------------------------- LineSplitter
std::vector<std::string> Split(const std::vector<std::string>& chunks, std::size_t max) {
  LineSplitter sp(max);
  std::vector<std::string> got;
  auto on = [&](const InputLine& l) {
    got.push_back(l.too_long ? fmt::format("<{} bytes, line {}>", l.bytes, l.number)
                             : std::string(l.text));
    return true;
  };
  for (const auto& c : chunks) EXPECT_TRUE(sp.Feed(c, on));
  EXPECT_TRUE(sp.Finish(on));
  return got;
}

TEST(LineSplitter, LinesAcrossChunksLongLinesSkippedWithTheirLength) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Split({"ab\ncd", "ef\n", "g"}, 8), (V{"ab", "cdef", "g"}));
  EXPECT_EQ(Split({"12345678\n123456789\nok\n"}, 8), (V{"12345678", "<9 bytes, line 2>", "ok"}));
  EXPECT_EQ(Split({"1234", "5678", "9", "\nok"}, 8), (V{"<9 bytes, line 1>", "ok"}));
  EXPECT_EQ(Split({std::string(100, 'x')}, 8), (V{"<100 bytes, line 1>"}))
      << "no newline at the end";
  EXPECT_EQ(Split({"a\r\n\n"}, 8), (V{"a\r", ""}));
  EXPECT_EQ(Split({}, 8), V{});
}

TEST(LineSplitter, StopsWhenTheCallbackSaysSo) {
  LineSplitter sp(8);
  int n = 0;
  EXPECT_FALSE(sp.Feed("a\nb\nc\n", [&](const InputLine&) { return ++n < 2; }));
  EXPECT_EQ(n, 2);
}

TEST(LiveController, AggregatesInAnIntervalAreCombined) {
  Harness h;
  ASSERT_TRUE(h.Aggregate(0, 10, 2, 30).ok());   // ends 30: interval (0, 60]
  ASSERT_TRUE(h.Aggregate(30, 20, 0, 30).ok());  // ends 60: same interval
  ASSERT_TRUE(h.Aggregate(60, 5, 5, 60).ok());   // ends 120: decides (0, 60]
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_EQ(h.out[0].counts[0], 30);
  EXPECT_EQ(h.out[0].counts[2], 2);
  EXPECT_EQ(h.out[0].records, 2);
}

TEST(LiveController, MissingPeriodMeanIsAnError) {
  config::Scenario s = Paper();
  s.control.target.periods[1].mean_level_dba.reset();
  auto r = LiveController::Create(s.acoustics, s.control, [](const IntervalResult&) {});
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("control.target.periods[1].mean_level_dba"));
}

TEST(Output, JsonLineHasTheAgreedFields) {
  Harness h;
  ASSERT_TRUE(h.Passage(3600 * 8 + 1).ok());
  h.lc->Finish();
  ASSERT_EQ(h.out.size(), 1u);
  auto j = nlohmann::json::parse(IntervalJson(h.out[0], h.scenario.control));
  for (const char* key :
       {"time", "clock", "period", "indicator_dba", "target_dba", "desired_stage", "active_stage",
        "persistence_count", "limits_kmh", "data", "reason", "counts"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["clock"], "08:01:00");
  EXPECT_EQ(j["period"], "day");
  EXPECT_EQ(j["indicator_dba"].size(), 5u);
  EXPECT_EQ(j["limits_kmh"]["pass"], 100);
  EXPECT_EQ(j["data"], "ok");
  EXPECT_EQ(ClockText(86400 + 3661.9), "01:01:01");
}

// ---------------------------------------------------------------- the program
struct ProcResult {
  int exit_code = -1;
  std::string out;
};

ProcResult RunShell(const std::string& cmd) {
  ProcResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A file of this program's tests, in one temporary folder removed at exit.
std::string TempPath(const std::string& name) {
  static const test::TempDir dir("live");
  return dir.File(name);
}

// A recorded day: 60 s aggregates from a diurnal shape (two peaks, HGV share higher at
// night), deterministic pseudo-random fluctuation, and a 20-minute detector outage.
std::vector<traffic::Aggregate> DiurnalDay() {
  std::vector<traffic::Aggregate> day;
  std::uint64_t lcg = 12345;
  auto uniform = [&] {
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(lcg >> 11) / 9007199254740992.0;
  };
  for (int minute = 0; minute < 24 * 60; ++minute) {
    const double h = minute / 60.0;
    if (h >= 10.0 && h < 10.0 + 20.0 / 60) continue;  // outage 10:00–10:20
    const double total_vph = 300 + 3200 * std::exp(-std::pow((h - 8) / 1.5, 2)) +
                             2800 * std::exp(-std::pow((h - 17) / 2.0, 2)) +
                             1500 * std::exp(-std::pow((h - 13) / 4.0, 2));
    const double hgv_share = (h < 5 || h >= 22) ? 0.30 : 0.12;  // higher at night
    const double per_min = total_vph / 60 * (0.8 + 0.4 * uniform());
    traffic::Aggregate a;
    a.start_s = minute * 60.0;
    a.length_s = 60;
    a.count[0] = static_cast<int>(std::lround(per_min * (1 - hgv_share) * 0.97));
    a.count[1] = static_cast<int>(std::lround(per_min * hgv_share * 0.3));
    a.count[2] = static_cast<int>(std::lround(per_min * hgv_share * 0.7));
    a.count[4] = uniform() < 0.1 ? 1 : 0;
    a.mean_speed_kmh = {std::round((105 + 15 * uniform()) * 10) / 10, 84.5,
                        std::round((80 + 8 * uniform()) * 10) / 10, 0,
                        std::round((110 + 20 * uniform()) * 10) / 10};
    for (int m = 0; m < acoustics::kCategories; ++m) {
      if (a.count[m] == 0) a.mean_speed_kmh[m] = 0;
    }
    day.push_back(a);
  }
  return day;
}

std::string AggregateLine(const traffic::Aggregate& a) {
  std::ostringstream s;
  s << R"({"time": )" << a.start_s << R"(, "length_s": )" << a.length_s << R"(, "counts": {)";
  std::ostringstream speeds;
  bool first = true;
  for (acoustics::Category c : acoustics::kAllCategories) {
    const int m = acoustics::Index(c);
    s << (m ? ", " : "") << '"' << acoustics::CategoryName(c) << "\": " << a.count[m];
    if (a.count[m] > 0) {
      speeds << (first ? "" : ", ") << '"' << acoustics::CategoryName(c)
             << "\": " << a.mean_speed_kmh[m];
      first = false;
    }
  }
  s << R"(}, "mean_speed_kmh": {)" << speeds.str() << "}}";
  return s.str();
}

double JsonNum(const nlohmann::json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

TEST(Replay, ProgramDecisionsEqualTheLibrarysLineByLine) {
  const auto day = DiurnalDay();
  const std::string in = TempPath("replay.jsonl");
  {
    std::ofstream f(in);
    for (const auto& a : day) f << AggregateLine(a) << '\n';
  }
  const std::string cfg = std::string(NOISEVSL_SOURCE_DIR) + "/configs/paper.toml";
  const ProcResult pr = RunShell(std::string(NOISEVSL_BINARY) + " control --config " + cfg + " < " +
                                 in + " 2>/dev/null");
  ASSERT_EQ(pr.exit_code, 0);

  // The library, driven directly with the same states.
  auto scenario = config::LoadScenario(cfg, Env::Default());
  ASSERT_TRUE(scenario.ok());
  auto model =
      acoustics::EmissionModel::Create(scenario->acoustics.coefficients, scenario->acoustics.road);
  ASSERT_TRUE(model.ok());
  auto target = control::TargetProfile::Create(scenario->control.target, {});
  ASSERT_TRUE(target.ok());
  auto ctl = control::Controller::Create(scenario->control, *model, std::move(*target), 0);
  ASSERT_TRUE(ctl.ok());
  std::vector<control::Decision> expected;
  double next_end = day.front().start_s + 60;
  for (const auto& a : day) {
    const double end = a.start_s + a.length_s;
    for (; next_end < end; next_end += 60) expected.push_back(ctl->DecideNoData(next_end));
    expected.push_back(ctl->Decide(traffic::StateFromAggregate(a), end));
    next_end = end + 60;
  }

  std::istringstream lines(pr.out);
  std::string line;
  std::size_t i = 0;
  int stage_changes = 0, failsafe = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(i, expected.size());
    const auto j = nlohmann::json::parse(line);
    const control::Decision& d = expected[i];
    SCOPED_TRACE("line " + std::to_string(i + 1) + ": " + line);
    ASSERT_EQ(j["time"].get<double>(), d.time_s);
    ASSERT_EQ(j["desired_stage"].get<int>(), d.desired_stage);
    ASSERT_EQ(j["active_stage"].get<int>(), d.active_stage);
    ASSERT_EQ(j["persistence_count"].get<int>(), d.persistence_count);
    ASSERT_EQ(j["reason"].get<std::string>(), control::ReasonName(d.reason));
    ASSERT_EQ(j["data"].get<std::string>(), d.data_ok ? "ok" : "missing");
    ASSERT_EQ(j["target_dba"].get<double>(), d.target_dba);
    ASSERT_EQ(j["limits_kmh"]["pass"].get<double>(), d.limits.pass_kmh);
    ASSERT_EQ(j["limits_kmh"]["hgv"].get<double>(), d.limits.hgv_kmh);
    ASSERT_EQ(j["indicator_dba"].size(), static_cast<std::size_t>(d.num_stages));
    for (int k = 0; k < d.num_stages; ++k) {
      const double want = d.indicator_dba[static_cast<std::size_t>(k)];
      const double got = JsonNum(j["indicator_dba"][static_cast<std::size_t>(k)]);
      if (std::isfinite(want)) {
        ASSERT_EQ(got, want) << "stage " << k;
      } else {
        ASSERT_TRUE(std::isnan(got));
      }
    }
    if (d.active_stage != d.previous_stage) ++stage_changes;
    if (d.reason == control::Reason::kFailsafe) ++failsafe;
    ++i;
  }
  EXPECT_EQ(i, expected.size());
  EXPECT_EQ(i, 24u * 60u);
  // The replay exercises the controller: it moves, and the outage reached the failsafe.
  EXPECT_GT(stage_changes, 2);
  EXPECT_GT(failsafe, 0);
  std::filesystem::remove(in);
}

// The same recorded day as CSV (--input csv; columns in another order, an extra column,
// empty counts for zero) gives byte for byte the decisions of the JSON lines.
TEST(Program, CsvInputDecidesExactlyAsJsonLines) {
  const auto day = DiurnalDay();
  const std::string jsonl = TempPath("same.jsonl"), csv = TempPath("same.csv");
  {
    std::ofstream j(jsonl), c(csv);
    c << "station,count_1,count_2,count_3,count_4a,count_4b,time,length_s,mean_speed_kmh_1,mean_"
         "speed_kmh_2,"
         "mean_speed_kmh_3,mean_speed_kmh_4a,mean_speed_kmh_4b\n";
    for (const auto& a : day) {
      j << AggregateLine(a) << '\n';
      c << "\"A4, km 12\"";
      for (int m = 0; m < acoustics::kCategories; ++m) {
        c << ',';
        if (a.count[m] > 0) c << a.count[m];
      }
      c << ',' << a.start_s << ',' << a.length_s;
      for (int m = 0; m < acoustics::kCategories; ++m) {
        c << ',';
        if (a.count[m] > 0) c << a.mean_speed_kmh[m];
      }
      c << '\n';
    }
  }
  const std::string bin = NOISEVSL_BINARY;
  const ProcResult from_json = RunShell(bin + " control < " + jsonl + " 2>/dev/null");
  const ProcResult from_csv = RunShell(bin + " control --input csv < " + csv + " 2>/dev/null");
  ASSERT_EQ(from_json.exit_code, 0);
  ASSERT_EQ(from_csv.exit_code, 0);
  EXPECT_EQ(std::count(from_csv.out.begin(), from_csv.out.end(), '\n'), 24 * 60);
  EXPECT_EQ(from_csv.out, from_json.out);
  std::filesystem::remove(jsonl);
  std::filesystem::remove(csv);
}

TEST(Program, CsvBadHeaderOneMessageExitTwo) {
  const std::string in = TempPath("bad_header.csv");
  { std::ofstream(in) << "\ntime;speed\n1;90\n"; }
  const ProcResult r =
      RunShell(std::string(NOISEVSL_BINARY) + " control --input csv < " + in + " 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("noisevsl control: stdin:2: header: expected passage columns"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const std::string rows = TempPath("bad_row.csv");
  { std::ofstream(rows) << "time,category,speed_kmh\n100,1,90\n130,1,fast\n160,1,90\n"; }
  const ProcResult lax = RunShell(std::string(NOISEVSL_BINARY) + " control --input csv < " + rows +
                                  " 2>&1 >/dev/null");
  EXPECT_EQ(lax.exit_code, 0);
  EXPECT_THAT(
      lax.out,
      HasSubstr(
          "stdin:3: speed_kmh: expected a number in [0, 400], got \"fast\" (record skipped)"));
  EXPECT_THAT(
      lax.out,
      HasSubstr("3 records (2 passages, 0 aggregates, 0 heartbeats), 1 rejected (1 malformed"));
  std::filesystem::remove(in);
  std::filesystem::remove(rows);
}

TEST(Program, StrictExitsTwoOnMalformedLine) {
  const std::string in = TempPath("strict.jsonl");
  {
    std::ofstream f(in);
    f << R"({"time": 100, "category": "1", "speed_kmh": 90})"
      << "\n"
      << "oops\n"
      << R"({"time": 200, "category": "1", "speed_kmh": 90})"
      << "\n";
  }
  const std::string bin = NOISEVSL_BINARY;
  ProcResult lax = RunShell(bin + " control < " + in + " 2>&1");
  EXPECT_EQ(lax.exit_code, 0);
  EXPECT_THAT(lax.out, HasSubstr("stdin:2: not a JSON object"));
  EXPECT_THAT(lax.out, HasSubstr("1 malformed"));
  ProcResult strict = RunShell(bin + " control --strict < " + in + " 2>&1");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_THAT(strict.out, HasSubstr("stdin:2:"));
  std::filesystem::remove(in);
}

TEST(Program, BadConfigExitsTwo) {
  const std::string cfg = TempPath("bad.toml");
  { std::ofstream(cfg) << "[control]\nwindow_s = 0\n"; }
  ProcResult r =
      RunShell(std::string(NOISEVSL_BINARY) + " control --config " + cfg + " < /dev/null 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("control.window_s"));
  std::filesystem::remove(cfg);
}

TEST(Program, ClosedStdoutPipeEndsQuietlyWithExitThree) {
  const auto day = DiurnalDay();
  const std::string in = TempPath("pipe.jsonl");
  {
    std::ofstream f(in);
    for (const auto& a : day) f << AggregateLine(a) << '\n';
  }
  const std::string err = TempPath("pipe.err");
  ProcResult r = RunShell("bash -c '" + std::string(NOISEVSL_BINARY) + " control < " + in + " 2>" +
                          err + " | head -n 1 >/dev/null; echo ${PIPESTATUS[0]}'");
  EXPECT_EQ(r.out, "3\n");
  EXPECT_EQ(test::ReadFile(err), "");
  std::filesystem::remove(in);
  std::filesystem::remove(err);
}

}  // namespace
}  // namespace noisevsl::live
