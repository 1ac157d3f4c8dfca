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

  live::ParseContext ctx;
  const bool csv_input = opt.input == "csv";
  std::optional<live::CsvRecordParser> csv_parser;  // from the first non-blank line
  int exit_code = 0;
  bool header_error = false;
  auto report = [&](std::int64_t line_no, const std::string& message) {
    std::fflush(stdout);
    fmt::print(stderr, "noisevsl control: stdin:{}: {} (record skipped)\n", line_no,
               TerminalSafe(message));
    if (opt.strict) exit_code = 2;
  };
  auto report_all = [&](const std::vector<live::Rejection>& rejections) {
    for (const live::Rejection& r : rejections) report(r.line, r.status.message());
  };
  auto on_line = [&](const live::InputLine& l) -> bool {
    if (l.too_long) {
      const std::string what = fmt::format("line too long: {} bytes, the limit is {} bytes",
                                           l.bytes, live::kMaxLineBytes);
      if (csv_input && !csv_parser) {  // the header: nothing can be read
        fmt::print(stderr, "noisevsl control: stdin:{}: header: {}\n", l.number,
                   TerminalSafe(what));
        header_error = true;
        return false;
      }
      lc->CountLine();
      lc->CountTooLong();
      report(l.number, TerminalSafe(what));
      return exit_code == 0 && write_state == WriteState::kOk;
    }
    std::string_view line = l.text;
    while (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) return true;  // blank line
    if (csv_input && !csv_parser) {
      auto p = live::CsvRecordParser::Create(line);
      if (!p.ok()) {  // nothing can be read: one message, no summary
        fmt::print(stderr, "noisevsl control: stdin:{}: {}\n", l.number,
                   TerminalSafe(p.status().message()));
        header_error = true;
        return false;
      }
      csv_parser = std::move(p).value();
      return true;
    }
    lc->CountLine();
    auto rec = csv_input ? csv_parser->Parse(line, &ctx) : live::ParseRecordLine(line, &ctx);
    if (!rec.ok()) {
      lc->CountMalformed();
      report(l.number, rec.status().message());
    } else {
      report_all(lc->Add(*rec, l.number));
    }
    return exit_code == 0 && write_state == WriteState::kOk;
  };

  // stdin is read with read(2) in chunks (never stdio: a read error must not look like
  // the end of input) and, with the stall watchdog on, poll(2) with a wall-clock timeout.
  live::LineSplitter splitter;
  std::vector<char> buf(std::size_t{64} * 1024);
  int read_errno = 0;
  bool eof = false;
  double accepted_time_s = lc->last_time_s();
  Clock::time_point accepted_at = Clock::now();
  std::optional<Clock::time_point> next_watchdog;
  bool go_on = true;
  while (go_on && write_state == WriteState::kOk) {
    if (stall_timeout_s > 0 && lc->started()) {
      if (lc->last_time_s() != accepted_time_s || !next_watchdog) {  // data moved the stream on
        accepted_time_s = lc->last_time_s();
        accepted_at = Clock::now();
        next_watchdog = accepted_at + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(stall_timeout_s));
      }
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(*next_watchdog - Clock::now());
      pollfd pfd{0, POLLIN, 0};
      const int pr =
          ::poll(&pfd, 1, static_cast<int>(std::clamp<std::int64_t>(wait.count() + 1, 0, 1 << 30)));
      if (pr < 0 && errno == EINTR) continue;
      if (pr == 0) {
        if (Clock::now() < *next_watchdog) continue;
        // Stalled: the stream clock runs on with the wall clock since the last record.
        const double since_s = std::chrono::duration<double>(Clock::now() - accepted_at).count();
        lc->AdvanceTo(accepted_time_s + since_s);
        next_watchdog = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(spec.interval_s));
        continue;
      }
    }
    const ssize_t n = ::read(0, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      read_errno = errno;
      break;
    }
    if (n == 0) {
      eof = true;
      break;
    }
    go_on = splitter.Feed(std::string_view(buf.data(), static_cast<std::size_t>(n)), on_line);
  }
  if (header_error) return exit_code::kUsage;
  if (write_state == WriteState::kPipeClosed)
    return exit_code::kIo;  // reader went away: quiet, I/O exit code
  if (read_errno != 0) {
    std::fflush(stdout);
    fmt::print(stderr,
               "noisevsl control: cannot read stdin: {} (after line {}; the open interval is not "
               "decided)\n",
               std::strerror(read_errno), splitter.lines());
    return exit_code::kIo;
  }
  if (eof && exit_code == 0 && splitter.Finish(on_line) && !header_error && exit_code == 0) {
    report_all(lc->Finish());
  }
  if (header_error) return exit_code::kUsage;
  if (write_state == WriteState::kPipeClosed) return exit_code::kIo;
  if (write_state == WriteState::kError) {
    fmt::print(stderr, "noisevsl control: cannot write to stdout: {}\n",
               std::strerror(write_errno));
    return exit_code::kIo;
  }
  const live::LiveStats& s = lc->stats();
  fmt::print(
      stderr,
      "noisevsl control: {} records ({} passages, {} aggregates, {} heartbeats), {} rejected "
      "({} malformed, {} too long, {} backwards, {} mixed kind, {} too far ahead); "
      "{} decisions ({} without data), {} by the stall watchdog{}\n",
      s.lines, s.passages, s.aggregates, s.heartbeats, s.rejected(), s.malformed, s.too_long,
      s.backwards, s.mixed_kind, s.too_far_ahead, s.decisions, s.missing_intervals,
      s.watchdog_decisions, exit_code == 2 ? "; stopped (--strict)" : "");
  return exit_code;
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
