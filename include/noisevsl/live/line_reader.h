// Bounded line splitting of the live detector stream (`noisevsl control`, docs/live.md
// §5): bytes read from stdin in chunks of any size are cut into lines at '\n'. A line of
// at most max_bytes bytes (before its '\n'; a '\r' before it counts) is delivered as is;
// a longer one is never buffered: its bytes are skipped up to its newline and it is
// delivered once, empty, marked too long, with its length. Memory stays O(max_bytes)
// whatever the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "noisevsl/live/records.h"

namespace noisevsl::live {

struct InputLine {
  std::string_view text;    // the line without '\n' (empty when too_long)
  std::int64_t number = 0;  // 1-based line number
  bool too_long = false;
  std::uint64_t bytes = 0;  // length of the line before '\n'
};

class LineSplitter {
 public:
  // Returns false to stop: Feed/Finish return at once (the rest of the chunk is dropped).
  using OnLine = std::function<bool(const InputLine&)>;

  explicit LineSplitter(std::size_t max_bytes = kMaxLineBytes) : max_bytes_(max_bytes) {}

  // Delivers every line that `chunk` completes. False if on_line stopped.
  bool Feed(std::string_view chunk, const OnLine& on_line);
  // End of input: delivers the last line if it had no '\n' (and any bytes). False if
  // on_line stopped.
  bool Finish(const OnLine& on_line);

  [[nodiscard]] std::int64_t lines() const { return number_; }

 private:
  bool Deliver(std::string_view text, const OnLine& on_line);

  std::size_t max_bytes_;
  std::string partial_;      // bytes of the current line so far (at most max_bytes_)
  std::uint64_t bytes_ = 0;  // length of the current line so far
  bool too_long_ = false;    // the current line passed max_bytes_
  std::int64_t number_ = 0;  // lines delivered
};

}  // namespace noisevsl::live
