// JSON input helpers shared by the acoustics parsers of user input (emission_case.cc,
// propagation_case.cc): strict parsing (duplicate keys, depth), key checks, bounded and
// escaped values in messages. Private to the acoustics layer (nlohmann-json is private).
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "noisevsl/common/status.h"

namespace noisevsl::acoustics::json_input {

using nlohmann::json;

// Deepest JSON nesting accepted (a case needs at most 4).
inline constexpr int kMaxJsonDepth = 32;
// Most characters of a file name shown in a message.
inline constexpr std::size_t kMaxPathChars = 256;

std::string TypeName(const json& j);
// A value of the input as it appears in a message: strings quoted and escaped, numbers,
// booleans and null as JSON, arrays and objects by their type (never dumped whole).
std::string Shown(const json& j);
// Rejects keys of `obj` not in `allowed`; path is the object's key path ("" for the root).
Status CheckKeys(const json& obj, const std::string& path,
                 std::initializer_list<std::string_view> allowed);
std::string Join(const std::string& path, std::string_view key);
// Reads an optional finite number; `lo`/`hi` bound it (inclusive unless lo_open).
Status OptNumber(const json& obj, const std::string& path, std::string_view key, double& out,
                 double lo, double hi, bool lo_open, bool required);
// Parses text strictly (duplicate keys, nesting deeper than kMaxJsonDepth and malformed
// JSON are errors, prefixed with the escaped source name and line:column). Never throws.
Result<json> ParseStrict(std::string_view json_text, std::string_view source_name);

}  // namespace noisevsl::acoustics::json_input
