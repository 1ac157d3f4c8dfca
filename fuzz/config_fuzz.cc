// libFuzzer target: the config parser (fuzz/entries.h RunConfig; docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "fuzz/entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return noisevsl::fuzz::FuzzConfig(data, size);
}
