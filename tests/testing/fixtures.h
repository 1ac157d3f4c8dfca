// Shared test fixtures for every test program (tests/CMakeLists.txt links noisevsl_testing
// into all of them): a temporary folder, whole-file reads and writes, and a gMock matcher
// for levels in dB. Namespace noisevsl::test, not noisevsl::testing: tests inside
// noisevsl::<subsystem> write `testing::HasSubstr`, which a noisevsl::testing would hide.
#pragma once

#include <gmock/gmock.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>

namespace noisevsl::test {

// A new, empty folder under $TMPDIR (or /tmp), unique to this object:
// "<tmp>/noisevsl_<tag>_XXXXXX" (mkdtemp, mode 0700; the tag defaults to the running
// test's suite name). Removed with its contents on destruction, unless a test has failed
// and NOISEVSL_KEEP_TEST_DIRS=1, in which case its path is printed to stderr.
// A failure to create it fails the test (ADD_FAILURE) and leaves path() empty. Movable (the
// moved-from object owns nothing), not copyable.
class TempDir {
 public:
  explicit TempDir(std::string_view tag = {});
  ~TempDir();
  TempDir(TempDir&& other) noexcept;
  TempDir& operator=(TempDir&& other) noexcept;
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  // path()/name as a string (name may contain '/').
  [[nodiscard]] std::string File(std::string_view name) const;

 private:
  void Remove();
  std::string path_;
};

// The whole file, bytes as they are; "" if it cannot be read (tests assert on content).
std::string ReadFile(const std::filesystem::path& path);
// Creates or truncates `path` with `content` (binary), creating missing parent folders;
// a failure fails the test.
void WriteFile(const std::filesystem::path& path, std::string_view content);

// Matches a level in dB within `tol_db` of `expected_db` (|actual − expected| <= tol_db);
// the message prints both levels and the difference in dB.
//   EXPECT_THAT(leq_dba, DbNear(71.3, 0.05));
MATCHER_P2(DbNear, expected_db, tol_db,
           std::string(negation ? "is not" : "is") + " within " + ::testing::PrintToString(tol_db) +
               " dB of " + ::testing::PrintToString(expected_db) + " dB") {
  const double actual = static_cast<double>(arg);
  const double expected = static_cast<double>(expected_db);
  *result_listener << "which is " << ::testing::PrintToString(actual) << " dB, "
                   << ::testing::PrintToString(actual - expected) << " dB off";
  return std::fabs(actual - expected) <= static_cast<double>(tol_db);
}

}  // namespace noisevsl::test
