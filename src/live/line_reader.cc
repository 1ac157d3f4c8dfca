#include "noisevsl/live/line_reader.h"

namespace noisevsl::live {

bool LineSplitter::Deliver(std::string_view text, const OnLine& on_line) {
  InputLine line;
  line.number = ++number_;
  line.too_long = too_long_;
  line.bytes = bytes_;
  if (!too_long_) line.text = text;
  const bool go_on = on_line(line);
  partial_.clear();
  bytes_ = 0;
  too_long_ = false;
  return go_on;
}

bool LineSplitter::Feed(std::string_view chunk, const OnLine& on_line) {
  while (!chunk.empty()) {
    const std::size_t nl = chunk.find('\n');
    const std::string_view piece = chunk.substr(0, nl);  // the whole rest without a '\n'
    bytes_ += piece.size();
    if (!too_long_) {
      if (bytes_ > max_bytes_) {
        too_long_ = true;
        partial_.clear();
        partial_.shrink_to_fit();
      } else if (nl != std::string_view::npos && partial_.empty()) {
        // The common case: the whole line is in this chunk, no copy.
        if (!Deliver(piece, on_line)) return false;
        chunk.remove_prefix(nl + 1);
        continue;
      } else {
        partial_.append(piece);
      }
    }
    if (nl == std::string_view::npos) return true;
    if (!Deliver(partial_, on_line)) return false;
    chunk.remove_prefix(nl + 1);
  }
  return true;
}

bool LineSplitter::Finish(const OnLine& on_line) {
  if (bytes_ == 0 && !too_long_) return true;
  return Deliver(partial_, on_line);
}

}  // namespace noisevsl::live
