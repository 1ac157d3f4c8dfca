// The sweep report (report/sweep_report.h): the Pareto front, the monotonic checks, the
// figures' data and scripts (input text only as data or inert literals), Markdown and HTML.
#include "noisevsl/report/sweep_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "noisevsl/report/figures.h"
#include "testing/fixtures.h"

namespace noisevsl::report {
namespace {

namespace fs = std::filesystem;
using results::MeanSd;
using results::SweepRow;
using results::SweepTable;

TEST(SweepReport, NonDominatedKeepsTheFastestForEachNoiseLevel) {
  const double nan = std::nan("");
  // (speed, ΔLeq): b dominates a; c and d trade off; e is NaN.
  const std::vector<bool> f =
      NonDominated({{70, -2.0}, {72, -2.5}, {60, -4.0}, {80, -1.0}, {nan, -9}, {72, -2.5}});
  EXPECT_EQ(f, (std::vector<bool>{false, true, true, true, false, true}));
}

SweepTable Table(const std::string& evil) {
  SweepTable t;
  t.axes = {"control.target.delta_l_db", "fleet.x"};
  t.metrics = {"leq_24h_dba", "speed_all_24h_kmh", "transitions_total", "delta_leq_24h_db",
               "delta_speed_all_24h_kmh"};
  const auto row = [&](std::string p, std::string sc, std::string dl, double leq, double v,
                       double dleq) {
    SweepRow r;
    r.point = std::move(p);
    r.scenario = std::move(sc);
    r.static_from = "p00";
    r.axis_values = {std::move(dl), evil};
    r.n_ok = 2;
    r.metrics = {{leq, 0.1, 2},
                 {v, 0.5, 2},
                 {3, 1, 2},
                 {dleq, results::kNaN, 2},
                 {v - 90, results::kNaN, 2}};
    return r;
  };
  t.rows = {row("p00", "S1", "0.5", 70, 90, 0), row("p00", "S2", "0.5", 69, 80, -1),
            row("p00", "S3", "0.5", 66, 60, -4), row("p01", "S2", "1.5", 67.5, 75, -2.5),
            row("p02", "S2", "3", 67.8, 65, -2.2)};  // p02: louder than p01 at a larger ΔL
  return t;
}

TEST(SweepReport, WritesTablesFrontChecksAndFigureDataWithoutRunningGnuplot) {
  const test::TempDir tmp("sweep_report");
  const std::string dir = tmp.path();
  const std::string evil = "x`touch /tmp/pwned`\"; system('id') @m |<b>";
  test::WriteFile(dir + "/sweep.csv", results::SweepCsv(Table(evil)));
  SweepReportOptions o;
  o.env = Env::Default();
  o.figures = false;
  ASSERT_TRUE(WriteSweepReport(dir, o).ok());
  const std::string md = test::ReadFile(dir + "/sweep_report.md");
  EXPECT_NE(md.find("2 of 3 S2 points are non-dominated"), std::string::npos) << md;
  EXPECT_NE(md.find("a larger ΔL never makes S2 louder: does NOT hold"), std::string::npos);
  EXPECT_NE(md.find("-2.9 dB at 68.5 km/h"), std::string::npos);  // the paper's point
  EXPECT_EQ(md.find("<b>"), std::string::npos);                   // escaped in Markdown
  const std::string html = test::ReadFile(dir + "/sweep_report.html");
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_NE(html.find("&lt;b&gt;"), std::string::npos);
  EXPECT_NE(html.find("p01 -&gt; p02: leq_24h_dba 67.5000 -&gt; 67.8000"), std::string::npos);
  // Figures: data and scripts written; no script holds the input's text outside a literal.
  for (const char* f : {"pareto", "sensitivity_0", "sensitivity_1"}) {
    const std::string gp = test::ReadFile(dir + "/sweep_figures/data/" + std::string(f) + ".gp");
    ASSERT_FALSE(gp.empty()) << f;
    EXPECT_EQ(gp.find("touch"), std::string::npos) << f;
    EXPECT_EQ(gp.find("system("), std::string::npos) << f;
  }
  const std::string front = test::ReadFile(dir + "/sweep_figures/data/pareto_front.csv");
  // p02 (65 km/h, -2.2 dB) is dominated by p01 (75 km/h, -2.5 dB); p00 is the fastest.
  EXPECT_EQ(front,
            "point,speed_kmh,delta_leq_db\n\"p01\",75.0000,-2.5000\n\"p00\",80.0000,-1.0000\n");
  EXPECT_NE(test::ReadFile(dir + "/sweep_figures/data/pareto_paper.csv").find("68.5000,-2.9000"),
            std::string::npos);
}

// Writes t as DIR/sweep.csv and the report from it, without running gnuplot.
Status ReportOf(const std::string& dir, const SweepTable& t) {
  test::WriteFile(dir + "/sweep.csv", results::SweepCsv(t));
  SweepReportOptions o;
  o.env = Env::Default();
  o.figures = false;
  return WriteSweepReport(dir, o);
}

// With issue #15's travel time in sweep.csv: a second Pareto figure, travel time against
// ΔLeq, whose front keeps the shorter travel time for each noise level; without it, none.
TEST(SweepReport, TravelTimeParetoOnlyWhenTheSweepHasTravelTimes) {
  const test::TempDir tmp("sweep_report_tt");
  const std::string dir = tmp.path();
  SweepTable t = Table("plain");
  ASSERT_TRUE(ReportOf(dir, t).ok());
  EXPECT_FALSE(fs::exists(dir + "/sweep_figures/data/pareto_travel_time.gp"));
  t.metrics.emplace_back("travel_time_all_24h_s");
  // Travel times of S1, S2 (p00), S3, S2 (p01), S2 (p02): p02 is slower and louder than p01.
  const double tt[] = {80, 90, 120, 100, 110};
  for (std::size_t i = 0; i < t.rows.size(); ++i) t.rows[i].metrics.push_back({tt[i], 1, 2});
  ASSERT_TRUE(ReportOf(dir, t).ok());
  EXPECT_FALSE(test::ReadFile(dir + "/sweep_figures/data/pareto_travel_time.gp").empty());
  EXPECT_EQ(test::ReadFile(dir + "/sweep_figures/data/pareto_tt_front.csv"),
            "point,travel_time_s,delta_leq_db\n\"p00\",90.0000,-1.0000\n\"p01\",100.0000,"
            "-2.5000\n");
  EXPECT_NE(test::ReadFile(dir + "/sweep_report.md").find("against the travel time"),
            std::string::npos);
}

// Scenarios other than S1–S3 (configs/operators.toml's comparators) appear on the Pareto
// figures as labelled reference points ("TVSL p00"), never in the S2 front; a sweep without
// them plots no such series.
TEST(SweepReport, OtherScenariosAreLabelledReferencePointsOnlyWhenPresent) {
  const test::TempDir tmp("sweep_report_other");
  const std::string dir = tmp.path();
  SweepTable t = Table("plain");
  ASSERT_TRUE(ReportOf(dir, t).ok());
  EXPECT_EQ(test::ReadFile(dir + "/sweep_figures/data/pareto.gp").find("other scenarios"),
            std::string::npos);
  SweepRow tvsl = t.rows[0];  // like S1: 90 km/h, 0 dB
  tvsl.scenario = "TVSL";
  tvsl.metrics[1] = {88, 0.5, 2};
  tvsl.metrics[3] = {-0.1, results::kNaN, 2};
  t.rows.push_back(tvsl);
  ASSERT_TRUE(ReportOf(dir, t).ok());
  EXPECT_EQ(test::ReadFile(dir + "/sweep_figures/data/pareto_other.csv"),
            "point,speed_kmh,delta_leq_db\n\"TVSL p00\",88.0000,-0.1000\n");
  const std::string gp = test::ReadFile(dir + "/sweep_figures/data/pareto.gp");
  EXPECT_NE(gp.find("'pareto_other.csv' using 2:3:1 with labels"), std::string::npos) << gp;
  EXPECT_EQ(test::ReadFile(dir + "/sweep_figures/data/pareto_front.csv").find("TVSL"),
            std::string::npos);
}

// Conditions (axes that are not control.* decisions, issue #24): the front is drawn per
// condition. At 30 % heavy vehicles every point is slower and louder than at 3 %, so one front
// over both would keep only the 3 % points; per condition each keeps its own.
TEST(SweepReport, TheFrontIsPerCondition) {
  const test::TempDir tmp("sweep_report_cond");
  const std::string dir = tmp.path();
  SweepTable t = Table("3");
  t.axes[1] = "demand.heavy_share_pct";
  const std::size_t n = t.rows.size();
  for (std::size_t i = 0; i < n; ++i) {
    SweepRow r = t.rows[i];
    r.point = "q" + r.point.substr(1);
    r.axis_values[1] = "30";
    r.metrics[1].mean -= 20;  // slower
    r.metrics[3].mean += 1;   // louder
    t.rows.push_back(r);
  }
  ASSERT_TRUE(ReportOf(dir, t).ok());
  EXPECT_EQ(test::ReadFile(dir + "/sweep_figures/data/pareto_front.csv"),
            "point,speed_kmh,delta_leq_db\n\"p01\",75.0000,-2.5000\n\"p00\",80.0000,-1.0000\n\n\n"
            "point,speed_kmh,delta_leq_db\n\"q01\",55.0000,-1.5000\n\"q00\",60.0000,0.0000\n");
  const std::string gp = test::ReadFile(dir + "/sweep_figures/data/pareto.gp");
  EXPECT_NE(gp.find("'pareto_front.csv' index 1 using 2:3"), std::string::npos) << gp;
  const std::string md = test::ReadFile(dir + "/sweep_report.md");
  EXPECT_NE(md.find("4 of 6 S2 points are non-dominated: no other S2 point of the same "
                    "condition"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| condition 2 | demand.heavy\\_share\\_pct = 30 |"), std::string::npos) << md;
}

// A longer N_persist adding transitions is explained when the initial descent from stage 0
// (N_persist × T_ctrl per stage) lasts past the warm-up, and said to be so.
TEST(SweepReport, NPersistViolationNamesTheWarmUpDescent) {
  const test::TempDir tmp("sweep_report_persist");
  const std::string dir = tmp.path();
  SweepTable t = Table("plain");
  t.axes[0] = "control.persist_intervals";
  t.rows[1].axis_values[0] = "5";
  t.rows[3].axis_values[0] = "10";
  t.rows[4].axis_values[0] = "20";
  t.rows[4].metrics[2] = {9, 1, 2};  // more transitions at N = 20 than at 10
  test::WriteFile(dir + "/sweep.csv", results::SweepCsv(t));
  SweepReportOptions o;
  o.env = Env::Default();
  o.figures = false;
  o.discard_s = 1800;  // 4 stages × 20 × 60 s = 80 min > 30 min: explained
  ASSERT_TRUE(WriteSweepReport(dir, o).ok());
  std::string md = test::ReadFile(dir + "/sweep_report.md");
  EXPECT_NE(md.find("1 pair(s) break it, all explained by the warm-up descent"), std::string::npos)
      << md;
  EXPECT_NE(md.find("with N_persist = 20 the descent takes up to 80 min, longer than the warm-up "
                    "(30 min)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("descends one stage per N_persist"), std::string::npos) << md;
  o.discard_s = 6 * 3600.0;  // the descent ends in the warm-up: not explained
  ASSERT_TRUE(WriteSweepReport(dir, o).ok());
  md = test::ReadFile(dir + "/sweep_report.md");
  EXPECT_NE(md.find("does NOT hold: 1 pair(s) break it, 0 explained by the warm-up descent, 1 not "
                    "explained"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| not explained |"), std::string::npos) << md;
}

TEST(SweepReport, RendersThePngsIntoTheHtmlWhenGnuplotRuns) {
  if (!GnuplotAvailable("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const test::TempDir tmp("sweep_report_png");
  const std::string dir = tmp.path();
  test::WriteFile(dir + "/sweep.csv", results::SweepCsv(Table("plain")));
  SweepReportOptions o;
  o.env = Env::Default();
  ASSERT_TRUE(WriteSweepReport(dir, o).ok());
  EXPECT_TRUE(fs::exists(dir + "/sweep_figures/pareto.png"));
  EXPECT_TRUE(fs::exists(dir + "/sweep_figures/sensitivity_0.svg"));
  const std::string html = test::ReadFile(dir + "/sweep_report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(test::ReadFile(dir + "/sweep_report.md").find("not drawn"), std::string::npos);
}

}  // namespace
}  // namespace noisevsl::report
