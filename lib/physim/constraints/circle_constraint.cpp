#include "physim/constraints/circle_constraint.hpp"

namespace physim::constraints {

void append_circle_rows(const CircleSet& circles, RowTopology& topology) {
  for (Index k = 0; k < circles.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    topology.add(circles.particle[u], -1, circles.source[u]);
    topology.add(circles.particle[u], -1, circles.source[u]);
  }
}

void evaluate_circles(const CircleSet& circles, Index first, const KinematicView& s,
                      RowValues& rows) {
  for (Index k = 0; k < circles.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const Index i = circles.particle[u];
    const Index plane_row = first + 2 * k;
    const Index sphere_row = plane_row + 1;
    const Vec3& n = circles.axis[u];
    const double inv_radius = 1.0 / circles.radius[u];
    const Vec3 r = s.x.col(i) - circles.center[u];
    const Vec3 v = s.v.col(i);

    // The wire's plane.
    rows.ja.col(plane_row) = n;
    rows.c[plane_row] = n.dot(r);
    rows.c_dot[plane_row] = n.dot(v);
    rows.jdot_qdot[plane_row] = 0.0;

    // The sphere of radius R about the centre.
    const Vec3 grad = r * inv_radius;
    rows.ja.col(sphere_row) = grad;
    rows.c[sphere_row] = 0.5 * (r.squaredNorm() * inv_radius - circles.radius[u]);
    rows.c_dot[sphere_row] = grad.dot(v);
    rows.jdot_qdot[sphere_row] = v.squaredNorm() * inv_radius;
  }
}

}  // namespace physim::constraints
