#include "noisevsl/report/figures.h"

#include <gtest/gtest.h>

#include <string>

#include "noisevsl/report/report.h"
#include "report/synthetic.h"

namespace noisevsl::report {
namespace {

TEST(Figures, ClockTicsWrapAroundMidnight) {
  EXPECT_EQ(ClockTics(7, 31, 6),
            "set xtics (\"07:00\" 7, \"13:00\" 13, \"19:00\" 19, \"01:00\" 25, \"07:00\" 31)");
  EXPECT_EQ(ClockTics(6.5, 8.2, 1),
            "set xtics (\"06:00\" 6, \"07:00\" 7, \"08:00\" 8, \"09:00\" 9)");
}

TEST(Figures, RepresentativeSeedIsClosestToTheMean) {
  ScenarioResults s;
  s.leq_dba["24h"] = {64.0, 0.2, 3};
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    RunRecord r;
    r.seed = seed;
    r.ok = r.has_run_json = true;
    r.leq_dba["24h"] = seed == 1 ? 63.7 : (seed == 2 ? 64.1 : 64.25);
    s.runs.push_back(r);
  }
  EXPECT_EQ(RepresentativeSeed(s), 2u);
  s.runs[1].ok = false;  // failed runs are never representative
  EXPECT_EQ(RepresentativeSeed(s), 3u);
}

TEST(Figures, DataFilesAndScriptsWithoutGnuplot) {
  const test::TempDir dir_tmp("report_figdata");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  ReportOptions opt;
  opt.figures = false;
  auto out = BuildReport(dir.string(), opt);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->figures.figures.size(), 6u);
  // Representative S2 seed: 24 h Leq 63.7 / 64.1 / 64.2 vs mean 64.0 → seed 2.
  EXPECT_EQ(out->figures.representative_seed, 2u);
  for (const auto& f : out->figures.figures) {
    EXPECT_TRUE(f.has_data) << f.id;
    EXPECT_FALSE(f.rendered) << f.id;
    EXPECT_GT(std::filesystem::file_size(dir / "figures/data" / (f.id + ".csv")), 100u) << f.id;
    const std::string gp = test::ReadFile(dir / "figures/data" / (f.id + ".gp"));
    EXPECT_NE(gp.find("set terminal pngcairo"), std::string::npos) << f.id;
    EXPECT_NE(gp.find("set terminal svg"), std::string::npos) << f.id;
  }
  // Fig. 2 runs on the simulated timeline: the hours after midnight follow 23:00 (24.5, ...)
  // instead of falling back to the left edge (the demand file gives the hour of the day).
  const std::string fig2 = test::ReadFile(dir / "figures/data/fig2_demand.csv");
  double previous_h = -1;
  int rows = 0;
  for (std::size_t pos = fig2.find('\n') + 1; pos < fig2.size(); pos = fig2.find('\n', pos) + 1) {
    const double x_h = std::stod(fig2.substr(pos, fig2.find(',', pos) - pos));
    EXPECT_GT(x_h, previous_h) << "row " << rows;
    previous_h = x_h;
    ++rows;
  }
  EXPECT_EQ(rows, 25);
  EXPECT_DOUBLE_EQ(previous_h, 30.5);
  // Fig. 4 bins: 5 min Leq of seed-offset levels; S3 has 2 seeds.
  const std::string fig4 = test::ReadFile(dir / "figures/data/fig4_receiver.csv");
  EXPECT_EQ(fig4.substr(0, fig4.find('\n')),
            "clock_h,S1_mean_dba,S1_sd_dba,S1_lo_dba,S1_hi_dba,S1_n,S2_mean_dba,S2_sd_dba,S2_lo_"
            "dba,S2_hi_dba,S2_n,"
            "S3_mean_dba,S3_sd_dba,S3_lo_dba,S3_hi_dba,S3_n");
  EXPECT_NE(fig4.find(",3,"), std::string::npos);
  // Fig. 3: the synthetic target has transition windows; they are drawn dashed.
  const std::string fig3 = test::ReadFile(dir / "figures/data/fig3_indicator.csv");
  EXPECT_NE(fig3.find("NaN"), std::string::npos);
  EXPECT_NE(test::ReadFile(dir / "figures/data/fig3_indicator.gp").find("set arrow"),
            std::string::npos);
}

