// noisevsl control --config FILE [--strict] [--input jsonl|csv] [--format jsonl|csv]
// Reads detector records (JSON lines, or CSV with a header line) from stdin, writes one
// decision per control interval to stdout, flushed per line. docs/live.md.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>

#include "cli/commands.h"
#include "noisevsl/config/scenario.h"
#include "noisevsl/live/csv_records.h"
#include "noisevsl/live/live_controller.h"
#include "noisevsl/live/records.h"

namespace noisevsl::cli {
namespace {

struct Options {
  std::string config;
  bool strict = false;
  std::string input = "jsonl";
  std::string format = "jsonl";
};

enum class WriteState { kOk, kPipeClosed, kError };

WriteState WriteLine(const std::string& line) {
  if (std::fwrite(line.data(), 1, line.size(), stdout) != line.size() || std::fputc('\n', stdout) == EOF ||
      std::fflush(stdout) != 0) {
    return errno == EPIPE ? WriteState::kPipeClosed : WriteState::kError;
  }
  return WriteState::kOk;
}

int Run(const Options& opt) {
  auto scenario = config::LoadScenario(opt.config);
  if (!scenario.ok()) {
    fmt::print(stderr, "{}\n", scenario.status().message());
    return scenario.status().ExitCode();
  }
  const config::ControlSpec& spec = scenario->control;
  const bool csv = opt.format == "csv";
  WriteState write_state = WriteState::kOk;
  int write_errno = 0;
  auto sink = [&](const live::IntervalResult& r) {
    if (write_state != WriteState::kOk) return;
    write_state = WriteLine(csv ? live::IntervalCsv(r, spec) : live::IntervalJson(r, spec));
    write_errno = errno;
  };
  auto lc = live::LiveController::Create(scenario->acoustics, spec, sink);
  if (!lc.ok()) {
    fmt::print(stderr, "{}: {}\n", scenario->source_name, lc.status().message());
    return lc.status().ExitCode();
  }
  std::signal(SIGPIPE, SIG_IGN);
  if (csv) write_state = WriteLine(live::IntervalCsvHeader(spec));

  live::ParseContext ctx;
  const bool csv_input = opt.input == "csv";
  std::optional<live::CsvRecordParser> csv_parser;  // from the first non-blank line
  char* buf = nullptr;
  std::size_t cap = 0;
  std::int64_t line_no = 0;
  int exit_code = 0;
  while (write_state == WriteState::kOk) {
    const ssize_t n = getline(&buf, &cap, stdin);
    if (n < 0) break;
    ++line_no;
    std::string_view line(buf, static_cast<std::size_t>(n));
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;  // blank line
    if (csv_input && !csv_parser) {
      auto p = live::CsvRecordParser::Create(line);
      if (!p.ok()) {  // nothing can be read: one message, no summary
        std::free(buf);
        fmt::print(stderr, "noisevsl control: stdin:{}: {}\n", line_no, p.status().message());
        return 2;
      }
      csv_parser = std::move(p).value();
      continue;
    }
    lc->CountLine();
    auto rec = csv_input ? csv_parser->Parse(line, &ctx) : live::ParseRecordLine(line, &ctx);
    Status st = rec.ok() ? lc->Add(*rec) : rec.status();
    if (!rec.ok()) lc->CountMalformed();
    if (!st.ok()) {
      std::fflush(stdout);
      fmt::print(stderr, "noisevsl control: stdin:{}: {} (record skipped)\n", line_no, st.message());
      if (opt.strict) {
        exit_code = 2;
        break;
      }
    }
  }
  std::free(buf);
  if (write_state == WriteState::kPipeClosed) return 3;  // reader went away: quiet, I/O exit code
  if (exit_code == 0) lc->Finish();
  if (write_state == WriteState::kPipeClosed) return 3;
  if (write_state == WriteState::kError) {
    fmt::print(stderr, "noisevsl control: cannot write to stdout: {}\n", std::strerror(write_errno));
    return 3;
  }
  if (std::ferror(stdin)) {
    fmt::print(stderr, "noisevsl control: cannot read stdin: {}\n", std::strerror(errno));
    return 3;
  }
  const live::LiveStats& s = lc->stats();
  fmt::print(stderr,
             "noisevsl control: {} records ({} passages, {} aggregates, {} heartbeats), {} rejected "
             "({} malformed, {} backwards, {} mixed kind, {} too far ahead); {} decisions ({} without data){}\n",
             s.lines, s.passages, s.aggregates, s.heartbeats, s.malformed + s.backwards + s.mixed_kind + s.too_far_ahead,
             s.malformed, s.backwards, s.mixed_kind, s.too_far_ahead, s.decisions, s.missing_intervals,
             exit_code == 2 ? "; stopped (--strict)" : "");
  return exit_code;
}

}  // namespace

Action AddControlCommand(CLI::App& root) {
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand(
      "control", "Live controller: detector records (JSON lines or CSV) on stdin, one decision per interval on stdout");
  cmd->add_option("--config", opt->config, "configuration file (default: the embedded paper.toml)");
  cmd->add_flag("--strict", opt->strict, "stop with exit code 2 at the first rejected record");
  cmd->add_option("--input", opt->input, "input format: JSON lines, or CSV with a header line (docs/live.md)")
      ->check(CLI::IsMember({"jsonl", "csv"}));
  cmd->add_option("--format", opt->format, "output format")->check(CLI::IsMember({"jsonl", "csv"}));
  return [opt] { return Run(*opt); };
}

}  // namespace noisevsl::cli
