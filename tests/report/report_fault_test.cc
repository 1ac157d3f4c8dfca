// WriteReport under FaultEnv (common/fault_env.h): the Nth write, fsync, rename or folder
// creation fails with ENOSPC. The report either succeeds or fails with kIoError naming the
// cause, and a failed report leaves neither report.md nor report.html (the marks of a
// complete report) and no temporary file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "noisevsl/common/fault_env.h"
#include "noisevsl/report/report.h"
#include "report/synthetic.h"

namespace noisevsl::report {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> TemporaryFiles(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().find(".tmp.") != std::string::npos)
      out.push_back(it->path().string());
  }
  return out;
}

class ReportUnderFaults : public ::testing::TestWithParam<EnvOp> {};

TEST_P(ReportUnderFaults, FailsWithAnIoErrorAndLeavesNoReportThatLooksComplete) {
  const EnvOp op = GetParam();
  const test::TempDir dir_tmp("report_fault");
  const fs::path dir = dir_tmp.path();
  testing::WriteSyntheticExperiment(dir);
  ReportOptions opt;
  opt.figures = false;  // gnuplot is not what is tested here
  int total = 0;
  {
    FaultEnv clean({op, 0});
    opt.env = &clean;
    const Status st = WriteReport(dir.string(), opt);
    ASSERT_TRUE(st.ok()) << st.ToString();
    total = clean.count(op);
  }
  ASSERT_GT(total, 0);
  int failures = 0;
  for (int n = 1; n <= total; ++n) {
    SCOPED_TRACE(::testing::Message() << "operation #" << n << " of " << total);
    FaultEnv env({op, n, ENOSPC});
    opt.env = &env;
    const Status st = WriteReport(dir.string(), opt);
    EXPECT_TRUE(env.fired());
    EXPECT_EQ(TemporaryFiles(dir), std::vector<std::string>{});
    if (st.ok()) {
      EXPECT_TRUE(fs::exists(dir / "report.md"));
      EXPECT_TRUE(fs::exists(dir / "report.html"));
      continue;
    }
    ++failures;
    EXPECT_EQ(st.code(), StatusCode::kIoError) << st.ToString();
    EXPECT_NE(st.message().find("No space left on device"), std::string::npos) << st.ToString();
    EXPECT_FALSE(fs::exists(dir / "report.md"));
    EXPECT_FALSE(fs::exists(dir / "report.html"));
  }
  EXPECT_GT(failures, 0);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Faults, ReportUnderFaults,
                         ::testing::Values(EnvOp::kWrite, EnvOp::kFsync, EnvOp::kRename,
                                           EnvOp::kCreateDirs),
                         [](const auto& info) {
                           switch (info.param) {
                             case EnvOp::kWrite:
                               return std::string("write");
                             case EnvOp::kFsync:
                               return std::string("fsync");
                             case EnvOp::kRename:
                               return std::string("rename");
                             case EnvOp::kCreateDirs:
                               return std::string("mkdir");
                             case EnvOp::kRemove:
                               break;
                           }
                           return std::string("remove");
                         });

}  // namespace
}  // namespace noisevsl::report
