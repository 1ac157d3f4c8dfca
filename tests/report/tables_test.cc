#include "noisevsl/report/tables.h"

#include <gtest/gtest.h>

#include "report/synthetic.h"

namespace noisevsl::report {
namespace {

using testing::kLeqBase;
using testing::kLeqSd;
using testing::kPeriodSpeedDelta;
using testing::kSpeedBase;
using testing::kStability;

class TablesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::WriteSyntheticExperiment(dir_, /*with_series=*/false);
    auto r = LoadExperiment(dir_.string(), Env::Default());
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    results_ = std::move(*r);
    auto p = EmbeddedPaperResults();
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    paper_ = std::move(*p);
    tables_ = BuildTables(results_, paper_, Tolerances{});
  }

  const TableRow& Row(const std::string& table, const std::vector<std::string>& keys) {
    const Table* t = tables_.Find(table);
    EXPECT_NE(t, nullptr) << table;
    static const TableRow kNone;
    if (t == nullptr) return kNone;
    const TableRow* r = t->Find(keys);
    EXPECT_NE(r, nullptr) << table << ": " << ::testing::PrintToString(keys);
    return r != nullptr ? *r : kNone;
  }

  // Checks one cell: our mean, sd, n, the paper's value and the difference.
  void Expect(const TableRow& r, double mean, double sd, int n, std::optional<double> paper) {
    EXPECT_NEAR(r.ours.mean, mean, 1e-9) << ::testing::PrintToString(r.keys);
    if (std::isnan(sd)) {
      EXPECT_TRUE(std::isnan(r.ours.sd)) << ::testing::PrintToString(r.keys);
    } else {
      EXPECT_NEAR(r.ours.sd, sd, 1e-9) << ::testing::PrintToString(r.keys);
    }
    EXPECT_EQ(r.ours.n, n) << ::testing::PrintToString(r.keys);
    ASSERT_EQ(r.paper.has_value(), paper.has_value()) << ::testing::PrintToString(r.keys);
    if (paper) {
      EXPECT_NEAR(*r.paper, *paper, 1e-9);
      ASSERT_TRUE(r.Diff().has_value());
      EXPECT_NEAR(*r.Diff(), mean - *paper, 1e-9);
    } else {
      EXPECT_FALSE(r.Diff().has_value());
    }
  }

  test::TempDir scratch_{"report_tables"};
  std::filesystem::path dir_ = scratch_.path();
  ExperimentResults results_;
  PaperResults paper_;
  ReportTables tables_;
};

TEST_F(TablesTest, TableIIIEveryCell) {
  const std::map<std::string, int> n = {{"S1", 3}, {"S2", 3}, {"S3", 2}};
  const std::map<std::string, double> paper_leq = {{"S1", 67.3}, {"S2", 64.4}, {"S3", 62.6}};
  for (const std::string s : {"S1", "S2", "S3"}) {
    Expect(Row("table3_overall", {"Leq 24 h", s}), kLeqBase.at(s).at("24h"), kLeqSd.at(s), n.at(s),
           paper_leq.at(s));
  }
  // ΔLeq: difference of the means; sd of paired per-seed differences.
  Expect(Row("table3_overall", {"ΔLeq vs S1", "S2"}), 64.0 - 67.0, 0.1, 3, -2.9);
  Expect(Row("table3_overall", {"ΔLeq vs S1", "S3"}), 62.5 - 67.0, std::sqrt(0.08), 2, -4.7);
  EXPECT_EQ(tables_.Find("table3_overall")->Find({"ΔLeq vs S1", "S1"}), nullptr);
  const std::map<std::string, std::map<std::string, double>> paper_speed = {
      {"car", {{"S1", 94.0}, {"S2", 68.6}, {"S3", 57.2}}},
      {"hgv", {{"S1", 78.9}, {"S2", 67.2}, {"S3", 56.0}}},
      {"all", {{"S1", 93.5}, {"S2", 68.5}, {"S3", 57.2}}}};
  const std::map<std::string, std::string> label = {{"car", "car"}, {"hgv", "HGV"}, {"all", "all"}};
  for (const std::string cls : {"car", "hgv", "all"}) {
    for (const std::string s : {"S1", "S2", "S3"}) {
      Expect(Row("table3_overall", {"Mean speed " + label.at(cls), s}), kSpeedBase.at(cls).at(s),
             10 * kLeqSd.at(s), n.at(s), paper_speed.at(cls).at(s));
    }
  }
  Expect(Row("table3_overall", {"Mean speed all, S2 − S3", "S2−S3"}), 69.5 - 57.8, std::sqrt(18.0),
         2, 11.3);
  EXPECT_EQ(tables_.Find("table3_overall")->rows.size(), 3u + 2u + 9u + 1u);
}

