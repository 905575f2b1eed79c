#include "engine/core/rng.h"

#include <atomic>

namespace viewseq {
namespace {

std::atomic<std::uint64_t> g_default_seed{20101018};

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t HashMix(std::uint64_t a, std::uint64_t b) {
  return SplitMix64(SplitMix64(a) ^ (b * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL));
}

Rng MakeRng(std::uint64_t seed, std::uint64_t stream) { return Rng(HashMix(seed, stream)); }

void SetDefaultSeed(std::uint64_t seed) { g_default_seed = seed; }
std::uint64_t DefaultSeed() { return g_default_seed; }

}  // namespace viewseq
