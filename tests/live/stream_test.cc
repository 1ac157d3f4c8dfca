// live::StreamRecords: the lines of a detector stream as `noisevsl control` and the fuzz
// targets take them (live/stream.h).
#include "noisevsl/live/stream.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "noisevsl/live/line_reader.h"

namespace noisevsl::live {
namespace {

using Kind = StreamLine::Kind;

// Every line of `text` through a LineSplitter (limit max_bytes) into one StreamRecords.
std::vector<StreamLine> TakeAll(const std::string& text, StreamFormat format,
                                std::size_t max_bytes = kMaxLineBytes) {
  StreamRecords records(format);
  LineSplitter splitter(max_bytes);
  std::vector<StreamLine> out;
  const LineSplitter::OnLine on_line = [&](const InputLine& l) {
    out.push_back(records.Take(l));
    return out.back().kind != Kind::kHeaderError;
  };
  if (splitter.Feed(text, on_line)) splitter.Finish(on_line);
  return out;
}

TEST(StreamRecords, JsonLinesSkipBlanksStripCrAndRejectBadLines) {
  const auto lines = TakeAll(
      "{\"time\": 10, \"category\": \"1\", \"speed_kmh\": 90}\r\n"
      "  \t\r\n"
      "{\"time\": 11, \"category\": \"9\", \"speed_kmh\": 90}\n"
      "{\"time\": 12, \"category\": \"2\", \"speed_kmh\": 80}",
      StreamFormat::kJsonLines);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].kind, Kind::kRecord);
  EXPECT_DOUBLE_EQ(lines[0].record.time_s, 10);
  EXPECT_EQ(lines[1].kind, Kind::kBlank);
  EXPECT_EQ(lines[2].kind, Kind::kMalformed);
  EXPECT_EQ(lines[2].error.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(lines[3].kind, Kind::kRecord);  // the stream goes on after a rejection
}

TEST(StreamRecords, CsvReadsTheFirstNonBlankLineAsItsHeader) {
  const auto lines = TakeAll("\n time,category,speed_kmh\n10,1,90\n11,2,x\n", StreamFormat::kCsv);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].kind, Kind::kBlank);
  EXPECT_EQ(lines[1].kind, Kind::kHeader);
  EXPECT_EQ(lines[2].kind, Kind::kRecord);
  EXPECT_EQ(lines[3].kind, Kind::kMalformed);
}

TEST(StreamRecords, AnUnreadableOrTooLongHeaderEndsTheStream) {
  auto bad = TakeAll("speed_kmh\n10\n", StreamFormat::kCsv);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].kind, Kind::kHeaderError);
  auto long_header = TakeAll(std::string(100, 'x') + "\n10,1,90\n", StreamFormat::kCsv, 50);
  ASSERT_EQ(long_header.size(), 1u);
  EXPECT_EQ(long_header[0].kind, Kind::kHeaderError);
  EXPECT_NE(long_header[0].error.message().find("header: line too long"), std::string::npos);
}

TEST(StreamRecords, ATooLongDataLineIsSkippedAndCounted) {
  const auto lines = TakeAll(std::string(100, 'x') +
                                 "\n{\"time\": 1, \"category\": \"1\", "
                                 "\"speed_kmh\": 90}\n",
                             StreamFormat::kJsonLines, 60);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].kind, Kind::kTooLong);
  EXPECT_NE(lines[0].error.message().find("line too long: 100 bytes"), std::string::npos);
  EXPECT_EQ(lines[1].kind, Kind::kRecord);
}

}  // namespace
}  // namespace noisevsl::live
