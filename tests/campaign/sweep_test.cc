// RunSweep end to end without SUMO (the scripted backend): the points' folders, S1 shared
// within a calibration group (and the same S2 bits as a plain experiment of the point), the
// manifest, sweep.csv, and a sweep interrupted at several points and resumed giving the same
// bytes as an uninterrupted one.
#include "noisevsl/campaign/sweep.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "noisevsl/campaign/cluster.h"
#include "noisevsl/experiment/experiment.h"
#include "noisevsl/results/calibration.h"
#include "noisevsl/results/manifest.h"
#include "noisevsl/run/cancel.h"
#include "noisevsl/run/run.h"
#include "testing/fixtures.h"
#include "testing/scripted_backend.h"

namespace noisevsl::campaign {
using namespace experiment;  // NOLINT: campaigns are made of experiments
using namespace run;         // NOLINT
namespace {

namespace fs = std::filesystem;
using test::ReadFile;

struct Sweep {
  config::SweepSpec spec;
  std::string text;
  std::vector<config::SweepPoint> points;
};

Sweep Make(const std::string& axes) {
  Sweep s;
  s.text = "base = \"scripted.toml\"\nseeds = 2\n" + axes;
  Result<config::SweepSpec> spec = config::ParseSweep(s.text, "sweep.toml");
  EXPECT_TRUE(spec.ok()) << spec.status().ToString();
  s.spec = *spec;
  config::SweepBase base{testing::kScriptedToml, NOISEVSL_SOURCE_DIR, "scripted.toml"};
  Result<std::vector<config::SweepPoint>> pts = config::ExpandSweep(s.spec, base, Env::Default());
  EXPECT_TRUE(pts.ok()) << pts.status().ToString();
  s.points = *pts;
  return s;
}

// ΔL 1 and 3 dB (one S1 group) × T_discard 0.25 and 0.5 h (two groups): 4 points.
const Sweep& TwoByTwo() {
  static const Sweep s = Make(
      "[[axis]]\nkey = \"evaluation.discard_h\"\nvalues = [0.25, 0.5]\n"
      "[[axis]]\nkey = \"control.target.delta_l_db\"\nvalues = [1.0, 3.0]\n");
  return s;
}

SweepOptions Options(const std::string& dir, sim::SimulatorBackend* backend) {
  SweepOptions o;
  o.out_dir = dir;
  o.jobs = 2;
  o.progress = nullptr;
  o.env = Env::Default();
  o.backend = backend;
  return o;
}

// Every file below dir (relative path → bytes) but logs and the wall times of run.json.
std::map<std::string, std::string> Tree(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel.find("/logs/") != std::string::npos || rel.find(".noisevsl.lock") != std::string::npos)
      continue;
    std::string bytes = ReadFile(e.path().string());
    if (e.path().filename() == "run.json") {  // wall_time_s differs between runs: drop it
      const std::size_t at = bytes.find("\"wall_time_s\"");
      if (at != std::string::npos) bytes.erase(at, bytes.find(',', at) - at);
      const std::size_t d = bytes.find("\"digest\"");
      if (d != std::string::npos) bytes.erase(d);
    }
    out[rel] = bytes;
  }
  return out;
}

