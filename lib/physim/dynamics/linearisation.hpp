#pragma once
/// The force-level linearisation of a Model for implicit integrators (Baraff &
/// Witkin 1998): the total force f and the Jacobians df/dx, df/dv, over position
/// coordinates (index 3 i + c for component c of particle i).
///
/// What each force kind contributes:
///   springs and dampers  f, df/dx (compression clamped), df/dv (forces/spring_force.hpp)
///   drag                 f, df/dv = -nu I
///   gravity              f only: it is constant
///   gravitation, Coulomb f only: an all-pairs law has a dense Jacobian (N^2 blocks,
///                        against 4 per spring), so it is treated explicitly; an
///                        implicit method then resolves its time scales (close
///                        encounters) no better than explicit Euler would.
///   force fields         f, df/dv = -c I of the winds' drag; their position terms
///                        f only (forces/field_table.hpp: not symmetric negative
///                        semidefinite, so conjugate gradients cannot take them)
///   constraint forces    f only (Q_c = J^T lambda for the applied force at y): the
///                        multipliers are treated explicitly, see scenes/README.md "Constraints".
/// The Jacobians are symmetric and, with the compression clamp, negative
/// semidefinite: what conjugate gradients needs.
#include <vector>

#include "physim/core/sparse.hpp"
#include "physim/core/status.hpp"
#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim::dynamics {

struct Workspace;

/// A square sparse matrix assembled from triplets whose (row, col) sequence
/// repeats from call to call, as it does for a fixed topology. The first call,
/// and any call after the sequence or the matrix changed, builds the matrix with
/// setFromTriplets (which allocates) and records where each triplet lands in the
/// value array; every other call zeroes the values and adds each triplet at its
/// slot, allocating nothing. Both paths sum duplicates in triplet order, so they
/// give the same bits, and a symmetric triplet sequence an exactly symmetric matrix.
struct TripletAssembly {
  std::vector<Triplet> triplets;  ///< this call's entries; clear() keeps the capacity
  std::vector<Index> slots;       ///< value index of each triplet, from the last rebuild
  long rebuilds = 0;              ///< pattern (re)builds so far (tests, benchmarks)

  /// Writes the sum of `triplets` into `matrix`, making it size x size and compressed.
  void assemble(Index size, SparseMatrix& matrix);
};

/// Scratch of eval_linearisation, kept in the Workspace.
struct LinearisationScratch {
  TripletAssembly dfdx;
  TripletAssembly dfdv;
};

/// Fills force [N] (resized to 3N) with the total applied force of every kind
/// plus the constraint forces (exactly what eval_derivative uses), and dfdq [N/m],
/// dfdv [N s/m] (3N x 3N, symmetric) with the Jacobians listed above. Fixed
/// particles get their rows like any other: the integrator masks them through
/// the inverse mass. Always returns ok; non-finite values are caught after the
/// step, as for eval_derivative.
Status eval_linearisation(const Model& model, double t, const VectorXd& y, VectorXd& force,
                          SparseMatrix& dfdq, SparseMatrix& dfdv, Workspace& ws);

/// Inverse mass per position coordinate [1/kg] (3N, 0 for fixed particles): the
/// OdeSystem::inverse_mass of `model`.
VectorXd coordinate_inverse_mass(const Model& model);

}  // namespace physim::dynamics
