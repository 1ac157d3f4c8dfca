// libFuzzer target: the BASt annual statistics parser (fuzz/entries.h RunStations;
// docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "fuzz/entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return noisevsl::fuzz::FuzzStations(data, size);
}
