// RunOne and RunExperiment end to end without SUMO: the scripted backend
// (experiment/scripted_backend.h) through the whole folder, calibration and summary path, and
// the same under FaultEnv (common/fault_env.h): the Nth write, fsync, rename or folder
// creation fails, and the experiment either succeeds (failed runs listed) or fails with a
// clear kIoError, never leaving a result that looks complete but is not.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "noisevsl/common/fault_env.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/experiment/summary.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/run/run.h"
#include "testing/fixtures.h"
#include "testing/scripted_backend.h"

namespace noisevsl::experiment {
using namespace run;  // NOLINT: the experiment runs the run layer's runs
namespace {

namespace fs = std::filesystem;

using test::ReadFile;

const config::Scenario& Scenario() {
  static const config::Scenario sc = [] {
    auto r = config::ParseScenario(testing::kScriptedToml, "scripted.toml", NOISEVSL_SOURCE_DIR,
                                   Env::Default());
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return *r;
  }();
  return sc;
}

ExperimentOptions Options(const std::string& dir, Env* env, sim::SimulatorBackend* backend) {
  ExperimentOptions o;
  o.out_dir = dir;
  o.seeds = 1;
  o.jobs = 1;
  o.progress = nullptr;
  o.env = env;
  o.backend = backend;
  return o;
}

// Every entry below dir whose name marks a temporary file of WriteFileAtomic.
std::vector<std::string> TemporaryFiles(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().find(".tmp.") != std::string::npos)
      out.push_back(it->path().string());
  }
  return out;
}

TEST(ScriptedExperiment, RunsEndToEndWithoutSumoAndResumes) {
  const test::TempDir tmp("e2e");
  const std::string dir = tmp.File("out");
  testing::ScriptedBackend backend;
  ExperimentOptions o = Options(dir, Env::Default(), &backend);
  o.seeds = 2;
  o.jobs = 2;
  Result<ExperimentResult> r = RunExperiment(Scenario(), "# scripted\n", o, &RunOne);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->completed, 6);
  EXPECT_EQ(r->failed, 0) << (r->runs.empty() ? "" : r->runs[0].error);
  // The inputs are built once, in DIR/sumo/, before the runs; no run builds its own.
  EXPECT_EQ(backend.inputs_written, 1);
  EXPECT_TRUE(fs::exists(dir + "/sumo/scripted.txt"));
  EXPECT_TRUE(fs::exists(dir + "/demand_hourly.csv"));
  for (const RunRecord& rec : r->runs) {
    const std::string run = dir + "/" + rec.dir;
    EXPECT_TRUE(IsCompleteRun(run, Scenario().hash, rec.scenario, rec.seed, Env::Default()))
        << results::IncompleteRunReason(run, Scenario().hash, rec.scenario, rec.seed,
                                        Env::Default());
    EXPECT_FALSE(fs::exists(run + "/sumo/scripted.txt")) << rec.dir;
    // The replay names the experiment's files from the run's folder.
    EXPECT_NE(ReadFile(run + "/sumo/replay.sumocfg").find("\"../../../sumo/corridor.net.xml\""),
              std::string::npos)
        << ReadFile(run + "/sumo/replay.sumocfg");
  }
  const std::string cal = ReadFile(dir + "/calibration.json");
  EXPECT_NE(cal.find("\"baseline\""), std::string::npos) << cal;
  const std::string summary = ReadFile(dir + "/summary.json");
  ASSERT_FALSE(summary.empty());
  EXPECT_NE(summary.find("\"S2\""), std::string::npos);

  // Again: everything is complete, nothing runs, and the summary has the same bytes.
  r = RunExperiment(Scenario(), "# scripted\n", o, &RunOne);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->skipped, 6);
  EXPECT_EQ(r->completed, 0);
  EXPECT_EQ(ReadFile(dir + "/summary.json"), summary);
}

// The same seed gives the same files, whether the run builds its own inputs (`noisevsl
// run`) or uses the experiment's.
TEST(ScriptedExperiment, RunOneWithOwnInputsMatchesTheExperimentsRun) {
  const test::TempDir tmp("own");
  const std::string dir = tmp.File("out");
  testing::ScriptedBackend backend;
  ASSERT_TRUE(RunExperiment(Scenario(), "", Options(dir, Env::Default(), &backend), &RunOne).ok());
  RunRequest req;
  req.scenario = &Scenario();
  req.scenario_name = "S3";
  req.seed = 1;
  req.out_dir = dir + "/own/S3_seed1";
  req.backend = &backend;
  req.env = Env::Default();
  ASSERT_TRUE(RunOne(req).ok());
  EXPECT_TRUE(fs::exists(req.out_dir + "/sumo/scripted.txt"));
  for (const char* f : {"receiver_10s.csv", "control_60s.csv", "stability_e1.csv", "limits.csv"})
    EXPECT_EQ(ReadFile(req.out_dir + "/" + f), ReadFile(dir + "/runs/S3_seed1/" + f)) << f;
}