TEST_F(TablesTest, TableIVEveryCell) {
  const std::map<std::string, int> n = {{"S1", 3}, {"S2", 3}, {"S3", 2}};
  const std::map<std::string, std::map<std::string, double>> paper_leq = {
      {"day", {{"S1", 69.0}, {"S2", 66.2}, {"S3", 64.3}}},
      {"evening", {{"S1", 67.7}, {"S2", 64.9}, {"S3", 62.9}}},
      {"night", {{"S1", 60.7}, {"S2", 56.1}, {"S3", 55.8}}}};
  const std::map<std::string, std::map<std::string, double>> paper_speed = {
      {"day", {{"S1", 92.4}, {"S2", 69.0}, {"S3", 56.9}}},
      {"evening", {{"S1", 96.0}, {"S2", 69.6}, {"S3", 57.8}}},
      {"night", {{"S1", 99.7}, {"S2", 61.1}, {"S3", 59.5}}}};
  for (const std::string p : {"day", "evening", "night"}) {
    for (const std::string s : {"S1", "S2", "S3"}) {
      Expect(Row("table4_periods", {p, "Leq", s}), kLeqBase.at(s).at(p), kLeqSd.at(s), n.at(s),
             paper_leq.at(p).at(s));
      Expect(Row("table4_periods", {p, "Mean speed all", s}),
             kSpeedBase.at("all").at(s) + kPeriodSpeedDelta.at(p), 10 * kLeqSd.at(s), n.at(s),
             paper_speed.at(p).at(s));
    }
    Expect(Row("table4_periods", {p, "ΔLeq vs S1", "S2"}),
           kLeqBase.at("S2").at(p) - kLeqBase.at("S1").at(p), 0.1, 3,
           paper_leq.at(p).at("S2") - paper_leq.at(p).at("S1"));
    Expect(Row("table4_periods", {p, "ΔLeq vs S1", "S3"}),
           kLeqBase.at("S3").at(p) - kLeqBase.at("S1").at(p), std::sqrt(0.08), 2,
           paper_leq.at(p).at("S3") - paper_leq.at(p).at("S1"));
  }
  EXPECT_EQ(tables_.Find("table4_periods")->rows.size(), 3u * (3u + 2u + 3u));
}

TEST_F(TablesTest, TableVEveryCell) {
  const std::map<std::string, std::vector<double>> paper = {
      {"day", {0.0, 1.0, 46.0, 48.4, 4.6}}, {"evening", {0.0, 32.8, 14.0, 41.8, 11.4}}};
  for (const auto& [period, shares] : testing::kShares) {
    for (std::size_t k = 0; k < shares.size(); ++k) {
      std::optional<double> p;
      if (paper.count(period)) p = paper.at(period)[k];
      Expect(Row("table5_stages", {period, "stage " + std::to_string(k) + " share"}),
             100 * shares[k], 1.0, 3, p);
    }
    std::optional<double> pt;
    if (period == "day") pt = 8.2;
    if (period == "evening") pt = 6.2;
    Expect(Row("table5_stages", {period, "transitions"}), testing::kTransitions.at(period), 1.0, 3,
           pt);
  }
  EXPECT_EQ(tables_.Find("table5_stages")->rows.size(), 3u * 6u);
}

