// JSON input helpers of the acoustics parsers (json_input.h).
#include "acoustics/json_input.h"

#include <fmt/core.h>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "noisevsl/common/text.h"

namespace noisevsl::acoustics::json_input {
namespace {

struct DuplicateKey {
  std::string key;
};
struct TooDeep {};

std::string KeyText(std::string_view key) { return KeyInPath(key); }

std::pair<int, int> LineColumn(std::string_view text, std::size_t byte) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

}  // namespace

std::string TypeName(const json& j) { return j.type_name(); }

// A value of the input as it appears in a message: strings quoted and escaped, numbers,
// booleans and null as JSON, arrays and objects by their type (never dumped whole).
std::string Shown(const json& j) {
  if (j.is_string()) return QuoteInput(j.get_ref<const std::string&>());
  if (j.is_array() || j.is_object()) return fmt::format("an {}", TypeName(j));
  return EscapeInput(j.dump());
}

// Rejects keys of `obj` not in `allowed`; path is the object's key path ("" for the root).
Status CheckKeys(const json& obj, const std::string& path,
                 std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : obj.items()) {
    bool ok = false;
    for (std::string_view a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return Status::InvalidInput(fmt::format("{}{}: unknown key; expected one of {}",
                                              path.empty() ? "" : path + ".", KeyText(key), list));
    }
  }
  return Status::Ok();
}

std::string Join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

// Reads an optional finite number; `lo`/`hi` bound it (inclusive unless lo_open).
Status OptNumber(const json& obj, const std::string& path, std::string_view key, double& out,
                 double lo, double hi, bool lo_open, bool required) {
  auto it = obj.find(key);
  const std::string kp = Join(path, key);
  const std::string range = fmt::format("{}{}, {}]", lo_open ? "(" : "[", lo, hi);
  // Numbers are shown as the input wrote them (dump), bounded.
  if (it == obj.end()) {
    if (required)
      return Status::InvalidInput(fmt::format("{}: missing; expected a number in {}", kp, range));
    return Status::Ok();
  }
  if (!it->is_number()) {
    return Status::InvalidInput(fmt::format("{}: expected a number in {}, got {} {}", kp, range,
                                            TypeName(*it), Shown(*it)));
  }
  const double v = it->get<double>();
  if (!std::isfinite(v) || (lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
    return Status::InvalidInput(
        fmt::format("{}: expected a number in {}, got {}", kp, range, Shown(*it)));
  }
  out = v;
  return Status::Ok();
}

Result<json> ParseStrict(std::string_view json_text, std::string_view source_name) {
  const std::string src = EscapeInput(source_name, kMaxPathChars);
  json root;
  try {
    // Duplicate keys: nlohmann keeps the last silently; reject them instead.
    std::vector<std::set<std::string>> keys;
    auto cb = [&keys](int depth, json::parse_event_t ev, json& parsed) {
      // Deeper values would overflow the stack when dumped into a message.
      if (depth > kMaxJsonDepth) throw TooDeep{};
      if (ev == json::parse_event_t::object_start)
        keys.emplace_back();
      else if (ev == json::parse_event_t::object_end)
        keys.pop_back();
      else if (ev == json::parse_event_t::key && !keys.empty()) {
        std::string k = parsed.get<std::string>();
        if (!keys.back().insert(k).second) throw DuplicateKey{std::move(k)};
      }
      return true;
    };
    root = json::parse(json_text.begin(), json_text.end(), cb);
  } catch (const json::parse_error& e) {
    const auto [line, col] = LineColumn(json_text, e.byte);
    std::string what = e.what();
    if (auto p = what.find(": "); p != std::string::npos) what = what.substr(p + 2);
    // nlohmann's text quotes the input it read ("last read: '...'"): escape and bound it.
    return Status::InvalidInput(
        fmt::format("{}:{}:{}: malformed JSON: {}", src, line, col, EscapeInput(what, 200)));
  } catch (const DuplicateKey& d) {
    return Status::InvalidInput(fmt::format("{}: duplicate key {}", src, QuoteInput(d.key)));
  } catch (const TooDeep&) {
    return Status::InvalidInput(
        fmt::format("{}: JSON nested deeper than {} levels", src, kMaxJsonDepth));
  } catch (const json::exception& e) {
    return Status::InvalidInput(fmt::format("{}: {}", src, EscapeInput(e.what(), 200)));
  }
  return root;
}

}  // namespace noisevsl::acoustics::json_input
