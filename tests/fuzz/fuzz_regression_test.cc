// Replays the fuzz seed corpora (fuzz/corpus/<target>/) and every input a fuzzer found
// (fuzz/regressions/<target>/) through the same entry functions as the libFuzzer targets
// (fuzz/entries.h), without libFuzzer: each must return OK or a clear user error.
// Runs under ASan+UBSan in CI (label fast), so a memory error or UB fails it too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "../../fuzz/entries.h"
#include "testing/fixtures.h"

namespace noisevsl::fuzz {

void PrintTo(const Target& t, std::ostream* os) { *os << t.name; }

namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(NOISEVSL_SOURCE_DIR) / "fuzz";

// Regular, non-hidden files of dir (sorted), excluding README.md.
std::vector<fs::path> InputsIn(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.front() != '.' && name != "README.md") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzReplay : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, SeedsAndRegressionsReturnOkOrAClearError) {
  const Target& t = GetParam();
  int files = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    for (const fs::path& p : InputsIn(kFuzzDir / kind / t.name)) {
      SCOPED_TRACE(p.string());
      const Status s = t.run(test::ReadFile(p));
      EXPECT_TRUE(Acceptable(s)) << s.ToString();
      if (!s.ok()) {
        EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.ToString();
        EXPECT_FALSE(s.message().empty());
      }
      ++files;
    }
  }
  EXPECT_GT(files, 0) << "no inputs under fuzz/corpus/" << t.name;
}

// A corpus the parser rejects entirely would keep the fuzzer out of everything after the
// syntax checks: each target needs seeds that parse and seeds that are rejected.
TEST_P(FuzzReplay, CorpusHasAcceptedAndRejectedSeeds) {
  const Target& t = GetParam();
  int ok = 0, rejected = 0;
  for (const fs::path& p : InputsIn(kFuzzDir / "corpus" / t.name)) {
    (t.run(test::ReadFile(p)).ok() ? ok : rejected)++;
  }
  EXPECT_GT(ok, 0) << t.name;
  EXPECT_GT(rejected, 0) << t.name;
}

// The seed corpus stays small (committed; the fuzzer works on a copy).
TEST_P(FuzzReplay, CorpusFilesAreSmall) {
  const Target& t = GetParam();
  std::uintmax_t total = 0;
  for (const fs::path& p : InputsIn(kFuzzDir / "corpus" / t.name)) {
    EXPECT_LT(fs::file_size(p), 64u * 1024u) << p;
    total += fs::file_size(p);
  }
  EXPECT_LT(total, 256u * 1024u) << t.name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(kTargets),
                         [](const ::testing::TestParamInfo<Target>& i) {
                           return std::string(i.param.name);
                         });

// The entry functions themselves: a user error passes, an invariant break does not.
TEST(FuzzEntries, AcceptableDistinguishesUserErrorsFromBugs) {
  EXPECT_TRUE(Acceptable(Status::Ok()));
  EXPECT_TRUE(Acceptable(Status::InvalidInput("x.toml: a: expected a number")));
  EXPECT_FALSE(Acceptable(Status::InvalidInput("")));
  EXPECT_FALSE(Acceptable(Status::Internal("fuzz invariant: y")));
}

TEST(FuzzEntries, EachEntryRejectsGarbageWithAMessage) {
  for (const Target& t : kTargets) {
    const Status s = t.run("\x01\xff{[;\"");
    EXPECT_FALSE(s.ok()) << t.name;
    EXPECT_TRUE(Acceptable(s)) << t.name << ": " << s.ToString();
  }
}

TEST(FuzzEntries, LiveReportsTheFirstBadLine) {
  const Status s =
      RunLive("{\"time\": 1, \"heartbeat\": true}\n{\"time\": -1, \"heartbeat\": true}\n[]");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("line 2: time:", 0), 0u) << s.message();
}

}  // namespace
}  // namespace noisevsl::fuzz
