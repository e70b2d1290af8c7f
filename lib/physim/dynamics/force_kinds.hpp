#pragma once
/// The force kinds: one row each (MuJoCo's mj_passive calls one function per
/// kind; warp one kernel per kind). A row says everything the engine needs of
/// its kind: whether a model has it, how it adds its force, its potential, its
/// Jacobian for the implicit method, and whether the fused symplectic Euler
/// step may take it. Every capability defaults to the safe answer: a kind
/// without `fused` stops the fused step (the generic step then evaluates it), a
/// kind without `jacobian` enters implicit_euler explicitly, and a kind with
/// neither `potential` nor `dissipative` fails the registry test.
///
/// The table's order is the evaluation order, so it is part of every result's
/// bits (floating-point sums depend on their order): add a new kind at the end.
#include <span>
#include <string_view>

#include "physim/core/types.hpp"
#include "physim/dynamics/workspace.hpp"
#include "physim/model/model.hpp"

namespace physim::dynamics {

/// Potential energies summed as they come, and the sum of their magnitudes
/// (the energy content the divergence watch compares with, sim/stability.hpp).
struct EnergyTally {
  double total = 0.0;    ///< [J]
  double content = 0.0;  ///< [J] sum of |part|
  void add(double part) {
    total += part;
    content += std::abs(part);
  }
};

struct ForceKind {
  std::string_view name;
  /// The model has this kind (the derivative runs only the kinds present).
  bool (*present)(const Model& model) = nullptr;
  /// Adds its force at y into ws.force (3 x N; rigid bodies also into ws.bodies).
  void (*accumulate)(const Model& model, const VectorXd& y, Workspace& ws) = nullptr;
  /// Adds its potential energy at y, part by part, to `tally`; null for a dissipative kind.
  void (*potential)(const Model& model, const VectorXd& y, Workspace& ws, EnergyTally& tally) = nullptr;
  /// The kind does work without a potential (drag): null `potential` is then right.
  bool dissipative = false;
  /// Appends the triplets of d f / d x and d f / d v (particles' coordinates) to
  /// ws.linearisation; null: the kind enters the implicit step explicitly.
  void (*jacobian)(const Model& model, const VectorXd& y, Workspace& ws) = nullptr;
  /// The fused symplectic Euler step (forces/spring_runs.hpp) evaluates this kind itself.
  bool fused = false;
};

/// Every force kind, in evaluation order.
std::span<const ForceKind> force_kinds();

}  // namespace physim::dynamics
