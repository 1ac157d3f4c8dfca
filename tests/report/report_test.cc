#include "noisevsl/report/report.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "report/synthetic.h"

namespace noisevsl::report {
namespace {

int Count(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = haystack.find(needle); pos != std::string::npos;
       pos = haystack.find(needle, pos + 1))
    ++n;
  return n;
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
}

ExperimentResults WithSetup(std::string source, std::string description, double start_h,
                            double duration_h, double discard_h) {
  ExperimentResults r;
  r.setup = results::ExperimentSetup{
      std::move(source), std::move(description),     "a title", start_h, duration_h,
      discard_h,         results::PaperNamedRoles(), {}};
  return r;
}

TEST(DemandSource, IsTheRecordedSetupEscaped) {
  EXPECT_EQ(DemandSourceLabel(WithSetup("hourly", "BASt hourly file zst7781_2023.csv", 6, 25, 1)),
            "BASt hourly file zst7781_2023.csv");
  const std::string bad = DemandSourceLabel(WithSetup("hourly", "x\x1b[2Jy", 6, 25, 1));
  EXPECT_EQ(bad.find('\x1b'), std::string::npos) << bad;
  EXPECT_NE(DemandSourceLabel(ExperimentResults{}).find("not recorded"), std::string::npos);
}

TEST(DemandSource, TheTitleIsTheShortFormEscaped) {
  ExperimentResults r = WithSetup("station", "long", 6, 25, 1);
  r.setup->demand_title = "BASt station 6912\x1b[2J";
  EXPECT_EQ(DemandSourceTitle(r).find('\x1b'), std::string::npos);
  EXPECT_EQ(DemandSourceTitle(ExperimentResults{}), "demand source not recorded");
}

TEST(EvaluationWindow, WarnsOnlyWhenTheWindowIsNot24Hours) {
  EXPECT_EQ(EvaluationWindowNote(WithSetup("station", "", 6, 25, 1)), "");
  EXPECT_EQ(EvaluationWindowNote(WithSetup("station", "", 6, 30, 6)), "");
  const std::string shortw = EvaluationWindowNote(WithSetup("station", "", 6.5, 2, 0.5));
  EXPECT_NE(shortw.find("evaluates 1.5 h (07:00 to 08:30), not the paper's 24 h"),
            std::string::npos)
      << shortw;
  EXPECT_EQ(EvaluationWindowNote(ExperimentResults{}), "");  // a folder without the setup
}

// Builds the report of the synthetic folder once for all tests of this fixture.
class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<test::TempDir>("report_doc");
    dir_ = scratch_->path();
    testing::WriteSyntheticExperiment(dir_);
    ReportOptions opt;
    opt.figures = GnuplotAvailable("gnuplot");
    auto out = BuildReport(dir_.string(), opt);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    outcome_ = std::move(*out);
    md_ = test::ReadFile(dir_ / "report.md");
    html_ = test::ReadFile(dir_ / "report.html");
  }
  void SetUp() override { ASSERT_FALSE(md_.empty()) << "report was not built"; }
  static void TearDownTestSuite() { scratch_.reset(); }
  static inline std::unique_ptr<test::TempDir> scratch_;
  static inline std::filesystem::path dir_;
  static inline ReportOutcome outcome_;
  static inline std::string md_, html_;
};

TEST_F(ReportTest, TablesAreWrittenAsCsvAndMarkdown) {
  for (const std::string id : {"table3_overall", "table4_periods", "table5_stages", "stability_e1",
                               "calibration", "against_paper"}) {
    EXPECT_GT(std::filesystem::file_size(dir_ / "tables" / (id + ".csv")), 50u) << id;
    EXPECT_GT(std::filesystem::file_size(dir_ / "tables" / (id + ".md")), 50u) << id;
  }
}

