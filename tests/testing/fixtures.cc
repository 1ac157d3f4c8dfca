#include "testing/fixtures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>
#include <utility>

namespace noisevsl::test {
namespace {

std::string SafeTag(std::string_view tag) {
  std::string out;
  for (char c : tag) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    out += ok ? c : '_';
  }
  return out.empty() ? "test" : out;
}

std::string DefaultTag() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return info != nullptr ? info->test_suite_name() : "test";
}

}  // namespace

TempDir::TempDir(std::string_view tag) {
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  std::string tmpl =
      ((ec ? std::filesystem::path("/tmp") : tmp) /
       ("noisevsl_" + SafeTag(tag.empty() ? std::string_view(DefaultTag()) : tag) + "_XXXXXX"))
          .string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    ADD_FAILURE() << tmpl << ": cannot create a temporary folder: " << std::strerror(errno);
    return;
  }
  path_ = tmpl;
}

TempDir::~TempDir() { Remove(); }

TempDir::TempDir(TempDir&& other) noexcept : path_(std::exchange(other.path_, {})) {}

TempDir& TempDir::operator=(TempDir&& other) noexcept {
  if (this != &other) {
    Remove();
    path_ = std::exchange(other.path_, {});
  }
  return *this;
}

void TempDir::Remove() {
  if (path_.empty()) return;
  const char* keep = std::getenv("NOISEVSL_KEEP_TEST_DIRS");
  // Inside a test: this test failed; outside (a suite's folder): any test failed.
  const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
  const bool failed =
      unit->current_test_info() != nullptr ? ::testing::Test::HasFailure() : unit->Failed();
  if (failed && keep != nullptr && std::string_view(keep) == "1") {
    std::cerr << "NOISEVSL_KEEP_TEST_DIRS=1: kept " << path_ << "\n";
    path_.clear();
    return;
  }
  std::error_code ec;
  if (std::filesystem::remove_all(path_, ec) == static_cast<std::uintmax_t>(-1) || ec) {
    // A test may leave a folder without write permission: give it back, then retry.
    for (auto it = std::filesystem::recursive_directory_iterator(path_, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      std::error_code ignored;
      if (it->is_directory(ignored) && !it->is_symlink(ignored))
        std::filesystem::permissions(it->path(), std::filesystem::perms::owner_all,
                                     std::filesystem::perm_options::add, ignored);
    }
    std::filesystem::remove_all(path_, ec);
  }
  path_.clear();
}

std::string TempDir::File(std::string_view name) const { return path_ + "/" + std::string(name); }

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const std::filesystem::path& path, std::string_view content) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) ADD_FAILURE() << path << ": cannot write the file";
}

}  // namespace noisevsl::test
