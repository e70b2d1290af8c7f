#pragma once
/// Contact of rigid bodies with planes, resolved between steps (first landing:
/// bodies against planes only; no body-body or body-particle contact).
///
/// After each accepted step, every shape's support points below a plane get
/// velocity impulses by sequential impulses (Catto's projected Gauss-Seidel on
/// the accumulated impulses): per contact point p with lever r = p - x, normal
/// effective mass 1/k_n, k_n = 1/M + n.((I_w^-1 (r x n)) x r), the accumulated
/// normal impulse is kept >= 0 and the accumulated friction impulse inside the
/// Coulomb disc |J_t| <= mu J_n; the target normal velocity is -e v_n0 for an
/// impact faster than the bounce threshold, else 0 (resting). Then the body is
/// moved along n out of the plane by its deepest penetration (projection).
/// Support points: sphere 1 (centre - r n), box 8 vertices, capsule its two cap
/// centres - r n, cylinder four rim points of each end disc (from the deepest).
#include "physim/model/model.hpp"

namespace physim::collision {

/// Sweeps of the sequential impulses per plane and body: 10 converge a box
/// resting on four vertices to 1e-3 of its impulse (the error falls by about
/// half per sweep for four coupled points).
inline constexpr int kBodyContactIterations = 10;

/// Impacts slower than this [m/s] are inelastic (restitution 0), whatever the
/// plane's restitution. Per-point restitution on a body touching at several
/// points feeds a rocking box forever: with the particles' 1e-3 m/s a box on
/// its four vertices kept 1e-2 J of rocking energy for seconds; at 0.05 m/s
/// boxes, capsules and cylinders came to rest (kinetic energy 1e-13 J). Box2D
/// uses 1 m/s for the same reason; 0.05 m/s keeps bounces a user can see (a
/// drop of 0.13 mm).
inline constexpr double kBodyBounceSpeed = 0.05;

/// What one pass did, for the solver log.
struct BodyContactTotals {
  double impulse = 0.0;   ///< [N s] sum of normal impulses
  int contacts = 0;       ///< support points that were below a plane
};

/// Support points [m] of body `k` at y that can touch a plane of normal `n`;
/// returns how many were written into `points` (at most 8).
int support_points(const Model& model, const VectorXd& y, Index k, const Vec3& n, Vec3* points);

/// Resolves every body against every plane at state y (velocities by impulses,
/// positions by projection). `bounce_speed` [m/s]: impacts slower than this end
/// in resting contact (restitution 0). Returns true when y changed.
bool resolve_body_plane_contacts(const Model& model, VectorXd& y, double bounce_speed, BodyContactTotals& totals);

}  // namespace physim::collision
