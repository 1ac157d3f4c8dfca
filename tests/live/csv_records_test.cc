#include "noisevsl/live/csv_records.h"  // first: the header compiles alone

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace noisevsl::live {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

CsvRecordParser Header(std::string_view h) {
  auto p = CsvRecordParser::Create(h);
  EXPECT_TRUE(p.ok()) << h << ": " << p.status().message();
  return std::move(p).value();
}

std::string HeaderErr(std::string_view h) {
  auto p = CsvRecordParser::Create(h);
  EXPECT_FALSE(p.ok()) << h;
  return p.ok() ? "" : p.status().message();
}

std::string RowErr(const CsvRecordParser& p, std::string_view row) {
  ParseContext ctx;
  auto r = p.Parse(row, &ctx);
  EXPECT_FALSE(r.ok()) << row;
  return r.ok() ? "" : r.status().message();
}

TEST(SplitCsvLine, QuotesBlanksAndEmptyFields) {
  auto f = SplitCsvLine(R"( a ,"b,c", "say ""hi""" ,,)", ',');
  ASSERT_TRUE(f.ok()) << f.status().message();
  EXPECT_THAT(*f, ElementsAre("a", "b,c", "say \"hi\"", "", ""));
  auto semi = SplitCsvLine("1;2;\"3;4\"", ';');
  ASSERT_TRUE(semi.ok());
  EXPECT_THAT(*semi, ElementsAre("1", "2", "3;4"));
  EXPECT_THAT(SplitCsvLine("a,\"b", ',').status().message(),
              HasSubstr("field 2: the quote at column 3 does not close"));
  EXPECT_THAT(SplitCsvLine("\"a\"x,b", ',').status().message(),
              HasSubstr("field 1: text after the closing quote"));
}

TEST(CsvRecords, PassagesIsoAndNumericTimesHeartbeatsExtraColumns) {
  const auto p = Header("lane,time,category,speed_kmh,heartbeat");
  EXPECT_EQ(p.layout(), RecordKind::kPassage);
  ParseContext ctx;
  auto a = p.Parse("2,2021-06-15T07:00:30,2,80.5,", &ctx);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->kind, RecordKind::kPassage);
  EXPECT_EQ(a->time_s, 7 * 3600 + 30);
  EXPECT_EQ(a->passage.time_s, a->time_s);
  EXPECT_EQ(a->passage.category, acoustics::Category::k2);
  EXPECT_EQ(a->passage.speed_kmh, 80.5);
  auto b = p.Parse("1,2021-06-16 00:00:01.5,4b,0,0", &ctx);  // day 2; "0": no heartbeat
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->time_s, 86400 + 1.5);
  EXPECT_EQ(b->passage.category, acoustics::Category::k4b);
  auto hb = p.Parse("1,90000,,,true", &ctx);
  ASSERT_TRUE(hb.ok()) << hb.status().message();
  EXPECT_EQ(hb->kind, RecordKind::kHeartbeat);
  EXPECT_EQ(hb->time_s, 90000);
}

TEST(CsvRecords, AggregatesAnyCategorySubsetSemicolonsQuotes) {
  const auto p =
      Header("\"mean_speed_kmh_1\";\"time\";length_s;count_1;count_3;mean_speed_kmh_3;station");
  EXPECT_EQ(p.layout(), RecordKind::kAggregate);
  EXPECT_EQ(p.delimiter(), ';');
  ParseContext ctx;
  auto r = p.Parse("95.1;25200;60;30;2;81.0;\"A4; km 12\"", &ctx);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->kind, RecordKind::kAggregate);
  EXPECT_EQ(r->aggregate.start_s, 25200);
  EXPECT_EQ(r->aggregate.length_s, 60);
  EXPECT_EQ(r->aggregate.count[0], 30);
  EXPECT_EQ(r->aggregate.count[1], 0);  // no column: 0
  EXPECT_EQ(r->aggregate.count[2], 2);
  EXPECT_EQ(r->aggregate.mean_speed_kmh[0], 95.1);
  EXPECT_EQ(r->aggregate.mean_speed_kmh[2], 81.0);
  EXPECT_EQ(r->OrderTime(), 25260);
  // An empty count is 0, and then the speed may be empty too.
  auto quiet = p.Parse(";25260;60;0;;;x", &ctx);
  ASSERT_TRUE(quiet.ok()) << quiet.status().message();
  EXPECT_EQ(quiet->aggregate.count[0], 0);
}

// Spreadsheet exports: a byte order mark, ';' with decimal commas (the comma cannot be a
// delimiter there); ',' files keep the decimal point only.
TEST(CsvRecords, ByteOrderMarkAndDecimalCommaWithSemicolons) {
  const auto p = Header("\xEF\xBB\xBFtime;category;speed_kmh");
  ParseContext ctx;
  auto r = p.Parse("25230,5;1;97,2", &ctx);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->time_s, 25230.5);
  EXPECT_EQ(r->passage.speed_kmh, 97.2);
  const auto a = Header("time;length_s;count_1;mean_speed_kmh_1");
  EXPECT_THAT(RowErr(a, "1;60;1,0;90"), HasSubstr("count_1: expected an integer"));
  const auto c = Header("time,category,speed_kmh");
  EXPECT_THAT(RowErr(c, "1,1,\"97,2\""),
              HasSubstr("speed_kmh: expected a number in [0, 400], got \"97,2\""));
}

TEST(CsvRecords, HeaderErrorsSayWhatIsMissing) {
  EXPECT_THAT(HeaderErr("category,speed_kmh"), HasSubstr("header: no \"time\" column"));
  EXPECT_THAT(HeaderErr("time,speed"),
              HasSubstr("expected passage columns \"time,category,speed_kmh\""));
  EXPECT_THAT(HeaderErr("time,category"), HasSubstr("need a \"speed_kmh\" column"));
  EXPECT_THAT(HeaderErr("time,count_1,mean_speed_kmh_1"), HasSubstr("need a \"length_s\" column"));
  EXPECT_THAT(HeaderErr("time,category,speed_kmh,count_1,length_s"),
              HasSubstr("a stream is one or the other"));
  EXPECT_THAT(HeaderErr("time,time,category,speed_kmh"),
              HasSubstr("column \"time\" appears twice (columns 1 and 2)"));
  EXPECT_THAT(HeaderErr("time,length_s,count_1,mean_speed_kmh_2"),
              HasSubstr("\"mean_speed_kmh_2\" without \"count_2\""));
  EXPECT_THAT(HeaderErr("time,\"category"), HasSubstr("header: field 2: the quote"));
}

TEST(CsvRecords, RowErrorsNameTheColumn) {
  const auto p = Header("time,category,speed_kmh,heartbeat");
  EXPECT_THAT(RowErr(p, "1,1,90"), HasSubstr("expected 4 fields as in the header, got 3"));
  EXPECT_THAT(RowErr(p, ",1,90,"), HasSubstr("time: missing value"));
  EXPECT_THAT(RowErr(p, "-1,1,90,"), HasSubstr("time: expected seconds since local midnight"));
  EXPECT_THAT(RowErr(p, "07:00,1,90,"), HasSubstr("time: expected an ISO-8601 local time"));
  EXPECT_THAT(RowErr(p, "1,5,90,"),
              HasSubstr("category: expected a CNOSSOS category 1, 2, 3, 4a or 4b, got \"5\""));
  EXPECT_THAT(RowErr(p, "1,,90,"), HasSubstr("category: missing value"));
  EXPECT_THAT(RowErr(p, "1,1,,"), HasSubstr("speed_kmh: missing value"));
  EXPECT_THAT(RowErr(p, "1,1,-3,"),
              HasSubstr("speed_kmh: expected a number in [0, 400], got \"-3\""));
  EXPECT_THAT(RowErr(p, "1,1,nan,"),
              HasSubstr("speed_kmh: expected a number in [0, 400], got \"nan\""));
  EXPECT_THAT(RowErr(p, "1,1,90 km/h,"), HasSubstr("got \"90 km/h\""));
  EXPECT_THAT(RowErr(p, "1,1,90,yes"), HasSubstr("heartbeat: expected 1, true, 0, false or empty"));
  EXPECT_THAT(RowErr(p, "1,1,90,1"),
              HasSubstr("a heartbeat row has an empty category and speed_kmh"));
  const auto a = Header("time,length_s,count_1,mean_speed_kmh_1,count_2");
  EXPECT_THAT(RowErr(a, "1,0,1,90,"),
              HasSubstr("length_s: expected a number in [1, 86400], got \"0\""));
  EXPECT_THAT(RowErr(a, "1,60,2.5,90,"),
              HasSubstr("count_1: expected an integer in [0, 1000000], got \"2.5\""));
  EXPECT_THAT(RowErr(a, "1,60,3,,"),
              HasSubstr("mean_speed_kmh_1: missing value (count_1 = 3 > 0)"));
  EXPECT_THAT(RowErr(a, "1,60,0,,4"),
              HasSubstr("mean_speed_kmh_2: no such column (count_2 = 4 > 0)"));
  EXPECT_THAT(RowErr(a, "1,60,3,401,"),
              HasSubstr("mean_speed_kmh_1: expected a number in [0, 400]"));
  EXPECT_THAT(RowErr(a, "31622399,60,0,,"),
              HasSubstr("aggregate ends more than 366 days after day 1"));
}

TEST(CsvRecords, RejectedRowDoesNotDefineDayOne) {
  const auto p = Header("time,category,speed_kmh");
  ParseContext ctx;
  EXPECT_FALSE(p.Parse("2021-06-10T07:00:00,x,1", &ctx).ok());
  EXPECT_FALSE(ctx.day1_days.has_value());
  ASSERT_TRUE(p.Parse("2021-06-15T07:00:00,1,90", &ctx).ok());
  auto before = p.Parse("2021-06-14T07:00:00,1,90", &ctx);
  ASSERT_FALSE(before.ok());
  EXPECT_THAT(before.status().message(), HasSubstr("before day 1"));
}

}  // namespace
}  // namespace noisevsl::live
