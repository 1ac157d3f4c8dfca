// libFuzzer target: names to paths and to gnuplot text (fuzz/entries.h RunNames; docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "fuzz/entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return noisevsl::fuzz::FuzzNames(data, size);
}
