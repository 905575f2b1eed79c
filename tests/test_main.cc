// The test main of every GoogleTest executable: seeds the engine's generators so that every
// run draws the same numbers (override with VIEWSEQ_TEST_SEED).
#include <cstdlib>

#include <gtest/gtest.h>

#include "engine/core/rng.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  std::uint64_t seed = 12345;
  if (const char* env = std::getenv("VIEWSEQ_TEST_SEED")) seed = std::strtoull(env, nullptr, 10);
  viewseq::SetDefaultSeed(seed);
  std::srand(static_cast<unsigned>(seed));
  return RUN_ALL_TESTS();
}
