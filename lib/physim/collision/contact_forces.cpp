#include "physim/collision/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "physim/collision/geometry.hpp"
#include "physim/collision/impulse.hpp"

namespace physim::collision {

std::vector<int> sphere_particles(const Model& model) {
  std::vector<int> ids;
  for (Index i = 0; i < model.particle_count(); ++i) {
    if (model.particles.radius[static_cast<size_t>(i)] > 0.0) ids.push_back(static_cast<int>(i));
  }
  return ids;
}

void add_resting_accelerations(const Model& model, const std::vector<RestingContact>& contacts,
                               const ConstParticleView& p, Points& a) {
  for (const RestingContact& c : contacts) {
    const auto i = static_cast<Index>(c.particle);
    if (model.particles.inv_mass[static_cast<size_t>(i)] == 0.0) continue;
    const Plane& plane = model.planes[static_cast<size_t>(c.plane)];
    const Vec3& n = plane.normal;
    Vec3 ai = a.col(i);
    const double an = n.dot(ai);
    if (!(an < 0.0)) continue;  // pulled away: no contact force
    ai -= an * n;
    const double limit = plane.friction * -an;  // mu |a_n|
    if (limit > 0.0) {
      if (c.sticking) {
        const double at = ai.norm();
        ai -= (at <= limit ? 1.0 : limit / at) * ai;
      } else {
        const Vec3 v = p.v.col(i);
        const Vec3 vt = v - n.dot(v) * n;
        const double slip = vt.norm();
        ai -= limit * (vt.dot(c.slide) > 0.0 && slip > 0.0 ? Vec3(vt / slip) : c.slide);
      }
    }
    a.col(i) = ai;
  }
}

namespace {

/// The penalty force [N] along unit n for gap d < 0 and normal speed vn, plus
/// friction on the tangential velocity vt.
Vec3 penalty_force(const CollisionModel& c, double d, double vn, const Vec3& n, const Vec3& vt, double mu) {
  const double fn = std::max(0.0, -c.stiffness * d - c.damping * vn);
  Vec3 f = fn * n;
  if (mu > 0.0 && fn > 0.0) {
    const double slip = vt.norm();
    f -= mu * fn / std::max(slip, c.resting_speed) * vt;
  }
  return f;
}

}  // namespace

void sphere_candidates(const Model& model, const ConstPoints& x0, const ConstPoints& x1,
                       ContactScratch& scratch) {
  const auto m = static_cast<Index>(scratch.spheres.size());
  scratch.lo.resize(3, m);
  scratch.hi.resize(3, m);
  for (Index b = 0; b < m; ++b) {
    const auto i = static_cast<Index>(scratch.spheres[static_cast<size_t>(b)]);
    const double r = model.particles.radius[static_cast<size_t>(i)];
    scratch.lo.col(b) = x0.col(i).cwiseMin(x1.col(i)).array() - r;
    scratch.hi.col(b) = x0.col(i).cwiseMax(x1.col(i)).array() + r;
  }
  scratch.broad.find_pairs(scratch.lo, scratch.hi, scratch.pairs);
  for (auto& [a, b] : scratch.pairs) {
    a = scratch.spheres[static_cast<size_t>(a)];
    b = scratch.spheres[static_cast<size_t>(b)];
  }
}

void add_penalty_accelerations(const Model& model, const ConstParticleView& p, Points& a,
                               ContactScratch& scratch) {
  const CollisionModel& c = *model.collisions;
  const ParticleSet& ps = model.particles;
  for (Index i = 0; i < model.particle_count(); ++i) {
    const auto si = static_cast<size_t>(i);
    if (ps.inv_mass[si] == 0.0) continue;
    for (const Plane& plane : model.planes) {
      const Vec3 x = p.x.col(i);
      const double d = plane_gap(plane, x, ps.radius[si]);
      if (!(d < 0.0) || !within_extent(plane, x)) continue;
      const Vec3 v = p.v.col(i);
      const double vn = plane.normal.dot(v);
      a.col(i) += ps.inv_mass[si] * penalty_force(c, d, vn, plane.normal, v - vn * plane.normal, plane.friction);
    }
  }
  if (!c.spheres) return;
  sphere_candidates(model, p.x, p.x, scratch);
  for (const auto& [i, j] : scratch.pairs) {
    const auto si = static_cast<size_t>(i), sj = static_cast<size_t>(j);
    const Vec3 l = p.x.col(i) - p.x.col(j);
    const double dist = l.norm();
    const double d = dist - (ps.radius[si] + ps.radius[sj]);
    if (!(d < 0.0) || dist == 0.0) continue;
    const Vec3 n = l / dist;
    const Vec3 u = p.v.col(i) - p.v.col(j);
    const double un = n.dot(u);
    const Vec3 f = penalty_force(c, d, un, n, u - un * n, mix_friction(c.friction[si], c.friction[sj]));
    a.col(i) += ps.inv_mass[si] * f;
    a.col(j) -= ps.inv_mass[sj] * f;
  }
}

double penalty_energy(const Model& model, const ConstParticleView& p, ContactScratch& scratch) {
  const CollisionModel& c = *model.collisions;
  const ParticleSet& ps = model.particles;
  double energy = 0.0;
  for (Index i = 0; i < model.particle_count(); ++i) {
    for (const Plane& plane : model.planes) {
      const double d = plane_gap(plane, p.x.col(i), ps.radius[static_cast<size_t>(i)]);
      if (d < 0.0 && within_extent(plane, p.x.col(i))) energy += 0.5 * c.stiffness * d * d;
    }
  }
  if (!c.spheres) return energy;
  sphere_candidates(model, p.x, p.x, scratch);
  for (const auto& [i, j] : scratch.pairs) {
    const double d = sphere_gap(p.x.col(i), p.x.col(j),
                                ps.radius[static_cast<size_t>(i)] + ps.radius[static_cast<size_t>(j)]);
    if (d < 0.0) energy += 0.5 * c.stiffness * d * d;
  }
  return energy;
}

int count_contacts(const Model& model, const ConstParticleView& p, ContactScratch& scratch) {
  const ParticleSet& ps = model.particles;
  int count = 0;
  for (Index i = 0; i < model.particle_count(); ++i) {
    const Vec3 x = p.x.col(i);
    const double r = ps.radius[static_cast<size_t>(i)];
    for (const Plane& plane : model.planes) {
      if (plane_gap(plane, x, r) <= contact_slop(x.norm(), r) && within_extent(plane, x) &&
          plane.normal.dot(x - plane.point) >= -r) {
        ++count;
      }
    }
  }
  if (!model.collisions->spheres) return count;
  sphere_candidates(model, p.x, p.x, scratch);
  for (const auto& [i, j] : scratch.pairs) {
    const double rs = ps.radius[static_cast<size_t>(i)] + ps.radius[static_cast<size_t>(j)];
    if (sphere_gap(p.x.col(i), p.x.col(j), rs) <= contact_slop(p.x.col(i).norm(), rs)) ++count;
  }
  return count;
}

}  // namespace physim::collision
