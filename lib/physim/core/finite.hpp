#pragma once
/// A fast test that every element of an array is finite, for the once-per-step
/// numerical-failure chokepoint (Simulator::run_fixed): Eigen's allFinite()
/// compares element by element with an early exit and does not vectorise, which
/// cost about 6 % of a 128 x 128 cloth step (perf). This test reads the exponent
/// bits only: a double is inf or NaN exactly when its 11 exponent bits are all
/// ones, and then adding 1 to the exponent field carries into the sign bit.
/// Integer and/add/or only, so the compiler vectorises it with SSE2 and the
/// answer is exact (no floating-point operation, no rounding, no signalling NaN).
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace physim {

/// The exponent test for one value, to OR into an accumulator that starts at
/// 0: the accumulator's sign bit ends set exactly when some value was inf or
/// NaN (finite_marks_ok). For loops that test values as they write them.
inline std::uint64_t finite_mark(double value) {
  constexpr std::uint64_t kExponent = 0x7FF0000000000000ULL;
  constexpr std::uint64_t kExponentOne = 0x0010000000000000ULL;
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (bits & kExponent) + kExponentOne;
}

inline bool finite_marks_ok(std::uint64_t marks) { return (marks & 0x8000000000000000ULL) == 0; }

/// Built for AVX-512, AVX2 and baseline x86-64 (core/simd_clones.hpp): the
/// answer is exact on each.
bool all_finite(const double* data, std::size_t count);

}  // namespace physim
