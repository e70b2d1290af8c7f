#include "physim/constraints/distance_constraint.hpp"

namespace physim::constraints {

void append_distance_rows(const DistanceSet& distances, RowTopology& topology) {
  for (Index k = 0; k < distances.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    topology.add(distances.a[u], distances.b[u], distances.source[u]);
  }
}

void evaluate_distances(const DistanceSet& distances, Index first, const KinematicView& s,
                        RowValues& rows) {
  for (Index k = 0; k < distances.size(); ++k) {
    const auto u = static_cast<size_t>(k);
    const Index r = first + k;
    const int a = distances.a[u];
    const int b = distances.b[u];
    const double inv_length = 1.0 / distances.length[u];
    // The far end: a particle, or the fixed anchor.
    const Vec3 d = s.x.col(a) - (b >= 0 ? Vec3(s.x.col(b)) : distances.anchor[u]);
    const Vec3 w = b >= 0 ? Vec3(s.v.col(a) - s.v.col(b)) : Vec3(s.v.col(a));
    const Vec3 grad = d * inv_length;
    rows.ja.col(r) = grad;
    rows.jb.col(r) = b >= 0 ? Vec3(-grad) : Vec3::Zero();
    rows.c[r] = 0.5 * (d.squaredNorm() * inv_length - distances.length[u]);
    rows.c_dot[r] = grad.dot(w);
    rows.jdot_qdot[r] = w.squaredNorm() * inv_length;
  }
}

}  // namespace physim::constraints
