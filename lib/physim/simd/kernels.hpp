#pragma once
/// The two hot loops of cloth, written once over a "lanes" type so the scalar
/// path (ScalarLanes, one element) and the AVX path (four elements, in
/// kernels_avx.cpp) run the same operations in the same order and give the
/// same bits (see simd_path.hpp).
///
/// A lanes type L provides V (values), M (masks), `width`, and load/store of
/// `width` consecutive doubles, gather3/scatter3 of the three components of the
/// particles idx[0 .. width) in an array of stride 3, splat, sqrt, neg (sign flip), gt
/// (ordered >), neq (unordered !=, like C++ != on NaN), land, select(m, a, b)
/// (a where m, else b) and the arithmetic operators.
///
/// CAUTION: this header is also compiled with AVX enabled (kernels_avx.cpp), so
/// it includes nothing: an inline function from a shared header compiled there
/// could be chosen by the linker for the scalar code and fault on a CPU without AVX.

namespace physim::simd {

/// Distance constraints of one colour (no two share a particle), as pointers
/// into DistanceProjector's structure-of-arrays; positions particle-major, stride 3.
struct DistanceBlock {
  const int* a;
  const int* b;
  const double* wa;           ///< inverse mass of end a [1/kg]
  const double* wb;           ///< inverse mass of end b [1/kg]
  const double* rest;         ///< r [m]
  const double* alpha_tilde;  ///< alpha / h^2
  const double* gamma;        ///< alpha beta / h
  const double* inv_denominator;  ///< 1 / ((1 + gamma)(w_a + w_b) + alpha~), 0: both ends fixed
  double* lambda;             ///< multipliers, updated
  const double* x_start;      ///< positions at the substep's start
  double* p;                  ///< predicted positions, projected in place
  bool xpbd;                  ///< false: PBD (no multiplier memory)
};

/// Projects constraints k .. k + L::width - 1 once (pbd/distance_projector.hpp
/// gives the update). Constraints that are skipped (both ends fixed, or length
/// not > 0) leave everything as it was; a fixed end (w = 0) is never written
/// with a new value, so it stays on its path even when dlambda is not finite.
template <class L>
inline void project_distance(const DistanceBlock& d, int k) {
  using V = typename L::V;
  using M = typename L::M;
  const int* ia = d.a + k;
  const int* ib = d.b + k;
  const V zero = L::splat(0.0);
  const V inv_denominator = L::load(d.inv_denominator + k);
  V pa0, pa1, pa2, pb0, pb1, pb2;
  L::gather3(d.p, ia, pa0, pa1, pa2);
  L::gather3(d.p, ib, pb0, pb1, pb2);
  const V d0 = pa0 - pb0, d1 = pa1 - pb1, d2 = pa2 - pb2;
  const V length = L::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
  const M active = L::land(L::neq(inv_denominator, zero), L::gt(length, zero));
  const V inv_length = L::splat(1.0) / length;
  const V n0 = d0 * inv_length, n1 = d1 * inv_length, n2 = d2 * inv_length;
  const V c = length - L::load(d.rest + k);

  // Damping: gamma n.((p_a - x_a) - (p_b - x_b)), exactly 0 when gamma is.
  const V gamma = L::load(d.gamma + k);
  V xa0, xa1, xa2, xb0, xb1, xb2;
  L::gather3(d.x_start, ia, xa0, xa1, xa2);
  L::gather3(d.x_start, ib, xb0, xb1, xb2);
  const V rate = gamma * (n0 * ((pa0 - xa0) - (pb0 - xb0)) + n1 * ((pa1 - xa1) - (pb1 - xb1)) +
                          n2 * ((pa2 - xa2) - (pb2 - xb2)));
  const V rate_term = L::select(L::neq(gamma, zero), rate, zero);

  const V lambda = L::load(d.lambda + k);
  const V memory = d.xpbd ? L::load(d.alpha_tilde + k) * lambda : zero;
  const V dlambda = (L::neg(c) - memory - rate_term) * inv_denominator;
  L::store(d.lambda + k, L::select(active, lambda + dlambda, lambda));

  const V wa = L::load(d.wa + k);
  const V wb = L::load(d.wb + k);
  const M move_a = L::land(active, L::neq(wa, zero));
  const M move_b = L::land(active, L::neq(wb, zero));
  const V sa = wa * dlambda;
  const V sb = wb * dlambda;
  L::scatter3(d.p, ia, L::select(move_a, pa0 + sa * n0, pa0), L::select(move_a, pa1 + sa * n1, pa1),
              L::select(move_a, pa2 + sa * n2, pa2));
  L::scatter3(d.p, ib, L::select(move_b, pb0 - sb * n0, pb0), L::select(move_b, pb1 - sb * n1, pb1),
              L::select(move_b, pb2 - sb * n2, pb2));
}

/// Springs as structure-of-arrays; positions and velocities particle-major, stride 3.
struct SpringBlock {
  const int* a;
  const int* b;
  const double* rest;       ///< r [m]
  const double* stiffness;  ///< ks [N/m]
  const double* damping;    ///< kd [N s/m]
  const double* x;          ///< positions [m]
  const double* v;          ///< velocities [m/s]
};

/// Forces on the first ends of springs k .. k + L::width - 1 (forces/spring_force.hpp):
/// with l = x_a - x_b, L = |l|, d = l (1/L),
///   f_a = -(ks (L - r) + kd (v_a - v_b).d) d,
/// written to force[3 j + c] for spring k + j; active[j] = 0 (force 0) when L is not > 0.
template <class L>
inline void spring_force(const SpringBlock& s, int k, double* force, unsigned char* active) {
  using V = typename L::V;
  using M = typename L::M;
  const int* ia = s.a + k;
  const int* ib = s.b + k;
  const V zero = L::splat(0.0);
  V xa0, xa1, xa2, xb0, xb1, xb2, va0, va1, va2, vb0, vb1, vb2;
  L::gather3(s.x, ia, xa0, xa1, xa2);
  L::gather3(s.x, ib, xb0, xb1, xb2);
  L::gather3(s.v, ia, va0, va1, va2);
  L::gather3(s.v, ib, vb0, vb1, vb2);
  const V l0 = xa0 - xb0, l1 = xa1 - xb1, l2 = xa2 - xb2;
  const V length = L::sqrt(l0 * l0 + l1 * l1 + l2 * l2);
  const M ok = L::gt(length, zero);
  const V inv_length = L::splat(1.0) / length;
  const V d0 = l0 * inv_length, d1 = l1 * inv_length, d2 = l2 * inv_length;
  const V rate = (va0 - vb0) * d0 + (va1 - vb1) * d1 + (va2 - vb2) * d2;
  const V magnitude = L::load(s.stiffness + k) * (length - L::load(s.rest + k)) + L::load(s.damping + k) * rate;
  const V minus = L::neg(magnitude);
  L::store_rows(force, L::select(ok, minus * d0, zero), L::select(ok, minus * d1, zero),
                L::select(ok, minus * d2, zero));
  L::store_mask(active, ok);
}

/// Lanes of one double, for the scalar path and the tails of the AVX path.
struct ScalarLanes {
  static constexpr int width = 1;
  using V = double;
  using M = bool;
  static V load(const double* p) { return *p; }
  static void store(double* p, V x) { *p = x; }
  static V splat(double x) { return x; }
  static void gather3(const double* base, const int* idx, V& x0, V& x1, V& x2) {
    const double* q = base + 3 * idx[0];
    x0 = q[0];
    x1 = q[1];
    x2 = q[2];
  }
  static void scatter3(double* base, const int* idx, V x0, V x1, V x2) {
    double* q = base + 3 * idx[0];
    q[0] = x0;
    q[1] = x1;
    q[2] = x2;
  }
  static V sqrt(V x) { return __builtin_sqrt(x); }
  static V neg(V x) { return -x; }
  static M gt(V a, V b) { return a > b; }
  static M neq(V a, V b) { return a != b; }
  static M land(M a, M b) { return a && b; }
  static V select(M m, V a, V b) { return m ? a : b; }
  static void store_rows(double* out, V f0, V f1, V f2) {
    out[0] = f0;
    out[1] = f1;
    out[2] = f2;
  }
  static void store_mask(unsigned char* out, M m) { *out = m ? 1 : 0; }
};

/// The AVX path (kernels_avx.cpp, compiled for AVX): projects or evaluates
/// [begin, begin + 4 n) for the largest n that fits in [begin, end) and returns
/// begin + 4 n; the caller finishes the tail with ScalarLanes.
int project_distance_avx(const DistanceBlock& d, int begin, int end);
int spring_force_avx(const SpringBlock& s, int begin, int end, double* force, unsigned char* active);

/// Projects [begin, end) once, AVX where enabled (simd_path.hpp), same bits either way.
void project_distances(const DistanceBlock& d, int begin, int end);
/// Forces of springs [begin, end) into force[3 (k - begin) + c] and active[k - begin].
void spring_forces(const SpringBlock& s, int begin, int end, double* force, unsigned char* active);

}  // namespace physim::simd
