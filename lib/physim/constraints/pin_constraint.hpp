#pragma once
/// Pin: a particle held at a point p. C = x - p (3 rows), J = I,
/// C' = v, J' q' = 0.
#include "physim/constraints/constraint_rows.hpp"
#include "physim/constraints/constraint_set.hpp"

namespace physim::constraints {

/// Appends the pins' rows (3 per pin) to `topology`.
void append_pin_rows(const PinSet& pins, RowTopology& topology);

/// Fills rows [first, first + 3 pins.size()) of `rows` at state `s`.
void evaluate_pins(const PinSet& pins, Index first, const KinematicView& s, RowValues& rows);

}  // namespace physim::constraints
