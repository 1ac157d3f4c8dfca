// Bad live detector streams through `noisevsl control --config configs/paper.toml`
// (docs/errors.md §4): each rejected record gives one stderr line naming stdin:<line> and
// the field, is skipped and counted; --strict stops with exit 2; gaps are outages (hold,
// then the failsafe stage); a full disk on stdout is exit 3 with a message.
#include <fcntl.h>
#include <fmt/core.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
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
  const std::string input =
      Passage(25230) + Passage(25290) + GetParam().line + "\n" + Passage(25350);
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
        BadLine{"JsonNaN", R"({"time": 25260, "category": "1", "speed_kmh": NaN})",
                "not a JSON object"},
        BadLine{"StringNaN", R"({"time": 25260, "category": "1", "speed_kmh": "nan"})",
                "speed_kmh: expected"},
        BadLine{"NegativeSpeed", R"({"time": 25260, "category": "1", "speed_kmh": -5})",
                "speed_kmh: expected"},
        BadLine{"NegativeCount", R"({"time": 25260, "length_s": 60, "counts": {"1": -3}})",
                "counts.1: expected an integer in [0, 1000000]"},
        BadLine{"UnknownCategory", R"({"time": 25260, "category": "7", "speed_kmh": 90})",
                "category"},
        BadLine{"MissingTime", R"({"category": "1", "speed_kmh": 90})", "time: missing key"},
        BadLine{"NegativeTime", R"({"time": -1, "category": "1", "speed_kmh": 90})", "time"},
        BadLine{"Backwards", R"({"time": 25000, "category": "1", "speed_kmh": 90})",
                "time goes backwards"},
        BadLine{"JumpOverAWeek", R"({"time": 900000, "category": "1", "speed_kmh": 90})",
                "time jumps 874770 s ahead of 25230 s"},
        BadLine{"JumpTwoHours", R"({"time": 32430, "category": "1", "speed_kmh": 90})",
                "time jumps 7200 s ahead of 25230 s"},
        BadLine{"JumpPastTheNextInterval", R"({"time": 25400, "category": "1", "speed_kmh": 90})",
                "time jumps 170 s ahead of 25230 s"},
        BadLine{"DuplicateTimeKey",
                R"({"time": 25260, "time": 900000, "category": "1", "speed_kmh": 90})",
                "\"time\": duplicate key"},
        BadLine{"DuplicateSpeedKey",
                R"({"time": 25260, "category": "1", "speed_kmh": 90, "speed_kmh": -1})",
                "\"speed_kmh\": duplicate key"},
        BadLine{
            "DuplicateCountKey",
            R"({"time": 25200, "length_s": 60, "counts": {"1": 3, "1": 4}, "mean_speed_kmh": {"1": 90}})",
            "\"1\": duplicate key"},
        BadLine{
            "TinyAggregateLength",
            R"({"time": 25200, "length_s": 1e-300, "counts": {"1": 1000000}, "mean_speed_kmh": {"1": 90}})",
            "length_s: expected a number in [1, 86400], got 1e-300"},
        BadLine{
            "HalfSecondAggregate",
            R"({"time": 25200, "length_s": 0.5, "counts": {"1": 10}, "mean_speed_kmh": {"1": 90}})",
            "length_s: expected a number in [1, 86400], got 0.5"},
        BadLine{
            "KeyForgingALine",
            R"({"time": 25200, "length_s": 60, "counts": {"1\nnoisevsl control: stdin:9: forged": 1}})",
            R"(counts: unknown category "1\nnoisevsl control: stdin:9: forged")"},
        BadLine{
            "EscapeSequenceInAValue",
            R"({"time": 25260, "category": "\u001b]0;pwned\u0007\u001b[2J", "speed_kmh": 90})",
            R"(category: expected a CNOSSOS category "1", "2", "3", "4a" or "4b", got "\x1B]0;pwned\x07\x1B[2J")"},
        BadLine{
            "NulInAnIsoTime",
            R"({"time": "2021-06-15T07:00:00\u0000", "category": "1", "speed_kmh": 90})",
            R"(time: expected an ISO-8601 local time "YYYY-MM-DDTHH:MM:SS[.fff]" (no time zone), got "2021-06-15T07:00:00\x00")"},
        BadLine{"InvalidUtf8", "{\"time\": 25260, \"category\": \"\xff\xfe\", \"speed_kmh\": 90}",
                "not a JSON object"},
        BadLine{
            "MixedKinds",
            R"({"time": 25260, "length_s": 60, "counts": {"1": 3}, "mean_speed_kmh": {"1": 90}})",
            ""}),
    [](const ::testing::TestParamInfo<BadLine>& info) { return std::string(info.param.name); });

