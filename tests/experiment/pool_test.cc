// The process pool and the experiment scheduler with a fake run function (no SUMO):
// every fake run is a real forked child that writes synthetic results.
#include "noisevsl/experiment/pool.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "noisevsl/experiment/experiment.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/run/cancel.h"
#include "testing/fixtures.h"

namespace noisevsl::experiment {
using namespace run;  // NOLINT: the experiment runs the run layer's runs
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- ProcessPool ---------------------------------------------------------------------

std::vector<ProcessPool::Event> DrainAll(ProcessPool& pool) {
  std::vector<ProcessPool::Event> all;
  for (int i = 0; i < 4000 && pool.running() > 0; ++i) {
    for (auto& e : pool.Wait(0.05)) all.push_back(std::move(e));
  }
  return all;
}

TEST(ProcessPool, ReportsProgressResultsAndCrashes) {
  const test::TempDir dir_tmp("pool_pool");
  const std::string dir = dir_tmp.path();
  ProcessPool pool;
  auto ok = pool.Start(
      [](const ProcessPool::ProgressFn& p) {
        p(1.5);
        p(2.5);
        std::printf("to the log\n");
        return Status::Ok();
      },
      dir + "/ok.log");
  auto fail = pool.Start(
      [](const ProcessPool::ProgressFn&) { return Status::External("SUMO said no\nsecond line"); },
      dir + "/fail.log");
  auto segv = pool.Start(
      [](const ProcessPool::ProgressFn&) -> Status {
        std::signal(SIGSEGV, SIG_DFL);  // a plain death by signal 11, also under ASan's handler
        std::raise(SIGSEGV);
        return Status::Ok();
      },
      dir + "/segv.log");
  auto quit = pool.Start([](const ProcessPool::ProgressFn&) -> Status { std::_Exit(9); }, "");
  ASSERT_TRUE(ok.ok() && fail.ok() && segv.ok() && quit.ok());
  EXPECT_EQ(pool.running(), 4);
  std::map<int, Status> exits;
  double last_progress = -1;
  for (const auto& e : DrainAll(pool)) {
    if (e.kind == ProcessPool::Event::Kind::kExited) exits[e.id] = e.status;
    if (e.kind == ProcessPool::Event::Kind::kProgress && e.id == *ok) last_progress = e.value;
  }
  ASSERT_EQ(exits.size(), 4u);
  EXPECT_TRUE(exits[*ok].ok());
  EXPECT_DOUBLE_EQ(last_progress, 2.5);
  EXPECT_EQ(exits[*fail].code(), StatusCode::kExternal);
  EXPECT_EQ(exits[*fail].message(), "SUMO said no\nsecond line");
  EXPECT_EQ(exits[*segv].code(), StatusCode::kInternal);
  EXPECT_NE(exits[*segv].message().find("signal 11"), std::string::npos) << exits[*segv].message();
  EXPECT_NE(exits[*quit].message().find("exited with code 9 without reporting"), std::string::npos);
  EXPECT_EQ(test::ReadFile(dir + "/ok.log"), "to the log\n");
}

// A child that hangs (libsumo stuck in a step; SIGTERM ignored) is killed once past its
// time limit and reported as kExternal naming the limit; a child within its limit is not
// touched. Issue #11 item 6.
TEST(ProcessPool, ChildPastItsTimeLimitIsKilledAndReportedAsExternal) {
  ProcessPool pool;
  auto hung = pool.Start(
      [](const ProcessPool::ProgressFn&) -> Status {
        std::signal(SIGTERM, SIG_IGN);
        std::signal(SIGINT, SIG_IGN);
        for (;;) ::pause();
      },
      "", 1.0, "experiment.run_timeout_s");
  auto quick =
      pool.Start([](const ProcessPool::ProgressFn&) { return Status::Ok(); }, "", 600.0, "limit");
  ASSERT_TRUE(hung.ok() && quick.ok());
  std::map<int, Status> exits;
  for (const auto& e : DrainAll(pool)) {
    if (e.kind == ProcessPool::Event::Kind::kExited) exits[e.id] = e.status;
  }
  ASSERT_EQ(exits.size(), 2u);
  EXPECT_TRUE(exits[*quick].ok()) << exits[*quick].ToString();
  EXPECT_EQ(exits[*hung].code(), StatusCode::kExternal);
  EXPECT_EQ(exits[*hung].message(),
            "ran longer than its time limit of 1 s (experiment.run_timeout_s) and was killed");
}

// The per-run log is a fresh file: a symlink planted at its name (logs/<run>.log in a
// shared folder) is replaced, its target untouched. Issue #11 item 7.
TEST(ProcessPool, LogFileSymlinkIsNotFollowed) {
  const test::TempDir dir_tmp("pool_pool_log_link");
  const std::string dir = dir_tmp.path();
  { std::ofstream(dir + "/victim") << "precious\n"; }
  fs::create_symlink(dir + "/victim", dir + "/run.log");
  ProcessPool pool;
  auto id = pool.Start(
      [](const ProcessPool::ProgressFn&) {
        std::printf("child output\n");
        return Status::Ok();
      },
      dir + "/run.log");
  ASSERT_TRUE(id.ok());
  for (const auto& e : DrainAll(pool)) {
    if (e.kind == ProcessPool::Event::Kind::kExited) {
      EXPECT_TRUE(e.status.ok()) << e.status.ToString();
    }
  }
  EXPECT_EQ(test::ReadFile(dir + "/victim"), "precious\n");
  EXPECT_FALSE(fs::is_symlink(dir + "/run.log"));
  EXPECT_EQ(test::ReadFile(dir + "/run.log"), "child output\n");
}

// --- RunWatchdog (noisevsl run: libsumo in this process) -------------------------------

// Runs body in a forked child (the watchdog may _exit the process) and returns its exit
// code, or 128 + signal.
int InChild(const std::function<int()>& body) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(STDERR_FILENO);  // the watchdog's message is not part of the test output
    ::_exit(body());
  }
  int ws = 0;
  while (::waitpid(pid, &ws, 0) < 0) {
  }
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
}