TEST_F(TablesTest, StabilityEveryCell) {
  const std::map<std::string, int> n = {{"S1", 3}, {"S2", 3}, {"S3", 2}};
  const std::map<std::string, std::string> label = {{"speed_sd_mps", "speed sd"},
                                                    {"max_decel_mps2", "max deceleration"},
                                                    {"reversals", "reversals"}};
  const std::map<std::string, std::map<std::string, std::map<std::string, double>>> paper = {
      {"car",
       {{"speed_sd_mps", {{"S1", 0.78}, {"S2", 1.6}, {"S3", 2.39}}},
        {"max_decel_mps2", {{"S1", 1.76}, {"S2", 3.02}, {"S3", 3.55}}}}},
      {"hgv",
       {{"speed_sd_mps", {{"S1", 0.19}, {"S2", 0.44}, {"S3", 0.92}}},
        {"max_decel_mps2", {{"S1", 0.56}, {"S2", 1.46}, {"S3", 2.56}}}}}};
  for (const auto& [cls, metrics] : kStability) {
    for (const auto& [metric, values] : metrics) {
      for (const auto& [s, v] : values) {
        std::optional<double> p;
        if (metric != "reversals") p = paper.at(cls).at(metric).at(s);
        Expect(Row("stability_e1", {cls == "car" ? "car" : "HGV", label.at(metric), s}), v, 0.1,
               n.at(s), p);
      }
    }
  }
  EXPECT_EQ(tables_.Find("stability_e1")->rows.size(), 2u * 3u * 3u);
}

TEST_F(TablesTest, CalibrationEveryCell) {
  const double kNoSd = kNaN;
  Expect(Row("calibration", {"day", "L̄_p"}), 89.0, kNoSd, 3, 89.54);
  Expect(Row("calibration", {"day", "target"}), 87.5, kNoSd, 3, 89.54 - 1.5);
  Expect(Row("calibration", {"evening", "L̄_p"}), 88.0, kNoSd, 3, 88.10);
  Expect(Row("calibration", {"evening", "target"}), 86.5, kNoSd, 3, 88.10 - 1.5);
  Expect(Row("calibration", {"night", "L̄_p"}), 80.5, kNoSd, 3, 80.01);
  Expect(Row("calibration", {"night", "target"}), 79.0, kNoSd, 3, 80.01 - 1.5);
}

TEST_F(TablesTest, HeadlineVerdictsFollowTheTolerances) {
  std::map<std::string, const Headline*> by_item;
  for (const auto& h : tables_.headlines) by_item[h.item] = &h;
  ASSERT_EQ(tables_.headlines.size(), 2u + 9u + 1u + 2u);
  const Headline* d2 = by_item.at("ΔLeq S2 vs S1 (24 h)");
  EXPECT_NEAR(d2->diff, -3.0 - -2.9, 1e-9);
  EXPECT_EQ(d2->verdict, Verdict::kReproduces);
  EXPECT_EQ(d2->ours_text, "-3.00 ± 0.10");
  EXPECT_EQ(d2->paper_text, "-2.90");
  EXPECT_EQ(by_item.at("ΔLeq S3 vs S1 (24 h)")->verdict, Verdict::kReproduces);
  // S2 HGV speed 74.0 vs 67.2: +6.8 km/h > 5 km/h.
  const Headline* hgv = by_item.at("Mean speed HGV S2 (24 h)");
  EXPECT_NEAR(hgv->diff, 6.8, 1e-9);
  EXPECT_EQ(hgv->verdict, Verdict::kDiffers);
  EXPECT_EQ(by_item.at("Mean speed car S2 (24 h)")->verdict, Verdict::kReproduces);
  const Headline* gap = by_item.at("Mean speed all, S2 − S3 (24 h)");
  EXPECT_NEAR(gap->diff, 11.7 - 11.3, 1e-9);
  EXPECT_EQ(gap->verdict, Verdict::kReproduces);
  // Day shares: largest |Δ| is stage 2 (40 vs 46); evening: stage 1 (10 vs 32.8).
  const Headline* day = by_item.at("Stage distribution S2, day");
  EXPECT_NEAR(day->diff, 6.0, 1e-9);
  EXPECT_EQ(day->verdict, Verdict::kReproduces);
  const Headline* eve = by_item.at("Stage distribution S2, evening");
  EXPECT_NEAR(eve->diff, 22.8, 1e-9);
  EXPECT_EQ(eve->verdict, Verdict::kDiffers);
  EXPECT_EQ(eve->ours_text, "0.0 / 10.0 / 20.0 / 50.0 / 20.0");
  // A tighter tolerance flips a verdict.
  Tolerances tight;
  tight.level_db = 0.05;
  const ReportTables t2 = BuildTables(results_, paper_, tight);
  for (const auto& h : t2.headlines) {
    if (h.item == "ΔLeq S2 vs S1 (24 h)") {
      EXPECT_EQ(h.verdict, Verdict::kDiffers);
    }
  }
}

