// libFuzzer target: the propagation-case parser (fuzz/entries.h RunPropagation; docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "fuzz/entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return noisevsl::fuzz::FuzzPropagation(data, size);
}
