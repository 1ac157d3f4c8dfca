#include "noisevsl/common/paths.h"

#include <fmt/core.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "noisevsl/common/text.h"

namespace noisevsl {
namespace {

std::vector<std::string_view> Components(std::string_view rel) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= rel.size()) {
    std::size_t end = rel.find('/', start);
    if (end == std::string_view::npos) end = rel.size();
    out.push_back(rel.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

enum class Kind { kAbsent, kDir, kLink, kOther, kError };

Kind KindOf(const std::string& path, int* err) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    *err = errno;
    return errno == ENOENT ? Kind::kAbsent : Kind::kError;
  }
  if (S_ISLNK(st.st_mode)) return Kind::kLink;
  if (S_ISDIR(st.st_mode)) return Kind::kDir;
  return Kind::kOther;
}

}  // namespace

std::string RelativePathProblem(std::string_view rel) {
  if (rel.empty()) return "empty path";
  if (rel.front() == '/')
    return fmt::format("{}: an absolute path, expected a path inside the output folder",
                       QuoteInput(rel));
  for (std::string_view c : Components(rel)) {
    // A component is a safe name or one built from them ("S1_seed3"): the same pattern,
    // up to NAME_MAX (255) bytes.
    const bool safe =
        !c.empty() && c.size() <= 255 && c.front() != '.' && c.front() != '-' &&
        c.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-.") ==
            std::string_view::npos;
    if (!safe) {
      return fmt::format(
          "{}: component {} is not a safe file name (letters, digits, '_', '-', '.', not leading "
          "'.' "
          "or '-', at most 255 bytes)",
          QuoteInput(rel), QuoteInput(c));
    }
  }
  return {};
}

Result<std::string> JoinInside(const std::string& root, std::string_view rel) {
  const std::string why = RelativePathProblem(rel);
  if (!why.empty()) return Status::InvalidInput(why);
  return root + "/" + std::string(rel);
}

Status CreateDirsInside(const std::string& root, std::string_view rel) {
  auto joined = JoinInside(root, rel);
  if (!joined.ok()) return joined.status();
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec) return Status::IoError(root + ": cannot create directory: " + ec.message());
  std::string path = root;
  for (std::string_view c : Components(rel)) {
    path += "/";
    path += c;
    int err = 0;
    switch (KindOf(path, &err)) {
      case Kind::kDir:
        continue;
      case Kind::kAbsent:
        if (::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) {
          return Status::IoError(path + ": cannot create directory: " + std::strerror(errno));
        }
        if (KindOf(path, &err) != Kind::kDir)
          return Status::IoError(path + ": not a folder after mkdir");
        continue;
      case Kind::kLink:
        return Status::IoError(
            path + ": is a symbolic link; noisevsl does not follow links inside its output folder");
      case Kind::kOther:
        return Status::IoError(path + ": cannot create directory: Not a directory");
      case Kind::kError:
        return Status::IoError(path + ": " + std::strerror(err));
    }
  }
  return Status::Ok();
}

Status RemoveTreeInside(const std::string& root, std::string_view rel, Env* env) {
  auto joined = JoinInside(root, rel);
  if (!joined.ok()) return joined.status();
  const std::vector<std::string_view> parts = Components(rel);
  std::string path = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    path += "/";
    path += parts[i];
    int err = 0;
    const Kind k = KindOf(path, &err);
    if (k == Kind::kAbsent) return Status::Ok();
    if (k == Kind::kError) return Status::IoError(path + ": " + std::strerror(err));
    if (i + 1 < parts.size() && k == Kind::kLink) {
      return Status::IoError(path + ": is a symbolic link; noisevsl does not delete through links");
    }
  }
  return env->RemoveTree(*joined);
}

}  // namespace noisevsl
