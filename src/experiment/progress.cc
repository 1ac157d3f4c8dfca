// NewStreamObserver: the experiment's progress on a stream (the CLI: stderr).
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "noisevsl/common/text.h"
#include "noisevsl/experiment/experiment.h"

namespace noisevsl::experiment {
namespace {

std::string Hms(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

// One '\r'-refreshed line on a terminal, else a line every interval_s. Event lines (a run
// ended) are always printed in full.
class StreamObserver final : public ExperimentObserver {
 public:
  StreamObserver(std::FILE* out, double interval_s, std::string resume_command)
      : out_(out),
        tty_(::isatty(::fileno(out)) == 1),
        interval_s_(tty_ ? 1.0 : interval_s),
        resume_command_(std::move(resume_command)) {}

  void RunDone(const PlannedRun& run, double wall_s) override {
    Event(fmt::format("{} done ({} wall)", run.dir, Hms(wall_s)));
  }
  void RunFailed(const PlannedRun& run, const std::string& error, double wall_s,
                 const std::string& log_path) override {
    if (wall_s < 0) {
      Event(fmt::format("{} FAILED: {}", run.dir, error));
    } else {
      Event(fmt::format("{} FAILED after {}: {} (log: {})", run.dir, Hms(wall_s), error, log_path));
    }
  }
  void Calibrated(const Calibration& cal, const std::string& scenario, std::size_t sources,
                  const std::string& path) override {
    std::string values;
    for (std::size_t i = 0; i < cal.period_names.size(); ++i) {
      values += fmt::format("{}{} {:.2f} dB(A)", i ? ", " : "", cal.period_names[i],
                            cal.mean_level_dba[i]);
    }
    Event(fmt::format("calibration from {} {} runs: {} -> {}", sources, scenario, values, path));
  }
  void Interrupting(int running, double grace_s) override {
    Event(fmt::format(
        "interrupted: waiting up to {:.0f} s for {} running run(s) to stop (signal again to kill "
        "them now)",
        grace_s, running));
  }
  void Progress(const ProgressSnapshot& p, bool force) override {
    if (!force && p.elapsed_s - last_s_ < interval_s_ && (!tty_ || drawn_)) return;
    last_s_ = p.elapsed_s;
    const std::string eta = p.eta_s < 0 ? "?" : Hms(p.eta_s);
    const std::string line = fmt::format(
        "experiment: {:.1f}/{:.1f} sim-h ({:.0f}%) | runs {} done, {} failed, {} running, {} "
        "waiting, {} skipped | {} elapsed, ~{} left",
        p.done_h, p.total_h, p.total_h > 0 ? 100.0 * p.done_h / p.total_h : 100.0, p.done, p.failed,
        p.running, p.waiting, p.skipped, Hms(p.elapsed_s), eta);
    if (tty_) {
      std::fputs("\r\x1b[K", out_);
      std::fputs(line.c_str(), out_);
      drawn_ = true;
    } else {
      std::fputs(line.c_str(), out_);
      std::fputc('\n', out_);
    }
    std::fflush(out_);
  }
  void Interrupted(const std::vector<std::string>& complete, std::size_t planned) override {
    EndLine();
    std::string finished;
    for (const std::string& r : complete) finished += (finished.empty() ? "" : " ") + r;
    fmt::print(out_, "interrupted: {} of {} runs complete{}{}\n", complete.size(), planned,
               complete.empty() ? "" : ": ", finished);
    if (!resume_command_.empty()) fmt::print(out_, "resume with: {}\n", resume_command_);
    std::fflush(out_);
  }
  void Summarised(const ExperimentResult& r, std::size_t planned, const std::string& dir) override {
    EndLine();
    fmt::print(out_,
               "experiment: {} runs: {} done now, {} already complete, {} failed; "
               "{}/summary.json\n",
               planned, r.completed, r.skipped, r.failed, dir);
    std::fflush(out_);
  }

 private:
  void Event(const std::string& line) {
    if (tty_ && drawn_) std::fputs("\r\x1b[K", out_);
    std::fputs(TerminalSafe(line).c_str(), out_);  // run errors may quote input
    std::fputc('\n', out_);
    drawn_ = false;
    std::fflush(out_);
  }
  void EndLine() {
    if (tty_ && drawn_) std::fputc('\n', out_);
    drawn_ = false;
  }

  std::FILE* out_;
  bool tty_;
  double interval_s_;
  std::string resume_command_;
  double last_s_ = 0;
  bool drawn_ = false;
};

}  // namespace

std::unique_ptr<ExperimentObserver> NewStreamObserver(std::FILE* out, double interval_s,
                                                      std::string resume_command) {
  if (out == nullptr) return std::make_unique<ExperimentObserver>();
  return std::make_unique<StreamObserver>(out, interval_s, std::move(resume_command));
}

}  // namespace noisevsl::experiment
