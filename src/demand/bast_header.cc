#include "noisevsl/demand/bast_header.h"

#include <fmt/format.h>

#include <algorithm>

#include "noisevsl/common/fields.h"
#include "noisevsl/common/text.h"

namespace noisevsl::demand {
std::string_view StripBastField(std::string_view s) { return TrimBlanks(s); }

namespace {
std::string_view Strip(std::string_view s) { return StripBastField(s); }
}  // namespace

const std::vector<std::string>& RequiredBastColumns() {
  static const std::vector<std::string> kColumns = [] {
    std::vector<std::string> c = {"Datum", "Wotag", "Fahrtzw", "Stunde"};
    for (const char* dir : {"R1", "R2"}) {
      for (const char* cls : {"Pkw", "Lfw", "PmA", "Mot", "Bus", "LoA", "Lzg", "Son"}) {
        c.push_back(fmt::format("{}_{}", cls, dir));
        c.push_back(fmt::format("K_{}_{}", cls, dir));
      }
    }
    return c;
  }();
  return kColumns;
}

std::string_view BastHeaderLine(std::string_view contents) {
  std::string_view line = contents.substr(0, std::min(contents.find('\n'), contents.size()));
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::string BastHeaderProblem(std::string_view contents, std::string_view source_name) {
  const std::string src = EscapeInput(source_name, 256);
  const std::string_view header_line = BastHeaderLine(contents);
  if (Strip(header_line).empty())
    return fmt::format("{}: empty file, expected a BASt header line", src);
  if (header_line.find(';') == std::string_view::npos) {
    const char* hint =
        header_line.find(',') != std::string_view::npos    ? " (found ',': wrong separator?)"
        : header_line.find('\t') != std::string_view::npos ? " (found tabs: wrong separator?)"
                                                           : "";
    return fmt::format("{}:1: expected a ';'-separated BASt header{}", src, hint);
  }
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t pos = header_line.find(';', start);
    fields.push_back(Strip(header_line.substr(
        start, pos == std::string_view::npos ? std::string_view::npos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  std::string missing;
  for (const std::string& name : RequiredBastColumns()) {
    if (std::find(fields.begin(), fields.end(), name) == fields.end())
      missing += (missing.empty() ? "" : ", ") + name;
  }
  if (!missing.empty()) {
    return fmt::format(
        "{}:1: missing column(s) {} (expected a BASt hourly file, see docs/demand.md)", src,
        missing);
  }
  return {};
}

}  // namespace noisevsl::demand