TEST_F(TablesTest, CsvAndMarkdownCarryTheCells) {
  const Table* t3 = tables_.Find("table3_overall");
  const std::string csv = t3->ToCsv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "Metric,Scenario,unit,mean,sd,n,paper,diff,paper_ref");
  EXPECT_NE(csv.find("\nΔLeq vs S1,S2,dB,-3.0000,0.1000,3,-2.9000,-0.1000,Table III\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\nLeq 24 h,S3,dB(A),62.5000,0.1414,2,62.6000,-0.1000,Table III\n"),
            std::string::npos)
      << csv;
  const std::string md = t3->ToMarkdown();
  EXPECT_NE(md.find("| ΔLeq vs S1 | S3 | dB | -4.50 ± 0.28 | 2 | -4.70 | 0.20 | Table III |"),
            std::string::npos)
      << md;
  const std::string md5 = tables_.Find("table5_stages")->ToMarkdown();
  EXPECT_NE(md5.find("| night | stage 4 share | % | 95.0 ± 1.0 | 3 | – | – | – |"),
            std::string::npos)
      << md5;
  const std::string html = t3->ToHtml();
  EXPECT_NE(html.find("<td>ΔLeq vs S1</td><td>S2</td>"), std::string::npos);
}

TEST(Format, NumbersAndMeanSd) {
  EXPECT_EQ(FormatNumber(kNaN, 2), "n/a");
  EXPECT_EQ(FormatNumber(-0.001, 2), "0.00");
  EXPECT_EQ(FormatNumber(-2.345, 1), "-2.3");
  EXPECT_EQ(FormatMeanSd({1.234, 0.05, 3}, 2), "1.23 ± 0.05");
  EXPECT_EQ(FormatMeanSd({1.234, kNaN, 1}, 1), "1.2");
  EXPECT_EQ(HtmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
}

}  // namespace
}  // namespace noisevsl::report

namespace noisevsl::report {
namespace {

// Scenarios are data with kinds: renamed, they are compared with the paper by their roles
// (summary.json setup.roles), and the ΔLeq reference is the baseline role.
TEST_F(TablesTest, ThePaperIsComparedByRoleNotByName) {
  const std::map<std::string, std::string> renamed = {{"S1", "base"}, {"S2", "vsl"}, {"S3", "low"}};
  for (ScenarioResults& s : results_.scenarios) s.name = renamed.at(s.name);
  results::ExperimentSetup setup;
  setup.roles = {"base", "vsl", "low"};
  results_.setup = setup;
  tables_ = BuildTables(results_, paper_, Tolerances{});
  EXPECT_EQ(tables_.baseline, "base");
  Expect(Row("table3_overall", {"Leq 24 h", "vsl"}), kLeqBase.at("S2").at("24h"), kLeqSd.at("S2"),
         3, 64.4);
  Expect(Row("table3_overall", {"ΔLeq vs base", "low"}), 62.5 - 67.0, std::sqrt(0.08), 2, -4.7);
  EXPECT_NE(tables_.Find("table3_overall")->Find({"Mean speed all, vsl − low", "vsl−low"}),
            nullptr);
  bool stage_headline = false;
  for (const Headline& h : tables_.headlines)
    stage_headline = stage_headline || h.item.rfind("Stage distribution vsl", 0) == 0;
  EXPECT_TRUE(stage_headline);
}

}  // namespace
}  // namespace noisevsl::report
