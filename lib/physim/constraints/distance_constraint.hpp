#pragma once
/// Distance: a rigid rod of length L between ends a and b, each a particle or a
/// body point p = x + R anchor, or between a and a fixed anchor point (b = -1,
/// p_b = anchor, v_b = 0).
///   d = p_a - p_b, u = p_a' - p_b' (a body point moves with v + omega x r)
///   C = (d.d - L^2) / (2 L)          (= |d| - L + O((|d| - L)^2))
///   J = [d^T / L, (r_a x d)^T / L | -d^T / L, -(r_b x d)^T / L]   on (v_a, omega_a | v_b, omega_b)
///   C' = d.u / L
///   J' q' = (u.u + d.(omega_a x (omega_a x r_a) - omega_b x (omega_b x r_b))) / L
/// (r = 0, omega = 0 for particles: the particle formulas.)
#include "physim/constraints/constraint_rows.hpp"
#include "physim/model/constraint_set.hpp"

namespace physim::constraints {

/// Appends one row per distance constraint; bodies are ends `particle_count` + body.
void append_distance_rows(const DistanceSet& distances, Index particle_count, RowTopology& topology);

/// Fills rows [first, first + distances.size()) at state `s`.
void evaluate_distances(const DistanceSet& distances, Index first, const KinematicView& s,
                        RowValues& rows);

}  // namespace physim::constraints
