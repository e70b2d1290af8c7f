#pragma once
/// Pin: a particle, or a body point p = x + R anchor, held at a point p0.
/// C = p - p0 (3 rows). Row e (a unit axis) acts on (v, omega) as
/// [e^T, (r x e)^T] with r = R anchor (r = 0 for a particle):
///   C' = e . (v + omega x r),   J' q' = e . (omega x (omega x r)).
/// A joint (a second end b instead of p0: PinSet::other, other_body) has
/// C = p_a - p_b, rows [e^T, (r_a x e)^T | -e^T, -(r_b x e)^T], and the
/// difference of the two ends' C' and J' q'.
#include "physim/constraints/constraint_rows.hpp"
#include "physim/model/constraint_set.hpp"

namespace physim::constraints {

/// Appends the pins' rows (3 per pin) to `topology`; bodies are ends
/// `particle_count` + body.
void append_pin_rows(const PinSet& pins, Index particle_count, RowTopology& topology);

/// Fills rows [first, first + 3 pins.size()) of `rows` at state `s`.
void evaluate_pins(const PinSet& pins, Index first, const KinematicView& s, RowValues& rows);

}  // namespace physim::constraints
