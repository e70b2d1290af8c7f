#include "physim/constraints/pin_constraint.hpp"

namespace physim::constraints {

void append_pin_rows(const PinSet& pins, Index particle_count, RowTopology& topology) {
  for (Index k = 0; k < pins.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const int body = body_or_none(pins.body, u);
    const int end = body >= 0 ? static_cast<int>(particle_count) + body : pins.particle[u];
    const int other_body = body_or_none(pins.other_body, u);
    const int other = other_body >= 0 ? static_cast<int>(particle_count) + other_body : body_or_none(pins.other, u);
    for (int axis = 0; axis < 3; ++axis) topology.add(end, other, pins.source[u]);
  }
}

void evaluate_pins(const PinSet& pins, Index first, const KinematicView& s, RowValues& rows) {
  for (Index k = 0; k < pins.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const int body = body_or_none(pins.body, u);
    const int other = body_or_none(pins.other, u);
    const int other_body = body_or_none(pins.other_body, u);
    if (other >= 0 || other_body >= 0) {
      const EndState a = end_state(s, pins.particle[u], body, anchor_or_zero(pins.anchor, u));
      const EndState b = end_state(s, other, other_body, anchor_or_zero(pins.other_anchor, u));
      const Vec3 centripetal = a.omega.cross(a.omega.cross(a.lever)) - b.omega.cross(b.omega.cross(b.lever));
      for (int axis = 0; axis < 3; ++axis) {
        const Index r = first + 3 * k + axis;
        rows.ja.col(r) = Vec3::Unit(axis);
        rows.jb.col(r) = -Vec3::Unit(axis);
        rows.ra.col(r) = a.lever.cross(Vec3::Unit(axis));
        rows.rb.col(r) = -b.lever.cross(Vec3::Unit(axis));
        rows.c[r] = a.point[axis] - b.point[axis];
        rows.c_dot[r] = a.velocity[axis] - b.velocity[axis];
        rows.jdot_qdot[r] = centripetal[axis];
      }
      continue;
    }
    if (body < 0) {
      const Index i = pins.particle[u];
      for (int axis = 0; axis < 3; ++axis) {
        const Index r = first + 3 * k + axis;
        rows.ja.col(r) = Vec3::Unit(axis);
        rows.c[r] = s.x(axis, i) - pins.point[u][axis];
        rows.c_dot[r] = s.v(axis, i);
        rows.jdot_qdot[r] = 0.0;
      }
      continue;
    }
    const EndState e = end_state(s, -1, body, anchor_or_zero(pins.anchor, u));
    const Vec3 centripetal = e.omega.cross(e.omega.cross(e.lever));
    for (int axis = 0; axis < 3; ++axis) {
      const Index r = first + 3 * k + axis;
      rows.ja.col(r) = Vec3::Unit(axis);
      rows.ra.col(r) = e.lever.cross(Vec3::Unit(axis));
      rows.c[r] = e.point[axis] - pins.point[u][axis];
      rows.c_dot[r] = e.velocity[axis];
      rows.jdot_qdot[r] = centripetal[axis];
    }
  }
}

}  // namespace physim::constraints
