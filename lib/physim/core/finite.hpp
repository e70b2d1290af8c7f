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

namespace physim {

/// Built for AVX-512, AVX2 and baseline x86-64 (core/simd_clones.hpp): the
/// answer is exact on each.
bool all_finite(const double* data, std::size_t count);

}  // namespace physim
