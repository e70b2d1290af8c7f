#pragma once
/// Rigid bodies against planes: the support points that can touch a plane (each
/// shape's row, rigid/shape_table.hpp), and the bounce threshold. The contacts
/// themselves are resolved, together with body-body contacts, by
/// collision/body_contact_solver.hpp.
#include "physim/model/model.hpp"
#include "physim/rigid/shape_table.hpp"

namespace physim::collision {

/// Impacts slower than this [m/s] are inelastic (restitution 0), whatever the
/// plane's restitution. Per-point restitution on a body touching at several
/// points feeds a rocking box forever: with the particles' 1e-3 m/s a box on
/// its four vertices kept 1e-2 J of rocking energy for seconds; at 0.05 m/s
/// boxes, capsules and cylinders came to rest (kinetic energy 1e-13 J). Box2D
/// uses 1 m/s for the same reason; 0.05 m/s keeps bounces a user can see (a
/// drop of 0.13 mm).
inline constexpr double kBodyBounceSpeed = 0.05;

/// Support points [m] of body `k` at y that can touch a plane of normal `n`;
/// returns how many were written into `points` (at most rigid::kMaxSupportPoints).
int support_points(const Model& model, const VectorXd& y, Index k, const Vec3& n, Vec3* points);

}  // namespace physim::collision
