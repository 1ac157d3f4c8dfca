// Data files linked into the program (see cmake/Embed.cmake), byte for byte as shipped
// in data/ and configs/, so the installed program needs no data directory.
#pragma once

#include <string_view>

namespace noisevsl::embedded {

// data/cnossos/coefficients.json: CNOSSOS-EU coefficient sets 2015 and 2021, with provenance.
std::string_view CnossosCoefficientsJson();
// configs/paper.toml: the paper's experiment, the default configuration.
std::string_view PaperConfigToml();
// data/bast/zst5651_2021.csv: BASt hourly counts, station 5651 (A 4), 2021, the default demand.
std::string_view BastDefaultCsv();
// data/paper/paper_results.json: the paper's published numbers (Tables III-V, §III-C, §IV-C).
std::string_view PaperResultsJson();
// data/bast/Jawe2023_A66.csv: BASt annual statistics 2023 of the 39 stations of the A 66.
std::string_view StationsA66Csv();
// Name under which configurations refer to the embedded BASt file.
inline constexpr std::string_view kBastDefaultName = "builtin:zst5651_2021.csv";
// Name under which configurations refer to the embedded A 66 station statistics.
inline constexpr std::string_view kStationsA66Name = "builtin:Jawe2023_A66.csv";

}  // namespace noisevsl::embedded
