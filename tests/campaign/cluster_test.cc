// The scale-out path without SUMO (campaign/cluster.h): the manifest rows of a plan and
// the plan read back from them; WritePlan, the rows run one by one as `run --manifest` does
// (the configuration guard, what a row waits for, its period means), Collect, and the same
// bytes as RunExperiment; the emitters' shell quoting, run by a real shell.
#include "noisevsl/campaign/cluster.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "noisevsl/experiment/experiment.h"
#include "noisevsl/results/manifest.h"
#include "noisevsl/run/run.h"
#include "testing/scripted_backend.h"

namespace noisevsl::campaign {
using namespace experiment;  // NOLINT: campaigns are made of experiments
using namespace run;         // NOLINT
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string FreshDir(const std::string& tag) {
  const fs::path p =
      fs::temp_directory_path() / ("noisevsl_cluster_" + std::to_string(::getpid()) + "_" + tag);
  fs::remove_all(p);
  return p.string();
}

config::Scenario ThreeScenarios(config::TargetCalibration calibrate) {
  config::Scenario s;
  s.source_name = "test.toml";
  s.hash = "0123456789abcdef";
  s.control.target.periods = {{"day", 7, 89.5}, {"evening", 19, 88.1}, {"night", 23, 80.0}};
  s.control.target.calibrate = calibrate;
  s.scenarios = {{"S1", "baseline", config::ScenarioKind::kStatic, {100, 80}},
                 {"S2", "vsl", config::ScenarioKind::kController, {}},
                 {"S3", "low", config::ScenarioKind::kStatic, {60, 60}}};
  s.experiment.seeds = {1, 2, 3};
  s.experiment.calibration_scenario = "S1";
  return s;
}

const CompleteFn kNone = [](const PlannedRun&) { return false; };

ExperimentOptions Opts(int seeds, std::vector<std::string> scenarios = {}) {
  ExperimentOptions o;
  o.seeds = seeds;
  o.scenarios = std::move(scenarios);
  return o;
}

void ExpectSamePlan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.scenarios, b.scenarios);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].dir, b.runs[i].dir);
    EXPECT_EQ(a.runs[i].needs_calibration, b.runs[i].needs_calibration);
    EXPECT_EQ(a.runs[i].calibration_source, b.runs[i].calibration_source);
  }
  EXPECT_EQ(a.start_order, b.start_order);
  EXPECT_EQ(a.calibrate_from_runs, b.calibrate_from_runs);
  EXPECT_EQ(a.any_controller, b.any_controller);
}

TEST(ManifestPlan, RowsWaitForTheCalibrationSourcesAndReadBackAsThePlan) {
  for (auto cal : {config::TargetCalibration::kBaseline, config::TargetCalibration::kConfig}) {
    for (const auto& o : {Opts(0), Opts(2), Opts(1, {"S3"}), Opts(3, {"S2"})}) {
      const config::Scenario sc = ThreeScenarios(cal);
      Result<Plan> plan = PlanExperiment(sc, o, kNone);
      ASSERT_TRUE(plan.ok()) << plan.status().ToString();
      results::Manifest m;
      ASSERT_TRUE(AppendPlanRows(*plan, sc, "", "", &m).ok());
      ASSERT_EQ(m.rows.size(), plan->runs.size());
      for (const results::ManifestRow& r : m.rows) {
        const bool waits = cal == config::TargetCalibration::kBaseline && r.scenario == "S2";
        EXPECT_EQ(!r.waits_for.empty(), waits) << r.run_dir;
        for (std::size_t w : r.waits_for) {
          EXPECT_LT(w, r.index);
          EXPECT_EQ(m.rows[w].scenario, "S1");
        }
        if (waits) {
          EXPECT_EQ(r.waits_for.size(), plan->seeds.size());
        }
        EXPECT_EQ(r.config_hash, sc.hash);
      }
      // Through the file and back: the same plan.
      Result<results::Manifest> read = results::ParseManifest(results::ManifestTsv(m), "m.tsv");
      ASSERT_TRUE(read.ok()) << read.status().ToString();
      Result<Plan> again = PlanFromRows(sc, read->rows, kNone, "m.tsv");
      ASSERT_TRUE(again.ok()) << again.status().ToString();
      ExpectSamePlan(*plan, *again);
    }
  }
}

