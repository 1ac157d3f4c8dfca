// BASt hourly counts ("Stundenwerte" of the permanent automatic counting stations of the
// German Federal Highway Research Institute, BASt): the parser of the hourly file. The
// demand built from it (the daily profile) is demand/profile.h. Format and flags:
// docs/demand.md. Units: counts are vehicles per hour and direction.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"

namespace noisevsl::demand {

// BASt columns read per direction: the eight TLS classes used for the mapping, Sat
// (a part of Lzg, informational) and the aggregates PLZ, Lkw, KFZ (identity checks).
enum class BastColumn : std::uint8_t {
  kPkw,
  kLfw,
  kPmA,
  kMot,
  kBus,
  kLoA,
  kLzg,
  kSon,  // classes (mapped)
  kSat,  // semi-trailers, included in Lzg
  kPlz,
  kLkw,
  kKfz,  // aggregates
};
inline constexpr int kBastColumns = 12;
inline constexpr int kBastClasses = 8;  // kPkw..kSon
// "Pkw", ..., "KFZ" (as in the file's header, without the _R1/_R2 suffix).
std::string_view BastColumnName(BastColumn c);
std::optional<BastColumn> ParseBastClass(std::string_view name);  // the 8 classes only

struct BastValue {
  std::int32_t count = 0;
  char flag = '-';  // K_* quality flag; '-' original
};

// One hour of one day (one data line of the file).
struct BastRow {
  int year = 0, month = 0, day = 0;  // from Datum YYMMDD (year 2000 + YY)
  int weekday = 0;                   // Wotag: 1 Monday .. 7 Sunday
  char day_type = 'w';  // Fahrtzw: 'w' working day, 'u' school holiday, 's' Sunday/holiday
  int hour = 0;         // Stunde 1..24; hour 1 = 00:00–01:00
  int line = 0;         // 1-based line number in the file (header = 1)
  std::array<std::array<BastValue, kBastColumns>, 2> dir{};  // [0] R1, [1] R2
};

struct BastTable {
  std::string source_name;  // file name used in messages
  std::vector<BastRow> rows;
  // Which optional columns (Sat and aggregates) the file has; the 8 classes are required.
  std::array<bool, kBastColumns> present{};
  int identity_failures =
      0;  // rows where KFZ != PLZ+Lkw+PmA+Son, PLZ != Pkw+Lfw+Mot or Lkw != Bus+LoA+Lzg
};

// Whether one direction's counts break BASt's sums (the one check of them): Kfz = PLZ +
// Lkw + PmA + Son, PLZ = Pkw + Lfw + Mot, Lkw = Bus + LoA + Lzg, in 64 bits (sums of counts
// near INT_MAX). Meaningful only when the table has the aggregate columns (HasAggregates).
bool BreaksBastSums(const std::array<BastValue, kBastColumns>& v);
// Whether the table has the aggregate columns PLZ, Lkw and Kfz.
bool HasAggregates(const BastTable& table);

// Parses the text of a BASt hourly file: Latin-1, ';'-separated, fields padded with
// spaces (stripped), CRLF or LF. Columns are located by header name. Errors name file,
// line and column: "zst5651_2021.csv:1234: column Lzg_R1: expected an integer count, got \"x1\"".
Result<BastTable> ParseBastCsv(std::string_view contents, const std::string& source_name);
// Reads a file, or the embedded station 5651 file for embedded::kBastDefaultName.
Result<BastTable> LoadBast(const std::string& path_or_builtin, Env* env);

// Latin-1 bytes → UTF-8, for quoting file contents in messages.
std::string Latin1ToUtf8(std::string_view latin1);
// A K_* flag of a value that is real data: '-' original, 's'/'u' marked (docs/demand.md).
bool IsRealDataFlag(char flag);

}  // namespace noisevsl::demand
