#include "physim/constraints/pin_constraint.hpp"

namespace physim::constraints {

void append_pin_rows(const PinSet& pins, RowTopology& topology) {
  for (Index k = 0; k < pins.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    for (int axis = 0; axis < 3; ++axis) topology.add(pins.particle[u], -1, pins.source[u]);
  }
}

void evaluate_pins(const PinSet& pins, Index first, const KinematicView& s, RowValues& rows) {
  for (Index k = 0; k < pins.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const Index i = pins.particle[u];
    for (int axis = 0; axis < 3; ++axis) {
      const Index r = first + 3 * k + axis;
      rows.ja.col(r) = Vec3::Unit(axis);
      rows.c[r] = s.x(axis, i) - pins.point[u][axis];
      rows.c_dot[r] = s.v(axis, i);
      rows.jdot_qdot[r] = 0.0;
    }
  }
}

}  // namespace physim::constraints
