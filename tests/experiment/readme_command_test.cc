// The README's main command form, as a newcomer types it: a relative --out from the
// project folder (issue #12 defect 1: every gnuplot call failed there, and the report
// looked complete without a figure). Then `noisevsl report results` from the same folder.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ReadmeCommand, RelativeOutFolderGetsEveryFigure) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot not installed";
  const fs::path project =
      fs::temp_directory_path() / fmt::format("noisevsl_readme_{}", ::getpid());
  fs::remove_all(project);
  fs::create_directories(project);
  // `noisevsl experiment --out results` (short configuration: the form, not the length).
  const std::string cmd = fmt::format(
      "cd '{}' && SUMO_HOME=/usr/share/sumo '{}' experiment --config '{}/configs/short.toml' --out "
      "results "
      ">out.txt 2>err.txt",
      project.string(), NOISEVSL_BINARY, NOISEVSL_SOURCE_DIR);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(project / "err.txt");
  for (const char* f : {"fig2_demand", "fig3_indicator", "fig4_receiver", "fig5_stages",
                        "fig6_stability", "fig7_tradeoff"}) {
    for (const char* ext : {".png", ".svg"}) {
      const fs::path p = project / "results" / "figures" / (std::string(f) + ext);
      EXPECT_TRUE(fs::exists(p) && fs::file_size(p) > 1000) << p;
    }
  }
  EXPECT_EQ(Slurp(project / "results" / "report.md").find("INCOMPLETE"), std::string::npos);
  EXPECT_EQ(Slurp(project / "err.txt").find("cannot run gnuplot"), std::string::npos)
      << Slurp(project / "err.txt");
  // `noisevsl report results` from the project folder.
  const std::string report = fmt::format("cd '{}' && '{}' report results >rep.txt 2>rep.err",
                                         project.string(), NOISEVSL_BINARY);
  ASSERT_EQ(std::system(report.c_str()), 0) << Slurp(project / "rep.err");
  EXPECT_NE(Slurp(project / "rep.txt").find("6 of 6 figures"), std::string::npos)
      << Slurp(project / "rep.txt");
  // The SVG shows what the figure is about: its axis label and the scenarios' key entries.
  const std::string svg = Slurp(project / "results" / "figures" / "fig4_receiver.svg");
  EXPECT_NE(svg.find("Receiver level"), std::string::npos);
  EXPECT_NE(svg.find("S2 (mean"), std::string::npos);
  fs::remove_all(project);
}

}  // namespace
