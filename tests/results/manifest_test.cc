// The run manifest (results/manifest.h): written and read back to the same bytes, and the
// reader on hostile input: bounded, paths confined to DIR, errors naming file:line with the
// file's text escaped.
#include "noisevsl/results/manifest.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace noisevsl::results {
namespace {

const std::string kHash = "47c9f6bec3364a78";

Manifest Sample() {
  Manifest m;
  m.config_base = "/home/u/study";
  m.rows = {{0, "S1", 1, "", "runs/S1_seed1", {}, kHash},
            {1, "S1", 2, "", "runs/S1_seed2", {}, kHash},
            {2, "S2", 1, "", "runs/S2_seed1", {0, 1}, kHash},
            {3, "S3", 1, "p03", "points/p03/runs/S3_seed1", {}, kHash}};
  return m;
}

const std::string kHeader =
    "# noisevsl manifest 1\n# config_base\t\nindex\tscenario\tseed\tsweep_point\trun_dir\twaits_for"
    "\tconfig_hash\n";

std::string WithRow(const std::string& row) { return kHeader + row + "\n"; }

TEST(Manifest, WritesAndReadsBackTheSameBytes) {
  const std::string text = ManifestTsv(Sample());
  EXPECT_EQ(text.substr(0, 22), "# noisevsl manifest 1\n");
  EXPECT_NE(text.find("2\tS2\t1\t\truns/S2_seed1\t0,1\t" + kHash + "\n"), std::string::npos);
  Result<Manifest> m = ParseManifest(text, "DIR/manifest.tsv");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->config_base, "/home/u/study");
  ASSERT_EQ(m->rows.size(), 4u);
  EXPECT_EQ(m->rows[2].waits_for, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(m->rows[3].sweep_point, "p03");
  EXPECT_EQ(m->rows[3].Folder(), "points/p03/");
  EXPECT_EQ(m->rows[0].Folder(), "");
  EXPECT_EQ(ManifestTsv(*m), text);
}

TEST(Manifest, AcceptsCrlfLineEnds) {
  std::string text = ManifestTsv(Sample()), crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  Result<Manifest> m = ParseManifest(crlf, "m.tsv");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(ManifestTsv(*m), text);
}

struct Bad {
  const char* name;
  std::string text;
  std::string message;  // a part of the expected error
};

class ManifestRejects : public ::testing::TestWithParam<Bad> {};

TEST_P(ManifestRejects, WithFileLineAndEscapedText) {
  const Bad& b = GetParam();
  Result<Manifest> m = ParseManifest(b.text, "DIR/manifest.tsv");
  ASSERT_FALSE(m.ok()) << b.name;
  EXPECT_EQ(m.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(m.status().message().find(b.message), std::string::npos) << m.status().message();
  EXPECT_EQ(m.status().message().rfind("DIR/manifest.tsv", 0), 0u) << m.status().message();
  for (char c : m.status().message()) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << b.name;
  EXPECT_LT(m.status().message().size(), 600u);
}

const std::string kRow0 = "0\tS1\t1\t\truns/S1_seed1\t\t" + kHash;

INSTANTIATE_TEST_SUITE_P(
    Hostile, ManifestRejects,
    ::testing::Values(
        Bad{"Empty", "", "truncated"},
        Bad{"OtherFile", "index,scenario\n", ":1: expected \"# noisevsl manifest 1\""},
        Bad{"NoHeader", "# noisevsl manifest 1\n# config_base\t\n", "truncated"},
        Bad{"NoRows", kHeader, "no rows"},
        Bad{"RelativeBase", "# noisevsl manifest 1\n# config_base\tetc\n", ":2: config_base"},
        Bad{"BaseWithEscape", "# noisevsl manifest 1\n# config_base\t/a\x1b[2Jb\n",
            ":2: config_base"},
        Bad{"OtherColumns", "# noisevsl manifest 1\n# config_base\t\nindex\tscenario\n",
            ":3: expected the column header"},
        Bad{"TooFewFields", WithRow("0\tS1\t1"), ":4: expected 7 tab-separated fields, got 3"},
        Bad{"IndexGap", WithRow("1\tS1\t1\t\truns/S1_seed1\t\t" + kHash), ":4: index: expected 0"},
        Bad{"IndexLeadingZero", WithRow("00\tS1\t1\t\truns/S1_seed1\t\t" + kHash), "index"},
        Bad{"UnsafeScenario", WithRow("0\t../S1\t1\t\truns/S1_seed1\t\t" + kHash), "scenario"},
        Bad{"SeedTooLarge", WithRow("0\tS1\t2147483648\t\truns/S1_seed1\t\t" + kHash), "seed"},
        Bad{"SeedNegative", WithRow("0\tS1\t-1\t\truns/S1_seed1\t\t" + kHash), "seed"},
        Bad{"UnsafePoint", WithRow("0\tS1\t1\t.x\truns/S1_seed1\t\t" + kHash), "sweep_point"},
        Bad{"AbsoluteRunDir", WithRow("0\tS1\t1\t\t/etc/runs/S1_seed1\t\t" + kHash), "run_dir"},
        Bad{"DotDotRunDir", WithRow("0\tS1\t1\t\t../runs/S1_seed1\t\t" + kHash), "run_dir"},
        Bad{"OtherRunDir", WithRow("0\tS1\t1\t\truns/S2_seed1\t\t" + kHash),
            "run_dir: expected a path ending in runs/S1_seed1"},
        Bad{"GluedRunDir", WithRow("0\tS1\t1\t\txruns/S1_seed1\t\t" + kHash), "run_dir"},
        Bad{"WaitsForItself", WithRow("0\tS1\t1\t\truns/S1_seed1\t0\t" + kHash), "waits_for"},
        Bad{"WaitsForLater", WithRow(kRow0 + "\n1\tS2\t1\t\truns/S2_seed1\t2\t" + kHash),
            ":5: waits_for"},
        Bad{"WaitsNotAscending",
            WithRow(kRow0 + "\n1\tS1\t2\t\truns/S1_seed2\t\t" + kHash +
                    "\n2\tS2\t1\t\truns/S2_seed1\t1,0\t" + kHash),
            ":6: waits_for"},
        Bad{"BadHash", WithRow("0\tS1\t1\t\truns/S1_seed1\t\tXYZ"), "config_hash"},
        Bad{"ControlBytes", WithRow("0\tS\x01\x1b\t1\t\truns/S1_seed1\t\t" + kHash), "scenario"},
        Bad{"LongLine", WithRow(std::string(9000, 'x')), "line longer than 8192 bytes"},
        Bad{"TooLarge", std::string(kMaxManifestBytes + 1, '\n'), "larger than"}),
    [](const ::testing::TestParamInfo<Bad>& i) { return std::string(i.param.name); });

TEST(IndexRanges, CompressesRuns) {
  EXPECT_EQ(IndexRanges({}), "");
  EXPECT_EQ(IndexRanges({4}), "4");
  EXPECT_EQ(IndexRanges({0, 1, 2, 3, 5, 7, 8, 9}), "0-3,5,7-9");
}

}  // namespace
}  // namespace noisevsl::results
