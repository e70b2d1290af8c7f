// The AVX path of kernels.hpp: four doubles per instruction. Everything in this
// file is compiled for AVX (the pragma), and it is called only after
// avx_enabled() said yes. It includes nothing but the intrinsics and the
// include-free kernels.hpp (see the CAUTION there). No FMA: AVX has none, so
// every product is rounded before its sum, as on the scalar path.
#if defined(__x86_64__) || defined(__i386__)
#pragma GCC target("avx")
#include <immintrin.h>
#define PHYSIM_HAVE_AVX_PATH 1
#endif

#include "physim/simd/kernels.hpp"

namespace physim::simd {

#if defined(PHYSIM_HAVE_AVX_PATH)

namespace {

struct AvxLanes {
  static constexpr int width = 4;
  struct V {
    __m256d v;
  };
  struct M {
    __m256d m;
  };
  static V load(const double* p) { return {_mm256_loadu_pd(p)}; }
  static void store(double* p, V x) { _mm256_storeu_pd(p, x.v); }
  static V splat(double x) { return {_mm256_set1_pd(x)}; }
  // Row (x, y, z, 0) of a particle: a 16-byte and an 8-byte load, nothing past z.
  static __m256d row(const double* q) {
    return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q)), _mm_load_sd(q + 2), 1);
  }
  // Rows of four particles, transposed into three lanes.
  static void gather3(const double* base, const int* idx, V& x0, V& x1, V& x2) {
    const __m256d r0 = row(base + 3 * idx[0]);
    const __m256d r1 = row(base + 3 * idx[1]);
    const __m256d r2 = row(base + 3 * idx[2]);
    const __m256d r3 = row(base + 3 * idx[3]);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // x0 x1 z0 z1
    const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // y0 y1 .. ..
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3);  // x2 x3 z2 z3
    const __m256d t3 = _mm256_unpackhi_pd(r2, r3);  // y2 y3 .. ..
    x0.v = _mm256_permute2f128_pd(t0, t2, 0x20);
    x1.v = _mm256_permute2f128_pd(t1, t3, 0x20);
    x2.v = _mm256_permute2f128_pd(t0, t2, 0x31);
  }
  // The inverse: (x, y) as one 16-byte store and z as one 8-byte store per particle.
  static void scatter3(double* base, const int* idx, V x0, V x1, V x2) {
    const __m256d xy_lo = _mm256_unpacklo_pd(x0.v, x1.v);  // x0 y0 x2 y2
    const __m256d xy_hi = _mm256_unpackhi_pd(x0.v, x1.v);  // x1 y1 x3 y3
    const __m128d z_lo = _mm256_castpd256_pd128(x2.v);     // z0 z1
    const __m128d z_hi = _mm256_extractf128_pd(x2.v, 1);   // z2 z3
    double* q0 = base + 3 * idx[0];
    double* q1 = base + 3 * idx[1];
    double* q2 = base + 3 * idx[2];
    double* q3 = base + 3 * idx[3];
    _mm_storeu_pd(q0, _mm256_castpd256_pd128(xy_lo));
    _mm_storeu_pd(q1, _mm256_castpd256_pd128(xy_hi));
    _mm_storeu_pd(q2, _mm256_extractf128_pd(xy_lo, 1));
    _mm_storeu_pd(q3, _mm256_extractf128_pd(xy_hi, 1));
    _mm_storel_pd(q0 + 2, z_lo);
    _mm_storeh_pd(q1 + 2, z_lo);
    _mm_storel_pd(q2 + 2, z_hi);
    _mm_storeh_pd(q3 + 2, z_hi);
  }
  static V sqrt(V x) { return {_mm256_sqrt_pd(x.v)}; }
  static V neg(V x) { return {_mm256_xor_pd(x.v, _mm256_set1_pd(-0.0))}; }
  static M gt(V a, V b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
  static M neq(V a, V b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_NEQ_UQ)}; }
  static M land(M a, M b) { return {_mm256_and_pd(a.m, b.m)}; }
  static V select(M m, V a, V b) { return {_mm256_blendv_pd(b.v, a.v, m.m)}; }
  // Four springs' (f0, f1, f2) rows, interleaved as force[3 j + c].
  static void store_rows(double* out, V f0, V f1, V f2) {
    alignas(32) double t0[4], t1[4], t2[4];
    _mm256_store_pd(t0, f0.v);
    _mm256_store_pd(t1, f1.v);
    _mm256_store_pd(t2, f2.v);
    for (int j = 0; j < 4; ++j) {
      out[3 * j] = t0[j];
      out[3 * j + 1] = t1[j];
      out[3 * j + 2] = t2[j];
    }
  }
  static void store_mask(unsigned char* out, M m) {
    const int bits = _mm256_movemask_pd(m.m);
    for (int j = 0; j < 4; ++j) out[j] = static_cast<unsigned char>((bits >> j) & 1);
  }
};

inline AvxLanes::V operator+(AvxLanes::V a, AvxLanes::V b) { return {_mm256_add_pd(a.v, b.v)}; }
inline AvxLanes::V operator-(AvxLanes::V a, AvxLanes::V b) { return {_mm256_sub_pd(a.v, b.v)}; }
inline AvxLanes::V operator*(AvxLanes::V a, AvxLanes::V b) { return {_mm256_mul_pd(a.v, b.v)}; }
inline AvxLanes::V operator/(AvxLanes::V a, AvxLanes::V b) { return {_mm256_div_pd(a.v, b.v)}; }

}  // namespace

int project_distance_avx(const DistanceBlock& d, int begin, int end) {
  int k = begin;
  for (; k + AvxLanes::width <= end; k += AvxLanes::width) project_distance<AvxLanes>(d, k);
  return k;
}

int spring_force_avx(const SpringBlock& s, int begin, int end, double* force, unsigned char* active) {
  int k = begin;
  for (; k + AvxLanes::width <= end; k += AvxLanes::width) {
    spring_force<AvxLanes>(s, k, force + 3 * (k - begin), active + (k - begin));
  }
  return k;
}

#else

int project_distance_avx(const DistanceBlock&, int begin, int) { return begin; }
int spring_force_avx(const SpringBlock&, int begin, int, double*, unsigned char*) { return begin; }

#endif

}  // namespace physim::simd
