#include "noisevsl/common/embedded.h"

#include <cstddef>

extern "C" {
extern const char noisevsl_cnossos_json_begin[];
extern const char noisevsl_cnossos_json_end[];
extern const char noisevsl_paper_toml_begin[];
extern const char noisevsl_paper_toml_end[];
extern const char noisevsl_bast_csv_begin[];
extern const char noisevsl_bast_csv_end[];
extern const char noisevsl_paper_results_json_begin[];
extern const char noisevsl_paper_results_json_end[];
extern const char noisevsl_jawe_a66_csv_begin[];
extern const char noisevsl_jawe_a66_csv_end[];
}

namespace noisevsl::embedded {
namespace {
std::string_view Span(const char* begin, const char* end) {
  return {begin, static_cast<std::size_t>(end - begin)};
}
}  // namespace

std::string_view CnossosCoefficientsJson() {
  return Span(noisevsl_cnossos_json_begin, noisevsl_cnossos_json_end);
}
std::string_view PaperConfigToml() {
  return Span(noisevsl_paper_toml_begin, noisevsl_paper_toml_end);
}
std::string_view BastDefaultCsv() { return Span(noisevsl_bast_csv_begin, noisevsl_bast_csv_end); }
std::string_view PaperResultsJson() {
  return Span(noisevsl_paper_results_json_begin, noisevsl_paper_results_json_end);
}

std::string_view StationsA66Csv() {
  return Span(noisevsl_jawe_a66_csv_begin, noisevsl_jawe_a66_csv_end);
}

}  // namespace noisevsl::embedded