// A long gap is an outage: hold, then the failsafe stage after control.outage.timeout_s
// (600 s), then "recovered" — no error, exit 0.
TEST(LiveStream, LongGapGoesToFailsafeThenRecovers) {
  const Proc r =
      Control(Passage(25230) + Passage(25240) + Passage(25230 + 1800) + Passage(25240 + 1800));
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
  EXPECT_THAT(r.err, HasSubstr("0 rejected"));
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
  EXPECT_THAT(r.err,
              HasSubstr("noisevsl control: cannot write to stdout: No space left on device"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

TEST(LiveStream, UnknownFormatIsAUsageError) {
  const Proc r = Control(Passage(25230), {"--format", "xml"});
  ExpectOneMessage(r, 2, "--format");
}

// --------------------------------------------------------------------------------------
// Issue #11 items 3, 5, 8, 13, 14 through the binary.

std::string Passages(double from, double to, double step = 10) {
  std::string s;
  for (double t = from; t < to; t += step) s += Passage(t);
  return s;
}

// Item 3: one record far ahead used to emit thousands of decisions for the future and
// then reject every real record as "time goes backwards". Now it costs that record only:
// the decisions are byte for byte those of the stream without it.
TEST(LiveStream, OneBadTimestampCostsOnlyThatRecord) {
  const std::string before = Passages(25205, 25655), after = Passages(25655, 26105);
  const Proc clean = Control(before + after);
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  struct Case {
    std::string where, bad;
  };
  const std::vector<Case> cases = {
      {"six days ahead, mid-stream", before + Passage(25655 + 6 * 86400.0) + after},
      {"an ISO time in a numeric stream (day 1 07:00, behind)",
       before +
           R"({"time": "2021-06-21T07:00:00", "category": "1", "speed_kmh": 90})"
           "\n" +
           after},
      {"an hour ahead", before + Passage(25655 + 3600) + after},
      {"six days ahead, first line", Passage(25205 + 6 * 86400.0) + before + after},
      {"six hours behind, first line", Passage(3600) + before + after},
      {"six days ahead, last line", before + after + Passage(26105 + 6 * 86400.0)},
      {"time zero mid-stream", before + Passage(0) + after},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.where);
    const Proc r = Control(c.bad);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, clean.out) << "the same decisions as without the bad record";
    EXPECT_THAT(r.err, HasSubstr(" 1 rejected ("));
    EXPECT_EQ(Lines(r.err), 2) << "one message and the summary:\n" << r.err;
  }
}

// Item 13: hourly aggregates with 60 s intervals are spread over the hour they cover; the
// controller never counts 59 of 60 intervals as outage nor goes to failsafe.
TEST(LiveStream, HourlyAggregatesCoverTheirHourAndNeverTriggerTheFailsafe) {
  std::string in;
  for (int h = 7; h < 11; ++h) {
    in += fmt::format(
        R"({{"time": {}, "length_s": 3600, "counts": {{"1": 3000, "3": 300}}, "mean_speed_kmh": {{"1": 100, "3": 80}}}})"
        "\n",
        h * 3600);
  }
  const Proc r = Control(in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = Decisions(r.out);
  ASSERT_EQ(d.size(), 3u * 60 + 1);
  for (const auto& j : d) {
    EXPECT_EQ(j.at("data"), "ok") << j.dump();
    EXPECT_NE(j.at("reason"), "failsafe");
    EXPECT_EQ(j.at("counts").at("1"), 50) << "3000 per hour = 50 per minute";
  }
  EXPECT_THAT(r.err, HasSubstr("(0 without data)"));
  // 15-minute aggregates, then 2-hour ones, likewise (the first 2-hour one is 8 times
  // longer than the stream's aggregates: held until the next one confirms it).
  const Proc q = Control(
      R"({"time": 25200, "length_s": 900, "counts": {"1": 600}, "mean_speed_kmh": {"1": 100}})"
      "\n"
      R"({"time": 26100, "length_s": 900, "counts": {"1": 600}, "mean_speed_kmh": {"1": 100}})"
      "\n"
      R"({"time": 27000, "length_s": 7200, "counts": {"1": 4800}, "mean_speed_kmh": {"1": 100}})"
      "\n"
      R"({"time": 34200, "length_s": 7200, "counts": {"1": 4800}, "mean_speed_kmh": {"1": 100}})"
      "\n");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_THAT(q.err, HasSubstr(" 0 rejected"));
  const auto e = Decisions(q.out);
  ASSERT_EQ(e.size(), 1u + 15u + 240u);
  for (const auto& j : e) EXPECT_EQ(j.at("data"), "ok") << j.dump();
}

// A spawned `noisevsl control` with pipes (for the stall watchdog) or a given stdin fd
// set-up, and its peak memory (wait4).
struct Spawned {
  int exit_code = -1;
  std::string out, err;
  long max_rss_kb = 0;
};

enum class StdinMode { kFile, kWriteOnly, kClosed };

Spawned RunWithStdin(const std::vector<std::string>& args, const std::string& stdin_path,
                     StdinMode mode) {
  const test::TempDir tmp_tmp("errors_spawn");
  const std::filesystem::path tmp = tmp_tmp.path();
  const std::string out = (tmp / "out").string(), err = (tmp / "err").string();
  std::vector<std::string> argv_s = {NOISEVSL_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) _exit(122);
    ::close(0);
    if (mode != StdinMode::kClosed) {
      const int fd = ::open(stdin_path.c_str(), mode == StdinMode::kFile ? O_RDONLY : O_WRONLY);
      if (fd < 0 || (fd != 0 && ::dup2(fd, 0) < 0)) _exit(121);
    }
    ::execv(NOISEVSL_BINARY, argv.data());
    _exit(123);
  }
  Spawned r;
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.max_rss_kb = ru.ru_maxrss;
  r.out = test::ReadFile(out);
  r.err = test::ReadFile(err);
  return r;
}

// Item 5: a line over 64 KiB is skipped up to its newline without being buffered,
// rejected with one message and counted; the records after it are decided.
TEST(LiveStream, OverlongLinesRejectedCountedAndTheRestDecided) {
  const std::string good_line = R"({"time": 25240, "category": "1", "speed_kmh": 90, "pad": ")";
  auto padded = [&](std::size_t total) {  // a valid record line of exactly `total` bytes
    return good_line + std::string(total - good_line.size() - 2, 'x') + "\"}";
  };
  struct Case {
    std::string name, line;
    bool rejected;
  };
  const std::vector<Case> cases = {
      {"exactly 64 KiB", padded(65536), false},
      {"64 KiB + 1", padded(65537), true},
      {"1 MiB of JSON", padded(1 << 20), true},
      {"1 MiB of garbage", std::string(1 << 20, '{'), true},
      {"64 KiB + CR", padded(65536) + "\r", true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Proc r = Control(Passage(25230) + c.line + "\n" + Passage(25290) + Passage(25350));
    EXPECT_EQ(r.exit_code, 0) << r.err.substr(0, 500);
    EXPECT_EQ(Decisions(r.out).size(), 3u);
    if (c.rejected) {
      EXPECT_THAT(r.err,
                  HasSubstr(fmt::format(
                      "noisevsl control: stdin:2: line too long: {} bytes, the limit is 65536 "
                      "bytes (record skipped)",
                      c.line.size())));
      EXPECT_THAT(r.err, HasSubstr("4 records (3 passages, 0 aggregates, 0 heartbeats), 1 rejected "
                                   "(0 malformed, 1 too long"));
      EXPECT_EQ(Lines(r.err), 2) << r.err.substr(0, 500);
    } else {
      EXPECT_THAT(r.err, HasSubstr("4 passages"));
      EXPECT_EQ(Lines(r.err), 1) << r.err.substr(0, 500);
    }
  }
  // The last line, without a newline; --strict stops on it with exit 2.
  const Proc last =
      Control(Passage(25230) + Passage(25240) + std::string(100000, 'a'), {"--strict"});
  EXPECT_EQ(last.exit_code, 2);
  EXPECT_THAT(last.err, HasSubstr("stdin:3: line too long: 100000 bytes"));
  // A CSV header over the limit: nothing can be read, one message, exit 2.
  const Proc csv = Control("time,category,speed_kmh," + std::string(70000, 'c') + "\n1,1,90\n",
                           {"--input", "csv"});
  ExpectOneMessage(csv, 2, "noisevsl control: stdin:1: header: line too long: 70024 bytes");
}

// Item 5: memory stays bounded: a 48 MiB line costs no more than a short one (it took
// 4 x its size before, and under a memory limit its read failure was taken for EOF).
TEST(LiveStream, AHugeLineDoesNotGrowMemory) {
  const test::TempDir dir_tmp("errors_huge");
  const std::filesystem::path dir = dir_tmp.path();
  const std::string small = (dir / "small.jsonl").string(), huge = (dir / "huge.jsonl").string();
  test::WriteFile(small, Passage(25230) + Passage(25240) + Passage(25290));
  {
    std::ofstream f(huge, std::ios::binary);
    f << Passage(25230) << Passage(25240)
      << R"({"time": 25250, "category": "1", "speed_kmh": 90, "x": ")";
    const std::string block(1 << 20, 'x');
    for (int i = 0; i < 48; ++i) f << block;
    f << "\"}\n" << Passage(25290);
  }
  const Spawned a = RunWithStdin({"control", "--config", kPaper}, small, StdinMode::kFile);
  const Spawned b = RunWithStdin({"control", "--config", kPaper}, huge, StdinMode::kFile);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out) << "the records after the huge line are decided";
  EXPECT_THAT(b.err, HasSubstr("stdin:3: line too long"));
  EXPECT_LT(b.max_rss_kb - a.max_rss_kb, 16 * 1024)
      << "peak memory grew with the line: " << a.max_rss_kb << " kB vs " << b.max_rss_kb << " kB";
}