// A run that stops at the cancel flag: past the limit the watchdog cancels it and reports
// timed_out(); the process is not ended.
TEST(RunWatchdog, TimeLimitCancelsACooperativeRun) {
  EXPECT_EQ(InChild([] {
              ResetCancel();
              RunWatchdog w(0.5, 30, "test");
              while (!CancelRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
              return w.timed_out() ? 0 : 1;
            }),
            0);
}

// A hung run (a libsumo step that never returns): past the limit and the grace period the
// process ends with 4 (time-out, a tool/SUMO failure).
TEST(RunWatchdog, HungRunPastTheLimitEndsTheProcessWithExitFour) {
  EXPECT_EQ(InChild([] {
              ResetCancel();
              RunWatchdog w(0.5, 0.5, "test");
              for (;;) ::pause();
              return 0;
            }),
            4);
}

// A hung run and SIGTERM: 130 after the grace period; a second SIGINT ends it at once.
TEST(RunWatchdog, HungRunEndsWith130AfterTheGracePeriodOrASecondSignal) {
  EXPECT_EQ(InChild([] {
              ResetCancel();
              InstallCancelSignalHandlers();
              RunWatchdog w(0, 0.5, "test");
              ::kill(::getpid(), SIGTERM);
              for (;;) ::pause();
              return 0;
            }),
            130);
  EXPECT_EQ(InChild([] {
              ResetCancel();
              InstallCancelSignalHandlers();
              RunWatchdog w(0, 3600, "test");  // only the second signal can end it
              ::kill(::getpid(), SIGINT);
              ::kill(::getpid(), SIGINT);
              for (;;) ::pause();
              return 0;
            }),
            130);
}

// --- Experiment with fake runs ---------------------------------------------------------

config::Scenario TestScenario(const std::string& hash) {
  config::Scenario s;
  s.source_name = "test.toml";
  s.hash = hash;
  s.evaluation.duration_h = 2;
  s.control.target.periods = {
      {"day", 7, std::nullopt}, {"evening", 19, std::nullopt}, {"night", 23, std::nullopt}};
  s.control.target.smooth_half_width_s = 0;
  s.control.target.calibrate = control::TargetCalibration::kBaseline;
  config::ScenarioSpec s1{"S1", "baseline", config::ScenarioKind::kStatic, {100, 80}};
  config::ScenarioSpec s2{"S2", "vsl", config::ScenarioKind::kController, {}};
  config::ScenarioSpec s3{"S3", "low", config::ScenarioKind::kStatic, {60, 60}};
  s.scenarios = {s1, s2, s3};
  s.experiment.seeds = {1, 2, 3};
  s.experiment.calibration_scenario = "S1";
  return s;
}

// Appends one line to a file shared by all children (O_APPEND: atomic small writes).
void AppendLine(const std::string& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  const std::string l = line + "\n";
  (void)!::write(fd, l.data(), l.size());
  ::close(fd);
}

std::vector<std::string> Lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The fake run: S1 writes a control_60s.csv whose indicator is 80 + seed; every run
// writes run.json (last). S2 fails unless it got period means equal to the S1 calibration
// and calibration.json exists. Behaviour overrides per run name: "segv", "abort", "fail".
struct Fake {
  std::string calls;  // log of invoked runs
  std::map<std::string, std::string> behaviour;
  Status operator()(const RunRequest& r) const {
    const std::string name = RunDirName(r.scenario_name, r.seed);
    AppendLine(calls, name);
    fs::create_directories(r.out_dir);
    if (r.progress) r.progress(1.0);
    const auto b = behaviour.find(name);
    if (b != behaviour.end()) {
      std::ofstream(r.out_dir + "/receiver_10s.csv") << "partial\n";
      if (b->second == "segv") {
        std::signal(SIGSEGV, SIG_DFL);  // bypass ASan's SEGV handler: die by signal 11
        std::raise(SIGSEGV);
      }
      if (b->second == "abort") std::abort();
      if (b->second == "fail") return Status::External("teleport storm: 250 teleports > 100");
      if (b->second == "hang") {  // a stuck simulation step: no cooperation at all
        std::signal(SIGTERM, SIG_IGN);
        for (;;) ::pause();
      }
      if (b->second == "wait") {  // until cancelled
        while (!CancelRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return Status::Cancelled("run cancelled");
      }
    }
    const double level = 60.0 + r.seed +
                         (r.scenario_name == "S3"   ? -4
                          : r.scenario_name == "S2" ? -2
                                                    : 0);
    std::vector<std::pair<std::string, std::string>> files;
    if (r.scenario_name == "S1") {
      std::string csv = "time_s,clock_s,indicator_obs_dba\n";
      for (int h = 0; h < 24; ++h)
        csv += fmt::format("{},{},{}\n", h * 3600, (7 + h) * 3600, 80 + r.seed);
      std::ofstream(r.out_dir + "/control_60s.csv") << csv;
      files.emplace_back("control_60s.csv", csv);
    }
    if (r.scenario_name == "S2") {
      const fs::path dir = fs::path(r.out_dir).parent_path().parent_path();
      if (!fs::exists(dir / "calibration.json"))
        return Status::Internal("S2 started before calibration.json");
      if (r.period_means_dba.size() != 3) return Status::Internal("S2 got no period means");
      for (double m : r.period_means_dba) {
        if (std::abs(m - 82.0) > 1e-9) return Status::Internal("S2 got wrong period means");
      }
    }
    if (r.progress) r.progress(2.0);
    json j;
    j["ok"] = true;
    j["scenario"] = r.scenario_name;
    j["seed"] = r.seed;
    j["config_hash"] = r.scenario->hash;
    j["sumo_version"] = "fake";
    j["leq_dba"] = {{"24h", level}};
    j["speed_kmh"] = {{"car", {{"24h", 90.0}}}};
    j["anomalies"] = {{"teleports", 1}};
    std::ofstream(r.out_dir + "/run.json")
        << *results::SealRunJson(j.dump(), files);  // as RunOne does
    return Status::Ok();
  }
};

ExperimentOptions Options(const std::string& dir) {
  ExperimentOptions o;
  o.out_dir = dir;
  o.jobs = 2;
  o.progress = nullptr;
  o.env = Env::Default();
  return o;
}

TEST(Experiment, RunsEverythingCalibratesS2FromS1AndSummarises) {
  const test::TempDir dir_tmp("pool_all");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_all_" + std::to_string(::getpid()), {}};
  fs::remove(fake.calls);
  std::FILE* progress = std::tmpfile();
  ExperimentOptions o = Options(dir);
  o.progress = progress;
  o.progress_interval_s = 0;
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "# config\n", o, fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->completed, 9);
  EXPECT_EQ(r->failed, 0);
  EXPECT_FALSE(r->cancelled);
  EXPECT_EQ(test::ReadFile(dir + "/config.toml"), "# config\n");
  EXPECT_EQ(test::ReadFile(dir + "/config_hash.txt"), "h1\n");
  // Every S1 run was started before any S2 run.
  const std::vector<std::string> calls = Lines(fake.calls);
  ASSERT_EQ(calls.size(), 9u);
  size_t last_s1 = 0, first_s2 = calls.size();
  for (size_t i = 0; i < calls.size(); ++i) {
    if (calls[i].rfind("S1", 0) == 0) last_s1 = i;
    if (calls[i].rfind("S2", 0) == 0) first_s2 = std::min(first_s2, i);
  }
  EXPECT_LT(last_s1, first_s2);
  const json cal = json::parse(test::ReadFile(dir + "/calibration.json"));
  EXPECT_DOUBLE_EQ(cal["periods"][0]["mean_level_dba"].get<double>(), 82.0);  // mean of 81, 82, 83
  const json s = json::parse(test::ReadFile(dir + "/summary.json"));
  EXPECT_DOUBLE_EQ(s["scenarios"]["S3"]["leq_dba"]["24h"]["mean"].get<double>(), 58.0);
  EXPECT_DOUBLE_EQ(s["scenarios"]["S3"]["leq_dba"]["24h"]["sd"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["calibration"]["night"].get<double>(), 82.0);
  EXPECT_EQ(s["anomalies"]["teleports"], 9);
  EXPECT_TRUE(s["failed_runs"].empty());
  EXPECT_EQ(Lines(dir + "/summary_runs.csv").size(), 10u);
  // The progress display (not a terminal: full lines).
  std::rewind(progress);
  std::string out;
  for (int c; (c = std::fgetc(progress)) != EOF;) out += static_cast<char>(c);
  std::fclose(progress);
  EXPECT_NE(out.find("experiment: 18.0/18.0 sim-h (100%) | runs 9 done, 0 failed, 0 running"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("runs/S2_seed3 done"), std::string::npos);
  EXPECT_NE(out.find("calibration from 3 S1 runs"), std::string::npos);
}

struct FileId {
  ino_t inode;
  std::int64_t mtime_ns;
  std::string content;
  bool operator==(const FileId&) const = default;
};
FileId Id(const std::string& path) {
  struct stat st {};
  ::stat(path.c_str(), &st);
  return {st.st_ino, static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec,
          test::ReadFile(path)};
}

TEST(Experiment, ResumeSkipsCompleteRunsAndRedoesIncompleteOnes) {
  const test::TempDir dir_tmp("pool_resume");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_resume_" + std::to_string(::getpid()), {}};
  fs::remove(fake.calls);
  ASSERT_TRUE(RunExperiment(TestScenario("h1"), "", Options(dir), fake).ok());
  const std::string summary_before = test::ReadFile(dir + "/summary.json");
  const FileId s1_kept = Id(dir + "/runs/S1_seed1/run.json");
  const FileId s2_kept = Id(dir + "/runs/S2_seed2/run.json");
  // Damage: one run lost its run.json (left with a partial file), one says ok: false,
  // one belongs to another configuration.
  fs::remove(dir + "/runs/S3_seed2/run.json");
  std::ofstream(dir + "/runs/S3_seed2/receiver_10s.csv") << "partial";
  json bad = json::parse(test::ReadFile(dir + "/runs/S1_seed3/run.json"));
  bad["ok"] = false;
  std::ofstream(dir + "/runs/S1_seed3/run.json") << bad.dump();
  json other = json::parse(test::ReadFile(dir + "/runs/S2_seed1/run.json"));
  other["config_hash"] = "h0";
  std::ofstream(dir + "/runs/S2_seed1/run.json") << other.dump();
  fs::remove(fake.calls);

  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", Options(dir), fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->skipped, 6);
  EXPECT_EQ(r->completed, 3);
  std::vector<std::string> calls = Lines(fake.calls);
  std::sort(calls.begin(), calls.end());
  EXPECT_EQ(calls, (std::vector<std::string>{"S1_seed3", "S2_seed1", "S3_seed2"}));
  EXPECT_FALSE(fs::exists(dir + "/runs/S3_seed2/receiver_10s.csv"));  // stale content removed
  EXPECT_EQ(Id(dir + "/runs/S1_seed1/run.json"), s1_kept);
  EXPECT_EQ(Id(dir + "/runs/S2_seed2/run.json"), s2_kept);
  EXPECT_EQ(test::ReadFile(dir + "/summary.json"), summary_before);

  // Nothing to do: a third invocation runs nothing and writes the same summary.
  fs::remove(fake.calls);
  r = RunExperiment(TestScenario("h1"), "", Options(dir), fake);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->skipped, 9);
  EXPECT_TRUE(Lines(fake.calls).empty());
  EXPECT_EQ(test::ReadFile(dir + "/summary.json"), summary_before);
}

TEST(Experiment, CrashingAndFailingRunsAreReportedAndTheOthersComplete) {
  const test::TempDir dir_tmp("pool_crash");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_crash_" + std::to_string(::getpid()),
            {{"S3_seed1", "segv"}, {"S3_seed2", "abort"}, {"S2_seed3", "fail"}}};
  std::FILE* progress = std::tmpfile();
  ExperimentOptions o = Options(dir);
  o.progress = progress;
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->failed, 3);
  EXPECT_EQ(r->completed, 6);
  const json s = json::parse(test::ReadFile(dir + "/summary.json"));
  EXPECT_EQ(s["failed_runs"], json({"S2_seed3", "S3_seed1", "S3_seed2"}));
  const json& s3 = s["scenarios"]["S3"];
  EXPECT_EQ(s3["seeds_ok"], 1);
  EXPECT_NE(s3["runs"][0]["error"].get<std::string>().find("signal 11"), std::string::npos);
  EXPECT_NE(s3["runs"][1]["error"].get<std::string>().find("signal 6"), std::string::npos);
  EXPECT_NE(s["scenarios"]["S2"]["runs"][2]["error"].get<std::string>().find("teleport storm"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(s3["leq_dba"]["24h"]["mean"].get<double>(), 59.0);  // seed 3 only
  EXPECT_TRUE(s3["leq_dba"]["24h"]["sd"].is_null());
  std::rewind(progress);
  std::string out;
  for (int c; (c = std::fgetc(progress)) != EOF;) out += static_cast<char>(c);
  std::fclose(progress);
  EXPECT_NE(out.find("runs/S3_seed1 FAILED"), std::string::npos) << out;
  EXPECT_NE(out.find("logs/S3_seed1.log"), std::string::npos);
}

// A run that hangs past experiment.run_timeout_s is killed and reported as failed (not as
// an interrupt), the other runs complete and the summary is written.
TEST(Experiment, HungRunIsKilledAtTheRunTimeLimitAndTheOthersComplete) {
  const test::TempDir dir_tmp("pool_hung");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_hung_" + std::to_string(::getpid()), {{"S3_seed2", "hang"}}};
  fs::remove(fake.calls);
  ExperimentOptions o = Options(dir);
  o.run_timeout_s = 1;
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->cancelled);
  EXPECT_EQ(r->failed, 1);
  EXPECT_EQ(r->completed, 8);
  const json s = json::parse(test::ReadFile(dir + "/summary.json"));
  EXPECT_EQ(s["failed_runs"], json({"S3_seed2"}));
  EXPECT_NE(s["scenarios"]["S3"]["runs"][1]["error"].get<std::string>().find(
                "time limit of 1 s (experiment.run_timeout_s)"),
            std::string::npos)
      << s["scenarios"]["S3"]["runs"][1]["error"];
}

TEST(Experiment, FailedCalibrationRunMeansS2IsNotRun) {
  const test::TempDir dir_tmp("pool_calfail");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_calfail_" + std::to_string(::getpid()), {{"S1_seed2", "fail"}}};
  fs::remove(fake.calls);
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", Options(dir), fake);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->failed, 4);  // S1_seed2 + the three S2 runs
  for (const std::string& call : Lines(fake.calls)) EXPECT_NE(call.rfind("S2", 0), 0u) << call;
  const json s = json::parse(test::ReadFile(dir + "/summary.json"));
  EXPECT_NE(s["scenarios"]["S2"]["runs"][0]["error"].get<std::string>().find(
                "not run: the calibration needs every S1 run, and runs/S1_seed2 failed"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/calibration.json"));
}

TEST(Experiment, SelectionOfSeedsAndScenarios) {
  const test::TempDir dir_tmp("pool_select");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_select_" + std::to_string(::getpid()), {}};
  fs::remove(fake.calls);
  ExperimentOptions o = Options(dir);
  o.seeds = 2;
  o.scenarios = {"S2"};  // pulls in S1 for the calibration
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_TRUE(r.ok());
  std::vector<std::string> calls = Lines(fake.calls);
  std::sort(calls.begin(), calls.end());
  EXPECT_EQ(calls, (std::vector<std::string>{"S1_seed1", "S1_seed2", "S2_seed1", "S2_seed2"}));
  o.seeds = 4;
  r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find("--seeds 4"), std::string::npos);
  o.seeds = 0;
  o.scenarios = {"S9"};
  r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("unknown scenario \"S9\""), std::string::npos);
}

TEST(Experiment, ConfigHashMismatchIsRefusedUnlessForced) {
  const test::TempDir dir_tmp("pool_hash");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_hash_" + std::to_string(::getpid()), {}};
  ASSERT_TRUE(RunExperiment(TestScenario("h1"), "", Options(dir), fake).ok());
  const std::string summary = test::ReadFile(dir + "/summary.json");
  Result<ExperimentResult> r = RunExperiment(TestScenario("h2"), "", Options(dir), fake);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_EQ(r.status().ExitCode(), 2);
  EXPECT_NE(r.status().message().find("config_hash.txt"), std::string::npos);
  EXPECT_NE(r.status().message().find("hash h1"), std::string::npos);
  EXPECT_NE(r.status().message().find("hash h2"), std::string::npos);
  EXPECT_NE(r.status().message().find("--force"), std::string::npos);
  EXPECT_EQ(test::ReadFile(dir + "/config_hash.txt"), "h1\n");  // untouched
  EXPECT_EQ(test::ReadFile(dir + "/summary.json"), summary);

  ExperimentOptions o = Options(dir);
  o.force = true;
  fs::remove(fake.calls);
  r = RunExperiment(TestScenario("h2"), "", o, fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->completed, 9);
  EXPECT_EQ(Lines(fake.calls).size(), 9u);
  EXPECT_EQ(test::ReadFile(dir + "/config_hash.txt"), "h2\n");
}

TEST(Experiment, InterruptStopsChildrenRemovesPartialRunsAndResumes) {
  const test::TempDir dir_tmp("pool_cancel");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_cancel_" + std::to_string(::getpid()),
            {{"S1_seed2", "wait"}, {"S1_seed3", "wait"}}};
  fs::remove(fake.calls);
  std::FILE* progress = std::tmpfile();
  ExperimentOptions o = Options(dir);
  o.jobs = 3;
  o.progress = progress;
  o.resume_command = "noisevsl experiment --out X";
  // Once the first run is done, the experiment gets SIGTERM (as from `kill`).
  o.on_run_finished = [](const RunRecord& rec) {
    if (rec.ok) ::kill(::getpid(), SIGTERM);
  };
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->cancelled);
  EXPECT_EQ(r->completed, 1);
  EXPECT_TRUE(IsCompleteRun(dir + "/runs/S1_seed1", "h1", "S1", 1, Env::Default()));
  EXPECT_FALSE(fs::exists(dir + "/runs/S1_seed2"));  // partial folders removed
  EXPECT_FALSE(fs::exists(dir + "/runs/S1_seed3"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  std::rewind(progress);
  std::string out;
  for (int c; (c = std::fgetc(progress)) != EOF;) out += static_cast<char>(c);
  std::fclose(progress);
  EXPECT_NE(out.find("interrupted: 1 of 9 runs complete: S1_seed1"), std::string::npos) << out;
  EXPECT_NE(out.find("resume with: noisevsl experiment --out X"), std::string::npos);
  // The handlers are restored: the test process still has its default SIGTERM action.
  struct sigaction sa {};
  sigaction(SIGTERM, nullptr, &sa);
  EXPECT_EQ(sa.sa_handler, SIG_DFL);

  Fake resumed{fake.calls, {}};
  fs::remove(fake.calls);
  ResetCancel();
  r = RunExperiment(TestScenario("h1"), "", Options(dir), resumed);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->skipped, 1);
  EXPECT_EQ(r->completed, 8);
  EXPECT_EQ(Lines(fake.calls).size(), 8u);
}

}  // namespace
}  // namespace noisevsl::experiment