TEST(Sweep, SharesS1WithinACalibrationGroupAndWritesManifestAndTable) {
  const test::TempDir tmp("sweep_e2e");
  const std::string dir = tmp.File("out");
  testing::ScriptedBackend backend;
  const Sweep& s = TwoByTwo();
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(CalibrationOwners(s.points), (std::vector<std::size_t>{0, 0, 2, 2}));
  Result<SweepResult> r = RunSweep(s.spec, s.text, s.points, Options(dir, &backend), &RunOne);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // Owners: S1, S2, S3 × 2 seeds; the others S2 × 2 seeds (their static runs are the owner's).
  EXPECT_EQ(r->planned_runs, 16u);
  EXPECT_EQ(r->completed, 16);
  EXPECT_EQ(r->failed, 0);
  EXPECT_TRUE(fs::exists(dir + "/points/p00/runs/S1_seed1/run.json"));
  EXPECT_FALSE(fs::exists(dir + "/points/p01/runs/S1_seed1"));
  EXPECT_FALSE(fs::exists(dir + "/points/p01/runs/S3_seed1"));
  EXPECT_TRUE(fs::exists(dir + "/points/p02/runs/S1_seed2/run.json"));
  EXPECT_FALSE(fs::exists(dir + "/points/p03/runs/S1_seed2"));

  // p01's calibration: L̄_p from p00's S1 runs, its own ΔL and configuration hash.
  Result<results::Calibration> c0 =
      results::ParseCalibration(ReadFile(dir + "/points/p00/calibration.json"), "c0");
  Result<results::Calibration> c1 =
      results::ParseCalibration(ReadFile(dir + "/points/p01/calibration.json"), "c1");
  ASSERT_TRUE(c0.ok() && c1.ok());
  EXPECT_EQ(c1->source_runs, c0->source_runs);
  EXPECT_EQ(c1->config_hash, s.points[1].scenario.hash);
  EXPECT_DOUBLE_EQ(c1->delta_l_db, 3.0);
  ASSERT_EQ(c1->periods.size(), c0->periods.size());
  for (std::size_t p = 0; p < c0->periods.size(); ++p) {
    EXPECT_EQ(c1->periods[p].mean_level_dba, c0->periods[p].mean_level_dba);
    EXPECT_DOUBLE_EQ(c1->periods[p].target_dba, c0->periods[p].mean_level_dba - 3.0);
  }

  // A plain experiment of p01's configuration gives the same S2 bits (its own S1 runs are
  // the same simulations as p00's), and its S3 runs are p00's.
  const std::string plain = tmp.File("plain");
  ExperimentOptions eo;
  eo.out_dir = plain;
  eo.seeds = 2;
  eo.jobs = 2;
  eo.progress = nullptr;
  eo.env = Env::Default();
  eo.backend = &backend;
  ASSERT_TRUE(RunExperiment(s.points[1].scenario, s.points[1].config_text, eo, &RunOne).ok());
  for (const char* run : {"S2_seed1", "S2_seed2"}) {
    for (const char* f : {"receiver_10s.csv", "control_60s.csv", "limits.csv"}) {
      EXPECT_TRUE(ReadFile(dir + "/points/p01/runs/" + run + "/" + f) ==
                  ReadFile(plain + "/runs/" + run + "/" + f))
          << run << "/" << f;
    }
  }
  // The noise and the traffic of S1 and S3 do not depend on ΔL (the calibration key's rule).
  for (const char* run : {"S1_seed1", "S3_seed2"}) {
    for (const char* f : {"receiver_10s.csv", "limits.csv", "stability_e1.csv"}) {
      EXPECT_TRUE(ReadFile(dir + "/points/p00/runs/" + run + "/" + f) ==
                  ReadFile(plain + "/runs/" + run + "/" + f))
          << run << "/" << f;
    }
  }

  // The manifest: every run; p01's S2 rows wait for p00's S1 rows.
  Result<results::Manifest> m =
      results::ParseManifest(ReadFile(dir + "/manifest.tsv"), dir + "/manifest.tsv");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->rows.size(), 16u);
  std::vector<std::size_t> p00_s1;
  for (const results::ManifestRow& row : m->rows) {
    if (row.sweep_point == "p00" && row.scenario == "S1") p00_s1.push_back(row.index);
    EXPECT_EQ(row.run_dir.rfind("points/" + row.sweep_point + "/runs/", 0), 0u) << row.run_dir;
  }
  ASSERT_EQ(p00_s1.size(), 2u);
  int waiting = 0;
  for (const results::ManifestRow& row : m->rows) {
    if (row.sweep_point == "p01" && row.scenario == "S2") {
      EXPECT_EQ(row.waits_for, p00_s1);
      ++waiting;
    }
    if (row.sweep_point == "p01") {
      EXPECT_EQ(row.scenario, "S2");
    }
  }
  EXPECT_EQ(waiting, 2);
  // `noisevsl run --manifest --index N` of a p01 S2 row: ready, with p01's calibration.
  for (const results::ManifestRow& row : m->rows) {
    if (row.sweep_point != "p01" || row.scenario != "S2") continue;
    Result<config::Scenario> sc = LoadRowScenario(dir, *m, row, Env::Default());
    ASSERT_TRUE(sc.ok()) << sc.status().ToString();
    EXPECT_EQ(sc->hash, s.points[1].scenario.hash);
    EXPECT_EQ(RowNotReady(dir, *m, row, *sc, Env::Default()), "");
    Result<std::vector<double>> means = RowPeriodMeans(dir, row, *sc, Env::Default());
    ASSERT_TRUE(means.ok()) << means.status().ToString();
    ASSERT_EQ(means->size(), c1->periods.size());
    for (std::size_t p = 0; p < means->size(); ++p)
      EXPECT_EQ((*means)[p], c1->periods[p].mean_level_dba);
  }

  // sweep.csv: every point × scenario, S1 and S3 of p01 from p00, ΔLeq against S1.
  Result<results::SweepTable> t = results::ParseSweepCsv(ReadFile(dir + "/sweep.csv"), "sweep.csv");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->axes,
            (std::vector<std::string>{"evaluation.discard_h", "control.target.delta_l_db"}));
  ASSERT_EQ(t->rows.size(), 12u);
  EXPECT_EQ(t->rows[3].point, "p01");
  EXPECT_EQ(t->rows[3].scenario, "S1");
  EXPECT_EQ(t->rows[3].static_from, "p00");
  EXPECT_EQ(t->rows[3].axis_values, (std::vector<std::string>{"0.25", "3"}));
  EXPECT_EQ(t->rows[5].scenario, "S3");
  EXPECT_EQ(t->rows[5].static_from, "p00");
  EXPECT_EQ(results::SweepCsv(*t).find("p01,S3,p00,0.25,3,2,") != std::string::npos, true);
  const int leq = t->Metric("leq_24h_dba"), dleq = t->Metric("delta_leq_24h_db");
  ASSERT_GE(leq, 0);
  ASSERT_GE(dleq, 0);
  EXPECT_EQ(t->rows[3].n_ok, 2);
  EXPECT_NEAR(t->rows[3].metrics[static_cast<std::size_t>(dleq)].mean, 0, 1e-9);
  EXPECT_NEAR(t->rows[4].metrics[static_cast<std::size_t>(dleq)].mean,
              t->rows[4].metrics[static_cast<std::size_t>(leq)].mean -
                  t->rows[0].metrics[static_cast<std::size_t>(leq)].mean,
              1e-3);
  EXPECT_EQ(results::SweepCsv(*t), ReadFile(dir + "/sweep.csv"));  // read back, same bytes

  // A larger ΔL never makes S2 louder on the same seeds (and the helper finds a violation).
  EXPECT_TRUE(results::MonotonicViolations(*t, "control.target.delta_l_db", "leq_24h_dba", "S2",
                                           /*non_increasing=*/true)
                  .empty());
  // Asked the other way round, it names the pair (S2 is quieter at ΔL 3 than at 1).
  const std::size_t lq = static_cast<std::size_t>(leq);
  ASSERT_LT(t->rows[4].metrics[lq].mean, t->rows[1].metrics[lq].mean);
  const std::vector<std::string> v = results::MonotonicViolations(
      *t, "control.target.delta_l_db", "leq_24h_dba", "S2", /*non_increasing=*/false);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].rfind("p00 -> p01: leq_24h_dba", 0), 0u) << v[0];

  // Again: nothing runs, the same sweep.csv.
  const std::string csv = ReadFile(dir + "/sweep.csv");
  r = RunSweep(s.spec, s.text, s.points, Options(dir, &backend), &RunOne);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->skipped, 16);
  EXPECT_EQ(r->completed, 0);
  EXPECT_EQ(ReadFile(dir + "/sweep.csv"), csv);

  // Another sweep file in the folder is refused.
  Sweep other = Make("[[axis]]\nkey = \"control.target.delta_l_db\"\nvalues = [2.0]\n");
  r = RunSweep(other.spec, other.text, other.points, Options(dir, &backend), &RunOne);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("another sweep"), std::string::npos);
}

