// The results layer: every file type written and read back (same bytes), the CSV reader
// on hostile input, mean/sd, the period of a clock time, the run.json seal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "noisevsl/results/calibration.h"
#include "noisevsl/results/csv.h"
#include "noisevsl/results/experiment_summary.h"
#include "noisevsl/results/run_summary.h"
#include "noisevsl/results/run_tables.h"
#include "noisevsl/results/stats.h"
#include "testing/fixtures.h"

namespace noisevsl::results {
namespace {

namespace fs = std::filesystem;

TEST(MeanSd, SampleStandardDeviationOfTheFiniteValues) {
  const std::vector<double> xs = {1.0, 2.0, 3.0, 4.0};
  const MeanSd s = ComputeMeanSd(xs);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-12);  // n − 1
  EXPECT_EQ(s.n, 4);
  const std::vector<double> one = {7.0, kNaN, -INFINITY};
  EXPECT_DOUBLE_EQ(ComputeMeanSd(one).mean, 7.0);
  EXPECT_TRUE(std::isnan(ComputeMeanSd(one).sd));
  EXPECT_EQ(ComputeMeanSd(one).n, 1);
  EXPECT_TRUE(std::isnan(ComputeMeanSd({}).mean));
}

TEST(Csv, QuotedFieldsCrlfAndBlankLines) {
  auto t = CsvTable::Parse("a,b,c\r\n1,\"x, \"\"y\"\"\",\r\n\r\n2,z,3\n", "t.csv");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->rows(), 2u);
  std::vector<std::string> b;
  ASSERT_TRUE(t->StringColumn("b", &b).ok());
  EXPECT_EQ(b[0], "x, \"y\"");
  std::vector<double> c;
  ASSERT_TRUE(t->NumberColumn("c", &c, true).ok());
  EXPECT_TRUE(std::isnan(c[0]));
  EXPECT_FALSE(t->NumberColumn("c", &c, false).ok());
  EXPECT_EQ(CsvField("x, \"y\"\nz"), "\"x, \"\"y\"\" z\"");
  auto back = CsvTable::Parse("e\n" + CsvField("a,\"b\"") + "\n", "back.csv");
  ASSERT_TRUE(back.ok());
  ASSERT_TRUE(back->StringColumn("e", &b).ok());
  EXPECT_EQ(b[0], "a,\"b\"");
}

TEST(Csv, HostileInputIsAnErrorNamingFileAndLine) {
  auto bad = [](std::string_view text) {
    auto t = CsvTable::Parse(text, "h.csv");
    return t.ok() ? std::string("ok") : t.status().message();
  };
  EXPECT_NE(bad("a,b\n1\n").find("h.csv:2: expected 2 fields (as the header), got 1"),
            std::string::npos);
  EXPECT_NE(bad("a\n\"open\n").find("h.csv:2"), std::string::npos);
  EXPECT_NE(bad("a\n\"x\"y\n").find("text after the closing quote"), std::string::npos);
  EXPECT_NE(bad("a,a\n").find("h.csv:1: column \"a\" appears twice"), std::string::npos);
  EXPECT_NE(bad("").find("h.csv: empty file"), std::string::npos);
  EXPECT_NE(bad(std::string(kMaxCsvColumns + 1, ',')).find("more than 1024 fields"),
            std::string::npos);
  // A field of the file in a message is escaped: no terminal control bytes get through.
  auto t = CsvTable::Parse("n\n\x1b[31mred\n", "h.csv");
  ASSERT_TRUE(t.ok());
  std::vector<double> n;
  const Status st = t->NumberColumn("n", &n, false);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message().find('\x1b'), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("h.csv:2: n: expected a number"), std::string::npos);
  EXPECT_NE(t->NumberColumn("m", &n, true).message().find("h.csv:1: missing column \"m\""),
            std::string::npos);
}