struct FaultCase {
  EnvOp op;
  const char* name;
  int stride;  // every stride-th N (the write sweep takes every one)
};

class ScriptedExperimentUnderFaults : public ::testing::TestWithParam<FaultCase> {};

// For N = 1, 1 + stride, ... up to the number of such operations of a clean experiment:
// either the experiment succeeds (a run that hit the fault is failed, listed, not sealed)
// or it fails with kIoError; no temporary file is left; summary.json exists only for a
// successful experiment; a sealed run.json always verifies.
TEST_P(ScriptedExperimentUnderFaults, EachFaultIsReportedAndLeavesNothingLookingComplete) {
  const FaultCase fc = GetParam();
  testing::ScriptedBackend backend;
  int total = 0;
  {
    const test::TempDir tmp(std::string("clean_") + fc.name);
    const std::string dir = tmp.File("out");
    FaultEnv clean({fc.op, 0});
    ASSERT_TRUE(RunExperiment(Scenario(), "", Options(dir, &clean, &backend), &RunOne).ok());
    total = clean.count(fc.op);
  }
  ASSERT_GT(total, 0);
  int failed_experiments = 0, failed_runs = 0;
  for (int n = 1; n <= total; n += fc.stride) {
    SCOPED_TRACE(::testing::Message() << fc.name << " #" << n << " of " << total);
    const test::TempDir tmp(std::string("fault_") + fc.name);
    const std::string dir = tmp.File("out");
    FaultEnv env({fc.op, n, ENOSPC});
    Result<ExperimentResult> r =
        RunExperiment(Scenario(), "", Options(dir, &env, &backend), &RunOne);
    EXPECT_TRUE(env.fired());
    EXPECT_EQ(TemporaryFiles(dir), std::vector<std::string>{});
    if (!r.ok()) {
      ++failed_experiments;
      EXPECT_EQ(r.status().code(), StatusCode::kIoError) << r.status().ToString();
      EXPECT_NE(r.status().message().find("No space left on device"), std::string::npos)
          << r.status().ToString();
      EXPECT_FALSE(fs::exists(dir + "/summary.json"));
      EXPECT_FALSE(fs::exists(dir + "/summary_runs.csv"));
    } else {
      EXPECT_TRUE(fs::exists(dir + "/summary.json"));
      for (const RunRecord& rec : r->runs) {
        const bool sealed = IsCompleteRun(dir + "/" + rec.dir, Scenario().hash, rec.scenario,
                                          rec.seed, Env::Default());
        EXPECT_EQ(sealed, rec.ok) << rec.dir << ": " << rec.error;
        if (!rec.ok) {
          ++failed_runs;
          EXPECT_TRUE(rec.error.find("No space left on device") != std::string::npos ||
                      rec.error.find("calibration") != std::string::npos)
              << rec.error;
        }
      }
    }
    // Whatever the outcome: a run.json that claims a complete run verifies.
    std::error_code ec;
    for (fs::directory_iterator it(dir + "/runs", ec), end; !ec && it != end; it.increment(ec)) {
      const std::string run = it->path().string();
      if (ReadFile(run + "/run.json").find("\"ok\": true") == std::string::npos) continue;
      EXPECT_EQ(results::RunConfigHash(run, Env::Default()), Scenario().hash);
      const std::string name = it->path().filename().string();
      const std::string scenario = name.substr(0, name.find("_seed"));
      EXPECT_TRUE(IsCompleteRun(run, Scenario().hash, scenario, 1, Env::Default()))
          << results::IncompleteRunReason(run, Scenario().hash, scenario, 1, Env::Default());
    }
  }
  EXPECT_GT(failed_experiments + failed_runs, 0);
}

INSTANTIATE_TEST_SUITE_P(Faults, ScriptedExperimentUnderFaults,
                         ::testing::Values(FaultCase{EnvOp::kWrite, "write", 1},
                                           FaultCase{EnvOp::kFsync, "fsync", 3},
                                           FaultCase{EnvOp::kRename, "rename", 3},
                                           FaultCase{EnvOp::kCreateDirs, "mkdir", 1}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace noisevsl::experiment
