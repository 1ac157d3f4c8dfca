// Every text from a configuration or a result file reaches a gnuplot script only through
// GnuplotLiteral: inert (no command substitution, no macro, no line break) and, for
// exact values, the same string back in gnuplot.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "noisevsl/common/text.h"
#include "noisevsl/report/figures.h"
#include "noisevsl/report/report.h"
#include "report/synthetic.h"

namespace noisevsl::report {
namespace {

namespace fs = std::filesystem;

bool Inert(const std::string& lit) { return IsInertGnuplotLiteral(lit); }

RC_GTEST_PROP(GnuplotLiteral, AnyTextIsInert, (const std::string& text)) {
  RC_ASSERT(Inert(GpStr(text)));
  RC_ASSERT(Inert(GpLabel(text)));
  const std::string lit = GpLabel(text);
  RC_ASSERT(lit.find('`') == std::string::npos);
  RC_ASSERT(lit.find('@') == std::string::npos);
  RC_ASSERT(lit.find('\n') == std::string::npos);
  RC_ASSERT(lit.find('\'') == std::string::npos);
}

TEST(GnuplotLiteral, EscapesWhatTheLexerWouldInterpret) {
  EXPECT_EQ(GpStr("S1"), "\"S1\"");
  EXPECT_EQ(GpStr("X`id`"), "\"X\\140id\\140\"");
  EXPECT_EQ(GpStr("a\"b\\c"), "\"a\\042b\\134c\"");
  EXPECT_EQ(GpStr("@m"), "\"\\100m\"");
  EXPECT_EQ(GpStr("l1\nl2"), "\"l1 l2\"");     // a line break would end the command
  EXPECT_EQ(GpLabel("S_1"), R"("S\\\1371")");  // "\\" then "\137": enhanced text prints '_'
}

// Through real gnuplot: hostile strings print back as themselves and run nothing.
TEST(GnuplotLiteral, RealGnuplotPrintsTheValueAndRunsNothing) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot not installed";
  const test::TempDir dir_tmp("report_gplit");
  const fs::path dir = dir_tmp.path();
  const std::string marker = (dir / "PWNED").string();
  const std::vector<std::string> hostile = {"X`touch " + marker + "`",
                                            "`touch " + marker + "`@x",
                                            "a\"; system(\"touch " + marker + "\"); b=\"",
                                            "a'; system('touch " + marker + "'); b='",
                                            "\\\"`touch " + marker + "`\\\"",
                                            "@a @b ${x} $(touch " + marker + ")",
                                            "Δ L_{eq} ^2 &{} ~x",
                                            "back\\slash"};
  std::string script = "a = 'set'\nb = \"set\"\nset print '" + (dir / "out.txt").string() + "'\n";
  for (const auto& h : hostile) script += "print " + GpStr(h) + "\n";
  { std::ofstream(dir / "t.gp") << script; }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot t.gp 2>err.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::ReadFile(dir / "err.txt");
  EXPECT_FALSE(fs::exists(marker));
  std::string expected;
  for (const auto& h : hostile) expected += h + "\n";
  EXPECT_EQ(test::ReadFile(dir / "out.txt"), expected);
}

// The report of a folder whose summary.json carries a hostile scenario name: refused
// before any script exists (the name is also refused by the configuration loader).
TEST(GnuplotLiteral, ReportRefusesAHostileScenarioNameInSummaryJson) {
  const test::TempDir dir_tmp("report_gphostile");
  const fs::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  std::string summary = test::ReadFile(dir / "summary.json");
  const std::size_t at = summary.find("\"S3\"");
  ASSERT_NE(at, std::string::npos);
  summary.replace(at, 4, "\"X`id>PWN`\"");
  std::ofstream(dir / "summary.json", std::ios::trunc) << summary;
  ReportOptions opt;
  opt.figures = false;
  auto out = BuildReport(dir.string(), opt);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(out.status().message().find("\"X`id>PWN`\""), std::string::npos)
      << out.status().message();
  EXPECT_FALSE(fs::exists(dir / "figures"));
}

TEST(GnuplotLiteral, ReportRefusesARunDirOutsideTheFolder) {
  const test::TempDir dir_tmp("report_gpdir");
  const fs::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  std::string summary = test::ReadFile(dir / "summary.json");
  const std::size_t at = summary.find("\"runs/S1_seed1\"");
  ASSERT_NE(at, std::string::npos);
  summary.replace(at, 15, "\"../../etc\"");
  std::ofstream(dir / "summary.json", std::ios::trunc) << summary;
  auto out = BuildReport(dir.string(), ReportOptions{});
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("expected \"runs/S1_seed1\""), std::string::npos)
      << out.status().message();
}

// Every generated script of a normal report holds only inert literals where names go.
TEST(GnuplotLiteral, GeneratedScriptsHaveNoBackquoteOrMacro) {
  const test::TempDir dir_tmp("report_gpscripts");
  const fs::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  ReportOptions opt;
  opt.figures = false;
  auto out = BuildReport(dir.string(), opt);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  for (const auto& e : fs::directory_iterator(dir / "figures" / "data")) {
    if (e.path().extension() != ".gp") continue;
    const std::string gp = test::ReadFile(e.path());
    EXPECT_EQ(gp.find('`'), std::string::npos) << e.path();
    EXPECT_EQ(gp.find('@'), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace noisevsl::report
