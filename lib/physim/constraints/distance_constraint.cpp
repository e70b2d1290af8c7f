#include "physim/constraints/distance_constraint.hpp"

namespace physim::constraints {

void append_distance_rows(const DistanceSet& distances, Index particle_count, RowTopology& topology) {
  const int n = static_cast<int>(particle_count);
  for (Index k = 0; k < distances.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const int body_a = body_or_none(distances.body_a, u);
    const int body_b = body_or_none(distances.body_b, u);
    const int a = body_a >= 0 ? n + body_a : distances.a[u];
    const int b = body_b >= 0 ? n + body_b : distances.b[u];
    topology.add(a, b, distances.source[u]);
  }
}

void evaluate_distances(const DistanceSet& distances, Index first, const KinematicView& s,
                        RowValues& rows) {
  for (Index k = 0; k < distances.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const Index r = first + k;
    const int b = distances.b[u];
    const int body_b = body_or_none(distances.body_b, u);
    const double inv_length = 1.0 / distances.length[u];
    const EndState ea = end_state(s, distances.a[u], body_or_none(distances.body_a, u),
                                  anchor_or_zero(distances.anchor_a, u));
    // The far end: a particle, a body point, or the fixed anchor.
    const bool moving_b = b >= 0 || body_b >= 0;
    const EndState eb = moving_b ? end_state(s, b, body_b, anchor_or_zero(distances.anchor_b, u))
                                 : EndState{distances.anchor[u], Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    const Vec3 d = ea.point - eb.point;
    const Vec3 w = ea.velocity - eb.velocity;
    const Vec3 grad = d * inv_length;
    rows.ja.col(r) = grad;
    rows.jb.col(r) = moving_b ? Vec3(-grad) : Vec3::Zero();
    rows.ra.col(r) = ea.lever.cross(grad);
    rows.rb.col(r) = -eb.lever.cross(grad);
    rows.c[r] = 0.5 * (d.squaredNorm() * inv_length - distances.length[u]);
    rows.c_dot[r] = grad.dot(w);
    const Vec3 centripetal = ea.omega.cross(ea.omega.cross(ea.lever)) - eb.omega.cross(eb.omega.cross(eb.lever));
    rows.jdot_qdot[r] = (w.squaredNorm() + d.dot(centripetal)) * inv_length;
  }
}

}  // namespace physim::constraints
