// FNV-1a 64 (Fowler–Noll–Vo, 64-bit offset basis 0xcbf29ce484222325, prime 0x100000001b3):
// the digest of configurations (Scenario::hash), data files and run folders' seals. Not a
// cryptographic hash: it detects change, not tampering.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace noisevsl {

std::uint64_t Fnv1a64(std::string_view bytes);
// Fnv1a64 as 16 lower-case hex digits, the form every file and hash shows.
std::string Fnv1a64Hex(std::string_view bytes);
std::string Hex64(std::uint64_t v);

}  // namespace noisevsl
