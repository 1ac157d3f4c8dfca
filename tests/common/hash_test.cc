// common/hash.h: FNV-1a 64 against the published test vectors.
#include "noisevsl/common/hash.h"

#include <gtest/gtest.h>

namespace noisevsl {
namespace {

TEST(Hash, KnownFnvVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(Hex64(1), "0000000000000001");
}

}  // namespace
}  // namespace noisevsl