// Items 5 and 14: a read error on stdin is an I/O error (exit 3, one message naming it),
// never the end of input (exit 0) nor malformed JSON (exit 2).
TEST(LiveStream, ReadErrorOnStdinIsExitThreeNotEndOfInput) {
  const test::TempDir dir_tmp("errors_readerr");
  const std::filesystem::path dir = dir_tmp.path();
  const std::string file = (dir / "in.jsonl").string();
  test::WriteFile(file, Passage(25230) + Passage(25290));
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{}, {"--strict"}, {"--input", "csv"}, {"--stall-timeout-s", "0"}}) {
    std::vector<std::string> args = {"control", "--config", kPaper};
    args.insert(args.end(), extra.begin(), extra.end());
    SCOPED_TRACE(::testing::PrintToString(extra));
    ExecOptions o;
    o.stdin_path = dir.string();  // a folder: read(2) fails with EISDIR
    const Proc folder = Exec(args, o);
    ExpectOneMessage(folder, 3, "noisevsl control: cannot read stdin: Is a directory");
    const Spawned wronly = RunWithStdin(args, file, StdinMode::kWriteOnly);
    EXPECT_EQ(wronly.exit_code, 3) << wronly.err;
    EXPECT_THAT(wronly.err, HasSubstr("noisevsl control: cannot read stdin: Bad file descriptor"));
    EXPECT_EQ(Lines(wronly.err), 1) << wronly.err;
    const Spawned closed = RunWithStdin(args, file, StdinMode::kClosed);
    EXPECT_EQ(closed.exit_code, 3) << closed.err;
    EXPECT_THAT(closed.err, HasSubstr("noisevsl control: cannot read stdin: Bad file descriptor"));
  }
}

