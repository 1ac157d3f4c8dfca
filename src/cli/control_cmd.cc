// noisevsl control --config FILE [--strict] [--input jsonl|csv] [--format jsonl|csv]
//                  [--stall-timeout-s S]
// Reads detector records (JSON lines, or CSV with a header line) from stdin, writes one
// decision per control interval to stdout, flushed per line. docs/live.md.
#include <fmt/core.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.h"
#include "noisevsl/common/text.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/live/csv_records.h"
#include "noisevsl/live/line_reader.h"
#include "noisevsl/live/live_controller.h"
#include "noisevsl/live/records.h"
#include "noisevsl/live/stream.h"

namespace noisevsl::cli {
namespace {

struct Options {
  std::string config;
  bool strict = false;
  std::string input = "jsonl";
  std::string format = "jsonl";
  std::optional<double> stall_timeout_s;  // default: control.outage.timeout_s
};

enum class WriteState { kOk, kPipeClosed, kError };

// errno of the failed call in *err (never 0: a failure without errno reads as EIO).
WriteState WriteLine(const std::string& line, int* err) {
  errno = 0;
  if (std::fwrite(line.data(), 1, line.size(), stdout) != line.size() ||
      std::fputc('\n', stdout) == EOF || std::fflush(stdout) != 0) {
    *err = errno != 0 ? errno : EIO;
    return *err == EPIPE ? WriteState::kPipeClosed : WriteState::kError;
  }
  return WriteState::kOk;
}

using Clock = std::chrono::steady_clock;

// What `control` prints and decides per line of stdin.
struct Session {
  const Options* opt = nullptr;
  live::LiveController* lc = nullptr;
  live::StreamRecords* records = nullptr;
  const WriteState* write_state = nullptr;
  int exit_code = 0;
  bool header_error = false;