TEST(ManifestPlan, SweepPointsGetTheirFolderAndIndicesContinue) {
  const config::Scenario sc = ThreeScenarios(config::TargetCalibration::kBaseline);
  Result<Plan> plan = PlanExperiment(sc, Opts(1), kNone);
  ASSERT_TRUE(plan.ok());
  results::Manifest m;
  ASSERT_TRUE(AppendPlanRows(*plan, sc, "p00", "points/p00/", &m).ok());
  ASSERT_TRUE(AppendPlanRows(*plan, sc, "p01", "points/p01/", &m).ok());
  ASSERT_EQ(m.rows.size(), 6u);
  EXPECT_EQ(m.rows[4].run_dir, "points/p01/runs/S2_seed1");
  EXPECT_EQ(m.rows[4].waits_for, (std::vector<std::size_t>{3}));
  EXPECT_EQ(m.rows[4].Folder(), "points/p01/");
  EXPECT_TRUE(results::ParseManifest(results::ManifestTsv(m), "m.tsv").ok());
  EXPECT_FALSE(AppendPlanRows(*plan, sc, "../p", "points/p/", &m).ok());
  EXPECT_FALSE(AppendPlanRows(*plan, sc, "p", "../p/", &m).ok());
  EXPECT_FALSE(AppendPlanRows(*plan, sc, "p", "points/p", &m).ok());
}

TEST(ManifestPlan, RowsOfAnotherConfigurationAreRefused) {
  const config::Scenario sc = ThreeScenarios(config::TargetCalibration::kBaseline);
  std::vector<results::ManifestRow> rows = {{0, "S9", 1, "", "runs/S9_seed1", {}, sc.hash}};
  EXPECT_NE(PlanFromRows(sc, rows, kNone, "m.tsv").status().message().find("S9"),
            std::string::npos);
  rows = {{0, "S1", 7, "", "runs/S1_seed7", {}, sc.hash}};
  EXPECT_NE(PlanFromRows(sc, rows, kNone, "m.tsv").status().message().find("seed 7"),
            std::string::npos);
  rows = {{0, "S1", 1, "", "runs/S1_seed1", {}, sc.hash},
          {1, "S1", 1, "", "runs/S1_seed1", {}, sc.hash}};
  EXPECT_NE(PlanFromRows(sc, rows, kNone, "m.tsv").status().message().find("second row"),
            std::string::npos);
}

// ---- End to end with the scripted backend ---------------------------------------------

config::Scenario ScriptedScenario(const std::string& base) {
  auto r =
      config::ParseScenario(testing::kScriptedToml, base + "/config.toml", base, Env::Default());
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return *r;
}

ExperimentOptions FolderOptions(const std::string& dir, sim::SimulatorBackend* backend) {
  ExperimentOptions o;
  o.out_dir = dir;
  o.seeds = 2;
  o.jobs = 2;
  o.progress = nullptr;
  o.env = Env::Default();
  o.backend = backend;
  return o;
}

// One row as `noisevsl run --manifest` runs it (src/cli/run_cmd.cc), in this process.
// Returns "" (ran or skipped), "not ready: ..." or an error.
std::string RunRow(const std::string& dir, const results::Manifest& m, std::size_t i,
                   sim::SimulatorBackend* backend) {
  Env* env = Env::Default();
  const results::ManifestRow& row = m.rows[i];
  Result<config::Scenario> sc = LoadRowScenario(dir, m, row, env);
  if (!sc.ok()) return sc.status().ToString();
  const std::string run_dir = dir + "/" + row.run_dir;
  if (IsCompleteRun(run_dir, sc->hash, row.scenario, row.seed, env)) return "";
  if (std::string why = RowNotReady(dir, m, row, *sc, env); !why.empty())
    return "not ready: " + why;
  Result<std::vector<double>> means = RowPeriodMeans(dir, row, *sc, env);
  if (!means.ok()) return means.status().ToString();
  RunRequest req;
  req.scenario = &*sc;
  req.scenario_name = row.scenario;
  req.seed = row.seed;
  req.out_dir = run_dir;
  req.backend = backend;
  req.env = env;
  req.period_means_dba = *means;
  Status st = RunOne(req);
  return st.ok() ? "" : st.ToString();
}

