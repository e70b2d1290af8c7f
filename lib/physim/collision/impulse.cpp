#include "physim/collision/impulse.hpp"

#include <algorithm>
#include <cmath>

namespace physim::collision {

double mix_restitution(double e_i, double e_j) { return std::max(e_i, e_j); }

double mix_friction(double mu_i, double mu_j) { return std::sqrt(mu_i * mu_j); }

Vec3 plane_impulse(const Vec3& v, const Vec3& n, double e, double mu) {
  const double vn = v.dot(n);
  const double jn = -(1.0 + e) * vn;  // normal impulse per unit mass, > 0
  Vec3 dv = jn * n;
  if (mu > 0.0) {
    const Vec3 vt = v - vn * n;
    const double slip = vt.norm();
    if (slip > 0.0) dv -= std::min(mu * jn, slip) / slip * vt;
  }
  return dv;
}

Vec3 pair_impulse(const Vec3& vi, const Vec3& vj, double wi, double wj, const Vec3& n, double e,
                  double mu) {
  const Vec3 u = vi - vj;
  const double un = u.dot(n);
  const double w = wi + wj;
  const double jn = -(1.0 + e) * un / w;
  Vec3 impulse = jn * n;
  if (mu > 0.0) {
    const Vec3 ut = u - un * n;
    const double slip = ut.norm();
    if (slip > 0.0) impulse -= std::min(mu * jn, slip / w) / slip * ut;
  }
  return impulse;
}

}  // namespace physim::collision
