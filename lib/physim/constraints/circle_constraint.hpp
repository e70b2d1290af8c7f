#pragma once
/// Circle: a bead on a circular wire of centre c, unit axis n and radius R (the
/// course's bead on a wire, in 3D). The circle is the intersection of the
/// wire's plane and a sphere, one row each; with r = x - c:
///   C_1 = n.r                     J_1 = n^T       C'_1 = n.v      J'q'_1 = 0
///   C_2 = (r.r - R^2) / (2 R)     J_2 = r^T / R   C'_2 = r.v / R  J'q'_2 = v.v / R
/// On the circle J_1 J_2^T = n.r / R = 0: the rows are orthogonal, and the
/// sphere row alone gives the course's lambda = (-f.r - m v.v) / (r.r) (per R).
#include "physim/constraints/constraint_rows.hpp"
#include "physim/model/constraint_set.hpp"

namespace physim::constraints {

/// Appends two rows per circle (plane, then sphere).
void append_circle_rows(const CircleSet& circles, RowTopology& topology);

/// Fills rows [first, first + 2 circles.size()) at state `s`.
void evaluate_circles(const CircleSet& circles, Index first, const KinematicView& s,
                      RowValues& rows);

}  // namespace physim::constraints
