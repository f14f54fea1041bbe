#pragma once
// Counter-based random numbers: the value for (seed, index, component) is a pure function of
// those three integers, so any thread can draw attempt i without sharing state, and results
// never depend on the thread count or the order in which attempts are evaluated.
#include <cstdint>

namespace ebcs {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class CounterRandom {
 public:
  explicit CounterRandom(uint64_t seed) : key_(mix64(seed ^ 0x6a09e667f3bcc909ULL)) {}
  // 64 random bits for (index, component).
  uint64_t bits(uint64_t index, uint32_t component) const {
    return mix64(key_ + mix64(index * 0x9e3779b97f4a7c15ULL + component + 1));
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform(uint64_t index, uint32_t component) const {
    return double(bits(index, component) >> 11) * 0x1.0p-53;
  }

 private:
  uint64_t key_;
};

}  // namespace ebcs