  void Report(std::int64_t line_no, const std::string& message) {
    std::fflush(stdout);
    fmt::print(stderr, "noisevsl control: stdin:{}: {} (record skipped)\n", line_no,
               TerminalSafe(message));
    if (opt->strict) exit_code = exit_code::kUsage;
  }
  void ReportAll(const std::vector<live::Rejection>& rejections) {
    for (const live::Rejection& r : rejections) Report(r.line, r.status.message());
  }
  // False to stop reading.
  bool OnLine(const live::InputLine& l) {
    const live::StreamLine line = records->Take(l);
    switch (line.kind) {
      case live::StreamLine::Kind::kBlank:
      case live::StreamLine::Kind::kHeader:
        return true;
      case live::StreamLine::Kind::kHeaderError:  // nothing can be read: one message, no summary
        fmt::print(stderr, "noisevsl control: stdin:{}: {}\n", l.number,
                   TerminalSafe(line.error.message()));
        header_error = true;
        return false;
      case live::StreamLine::Kind::kTooLong:
        lc->CountLine();
        lc->CountTooLong();
        Report(l.number, line.error.message());
        break;
      case live::StreamLine::Kind::kMalformed:
        lc->CountLine();
        lc->CountMalformed();
        Report(l.number, line.error.message());
        break;
      case live::StreamLine::Kind::kRecord:
        lc->CountLine();
        ReportAll(lc->Add(line.record, l.number));
        break;
    }
    return exit_code == 0 && *write_state == WriteState::kOk;
  }
};

struct ReadEnd {
  int read_errno = 0;  // read(2) failed
  bool eof = false;
};

// stdin is read with read(2) in chunks (never stdio: a read error must not look like the
// end of input) and, with the stall watchdog on (stall_timeout_s > 0), poll(2) with a
// wall-clock timeout: when no record moves the stream on for that long, its clock runs on
// with the wall clock since the last record, one control interval at a time.
ReadEnd ReadStdin(live::LiveController& lc, double stall_timeout_s, double interval_s,
                  live::LineSplitter& splitter, const live::LineSplitter::OnLine& on_line,
                  const WriteState& write_state) {
  ReadEnd end;
  std::vector<char> buf(std::size_t{64} * 1024);
  double accepted_time_s = lc.last_time_s();
  Clock::time_point accepted_at = Clock::now();
  std::optional<Clock::time_point> next_watchdog;
  const auto after = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  bool go_on = true;
  while (go_on && write_state == WriteState::kOk) {
    if (stall_timeout_s > 0 && lc.started()) {
      if (lc.last_time_s() != accepted_time_s || !next_watchdog) {  // data moved the stream on
        accepted_time_s = lc.last_time_s();
        accepted_at = Clock::now();
        next_watchdog = accepted_at + after(stall_timeout_s);
      }
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(*next_watchdog - Clock::now());
      pollfd pfd{0, POLLIN, 0};
      const int pr =
          ::poll(&pfd, 1, static_cast<int>(std::clamp<std::int64_t>(wait.count() + 1, 0, 1 << 30)));
      if (pr < 0 && errno == EINTR) continue;
      if (pr == 0) {
        if (Clock::now() < *next_watchdog) continue;
        const double since_s = std::chrono::duration<double>(Clock::now() - accepted_at).count();
        lc.AdvanceTo(accepted_time_s + since_s);
        next_watchdog = Clock::now() + after(interval_s);
        continue;
      }
    }
    const ssize_t n = ::read(0, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      end.read_errno = errno;
      break;
    }
    if (n == 0) {
      end.eof = true;
      break;
    }
    go_on = splitter.Feed(std::string_view(buf.data(), static_cast<std::size_t>(n)), on_line);
  }
  return end;
}

void PrintStats(const live::LiveStats& s, bool stopped_strict) {
  fmt::print(
      stderr,
      "noisevsl control: {} records ({} passages, {} aggregates, {} heartbeats), {} rejected "
      "({} malformed, {} too long, {} backwards, {} mixed kind, {} too far ahead); "
      "{} decisions ({} without data), {} by the stall watchdog{}\n",
      s.lines, s.passages, s.aggregates, s.heartbeats, s.rejected(), s.malformed, s.too_long,
      s.backwards, s.mixed_kind, s.too_far_ahead, s.decisions, s.missing_intervals,
      s.watchdog_decisions, stopped_strict ? "; stopped (--strict)" : "");
}

int Run(const Options& opt) {
  auto scenario = config::LoadScenario(opt.config, Env::Default());
  if (!scenario.ok()) {
    fmt::print(stderr, "{}\n", TerminalSafe(scenario.status().message()));
    return scenario.status().ExitCode();
  }
  const control::ControlSpec& spec = scenario->control;
  const bool csv = opt.format == "csv";
  WriteState write_state = WriteState::kOk;
  int write_errno = 0;
  auto sink = [&](const live::IntervalResult& r) {
    if (write_state != WriteState::kOk) return;
    write_state =
        WriteLine(csv ? live::IntervalCsv(r, spec) : live::IntervalJson(r, spec), &write_errno);
  };
  live::LiveOptions live_options;
  live_options.strict = opt.strict;
  auto lc = live::LiveController::Create(scenario->acoustics, spec, sink, live_options);
  if (!lc.ok()) {
    fmt::print(stderr, "{}: {}\n", scenario->source_name, TerminalSafe(lc.status().message()));
    return lc.status().ExitCode();
  }
  const double stall_timeout_s = opt.stall_timeout_s.value_or(spec.outage.timeout_s);
  std::signal(SIGPIPE, SIG_IGN);
  if (csv) write_state = WriteLine(live::IntervalCsvHeader(spec), &write_errno);

  live::StreamRecords records(opt.input == "csv" ? live::StreamFormat::kCsv
                                                 : live::StreamFormat::kJsonLines);
  Session session{&opt, &*lc, &records, &write_state};
  const auto on_line = [&session](const live::InputLine& l) { return session.OnLine(l); };
  live::LineSplitter splitter;
  const ReadEnd end =
      ReadStdin(*lc, stall_timeout_s, spec.interval_s, splitter, on_line, write_state);
  if (session.header_error) return exit_code::kUsage;
  if (write_state == WriteState::kPipeClosed)
    return exit_code::kIo;  // reader went away: quiet, I/O exit code
  if (end.read_errno != 0) {
    std::fflush(stdout);
    fmt::print(stderr,
               "noisevsl control: cannot read stdin: {} (after line {}; the open interval is not "
               "decided)\n",
               std::strerror(end.read_errno), splitter.lines());
    return exit_code::kIo;
  }
  if (end.eof && session.exit_code == 0 && splitter.Finish(on_line) && !session.header_error &&
      session.exit_code == 0) {
    session.ReportAll(lc->Finish());
  }
  if (session.header_error) return exit_code::kUsage;
  if (write_state == WriteState::kPipeClosed) return exit_code::kIo;
  if (write_state == WriteState::kError) {
    fmt::print(stderr, "noisevsl control: cannot write to stdout: {}\n",
               std::strerror(write_errno));
    return exit_code::kIo;
  }
  PrintStats(lc->stats(), session.exit_code == exit_code::kUsage);
  return session.exit_code;
}

}  // namespace

Action AddControlCommand(CLI::App& root) {
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand("control",
                                      "Live controller: detector records (JSON lines or CSV) on "
                                      "stdin, one decision per interval on stdout");
  cmd->add_option("--config", opt->config, "configuration file (default: the embedded paper.toml)");
  cmd->add_flag("--strict", opt->strict, "stop with exit code 2 at the first rejected record");
  cmd->add_option("--input", opt->input,
                  "input format: JSON lines, or CSV with a header line (docs/live.md)")
      ->check(CLI::IsMember({"jsonl", "csv"}));
  cmd->add_option("--format", opt->format, "output format")->check(CLI::IsMember({"jsonl", "csv"}));
  cmd->add_option("--stall-timeout-s", opt->stall_timeout_s,
                  "wall-clock seconds without a record before the stream clock runs on with the "
                  "wall clock and "
                  "outage decisions are emitted; 0: off (default: control.outage.timeout_s)")
      ->check(CLI::Range(0.0, 86400.0));
  return [opt] { return Run(*opt); };
}

}  // namespace noisevsl::cli