// Interrupted (SIGTERM, as from `kill`) after the k-th run, resumed until complete: the
// same bytes as an uninterrupted sweep, for several k across the points.
TEST(Sweep, InterruptedAtSeveralPointsAndResumedEqualsAnUninterruptedSweep) {
  const test::TempDir tmp("sweep_resume");
  testing::ScriptedBackend backend;
  const Sweep& s = TwoByTwo();
  const std::string clean = tmp.File("clean");
  ASSERT_TRUE(RunSweep(s.spec, s.text, s.points, Options(clean, &backend), &RunOne).ok());
  const std::map<std::string, std::string> want = Tree(clean);
  ASSERT_GT(want.size(), 60u);
  for (int k : {1, 5, 9, 14}) {
    const std::string dir = tmp.File("cut" + std::to_string(k));
    SweepOptions o = Options(dir, &backend);
    int ended = 0;
    o.on_run_finished = [&ended, k](const RunRecord&) {
      if (++ended == k) ::kill(::getpid(), SIGTERM);
    };
    Result<SweepResult> r = RunSweep(s.spec, s.text, s.points, o, &RunOne);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_TRUE(r->cancelled) << k;
    EXPECT_FALSE(fs::exists(dir + "/sweep.csv"));
    int rounds = 0;
    do {
      r = RunSweep(s.spec, s.text, s.points, Options(dir, &backend), &RunOne);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
    } while (r->cancelled && ++rounds < 3);
    EXPECT_FALSE(r->cancelled);
    EXPECT_EQ(r->failed, 0);
    EXPECT_GT(r->skipped, 0) << k;
    const std::map<std::string, std::string> got = Tree(dir);
    EXPECT_EQ(got.size(), want.size()) << k;
    for (const auto& [path, bytes] : want) {
      auto it = got.find(path);
      EXPECT_TRUE(it != got.end() && it->second == bytes)
          << "interrupted after run " << k << ": " << path << " differs";
    }
  }
  struct sigaction sa {};
  sigaction(SIGTERM, nullptr, &sa);
  EXPECT_EQ(sa.sa_handler, SIG_DFL);  // the handlers are restored
}

