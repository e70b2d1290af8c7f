#include "physim/dynamics/linearisation.hpp"

#include <algorithm>

#include "physim/dynamics/eval_derivative.hpp"
#include "physim/dynamics/force_kinds.hpp"
#include "physim/dynamics/workspace.hpp"
#include "physim/state/state.hpp"

namespace physim::dynamics {

namespace {

// Adds the triplets into matrix's values at their recorded slots, after zeroing
// them. False (values then meaningless) when a slot does not hold its triplet's
// (row, col), i.e. the sequence or the matrix changed since the last rebuild.
bool add_at_slots(const TripletAssembly& assembly, Index size, SparseMatrix& matrix) {
  if (assembly.slots.size() != assembly.triplets.size()) return false;
  if (matrix.rows() != size || matrix.cols() != size || !matrix.isCompressed()) return false;
  const Index nonzeros = matrix.nonZeros();
  const auto* outer = matrix.outerIndexPtr();
  const auto* inner = matrix.innerIndexPtr();
  double* values = matrix.valuePtr();
  std::fill(values, values + nonzeros, 0.0);
  for (std::size_t k = 0; k < assembly.triplets.size(); ++k) {
    const Triplet& entry = assembly.triplets[k];
    const Index slot = assembly.slots[k];
    const Index col = entry.col();
    if (slot < outer[col] || slot >= outer[col + 1] || inner[slot] != entry.row()) return false;
    values[slot] += entry.value();
  }
  return true;
}

}  // namespace

void TripletAssembly::assemble(Index size, SparseMatrix& matrix) {
  // Fast path: the pattern is the one recorded at the last rebuild.
  if (add_at_slots(*this, size, matrix)) return;

  // Rebuild: setFromTriplets, then find each triplet's slot in its column.
  matrix.resize(size, size);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  const auto* outer = matrix.outerIndexPtr();
  const auto* inner = matrix.innerIndexPtr();
  slots.resize(triplets.size());
  for (std::size_t k = 0; k < triplets.size(); ++k) {
    const Index col = triplets[k].col();
    const auto* found = std::lower_bound(inner + outer[col], inner + outer[col + 1], triplets[k].row());
    slots[k] = found - inner;
  }
  ++rebuilds;
}

Status eval_linearisation(const Model& model, double t, const VectorXd& y, VectorXd& force,
                          SparseMatrix& dfdq, SparseMatrix& dfdv, Workspace& ws) {
  const Index n = model.particle_count();
  const Index size = 3 * n;

  // The total force of every kind present: the same force eval_derivative uses.
  // Constraint forces enter explicitly, without a Jacobian (scenes/README.md "Constraints").
  accumulate_forces(model, t, y, ws);
  if (Status status = add_constraint_forces(model, y, ws); !status.is_ok()) return status;
  force.resize(size);
  force = Eigen::Map<const VectorXd>(ws.force.data(), size);

  // Jacobian triplets of the kinds that have one; the others enter explicitly
  // (their force is in `force`, their Jacobian is taken as zero).
  LinearisationScratch& scratch = ws.linearisation;
  scratch.dfdx.triplets.clear();
  scratch.dfdv.triplets.clear();
  for (const ForceKind& kind : force_kinds()) {
    if (kind.jacobian != nullptr && kind.present(model)) kind.jacobian(model, y, ws);
  }

  // Into the caller's matrices, reusing their storage once the pattern is known.
  scratch.dfdx.assemble(size, dfdq);
  scratch.dfdv.assemble(size, dfdv);
  return Status::ok();
}

VectorXd coordinate_inverse_mass(const Model& model) {
  const Index n = model.particle_count();
  VectorXd inverse_mass(3 * n);
  for (Index i = 0; i < n; ++i) {
    inverse_mass.segment<3>(3 * i).setConstant(model.particles.inv_mass[static_cast<size_t>(i)]);
  }
  return inverse_mass;
}

}  // namespace physim::dynamics
