#pragma once
/// PHYSIM_SIMD_CLONES: build a hot loop three times, for AVX-512, AVX2 and
/// baseline x86-64, the dynamic loader picking one per machine (GCC's function
/// multi-versioning through an ifunc). Used only on loops whose clones do the
/// same IEEE operations in the same order per element: physim is compiled with
/// -ffp-contract=off (no clone fuses a multiply and an add), and square roots
/// and divisions are correctly rounded at any vector width, so every clone
/// gives the same bits and the same binary gives the same output everywhere.
/// Elsewhere (clang, other targets) the attribute is empty.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define PHYSIM_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PHYSIM_SIMD_CLONES
#endif