// Item 14: a failed write names its real cause, also for the CSV header (was "cannot
// write to stdout: Success").
TEST(LiveStream, FullDiskNamesTheCauseForEveryFormat) {
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--format", "csv"},
                                                {"--format", "jsonl"},
                                                {"--format", "csv", "--strict"}}) {
    SCOPED_TRACE(::testing::PrintToString(extra));
    std::vector<std::string> args = {"control", "--config", kPaper};
    args.insert(args.end(), extra.begin(), extra.end());
    ExecOptions o;
    o.stdin_text = Passages(25200, 25500);
    o.stdout_path = "/dev/full";
    const Proc r = Exec(args, o);
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot write to stdout: No space left on device"));
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("Success")));
    EXPECT_EQ(Lines(r.err), 1) << r.err;
  }
}

// Item 8: a 60 KB key gives a short message, not a 60 KB one.
TEST(LiveStream, LongKeysAreCutInMessages) {
  const std::string key(60000, 'k');
  const Proc r = Control(Passage(25230) + R"({"time": 25250, "length_s": 60, "counts": {")" + key +
                         "\": 1}}\n" + Passage(25290));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(Lines(r.err), 2) << r.err.substr(0, 400);
  EXPECT_LT(r.err.size(), 700u) << r.err.substr(0, 700);
  EXPECT_THAT(r.err, HasSubstr("(60000 bytes)"));
}

