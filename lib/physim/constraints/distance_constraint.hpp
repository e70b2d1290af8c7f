#pragma once
/// Distance: a rigid rod of length L between particles a and b, or between a
/// and a fixed anchor point (b = -1, x_b = anchor, v_b = 0).
///   d = x_a - x_b, u = v_a - v_b
///   C = (d.d - L^2) / (2 L)          (= |d| - L + O((|d| - L)^2))
///   J = [d^T / L, -d^T / L]          C' = d.u / L          J' q' = u.u / L
#include "physim/constraints/constraint_rows.hpp"
#include "physim/constraints/constraint_set.hpp"

namespace physim::constraints {

/// Appends one row per distance constraint.
void append_distance_rows(const DistanceSet& distances, RowTopology& topology);

/// Fills rows [first, first + distances.size()) at state `s`.
void evaluate_distances(const DistanceSet& distances, Index first, const KinematicView& s,
                        RowValues& rows);

}  // namespace physim::constraints
