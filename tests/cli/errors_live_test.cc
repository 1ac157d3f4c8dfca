// Bad live detector streams through `noisevsl control --config configs/paper.toml`
// (docs/errors.md §4): each rejected record gives one stderr line naming stdin:<line> and
// the field, is skipped and counted; --strict stops with exit 2; gaps are outages (hold,
// then the failsafe stage); a full disk on stdout is exit 3 with a message.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "cli/errors_exec.h"

namespace noisevsl::errors_test {
namespace {

using ::testing::HasSubstr;

const std::string kPaper = std::string(NOISEVSL_SOURCE_DIR) + "/configs/paper.toml";

std::string Passage(double t, const char* cat = "1", double v = 95) {
  return nlohmann::json{{"time", t}, {"category", cat}, {"speed_kmh", v}}.dump() + "\n";
}

Proc Control(const std::string& input, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"control", "--config", kPaper};
  args.insert(args.end(), extra.begin(), extra.end());
  ExecOptions o;
  o.stdin_text = input;
  return Exec(args, o);
}

std::vector<nlohmann::json> Decisions(const std::string& out) {
  std::vector<nlohmann::json> d;
  std::size_t pos = 0;
  while (pos < out.size()) {
    const std::size_t nl = out.find('\n', pos);
    d.push_back(nlohmann::json::parse(out.substr(pos, nl - pos)));
    pos = nl == std::string::npos ? out.size() : nl + 1;
  }
  return d;
}

// Lenient mode: the bad line is reported with its number and skipped, the rest goes on.
struct BadLine {
  const char* name;
  std::string line;
  std::string message;  // after "noisevsl control: stdin:2: "
};

class LiveBadRecord : public ::testing::TestWithParam<BadLine> {};

TEST_P(LiveBadRecord, ReportedSkippedCountedExitZero) {
  const std::string input = Passage(25230) + GetParam().line + "\n" + Passage(25290);
  const Proc r = Control(input);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("noisevsl control: stdin:2: " + GetParam().message));
  EXPECT_THAT(r.err, HasSubstr("(record skipped)"));
  EXPECT_THAT(r.err, HasSubstr("3 records (2 passages, 0 aggregates, 0 heartbeats), 1 rejected"));
  EXPECT_EQ(Lines(r.err), 2) << "one message and the summary:\n" << r.err;
  EXPECT_EQ(Decisions(r.out).size(), 2u) << "the good records are still decided";
}

TEST_P(LiveBadRecord, StrictStopsWithExitTwoAfterTheDecisionsSoFar) {
  const std::string input = Passage(25230) + Passage(25290) + GetParam().line + "\n" + Passage(25350);
  const Proc r = Control(input, {"--strict"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("noisevsl control: stdin:3: "));
  EXPECT_THAT(r.err, HasSubstr("stopped (--strict)"));
  // The interval of the first record ended before the bad line: decided and flushed; the
  // open interval is not decided.
  EXPECT_EQ(Decisions(r.out).size(), 1u) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Errors, LiveBadRecord,
    ::testing::Values(
        BadLine{"Garbage", "oops", "not a JSON object"},
        BadLine{"TruncatedJson", R"({"time": 25260, "category": "1", "speed)", "not a JSON object"},
        BadLine{"JsonNaN", R"({"time": 25260, "category": "1", "speed_kmh": NaN})", "not a JSON object"},
        BadLine{"StringNaN", R"({"time": 25260, "category": "1", "speed_kmh": "nan"})", "speed_kmh: expected"},
        BadLine{"NegativeSpeed", R"({"time": 25260, "category": "1", "speed_kmh": -5})", "speed_kmh: expected"},
        BadLine{"NegativeCount", R"({"time": 25260, "length_s": 60, "counts": {"1": -3}})", "counts.1: expected an integer in [0, 1000000]"},
        BadLine{"UnknownCategory", R"({"time": 25260, "category": "7", "speed_kmh": 90})", "category"},
        BadLine{"MissingTime", R"({"category": "1", "speed_kmh": 90})", "time: missing key"},
        BadLine{"NegativeTime", R"({"time": -1, "category": "1", "speed_kmh": 90})", "time"},
        BadLine{"Backwards", R"({"time": 25000, "category": "1", "speed_kmh": 90})", "time goes backwards"},
        BadLine{"JumpOverAWeek", R"({"time": 900000, "category": "1", "speed_kmh": 90})", "time jumps 874770 s ahead of the previous record (more than 7 days)"},
        BadLine{"MixedKinds", R"({"time": 25260, "length_s": 60, "counts": {"1": 3}, "mean_speed_kmh": {"1": 90}})", ""}),
    [](const ::testing::TestParamInfo<BadLine>& info) { return std::string(info.param.name); });

// A long gap is an outage: hold, then the failsafe stage after control.outage.timeout_s
// (600 s), then "recovered" — no error, exit 0.
TEST(LiveStream, LongGapGoesToFailsafeThenRecovers) {
  const Proc r = Control(Passage(25230) + Passage(25230 + 1800));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = Decisions(r.out);
  ASSERT_EQ(d.size(), 31u) << r.out;
  int missing = 0, failsafe = 0;
  for (const auto& j : d) {
    missing += j.at("data") == "missing";
    if (j.at("reason") == "failsafe") {
      ++failsafe;
      EXPECT_EQ(j.at("active_stage"), 2);
    }
  }
  EXPECT_EQ(missing, 29);
  EXPECT_GT(failsafe, 0);
  EXPECT_EQ(d.back().at("reason"), "recovered");
  EXPECT_THAT(r.err, HasSubstr("31 decisions (29 without data)"));
}

TEST(LiveStream, StrictOnAGoodStreamExitsZero) {
  const Proc r = Control(Passage(25230) + "\n" + Passage(25290), {"--strict"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("0 rejected"));
}

TEST(LiveStream, EmptyInputIsNoDecisionAndExitZero) {
  const Proc r = Control("");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
}

// stdout on a full disk: one message, exit 3 (the closed-pipe case, quiet exit 3, is
// live_test.cc Program.ClosedStdoutPipeEndsQuietlyWithExitThree).
TEST(LiveStream, FullDiskOnStdoutExitsThree) {
  ExecOptions o;
  o.stdin_text = Passage(25230) + Passage(25290) + Passage(25350);
  o.stdout_path = "/dev/full";
  const Proc r = Exec({"control", "--config", kPaper}, o);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("noisevsl control: cannot write to stdout: No space left on device"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

TEST(LiveStream, UnknownFormatIsAUsageError) {
  const Proc r = Control(Passage(25230), {"--format", "xml"});
  ExpectOneMessage(r, 2, "--format");
}

}  // namespace
}  // namespace noisevsl::errors_test
