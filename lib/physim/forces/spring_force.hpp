#pragma once
/// Springs with dampers between particle pairs (Witkin & Baraff, "Particle
/// System Dynamics"; the course's formulas):
///
///   l = x_a - x_b,  f_a = -[ks (|l| - r) + kd (v_a - v_b).l / |l|] l / |l|,  f_b = -f_a.
///
/// Evaluated as d = l (1 / |l|): one square root and one division per spring.
///
/// CAUTION: at |l| = 0 exactly the direction l/|l| is undefined; the spring then
/// exerts no force (for r = 0 that is the limit of -ks l; for r > 0 any direction
/// would be arbitrary). Any |l| > 0, however small, uses the formula.
#include <vector>

#include "physim/core/sparse.hpp"
#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim {
class ThreadPool;
}

namespace physim::forces {

/// Adds every spring's force [N] to f (3 x N). Newton's third law holds exactly.
void accumulate_springs(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                        const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f);

/// Scratch for accumulate_springs_parallel(), built once per topology.
struct SpringScratch {
  /// Springs at particle i: incidence[incidence_offsets[i] .. incidence_offsets[i+1]),
  /// each 2 k (particle i is spring k's first end) or 2 k + 1 (its second), by increasing k.
  std::vector<int> incidence_offsets;
  std::vector<int> incidence;
  Matrix3Xd spring_force;             ///< f_a of every spring [N], 3 x S
  std::vector<unsigned char> active;  ///< 0 for a spring of length 0 (no force, see CAUTION)

  SpringScratch() = default;
  SpringScratch(const SpringSet& springs, Index particle_count);
};

/// Below this many springs the serial pass is faster than waking the pool twice
/// (measured with tools/bench/cloth_bench: a 64 x 64 cloth, 16 002 springs, ran
/// slower on 2 threads than on 1). Both passes give the same bits, so this
/// changes no result.
inline constexpr Index kParallelSpringCount = 16384;

/// The same sum as accumulate_springs(), bit for bit, on `pool`'s threads: each
/// spring's force is computed once (in parallel over springs), then every
/// particle adds the forces of its springs in increasing spring order (in
/// parallel over particles), which is the order the serial loop adds them in.
/// So any thread count gives the serial loop's bits.
void accumulate_springs_parallel(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                                 const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f, SpringScratch& scratch,
                                 ThreadPool& pool);

/// U = sum_k ks_k (|l_k| - r_k)^2 / 2 [J]. Dampers store no energy.
double spring_potential(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x);

/// Appends the Jacobians of every spring's force, df/dx [N/m] and df/dv [N s/m],
/// as triplets over position coordinates (row and column 3 i + c for component c
/// of particle i; duplicates are meant to be summed, as setFromTriplets does).
///
/// With l = x_a - x_b, L = |l|, d = l / L and P = I - d d^T, the blocks of a are
///
///   df_a/dx_a = -ks [ (1 - r/L) P + d d^T ] = -ks [ alpha I + (1 - alpha) d d^T ],
///   df_a/dv_a = -kd d d^T,                      alpha = 1 - r/L,
///
/// and the other three blocks follow from f_b = -f_a and f_a depending on x_a - x_b
/// only: df_a/dx_b = df_b/dx_a = -df_a/dx_a, df_b/dx_b = df_a/dx_a (likewise for v).
/// Every block is symmetric, so both matrices are. The form alpha I + (1 - alpha) d d^T
/// makes a zero-rest-length spring (alpha = 1) give exactly -ks I, the derivative of
/// its exactly linear force -ks l.
///
/// What is left out, and why:
///  - The damper's position derivative, -(kd / L) [ d (dv^T P) + (dv . d) P ] with
///    dv = v_a - v_b (Baraff & Witkin 1998 drop it too). Its first part is not
///    symmetric, and its symmetric part has the sign of dv . d, so keeping it would
///    break the symmetric negative semidefinite structure conjugate gradients need.
///    Implicit Euler stays first order with any Jacobian approximation; the term
///    vanishes when the ends move with the same velocity.
///  - With `clamp_compression`, alpha is replaced by max(alpha, 0). For a compressed
///    spring (L < r) alpha < 0 and df/dx has the positive eigenvalue -ks alpha
///    across the spring (buckling), so -df/dx is indefinite and conjugate gradients
///    may fail; the clamp (the usual definiteness fix, e.g. Choi & Ko 2002) keeps
///    -df/dx positive semidefinite. It changes only this linearisation, never the
///    force. Stretched springs (L >= r) are not affected.
///
/// CAUTION: at L = 0 exactly the direction is undefined (the force is zero there,
/// see above); the spring then contributes -ks I for r = 0 (its exact derivative)
/// and zero blocks otherwise, and zero velocity blocks. The triplets of a spring
/// are appended at the same positions on every call, whatever its state (blocks
/// may hold zeros), so the sparsity pattern depends only on the topology: dfdx
/// gets 36 triplets per spring with ks != 0, dfdv 36 per spring with kd != 0.
void add_spring_jacobians(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                          std::vector<Triplet>& dfdx, std::vector<Triplet>& dfdv,
                          bool clamp_compression);

}  // namespace physim::forces