TEST(ScriptedCluster, RowsRunOneByOneThenCollectGiveTheExperimentsBytes) {
  testing::ScriptedBackend backend;
  const std::string local = FreshDir("local"), dir = FreshDir("plan");
  fs::create_directories(local);
  fs::create_directories(dir);
  const config::Scenario sc = ScriptedScenario(dir);
  ExperimentOptions lo = FolderOptions(local, &backend);
  lo.config_base = dir;  // the same manifest as the plan's
  ASSERT_TRUE(RunExperiment(sc, testing::kScriptedToml, lo, &RunOne).ok());

  ExperimentOptions po = FolderOptions(dir, &backend);
  po.config_base = dir;
  Result<results::Manifest> m = WritePlan(sc, testing::kScriptedToml, po);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->rows.size(), 6u);
  Result<results::Manifest> read = ReadManifest(dir + "/manifest.tsv", Env::Default());
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(results::ManifestTsv(*read), results::ManifestTsv(*m));

  // S2 (rows 2, 3) waits for the S1 rows, then for calibration.json.
  EXPECT_EQ(RunRow(dir, *m, 2, &backend).rfind("not ready: waits for rows not complete", 0), 0u);
  EXPECT_EQ(RunRow(dir, *m, 0, &backend), "");
  Result<CollectOutcome> early = Collect(dir, *m, true, Env::Default());
  ASSERT_TRUE(early.ok());
  EXPECT_FALSE(early->ready);
  EXPECT_NE(early->not_ready.find("runs/S1_seed2"), std::string::npos) << early->not_ready;
  EXPECT_EQ(RunRow(dir, *m, 1, &backend), "");
  EXPECT_NE(RunRow(dir, *m, 2, &backend).find("calibration.json is missing"), std::string::npos);
  Result<CollectOutcome> cal = Collect(dir, *m, true, Env::Default());
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  EXPECT_TRUE(cal->ready);
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  for (std::size_t i = 2; i < m->rows.size(); ++i) EXPECT_EQ(RunRow(dir, *m, i, &backend), "") << i;
  EXPECT_EQ(RunRow(dir, *m, 3, &backend), "");  // complete: skipped

  Result<CollectOutcome> out = Collect(dir, *m, false, Env::Default());
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->complete, 6);
  EXPECT_EQ(out->incomplete, 0);
  for (const char* f : {"summary.json", "summary_runs.csv", "calibration.json", "manifest.tsv"}) {
    EXPECT_EQ(ReadAll(dir + "/" + f), ReadAll(local + "/" + f)) << f;
  }

  // A folder of another configuration is refused; an incomplete run is listed.
  std::ofstream(dir + "/config_hash.txt") << "ffffffffffffffff\n";
  EXPECT_NE(RunRow(dir, *m, 0, &backend).find("another configuration"), std::string::npos);
  std::ofstream(dir + "/config_hash.txt") << sc.hash << "\n";
  fs::remove(dir + "/runs/S3_seed2/run.json");
  out = Collect(dir, *m, false, Env::Default());
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->incomplete, 1);
  EXPECT_NE(ReadAll(dir + "/summary.json").find("S3_seed2"), std::string::npos);
  fs::remove_all(local);
  fs::remove_all(dir);
}

// ---- Emitters ----------------------------------------------------------------------------

EmitOptions Emit(const std::string& dir) {
  EmitOptions o;
  o.noisevsl = "/opt/noise vsl/bin/noisevsl";
  o.dir = dir;
  return o;
}

