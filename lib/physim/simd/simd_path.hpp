#pragma once
/// Which instruction set the hot cloth kernels (simd/spring_kernel,
/// simd/distance_kernel) run on: four lanes of AVX when the CPU and the OS
/// support it, else the scalar path. Both paths perform the same IEEE
/// operations (add, sub, mul, div, sqrt, all correctly rounded; no FMA: the
/// library is built with -ffp-contract=off and the AVX code uses no FMA
/// instruction) in the same order on every constraint or spring, so they give
/// the same bits: the same scene gives the same trajectory on a CPU without AVX.
/// The detection happens once; tests force a path to check that claim.

namespace physim::simd {

/// True when the AVX kernels run (detected on first use, unless forced).
bool avx_enabled();

/// Forces the scalar path (false) or AVX (true, only if supported); returns the
/// previous setting. For tests and benchmarks; not thread-safe against running kernels.
bool set_avx_enabled(bool enabled);

/// Whether this CPU and OS can run the AVX kernels at all.
bool avx_supported();

}  // namespace physim::simd