TEST(Figures, GnuplotProducesPngAndSvgForEveryFigure) {
  if (!GnuplotAvailable("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const test::TempDir dir_tmp("report_figures");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  auto out = BuildReport(dir.string(), {});
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_TRUE(out->figures_status.ok()) << out->figures_status.ToString();
  for (const auto& f : out->figures.figures) {
    EXPECT_TRUE(f.rendered) << f.id << ": " << f.missing_reason;
    const std::string png = test::ReadFile(dir / "figures" / (f.id + ".png"));
    ASSERT_GT(png.size(), 5000u) << f.id;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f.id;
    const std::string svg = test::ReadFile(dir / "figures" / (f.id + ".svg"));
    ASSERT_GT(svg.size(), 5000u) << f.id;
    EXPECT_NE(svg.find("<svg"), std::string::npos) << f.id;
    EXPECT_FALSE(std::filesystem::exists(dir / "figures" / (".tmp-" + f.id + ".png")));
  }
}

TEST(Figures, MissingGnuplotStillWritesTheReport) {
  const test::TempDir dir_tmp("report_nognuplot");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  ReportOptions opt;
  opt.gnuplot = "/nonexistent/gnuplot";
  auto out = BuildReport(dir.string(), opt);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->figures_status.code(), StatusCode::kExternal);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  const std::string md = test::ReadFile(dir / "report.md");
  EXPECT_NE(md.find("*Figure missing: gnuplot (\"/nonexistent/gnuplot\") not found"),
            std::string::npos);
  opt.require_figures = true;
  auto strict = BuildReport(dir.string(), opt);
  ASSERT_FALSE(strict.ok());
  EXPECT_EQ(strict.status().code(), StatusCode::kExternal);
  EXPECT_EQ(WriteReport(dir.string(), opt).code(), StatusCode::kExternal);
}

// What each figure shows: its series titles and axis labels appear as text of the SVG that
// gnuplot drew from the synthetic experiment.
TEST(Figures, SvgShowsSeriesAndAxisLabels) {
  if (!GnuplotAvailable("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const test::TempDir dir_tmp("figlabels");
  const std::filesystem::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  auto out = BuildReport(dir.string(), {});
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  const std::map<std::string, std::vector<std::string>> shows = {
      {"fig2_demand",
       {"Total traffic volume (veh/h)", "HGV share (%)", "total volume (veh/h, left axis)",
        "Local time (hh:mm)", "08:00"}},
      {"fig3_indicator", {"S1 indicator (mean)", "Emission indicator L", "Local time (hh:mm)"}},
      {"fig4_receiver", {"S1 (mean", "S2 (mean", "S3 (mean", "Receiver level L"}},
      {"fig5_stages", {"desired stage", "active stage", "Active stage (car/HGV km/h)"}},
      {"fig6_stability",
       {"Speed standard deviation (m/s)", "Maximum deceleration (m/s", "paper", "HGV"}},
      {"fig7_tradeoff", {"Mean speed, all vehicles (km/h)", "paper (open)", "S2", "evening"}}};
  for (const auto& [id, texts] : shows) {
    const std::string svg = test::ReadFile(dir / "figures" / (id + ".svg"));
    ASSERT_FALSE(svg.empty()) << id;
    for (const std::string& t : texts) {
      EXPECT_NE(svg.find(t), std::string::npos) << id << ".svg does not show \"" << t << "\"";
    }
  }
}

}  // namespace
}  // namespace noisevsl::report
