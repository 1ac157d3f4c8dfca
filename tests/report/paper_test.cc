#include "noisevsl/report/paper.h"

#include <gtest/gtest.h>

namespace noisevsl::report {
namespace {

// Double entry: the values of data/paper/paper_results.json against the paper's text as
// transcribed independently into this test (Tables III–V, §III-C, §IV-C, Abstract).
TEST(PaperResults, EmbeddedFileHoldsThePublishedNumbers) {
  auto p = EmbeddedPaperResults();
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->seeds, 5);
  const std::map<std::string, double> leq = {{"S1", 67.3}, {"S2", 64.4}, {"S3", 62.6}};
  EXPECT_EQ(p->leq_24h_dba, leq);
  const std::map<std::string, double> dleq = {{"S2", -2.9}, {"S3", -4.7}};
  EXPECT_EQ(p->delta_leq_dba, dleq);
  EXPECT_EQ(p->speed_kmh.at("car"),
            (std::map<std::string, double>{{"S1", 94.0}, {"S2", 68.6}, {"S3", 57.2}}));
  EXPECT_EQ(p->speed_kmh.at("hgv"),
            (std::map<std::string, double>{{"S1", 78.9}, {"S2", 67.2}, {"S3", 56.0}}));
  EXPECT_EQ(p->speed_kmh.at("all"),
            (std::map<std::string, double>{{"S1", 93.5}, {"S2", 68.5}, {"S3", 57.2}}));
  // Table IV.
  EXPECT_EQ(p->period_leq_dba.at("day"),
            (std::map<std::string, double>{{"S1", 69.0}, {"S2", 66.2}, {"S3", 64.3}}));
  EXPECT_EQ(p->period_leq_dba.at("evening"),
            (std::map<std::string, double>{{"S1", 67.7}, {"S2", 64.9}, {"S3", 62.9}}));
  EXPECT_EQ(p->period_leq_dba.at("night"),
            (std::map<std::string, double>{{"S1", 60.7}, {"S2", 56.1}, {"S3", 55.8}}));
  EXPECT_EQ(p->period_speed_kmh.at("day"),
            (std::map<std::string, double>{{"S1", 92.4}, {"S2", 69.0}, {"S3", 56.9}}));
  EXPECT_EQ(p->period_speed_kmh.at("evening"),
            (std::map<std::string, double>{{"S1", 96.0}, {"S2", 69.6}, {"S3", 57.8}}));
  EXPECT_EQ(p->period_speed_kmh.at("night"),
            (std::map<std::string, double>{{"S1", 99.7}, {"S2", 61.1}, {"S3", 59.5}}));
  // Table V and transitions.
  EXPECT_EQ(p->stage_share_pct.at("day"), (std::vector<double>{0.0, 1.0, 46.0, 48.4, 4.6}));
  EXPECT_EQ(p->stage_share_pct.at("evening"), (std::vector<double>{0.0, 32.8, 14.0, 41.8, 11.4}));
  EXPECT_EQ(p->stage_share_pct.count("night"), 0u);
  EXPECT_EQ(p->transitions, (std::map<std::string, double>{{"day", 8.2}, {"evening", 6.2}}));
  // §IV-C stability.
  EXPECT_EQ(p->stability.at("car").at("speed_sd_mps"),
            (std::map<std::string, double>{{"S1", 0.78}, {"S2", 1.6}, {"S3", 2.39}}));
  EXPECT_EQ(p->stability.at("car").at("max_decel_mps2"),
            (std::map<std::string, double>{{"S1", 1.76}, {"S2", 3.02}, {"S3", 3.55}}));
  EXPECT_EQ(p->stability.at("hgv").at("speed_sd_mps"),
            (std::map<std::string, double>{{"S1", 0.19}, {"S2", 0.44}, {"S3", 0.92}}));
  EXPECT_EQ(p->stability.at("hgv").at("max_decel_mps2"),
            (std::map<std::string, double>{{"S1", 0.56}, {"S2", 1.46}, {"S3", 2.56}}));
  // §III-C calibration, headline.
  EXPECT_EQ(p->calibration_mean_level_dba,
            (std::map<std::string, double>{{"day", 89.54}, {"evening", 88.10}, {"night", 80.01}}));
  EXPECT_EQ(p->delta_l_db, 1.5);
  EXPECT_EQ(p->s2_minus_s3_speed_kmh, 11.3);
  // The headline difference is consistent with Table III (68.5 − 57.2).
  EXPECT_NEAR(p->speed_kmh.at("all").at("S2") - p->speed_kmh.at("all").at("S3"),
              p->s2_minus_s3_speed_kmh, 1e-9);
  EXPECT_FALSE(p->table3_cite.empty());
  EXPECT_FALSE(p->stability_cite.empty());
}

TEST(PaperResults, ErrorsNameTheKeyPath) {
  auto p = ParsePaperResults(
      R"({"source": {"title": "t", "venue": "v", "demand": "d", "seeds": "five"}})", "x.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(p.status().message().find("x.json:source.seeds: expected a number"), std::string::npos)
      << p.status().message();
  auto q = ParsePaperResults("{", "y.json");
  ASSERT_FALSE(q.ok());
  EXPECT_NE(q.status().message().find("y.json: not valid JSON"), std::string::npos);
}

}  // namespace
}  // namespace noisevsl::report