namespace noisevsl::experiment {
namespace {

// `--scenarios S3` after a full experiment runs S3 again only where needed and keeps S1
// and S2 in summary.json (was: summary.json rewritten with S3 alone).
TEST(Experiment, SelectedScenariosKeepTheOthersInTheSummary) {
  const test::TempDir dir_tmp("pool_selected");
  const std::string dir = dir_tmp.path();
  Fake fake{dir + "/../calls_selected_" + std::to_string(::getpid()), {}};
  fs::remove(fake.calls);
  Result<ExperimentResult> r = RunExperiment(TestScenario("h1"), "", Options(dir), fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const json before = json::parse(test::ReadFile(dir + "/summary.json"));
  fs::remove_all(dir + "/runs/S3_seed2");  // one S3 run to redo
  fs::remove(fake.calls);
  ExperimentOptions o = Options(dir);
  o.scenarios = {"S3"};
  r = RunExperiment(TestScenario("h1"), "", o, fake);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(Lines(fake.calls), std::vector<std::string>{"S3_seed2"});
  const json after = json::parse(test::ReadFile(dir + "/summary.json"));
  for (const char* s : {"S1", "S2", "S3"}) {
    ASSERT_TRUE(after["scenarios"].contains(s)) << s;
    EXPECT_EQ(after["scenarios"][s]["leq_dba"], before["scenarios"][s]["leq_dba"]) << s;
  }
}

}  // namespace
}  // namespace noisevsl::experiment
