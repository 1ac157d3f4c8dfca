// libFuzzer target: the emission parser (fuzz/entries.h RunEmission; docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "fuzz/entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return noisevsl::fuzz::FuzzEmission(data, size);
}