TEST(RunTables, EveryTableReadsBackToTheSameBytes) {
  ReceiverSeries r{{10, 20}, {25210, 25220}, {61.5, kNaN}, {60.25, 59.0}, {3, 0}};
  auto rr = ParseReceiverCsv(ReceiverCsv(r), "r.csv");
  ASSERT_TRUE(rr.ok()) << rr.status().ToString();
  EXPECT_EQ(ReceiverCsv(*rr), ReceiverCsv(r));
  EXPECT_TRUE(std::isnan(rr->lp_dba[1]));  // empty = silence

  ControlSeries c;
  c.num_stages = 2;
  c.time_s = {60};
  c.clock_s = {25260};
  c.period = {"day"};
  for (auto& f : c.flow_vph) f = {1200.5};
  c.indicator_obs_dba = {88.125};
  c.indicator_stage_dba = {{88.0}, {kNaN}};
  c.target_dba = {kNaN};
  c.desired_stage = {kNaN};
  c.active_stage = {1};
  c.persistence_count = {2};
  c.reason = {"ok"};
  c.pass_kmh = {90};
  c.hgv_kmh = {80};
  c.speed_e2_kmh = {std::vector<double>{95.5}, {81.0}, {kNaN}};
  const std::string ctext = ControlCsv(c);
  auto cr = ParseControlCsv(ctext, "c.csv");
  ASSERT_TRUE(cr.ok()) << cr.status().ToString();
  EXPECT_EQ(cr->num_stages, 2);
  EXPECT_EQ(ControlCsv(*cr), ctext);

  StabilitySeries s{{"veh0", "veh1"}, {"1", "3"}, {"car", "hgv"}, {1.5, 2},
                    {0.5, 0.25},      {1.125, 2}, {3, 0}};
  auto sr = ParseStabilityCsv(StabilityCsv(s), "s.csv");
  ASSERT_TRUE(sr.ok()) << sr.status().ToString();
  EXPECT_EQ(StabilityCsv(*sr), StabilityCsv(s));

  LimitsSeries l{{}, {0, 900}, {25200, 26100}, {0, kNaN}, {100, 90}, {80, 80}};
  auto lr = ParseLimitsCsv(LimitsCsv(l), "l.csv");
  ASSERT_TRUE(lr.ok()) << lr.status().ToString();
  EXPECT_EQ(LimitsCsv(*lr), LimitsCsv(l));
  EXPECT_EQ(LimitsCsv(l).rfind("time_s,", 0), 0U);  // the corridor: no gantry column
  // A road: the gantry of every row first.
  LimitsSeries road{{"g1", "g2"}, {0, 0}, {25200, 25200}, {0, 2}, {100, 80}, {80, 80}};
  auto lroad = ParseLimitsCsv(LimitsCsv(road), "l.csv");
  ASSERT_TRUE(lroad.ok()) << lroad.status().ToString();
  EXPECT_EQ(lroad->gantry, (std::vector<std::string>{"g1", "g2"}));
  EXPECT_EQ(LimitsCsv(*lroad), LimitsCsv(road));
  EXPECT_EQ(LimitsCsv(road).substr(0, 7), "gantry,");

  DemandSeries d;
  d.hour = {0, 1};
  d.clock_h = {23, 0};  // wraps midnight
  for (auto& f : d.flow_vph) f = {10.125, 20};
  d.total_vph = {50.625, 100};
  d.hgv_share_pct = {12.5, 0};
  auto dr = ParseDemandCsv(DemandHourlyCsv(d), "d.csv");
  ASSERT_TRUE(dr.ok()) << dr.status().ToString();
  EXPECT_EQ(DemandHourlyCsv(*dr), DemandHourlyCsv(d));
}

TEST(RunTables, RequiredColumnsOnly) {
  // Calibration reads two columns of control_60s.csv; the others may be absent.
  auto c = ParseControlCsv("time_s,clock_s,indicator_obs_dba\n0,25200,\n", "c.csv",
                           {"clock_s", "indicator_obs_dba"});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_TRUE(std::isnan(c->indicator_obs_dba[0]));
  EXPECT_TRUE(c->target_dba.empty());
  auto all = ParseControlCsv("time_s,clock_s,indicator_obs_dba\n0,25200,\n", "c.csv");
  ASSERT_FALSE(all.ok());
  EXPECT_NE(all.status().message().find("c.csv:1: missing column \"period\""), std::string::npos);
  auto d = ParseDemandCsv("hour,clock_h\n0,6\n", "d.csv", {"clock_h", "total_vph"});
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("d.csv:1: missing column \"total_vph\""), std::string::npos);
  auto x = ParseControlCsv("clock_s,indicator_obs_dba\n25260,x\n", "c.csv",
                           {"clock_s", "indicator_obs_dba"});
  ASSERT_FALSE(x.ok());
  EXPECT_NE(x.status().message().find("c.csv:2: indicator_obs_dba: expected a number, got \"x\""),
            std::string::npos);
}

