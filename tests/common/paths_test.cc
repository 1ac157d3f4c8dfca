// Path containment: names from configurations and result files never make a path that
// writes or deletes outside the output folder, and links planted inside it are not
// followed.
#include "noisevsl/common/paths.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "noisevsl/common/text.h"
#include "testing/fixtures.h"

namespace noisevsl {
namespace {

namespace fs = std::filesystem;

TEST(SafeName, Pattern) {
  for (const char* ok : {"S1", "S2_noise-aware", "a.b", "X", "0", "_x"})
    EXPECT_TRUE(IsSafeName(ok)) << ok;
  for (const char* bad : {"", ".", "..", "../../victim", "a/b", ".hidden", "-rf", "a b", "X`id`",
                          "a,b", "a\nb", "é", "a\\b", "a;b", "$(x)"}) {
    EXPECT_FALSE(IsSafeName(bad)) << bad;
    EXPECT_FALSE(SafeNameProblem(bad).empty());
  }
  EXPECT_TRUE(IsSafeName(std::string(kMaxNameLength, 'a')));
  EXPECT_FALSE(IsSafeName(std::string(kMaxNameLength + 1, 'a')));
}

// Property: any string accepted as a name yields a path that stays a direct child of the
// root, lexically and after normalisation.
RC_GTEST_PROP(SafeName, AcceptedNamesStayInside, ()) {
  // Every accepted name has this form; "..", ".x", "a..b" and "x." are in it.
  const char first = *rc::gen::element('a', 'Z', '0', '_');
  const std::string rest =
      *rc::gen::resize(70, rc::gen::container<std::string>(rc::gen::element('a', '_', '-', '.')));
  const std::string name = first + rest;
  RC_PRE(IsSafeName(name));
  const fs::path root = "/out/dir";
  auto joined = JoinInside(root.string(), "runs/" + name + "_seed1");
  RC_ASSERT(joined.ok());
  const fs::path norm = fs::path(*joined).lexically_normal();
  RC_ASSERT(norm.parent_path() == root / "runs");
  RC_ASSERT(norm.filename().string() == name + "_seed1");
}

RC_GTEST_PROP(SafeName, RejectedRelativePathsNeverJoin, (const std::string& rel)) {
  if (RelativePathProblem(rel).empty()) {
    const fs::path norm = (fs::path("/out") / rel).lexically_normal();
    RC_ASSERT(norm.string().rfind("/out/", 0) == 0);
  } else {
    RC_ASSERT(!JoinInside("/out", rel).ok());
  }
}

TEST(JoinInside, RefusesTraversalAndAbsolutePaths) {
  for (const char* bad :
       {"../x", "runs/../../x", "/etc/passwd", "runs//x", "runs/", "./x", "runs/.."}) {
    auto r = JoinInside("/out", bad);
    EXPECT_FALSE(r.ok()) << bad;
  }
  EXPECT_EQ(*JoinInside("/out", "runs/S1_seed1"), "/out/runs/S1_seed1");
}

TEST(RemoveTreeInside, DeletesInsideAndNeverFollowsALink) {
  const test::TempDir root_tmp("paths_rm");
  const fs::path root = root_tmp.path();
  const test::TempDir victim_tmp("paths_rm_victim");
  const fs::path victim = victim_tmp.path();
  std::ofstream(victim / "precious.txt") << "keep";
  fs::create_directories(root / "runs");
  fs::create_symlink(victim, root / "runs" / "S1_seed1");  // the run folder is a link
  ASSERT_TRUE(RemoveTreeInside(root.string(), "runs/S1_seed1", Env::Default()).ok());
  EXPECT_FALSE(fs::exists(fs::symlink_status(root / "runs" / "S1_seed1")));  // the link went
  EXPECT_TRUE(fs::exists(victim / "precious.txt"));                          // not what it named

  fs::remove_all(root / "runs");
  fs::create_symlink(victim, root / "runs");  // a folder above the run is a link
  std::ofstream(victim / "S1_seed1") << "keep too";
  const Status st = RemoveTreeInside(root.string(), "runs/S1_seed1", Env::Default());
  EXPECT_EQ(st.code(), StatusCode::kIoError);
  EXPECT_NE(st.message().find("symbolic link"), std::string::npos) << st.message();
  EXPECT_TRUE(fs::exists(victim / "S1_seed1"));
  EXPECT_FALSE(
      RemoveTreeInside(root.string(), "../" + victim.filename().string(), Env::Default()).ok());
  EXPECT_TRUE(fs::exists(victim / "precious.txt"));

  fs::remove(root / "runs");
  fs::create_directories(root / "runs" / "S1_seed1" / "sub");
  std::ofstream(root / "runs" / "S1_seed1" / "sub" / "f") << "x";
  EXPECT_TRUE(RemoveTreeInside(root.string(), "runs/S1_seed1", Env::Default()).ok());
  EXPECT_FALSE(fs::exists(root / "runs" / "S1_seed1"));
  EXPECT_TRUE(RemoveTreeInside(root.string(), "runs/S1_seed1", Env::Default())
                  .ok());  // absent: nothing to do
}

TEST(CreateDirsInside, RefusesAPlantedLink) {
  const test::TempDir root_tmp("paths_mk");
  const fs::path root = root_tmp.path();
  const test::TempDir victim_tmp("paths_mk_victim");
  const fs::path victim = victim_tmp.path();
  fs::create_symlink(victim, root / "runs");
  const Status st = CreateDirsInside(root.string(), "runs/S1_seed1");
  EXPECT_EQ(st.code(), StatusCode::kIoError);
  EXPECT_NE(st.message().find("symbolic link"), std::string::npos);
  EXPECT_FALSE(fs::exists(victim / "S1_seed1"));
  fs::remove(root / "runs");
  EXPECT_TRUE(CreateDirsInside(root.string(), "runs/S1_seed1").ok());
  EXPECT_TRUE(fs::is_directory(root / "runs" / "S1_seed1"));
  std::ofstream(root / "file") << "x";
  EXPECT_EQ(CreateDirsInside(root.string(), "file/x").code(), StatusCode::kIoError);
}

}  // namespace
}  // namespace noisevsl