TEST(Emit, OptionsThatCannotGoVerbatimIntoAScriptAreRefused) {
  EXPECT_TRUE(CheckEmitOptions(Emit("/scratch/u/exp")).ok());
  for (const std::string& dir : {std::string("relative"), std::string("/a\nb"),
                                 std::string("/a%jb"), std::string("/a\x1b[2J"), std::string("")}) {
    EXPECT_EQ(CheckEmitOptions(Emit(dir)).code(), StatusCode::kInvalidInput) << dir;
  }
  EmitOptions o = Emit("/x");
  for (const char* mem : {"2G", "500M", "1024"}) {
    o.mem = mem;
    EXPECT_TRUE(CheckEmitOptions(o).ok()) << mem;
  }
  for (const char* mem : {"", "2GB", "G", "2G\n#SBATCH --x", "-1"}) {
    o.mem = mem;
    EXPECT_FALSE(CheckEmitOptions(o).ok()) << mem;
  }
  o.mem = "2G";
  for (const char* t : {"30", "10:00", "4:00:00", "1-00", "2-12:30:00"}) {
    o.time = t;
    EXPECT_TRUE(CheckEmitOptions(o).ok()) << t;
  }
  for (const char* t : {"", "1:2:3:4", "a", "1-", "4:00:00 --x", "-5"}) {
    o.time = t;
    EXPECT_FALSE(CheckEmitOptions(o).ok()) << t;
  }
  o.time = "1:00:00";
  o.partition = "gpu;rm -rf";
  EXPECT_FALSE(CheckEmitOptions(o).ok());
  o.partition = "";
  o.cpus = 0;
  EXPECT_FALSE(CheckEmitOptions(o).ok());
}

results::Manifest PaperManifest() {
  const config::Scenario sc = ThreeScenarios(config::TargetCalibration::kBaseline);
  Plan plan = *PlanExperiment(sc, Opts(0), kNone);
  results::Manifest m;
  EXPECT_TRUE(AppendPlanRows(plan, sc, "", "", &m).ok());
  return m;
}

std::string Shell(const std::string& script) {
  const std::string path = FreshDir("sh") + ".sh";
  std::ofstream(path) << script;
  FILE* p = ::popen(("sh " + path + " 2>&1").c_str(), "r");
  std::string out;
  char buf[256];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  if (p != nullptr) ::pclose(p);
  fs::remove(path);
  return out;
}

// Everything up to and including the DIR= line of a script: what the shell makes of the paths.
std::string Preamble(const std::string& text) {
  const std::size_t at = text.find("\nDIR=");
  return text.substr(0, text.find('\n', at + 1) + 1);
}

TEST(Emit, SlurmChainAndPathsThatAShellReadsBackVerbatim) {
  const std::string hostile = "/tmp/it's $(touch /tmp/pwned) `id` \"q\" \\ ; & | *";
  const auto files = EmitSlurm(PaperManifest(), Emit(hostile));
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[0].name, "slurm/runs-1.sbatch");
  EXPECT_NE(files[0].text.find("#SBATCH --array=0-2\n"), std::string::npos);
  EXPECT_NE(files[2].text.find("#SBATCH --array=3-8\n"), std::string::npos);
  EXPECT_NE(files[0].text.find("#SBATCH --requeue\n"), std::string::npos);
  EXPECT_NE(files[1].text.find("collect \"$DIR\" --calibration"), std::string::npos);
  const std::string& submit = files[4].text;
  EXPECT_NE(submit.find("--dependency=afterok:$j1 "), std::string::npos);
  EXPECT_NE(submit.find("--dependency=afterok:$j3 "), std::string::npos);
  for (const auto& f : files) {
    const std::string out = Shell(Preamble(f.text) + "printf '%s|' \"$DIR\"\n");
    EXPECT_EQ(out, hostile + "|") << f.name;
    // #SBATCH lines carry only checked values: no path, no configuration text.
    std::istringstream lines(f.text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("#SBATCH", 0) == 0) {
        EXPECT_EQ(line.find('/'), std::string::npos) << line;
      }
    }
  }
  const auto parallel = EmitParallel(PaperManifest(), Emit(hostile));
  ASSERT_EQ(parallel.size(), 1u);
  EXPECT_NE(parallel[0].text.find("parallel --will-cite -q"), std::string::npos);
  EXPECT_NE(parallel[0].text.find("::: 0 1 2\n"), std::string::npos);
  EXPECT_NE(parallel[0].text.find("::: 3 4 5 6 7 8\n"), std::string::npos);
  EXPECT_EQ(Shell(Preamble(parallel[0].text) + "printf '%s|%s|' \"$NOISEVSL\" \"$DIR\"\n"),
            "/opt/noise vsl/bin/noisevsl|" + hostile + "|");
  EXPECT_FALSE(fs::exists("/tmp/pwned"));
}