// Item 13: a stalled stream (stdin open, nothing written) engages the failsafe by the
// wall-clock watchdog; a record for an interval the watchdog decided is rejected as
// backwards, later ones are used. The test waits for the output, it does not time it.
TEST(LiveStream, StalledStreamEngagesTheFailsafe) {
  const test::TempDir dir_tmp("errors_stall");
  const std::filesystem::path dir = dir_tmp.path();
  const std::string cfg = (dir / "fast.toml").string(), err = (dir / "err").string();
  test::WriteFile(
      cfg, "[control]\ninterval_s = 1.0\nwindow_s = 1.0\n[control.outage]\ntimeout_s = 2.0\n");
  int in[2], out[2];
  ASSERT_EQ(::pipe(in), 0);
  ASSERT_EQ(::pipe(out), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::dup2(::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    ::close(in[1]);
    ::close(out[0]);
    ::execl(NOISEVSL_BINARY, NOISEVSL_BINARY, "control", "--config", cfg.c_str(),
            "--stall-timeout-s", "0.5", static_cast<char*>(nullptr));
    _exit(123);
  }
  ::close(in[0]);
  ::close(out[1]);
  const std::string first = Passage(25230.2) + Passage(25230.5);
  ASSERT_EQ(::write(in[1], first.data(), first.size()), static_cast<ssize_t>(first.size()));
  std::string got;
  bool failsafe = false;
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::seconds(60);  // a hang guard only
  while (!failsafe && std::chrono::steady_clock::now() < give_up) {
    pollfd p{out[0], POLLIN, 0};
    if (::poll(&p, 1, 1000) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
    failsafe = got.find("\"reason\": \"failsafe\"") != std::string::npos;
  }
  // The stream comes back: a record for a decided interval, then current ones.
  const std::string late = Passage(25231.5);
  ASSERT_EQ(::write(in[1], late.data(), late.size()), static_cast<ssize_t>(late.size()));
  ::close(in[1]);
  char buf[4096];
  ssize_t n = 0;
  while ((n = ::read(out[0], buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
  ::close(out[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  const std::string e = test::ReadFile(err);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << e;
  ASSERT_TRUE(failsafe) << got << e;
  const auto d = Decisions(got);
  ASSERT_GE(d.size(), 3u);
  EXPECT_EQ(d[0].at("data"), "ok");
  EXPECT_EQ(d[0].at("time"), 25231);
  for (std::size_t i = 1; i < d.size(); ++i) {
    EXPECT_EQ(d[i].at("data"), "missing");
    EXPECT_EQ(d[i].at("time"), 25231 + static_cast<int>(i))
        << "one decision per interval, in order";
  }
  EXPECT_EQ(d.back().at("active_stage"), 2) << "control.outage.failsafe_stage";
  EXPECT_THAT(
      e, HasSubstr("stdin:3: time goes backwards: 25231.5 s is in an interval already decided"));
  EXPECT_THAT(e, ::testing::ContainsRegex(
                     "decisions \\([0-9]+ without data\\), [1-9][0-9]* by the stall watchdog"));
}

TEST(LiveStream, StallTimeoutOutOfRangeIsAUsageError) {
  ExpectOneMessage(Control(Passage(25230), {"--stall-timeout-s", "-1"}), 2, "--stall-timeout-s");
  ExpectOneMessage(Control(Passage(25230), {"--stall-timeout-s", "soon"}), 2, "--stall-timeout-s");
}

}  // namespace
}  // namespace noisevsl::errors_test
