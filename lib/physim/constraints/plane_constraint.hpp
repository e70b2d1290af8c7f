#pragma once
/// Plane: a particle sliding (bilaterally, without friction) on the plane
/// through p with unit normal n. C = n.(x - p), J = n^T, C' = n.v, J' q' = 0.
/// This is an equality constraint: the particle can neither leave the plane nor
/// lift off it (contact planes that only push are collisions).
#include "physim/constraints/constraint_rows.hpp"
#include "physim/model/constraint_set.hpp"

namespace physim::constraints {

/// Appends one row per plane constraint.
void append_plane_rows(const PlaneSet& planes, RowTopology& topology);

/// Fills rows [first, first + planes.size()) at state `s`.
void evaluate_planes(const PlaneSet& planes, Index first, const KinematicView& s, RowValues& rows);

}  // namespace physim::constraints
