#pragma once
/// Impulse response (Witkin & Baraff; the course's collision response):
/// velocities jump at the contact, restitution along the normal, Coulomb
/// friction along the tangent, with stick when friction can stop the slip.
#include "physim/core/types.hpp"

namespace physim::collision {

/// Restitution of a particle pair: the larger of the two (a bouncy ball bounces
/// off anything; Box2D's b2MixRestitution).
double mix_restitution(double e_i, double e_j);
/// Friction of a particle pair: the geometric mean (ice on anything slides;
/// Box2D's b2MixFriction).
double mix_friction(double mu_i, double mu_j);

/// Velocity change [m/s] of a particle hitting a static surface with unit
/// normal n (towards the particle), restitution e and friction mu:
/// v_n = (v.n) n < 0 becomes -e v_n; the tangential part v_t loses
/// mu (1 + e) |v.n| of its length, and stops (sticks) if that is more than it has.
/// Precondition: v.n < 0.
Vec3 plane_impulse(const Vec3& v, const Vec3& n, double e, double mu);

/// Impulse J [N s] on particle i (and -J on j) for two spheres in contact,
/// n the unit normal from j to i, w = 1/m the inverse masses (0: fixed). The
/// 1D formula along n: u = n.(v_i - v_j) < 0 becomes -e u,
/// J_n = -(1 + e) u / (w_i + w_j); Coulomb friction on the relative tangential
/// velocity u_t, |J_t| = min(mu J_n, |u_t| / (w_i + w_j)). Momentum is
/// conserved exactly (v_i += w_i J, v_j -= w_j J); for e = 1, mu = 0 so is energy.
/// Precondition: u < 0 and w_i + w_j > 0.
Vec3 pair_impulse(const Vec3& vi, const Vec3& vj, double wi, double wj, const Vec3& n, double e,
                  double mu);

}  // namespace physim::collision
