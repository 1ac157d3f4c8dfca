// The header line of a BASt hourly file ("Stundenwerte", docs/demand.md): the columns a
// file must have, defined once. ParseBastCsv locates its columns with it, and the
// configuration loader reads the first line of demand.bast_file at `config check` time
// so that a file that is not BASt hourly data is refused before any run.
// Depends on nothing above common/ (the configuration includes it).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace noisevsl::demand {

// Datum, Wotag, Fahrtzw, Stunde, then per direction R1, R2 the eight classes Pkw, Lfw,
// PmA, Mot, Bus, LoA, Lzg, Son with their flags: "Pkw_R1", "K_Pkw_R1", ...
const std::vector<std::string>& RequiredBastColumns();

// A field of a BASt line without the blanks, tabs and CRs around it.
std::string_view StripBastField(std::string_view s);

// The header line of `contents` (the file's first line, CR stripped; a UTF-8 byte-order
// mark is tolerated as part of the first, unused column).
std::string_view BastHeaderLine(std::string_view contents);

// "" if `contents` starts with a BASt hourly header, else one message prefixed with
// `source_name` (escaped here): "b.csv: empty file, expected a BASt header line",
// "b.csv:1: expected a ';'-separated BASt header (found ',': wrong separator?)",
// "b.csv:1: missing column(s) Lzg_R1, K_Lzg_R1 (expected a BASt hourly file, see docs/demand.md)".
std::string BastHeaderProblem(std::string_view contents, std::string_view source_name);

}  // namespace noisevsl::demand
