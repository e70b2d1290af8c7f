#include "physim/constraints/plane_constraint.hpp"

namespace physim::constraints {

void append_plane_rows(const PlaneSet& planes, RowTopology& topology) {
  for (Index k = 0; k < planes.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    topology.add(planes.particle[u], -1, planes.source[u]);
  }
}

void evaluate_planes(const PlaneSet& planes, Index first, const KinematicView& s, RowValues& rows) {
  for (Index k = 0; k < planes.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const Index r = first + k;
    const Index i = planes.particle[u];
    const Vec3& n = planes.normal[u];
    rows.ja.col(r) = n;
    rows.c[r] = n.dot(s.x.col(i) - planes.point[u]);
    rows.c_dot[r] = n.dot(s.v.col(i));
    rows.jdot_qdot[r] = 0.0;
  }
}

}  // namespace physim::constraints
