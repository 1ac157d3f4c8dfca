// FNV-1a 64 (common/hash.h).
#include "noisevsl/common/hash.h"

#include <fmt/core.h>

namespace noisevsl {

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string Hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

std::string Fnv1a64Hex(std::string_view bytes) { return Hex64(Fnv1a64(bytes)); }

}  // namespace noisevsl
