// Readers of JSON values with messages that name the file and key path (docs/conventions.md
// "Errors"). Private to src/results.
#pragma once

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "noisevsl/common/status.h"
#include "noisevsl/common/text.h"
#include "noisevsl/results/stats.h"

namespace noisevsl::results::json_read {

using Json = nlohmann::ordered_json;

// A JSON value of the file, escaped and shortened for a message.
inline std::string Quote(const Json& j) {
  return EscapeInput(j.dump(-1, ' ', false, Json::error_handler_t::replace), 40);
}
inline std::string K(std::string_view key) { return KeyInPath(key); }

inline Result<Json> Parse(std::string_view text, const std::string& name) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {
    // e.what(): "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    std::string what = e.what();
    const auto pos = what.find("parse error");
    return Status::InvalidInput(fmt::format("{}: not valid JSON: {}", name,
                                            pos == std::string::npos ? what : what.substr(pos)));
  }
}

// obj[key] as a number; null or absent → NaN (absent is an error when required).
inline Status Number(const Json& obj, const char* key, const std::string& path, double* out,
                     bool required = false) {
  *out = kNaN;
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) {
      return Status::InvalidInput(fmt::format("{}.{}: missing (expected a number)", path, key));
    }
    return Status::Ok();
  }
  if (it->is_null()) return Status::Ok();
  if (!it->is_number()) {
    return Status::InvalidInput(
        fmt::format("{}.{}: expected a number, got {}", path, key, Quote(*it)));
  }
  *out = it->get<double>();
  return Status::Ok();
}

// A JSON number with an integral value (3 or 3.0) as a count; nullopt otherwise.
inline std::optional<std::int64_t> Count(const Json& j) {
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (std::isfinite(v) && std::floor(v) == v && std::fabs(v) < 9e15) {
      return static_cast<std::int64_t>(v);
    }
  }
  return std::nullopt;
}

// obj[key] as a count; null or absent → nullopt.
inline Status OptionalCount(const Json& obj, const char* key, const std::string& path,
                            std::optional<std::int64_t>* out) {
  out->reset();
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return Status::Ok();
  *out = Count(*it);
  if (!*out) {
    return Status::InvalidInput(
        fmt::format("{}.{}: expected a count, got {}", path, key, Quote(*it)));
  }
  return Status::Ok();
}

inline Status String(const Json& obj, const char* key, const std::string& path, std::string* out) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return Status::Ok();
  if (!it->is_string()) {
    return Status::InvalidInput(
        fmt::format("{}.{}: expected a string, got {}", path, key, Quote(*it)));
  }
  *out = it->get<std::string>();
  return Status::Ok();
}

inline Status ExpectObject(const Json& j, const std::string& path) {
  if (j.is_object()) return Status::Ok();
  return Status::InvalidInput(fmt::format("{}: expected an object, got {}", path, Quote(j)));
}

}  // namespace noisevsl::results::json_read