TEST_F(ReportTest, MarkdownAndHtmlContainEveryTableAndTheVerdicts) {
  for (const auto& t : outcome_.tables.tables) {
    EXPECT_NE(md_.find("### " + t.title), std::string::npos) << t.id;
    EXPECT_NE(md_.find(t.ToMarkdown()), std::string::npos) << t.id;
    EXPECT_NE(html_.find(t.ToHtml()), std::string::npos) << t.id;
  }
  EXPECT_NE(md_.find("## Against the paper"), std::string::npos);
  EXPECT_NE(md_.find(HeadlinesMarkdown(outcome_.tables.headlines)), std::string::npos);
  EXPECT_NE(html_.find(HeadlinesHtml(outcome_.tables.headlines)), std::string::npos);
  EXPECT_NE(md_.find("**12 of 14 headline numbers reproduce.**"), std::string::npos);
  EXPECT_NE(md_.find("| Mean speed HGV S2 (24 h) | km/h | 74.0 ± 2.6 | 67.2 | 6.8 | ±5.0 | "
                     "**differs** | Table III |"),
            std::string::npos);
  // Demand provenance, seeds, versions, failures, anomalies, configuration.
  EXPECT_NE(md_.find("this experiment uses BASt station 5651 (A 4, 2021, zst5651_2021.csv) hourly "
                     "counts, direction R1, Tue-Thu working days, not the paper's BASt permanent "
                     "counting data, A66 (R1), 2023"),
            std::string::npos);
  EXPECT_NE(md_.find("seeds 1, 2, 3"), std::string::npos);
  EXPECT_NE(md_.find("SUMO 1.15.0"), std::string::npos);
  EXPECT_NE(md_.find("Failed runs (left out of every mean and sd): S3_seed3."), std::string::npos);
  EXPECT_NE(md_.find("| S3 | 3 | FAILED |"), std::string::npos);
  EXPECT_NE(md_.find("SUMO: teleport storm (150 > 100)"), std::string::npos);
  EXPECT_NE(md_.find("teleports: 7"), std::string::npos);
  EXPECT_NE(md_.find("```toml\n# synthetic test configuration"), std::string::npos);
  EXPECT_NE(html_.find("<pre><code># synthetic test configuration"), std::string::npos);
}

TEST_F(ReportTest, HtmlIsSelfContained) {
  EXPECT_EQ(html_.find("<link"), std::string::npos);
  EXPECT_EQ(html_.find("<script"), std::string::npos);
  EXPECT_EQ(html_.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html_.find("src=\"figures/"), std::string::npos);
  int rendered = 0;
  for (const auto& f : outcome_.figures.figures) rendered += f.rendered ? 1 : 0;
  EXPECT_EQ(Count(html_, "src=\"data:image/png;base64,"), rendered);
  if (rendered == 0) {
    EXPECT_NE(html_.find("Figure missing"), std::string::npos);
  }
}

TEST_F(ReportTest, RebuildingGivesIdenticalFiles) {
  ReportOptions opt;
  opt.figures = GnuplotAvailable("gnuplot");
  const std::string table3 = test::ReadFile(dir_ / "tables/table3_overall.csv");
  auto again = BuildReport(dir_.string(), opt);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(test::ReadFile(dir_ / "report.md"), md_);
  EXPECT_EQ(test::ReadFile(dir_ / "report.html"), html_);
  EXPECT_EQ(test::ReadFile(dir_ / "tables/table3_overall.csv"), table3);
}

int RunCli(const std::string& args) {
  const std::string cmd = std::string(NOISEVSL_BINARY) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(ReportCli, MissingOrMalformedSummaryExitsWith2) {
  const test::TempDir dir_tmp("report_cli");
  const std::filesystem::path dir = dir_tmp.path();
  EXPECT_EQ(RunCli("report " + dir.string()), 2);
  test::WriteFile(dir / "summary.json", "{ not json");
  EXPECT_EQ(RunCli("report " + dir.string()), 2);
  const std::string err_file = (dir / "stderr.txt").string();
  std::system(
      (std::string(NOISEVSL_BINARY) + " report " + dir.string() + " 2>" + err_file).c_str());
  EXPECT_NE(test::ReadFile(err_file).find((dir / "summary.json").string() + ": not valid JSON"),
            std::string::npos)
      << test::ReadFile(err_file);
  testing::WriteSyntheticExperiment(dir, false);
  EXPECT_EQ(RunCli("report --no-figures " + dir.string()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  EXPECT_EQ(RunCli("report"), 2);  // DIR is required
}

}  // namespace
}  // namespace noisevsl::report

namespace noisevsl::report {
namespace {

// Golden CSVs of the synthetic folder (values checked cell by cell in tables_test.cc;
// these pin the file format: header, decimals, quoting, verdict words).
TEST_F(ReportTest, TableCsvsMatchGoldenFiles) {
  const std::filesystem::path golden = std::filesystem::path(NOISEVSL_TEST_DATA_DIR) / "golden";
  EXPECT_EQ(test::ReadFile(dir_ / "tables/table3_overall.csv"),
            test::ReadFile(golden / "report_table3_overall.csv"));
  EXPECT_EQ(test::ReadFile(dir_ / "tables/against_paper.csv"),
            test::ReadFile(golden / "report_against_paper.csv"));
}

}  // namespace
}  // namespace noisevsl::report
