#pragma once
/// A deterministic uniform generator for test data: the same points on every
/// machine and standard library (std::uniform_real_distribution is not).
#include <cstdint>

namespace physim::test {

/// Uniform in [0, 1) (64-bit LCG, Knuth's constants).
struct Lcg {
  std::uint64_t state;
  double next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  }
};

}  // namespace physim::test