TEST(Sweep, PlanOnlyWritesTheFoldersAndTheManifestAndRunsNothing) {
  const test::TempDir tmp("sweep_plan");
  const std::string dir = tmp.File("out");
  testing::ScriptedBackend backend;
  const Sweep& s = TwoByTwo();
  SweepOptions o = Options(dir, &backend);
  o.plan_only = true;
  int calls = 0;
  RunFn count = [&calls](const RunRequest&) {
    ++calls;
    return Status::Ok();
  };
  Result<SweepResult> r = RunSweep(s.spec, s.text, s.points, o, count);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(r->planned_runs, 16u);
  for (const char* p : {"p00", "p01", "p02", "p03"}) {
    EXPECT_TRUE(fs::exists(dir + "/points/" + p + "/config.toml")) << p;
    EXPECT_TRUE(fs::exists(dir + "/points/" + p + "/config_hash.txt")) << p;
  }
  EXPECT_FALSE(fs::exists(dir + "/points/p01/calibration.json"));  // p00's S1 not run yet
  EXPECT_FALSE(fs::exists(dir + "/sweep.csv"));
  // A scheduler's task of a p01 S2 row does not start before p00's S1 rows (exit 75).
  Result<results::Manifest> m =
      results::ParseManifest(ReadFile(dir + "/manifest.tsv"), dir + "/manifest.tsv");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  bool checked = false;
  for (const results::ManifestRow& row : m->rows) {
    if (row.sweep_point != "p01" || row.scenario != "S2") continue;
    Result<config::Scenario> sc = LoadRowScenario(dir, *m, row, Env::Default());
    ASSERT_TRUE(sc.ok()) << sc.status().ToString();
    const std::string why = RowNotReady(dir, *m, row, *sc, Env::Default());
    EXPECT_NE(why.find("points/p00/runs/S1_seed1"), std::string::npos) << why;
    checked = true;
  }
  EXPECT_TRUE(checked);
}

}  // namespace
}  // namespace noisevsl::campaign