// A sweep folder: the step between the arrays is `sweep --plan-only` (the calibrations of
// every point) and the last `sweep` (summaries, sweep.csv), never `collect`, which does not
// know the sharing rule; the sweep file's path reaches the shell verbatim.
TEST(Emit, ASweepsStepsRunTheSweepCommandWithItsFile) {
  const std::string hostile = "/tmp/s w'eep $(touch /tmp/pwned2).toml";
  EmitOptions o = Emit("/scratch/sweep");
  o.sweep_file = hostile;
  ASSERT_TRUE(CheckEmitOptions(o).ok());
  const auto files = EmitSlurm(PaperManifest(), o);
  ASSERT_EQ(files.size(), 5u);
  EXPECT_NE(files[1].text.find("exec \"$NOISEVSL\" sweep --config \"$SWEEP\" --out \"$DIR\" "
                               "--plan-only\n"),
            std::string::npos);
  EXPECT_NE(files[3].text.find("exec \"$NOISEVSL\" sweep --config \"$SWEEP\" --out \"$DIR\" "
                               "--jobs 1\n"),
            std::string::npos);
  for (const auto& f : files) {
    EXPECT_EQ(f.text.find("\"$NOISEVSL\" collect"), std::string::npos) << f.name;
    if (f.name == "slurm/submit.sh") continue;
    EXPECT_EQ(Shell(f.text.substr(0, f.text.find("\nexec ") + 1) + "printf '%s|' \"$SWEEP\"\n"),
              hostile + "|")
        << f.name;
  }
  const auto parallel = EmitParallel(PaperManifest(), o);
  ASSERT_EQ(parallel.size(), 1u);
  const std::string& p = parallel[0].text;
  const std::size_t cal = p.find("sweep --config \"$SWEEP\" --out \"$DIR\" --plan-only\n");
  ASSERT_NE(cal, std::string::npos);
  EXPECT_LT(p.find("::: 0 1 2\n"), cal);
  EXPECT_GT(p.find("::: 3 4 5 6 7 8\n"), cal);
  EXPECT_NE(p.find("sweep --config \"$SWEEP\" --out \"$DIR\" --jobs 1\n"), std::string::npos);
  EXPECT_EQ(p.find("\"$NOISEVSL\" collect"), std::string::npos);
  EXPECT_FALSE(fs::exists("/tmp/pwned2"));
  for (const std::string bad : {"relative.toml", "/a\nb.toml", "/a%a.toml"}) {
    o.sweep_file = bad;
    EXPECT_EQ(CheckEmitOptions(o).code(), StatusCode::kInvalidInput) << bad;
  }
}

TEST(Emit, WithoutWaitingRowsOneArrayAndTheCollectJob) {
  const config::Scenario sc = ThreeScenarios(config::TargetCalibration::kConfig);
  Plan plan = *PlanExperiment(sc, Opts(1), kNone);
  results::Manifest m;
  ASSERT_TRUE(AppendPlanRows(plan, sc, "", "", &m).ok());
  const auto files = EmitSlurm(m, Emit("/x"));
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].name, "slurm/runs-2.sbatch");
  EXPECT_NE(files[0].text.find("#SBATCH --array=0-2\n"), std::string::npos);
  EXPECT_EQ(files[2].text.find("calibrate"), std::string::npos);
}

}  // namespace
}  // namespace noisevsl::campaign
