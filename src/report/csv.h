// Minimal reader of the project's CSV files (docs/outputs.md): one header line, comma
// separated, no quoting, LF or CRLF line ends. Columns are looked up by header name, so
// extra columns are ignored. Private to src/report.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/status.h"

namespace noisevsl::report {

class CsvTable {
 public:
  // Errors name the file and line: "runs/S1_seed1/control_60s.csv:12: expected 27 fields, got 26".
  static Result<CsvTable> Parse(std::string_view text, const std::string& name);

  [[nodiscard]] std::size_t rows() const { return rows_.size(); }
  [[nodiscard]] bool HasColumn(std::string_view column) const { return Index(column) >= 0; }
  // Numbers of one column; empty fields are NaN when allow_empty, an error otherwise.
  Status NumberColumn(std::string_view column, std::vector<double>* out, bool allow_empty) const;
  Status StringColumn(std::string_view column, std::vector<std::string>* out) const;

 private:
  [[nodiscard]] int Index(std::string_view column) const;
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string_view>> rows_;
  std::vector<int> line_;  // source line of each row
  std::shared_ptr<const std::string> text_;  // owns the bytes rows_ point into (stable on move)
};

}  // namespace noisevsl::report
