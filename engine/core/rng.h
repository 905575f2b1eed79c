#pragma once

#include <cstdint>
#include <random>

namespace viewseq {

using Rng = std::mt19937_64;

// A generator for one purpose, derived from a user seed and a stream id so that independent
// parts of a job (per frame, per thread) draw reproducible, uncorrelated numbers.
Rng MakeRng(std::uint64_t seed, std::uint64_t stream = 0);

// Mixes integers into one well-spread 64-bit value (splitmix64); stable across platforms.
std::uint64_t HashMix(std::uint64_t a, std::uint64_t b = 0);

// Process-wide default seed (set by the test main and by `--seed`).
void SetDefaultSeed(std::uint64_t seed);
std::uint64_t DefaultSeed();

}  // namespace viewseq
