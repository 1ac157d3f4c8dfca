// Reading one bounded JSON case from a file or stdin (emission, propagation).
#include <fmt/core.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "cli/commands.h"
#include "noisevsl/common/env.h"
#include "noisevsl/common/text.h"

namespace noisevsl::cli {

Result<std::string> ReadCaseInput(const std::string& input, std::size_t max_bytes,
                                  std::string_view what, std::string* source_name) {
  std::string text;
  *source_name = input;
  if (input == "-") {
    *source_name = "<stdin>";
    char buf[65536];
    while (std::cin.read(buf, sizeof buf) || std::cin.gcount() > 0) {
      text.append(buf, static_cast<std::size_t>(std::cin.gcount()));
      if (text.size() > max_bytes) {
        return Status::InvalidInput(
            fmt::format("<stdin>: longer than {} bytes: not {}", max_bytes, what));
      }
    }
    if (std::cin.bad()) return Status::IoError("<stdin>: read failed");
    return text;
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(input, ec) &&
      std::filesystem::file_size(input, ec) > max_bytes) {
    return Status::InvalidInput(
        fmt::format("{}: longer than {} bytes: not {}", EscapeInput(input), max_bytes, what));
  }
  return Env::Default()->ReadFile(input);
}

}  // namespace noisevsl::cli