RunSummary SampleRun(std::uint32_t seed, double leq) {
  RunSummary r;
  r.ok = true;
  r.scenario = "S2";
  r.seed = seed;
  r.config_hash = "h1";
  r.sumo_version = "SUMO 1.15.0";
  r.noisevsl_version = "0.1.0";
  r.wall_time_s = 12.5;
  r.sim_time_s = 4500;
  r.leq_dba = {{"24h", leq}, {"day", leq + 1}, {"night", kNaN}};
  r.speed_kmh = {{"car", {{"24h", 90.5}, {"day", 91}}, 1234}, {"all", {{"24h", 88}}, 1500}};
  r.stages = {{"day", {0.25, 0.75}, 3, 60}, {"night", {1.0, 0.0}, 0, 0}};
  r.stability = {{"car", 0.5, 1.25, 2.0, 100}, {"hgv", kNaN, kNaN, kNaN, 0}};
  r.period_means_dba = NamedValues{{"day", 89.5}, {"night", 80}};
  r.anomalies = {{"teleports", seed}, {"collisions", 0}};
  r.vehicles_inserted = 1000;
  r.vehicles_arrived = 990;
  return r;
}

TEST(RunSummary, ReadsBackToTheSameBytesAndSealVerifies) {
  const std::string text = RunSummaryJson(SampleRun(1, 60));
  auto back = ParseRunSummary(text, "run.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(RunSummaryJson(*back), text);
  EXPECT_TRUE(std::isnan(ValueOf(back->leq_dba, "night")));  // null
  EXPECT_EQ(back->stages[0].intervals, 60);

  const test::TempDir dir_tmp("results_seal");
  const std::string dir = dir_tmp.path();
  const std::vector<std::pair<std::string, std::string>> files = {{"a.csv", "x\n1\n"}};
  test::WriteFile(dir + "/a.csv", files[0].second);
  test::WriteFile(dir + "/run.json", *SealRunJson(text, files));
  EXPECT_EQ(IncompleteRunReason(dir, "h1", "S2", 1, Env::Default()), "");
  EXPECT_EQ(RunConfigHash(dir, Env::Default()), "h1");
  EXPECT_NE(IncompleteRunReason(dir, "h2", "S2", 1, Env::Default()).find("another configuration"),
            std::string::npos);
  EXPECT_NE(IncompleteRunReason(dir, "h1", "S2", 2, Env::Default()).find("scenario or seed"),
            std::string::npos);
  test::WriteFile(dir + "/a.csv", "x\n2\n");
  EXPECT_NE(IncompleteRunReason(dir, "h1", "S2", 1, Env::Default()).find("contents differ"),
            std::string::npos);
  test::WriteFile(dir + "/a.csv", "x\n");
  EXPECT_NE(IncompleteRunReason(dir, "h1", "S2", 1, Env::Default()).find("truncated"),
            std::string::npos);
  test::WriteFile(dir + "/run.json", text);  // unsealed
  EXPECT_NE(IncompleteRunReason(dir, "h1", "S2", 1, Env::Default()).find("no \"digest\""),
            std::string::npos);
  test::WriteFile(dir + "/run.json", FailedRunJson("S2", 1, "h1", Status::External("SUMO failed")));
  auto failed = ReadRunSummary(dir, Env::Default());
  ASSERT_TRUE(failed.ok()) << failed.status().ToString();
  EXPECT_FALSE(failed->ok);
  EXPECT_EQ(failed->exit_code, 4);
  EXPECT_NE(IncompleteRunReason(dir, "h1", "S2", 1, Env::Default()).find("not ok"),
            std::string::npos);
  fs::remove_all(dir);
  EXPECT_EQ(RunConfigHash(dir, Env::Default()), "");
}

TEST(RunSummary, ReceiverModelOnlyWhenNotThePapers) {
  results::RunSummary run = SampleRun(1, 60);
  const std::string paper = RunSummaryJson(run);
  EXPECT_EQ(paper.find("receiver_model"), std::string::npos);  // default bytes unchanged
  EXPECT_EQ(paper.find("leq_paper_dba"), std::string::npos);
  run.receiver_model = "cnossos";
  run.leq_paper_dba = results::NamedValues{{"24h", 70.5}, {"day", 71.25}};
  const std::string text = RunSummaryJson(run);
  auto back = ParseRunSummary(text, "run.json");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->receiver_model, "cnossos");
  ASSERT_TRUE(back->leq_paper_dba.has_value());
  EXPECT_EQ(back->leq_paper_dba->at(1).second, 71.25);
  EXPECT_EQ(RunSummaryJson(*back), text);
  auto bad = ParseRunSummary("{\"receiver_model\": \"iso\"}", "x/run.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("x/run.json: receiver_model: expected"), std::string::npos)
      << bad.status().message();
}

TEST(RunSummary, MalformedSectionsNameTheKeyPath) {
  auto r = ParseRunSummary("{\"stages\": {\"day\": {\"share\": [40, 60]}}}", "x/run.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find(
                "x/run.json: stages.day.share[0]: expected a share of control intervals"),
            std::string::npos)
      << r.status().message();
  r = ParseRunSummary("{\"leq_dba\": {\"24h\": \"loud\"}}", "x/run.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("x/run.json: leq_dba.24h: expected a number"),
            std::string::npos);
  r = ParseRunSummary("{\"ok\": tru", "x/run.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("x/run.json: not valid JSON"), std::string::npos);
}

// The setup (issue #24): typed facts the report states instead of parsing config.toml.
TEST(ExperimentSummary, SetupWrittenAndReadBackAndChecked) {
  SummaryInput in;
  in.config_hash = "h1";
  in.seeds = {1};
  in.scenarios = {"S2"};
  in.runs = {{"S2", 1, true, "runs/S2_seed1", ""}};
  const std::vector<RunSummary> runs = {SampleRun(1, 60)};
  auto without = ParseSummaryJson(SummaryJson(in, runs), "summary.json");
  ASSERT_TRUE(without.ok()) << without.status().ToString();
  EXPECT_FALSE(without->setup.has_value());
  in.setup = ExperimentSetup{"station",
                             "BASt annual statistics 2023",
                             "BASt station 6912",
                             6,
                             25,
                             1,
                             ScenarioRoles{"base", "vsl", ""},
                             {}};
  const std::string text = SummaryJson(in, runs);
  auto with = ParseSummaryJson(text, "summary.json");
  ASSERT_TRUE(with.ok()) << with.status().ToString();
  ASSERT_TRUE(with->setup.has_value());
  EXPECT_EQ(with->setup->demand_source, "station");
  EXPECT_EQ(with->setup->demand_description, "BASt annual statistics 2023");
  EXPECT_EQ(with->setup->duration_h, 25);
  // The roles read back; the paper's names follow them, other names stay.
  EXPECT_EQ(with->setup->roles.baseline, "base");
  EXPECT_EQ(with->setup->roles.PaperName("vsl"), "S2");
  EXPECT_EQ(with->setup->roles.PaperName("base"), "S1");
  EXPECT_EQ(with->setup->roles.PaperName("other"), "other");
  std::string unsafe = text;  // a role labels figures: only a safe name is read
  unsafe.replace(unsafe.find("\"base\""), 6, "\"a\\\"b\"");
  auto unsafe_read = ParseSummaryJson(unsafe, "summary.json");
  ASSERT_FALSE(unsafe_read.ok());
  EXPECT_NE(unsafe_read.status().message().find("setup.roles"), std::string::npos)
      << unsafe_read.status().message();
  std::string bad = text;
  bad.replace(bad.find("\"station\""), 9, "\"file\"");
  auto refused = ParseSummaryJson(bad, "summary.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("summary.json: setup.demand_source"), std::string::npos)
      << refused.status().message();
}

// The roles of a configuration come from its kinds, not its names.
TEST(ScenarioRoles, FromTheKindsOfTheScenarios) {
  config::Scenario sc;
  sc.scenarios = {{"low", "", config::ScenarioKind::kStatic, {60, 60}},
                  {"vsl", "", config::ScenarioKind::kController, {}},
                  {"base", "", config::ScenarioKind::kStatic, {100, 80}}};
  sc.experiment.calibration_scenario = "base";
  ScenarioRoles r = RolesOf(sc);
  EXPECT_EQ(r.baseline, "base");
  EXPECT_EQ(r.controller, "vsl");
  EXPECT_EQ(r.low, "low");
  sc.experiment.calibration_scenario = "vsl";  // not static: the first static is the baseline
  r = RolesOf(sc);
  EXPECT_EQ(r.baseline, "low");
  EXPECT_EQ(r.low, "base");
  const ScenarioRoles paper = PaperNamedRoles();
  EXPECT_EQ(paper.PaperName("S3"), "S3");
  EXPECT_EQ(paper.low, "S3");
}

TEST(ExperimentSummary, WrittenAndReadBack) {
  SummaryInput in;
  in.config_hash = "h1";
  in.seeds = {1, 2, 3};
  in.scenarios = {"S2"};
  in.runs = {{"S2", 1, true, "runs/S2_seed1", ""},
             {"S2", 2, true, "runs/S2_seed2", ""},
             {"S2", 3, false, "runs/S2_seed3", "external tool: SUMO failed, \"badly\""}};
  const std::vector<RunSummary> runs = {SampleRun(1, 60), SampleRun(2, 62), {}};
  auto s = ParseSummaryJson(SummaryJson(in, runs), "summary.json");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const ScenarioSummary& s2 = s->scenarios.at(0);
  EXPECT_EQ(s2.OkRuns(), 2);
  EXPECT_DOUBLE_EQ(s2.leq_dba.at("24h").mean, 61);
  EXPECT_DOUBLE_EQ(s2.leq_dba.at("24h").sd, std::sqrt(2.0));
  EXPECT_TRUE(std::isnan(s2.leq_dba.at("night").mean));
  EXPECT_DOUBLE_EQ(s2.stage_share.at("day").at(1).mean, 0.75);
  EXPECT_DOUBLE_EQ(s2.transitions.at("day").mean, 3);
  EXPECT_EQ(s->failed_runs, std::vector<std::string>{"S2_seed3"});
  EXPECT_EQ(s->periods, (std::vector<std::string>{"day", "night"}));
  ASSERT_EQ(s->anomalies.size(), 2u);
  EXPECT_DOUBLE_EQ(s->anomalies[0].second, 3);  // teleports 1 + 2
  auto csv = CsvTable::Parse(SummaryRunsCsv(in, runs), "summary_runs.csv");
  ASSERT_TRUE(csv.ok()) << csv.status().ToString();
  std::vector<std::string> errors, leq;
  ASSERT_TRUE(csv->StringColumn("error", &errors).ok());
  EXPECT_EQ(errors[2], "external tool: SUMO failed, \"badly\"");
  ASSERT_TRUE(csv->StringColumn("leq_24h_dba", &leq).ok());
  EXPECT_EQ(leq[1], "62.000");
  EXPECT_EQ(leq[2], "");
  auto escape = ParseSummaryJson(
      "{\"scenarios\": {\"S1\": {\"runs\": [{\"seed\": 1, \"ok\": true, \"dir\": \"../..\"}]}}}",
      "summary.json");
  ASSERT_FALSE(escape.ok());
  EXPECT_NE(escape.status().message().find("dir: expected \"runs/S1_seed1\""), std::string::npos);
}

TEST(Calibration, ReadsBackToTheSameBytes) {
  Calibration c;
  c.method = "baseline";
  c.config_hash = "h1";
  c.delta_l_db = 1.5;
  c.periods = {{"day", 89.25, 87.75, 89.54, "baseline", 0.5, {89.0, 89.5}},
               {"late", 80, 78.5, kNaN, "config", 0, {80, 80}}};
  c.source_runs = {"runs/S1_seed1", "runs/S1_seed2"};
  const std::string text = CalibrationJson(c);
  auto back = ParseCalibration(text, "calibration.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(back->present);
  EXPECT_TRUE(std::isnan(back->periods[1].paper_mean_level_dba));
  EXPECT_EQ(CalibrationJson(*back), text);
  c.method = "config";
  const std::string config = CalibrationJson(c);
  EXPECT_EQ(config.find("per_run_dba"), std::string::npos);
  auto bad = ParseCalibration("{\"periods\": [{\"name\": \"day\"}]}", "calibration.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("periods[0].mean_level_dba: missing"), std::string::npos);
}

}  // namespace
}  // namespace noisevsl::results
