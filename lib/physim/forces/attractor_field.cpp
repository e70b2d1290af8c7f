// Attractor: a pull towards `point`. With d = point - x, u = |d|^2 + eps^2 and
// phi = u^(-(p+1)/2), the acceleration is
//   a = s phi d,   |a| = s |d|^-p  for eps = 0,
// towards the point for s > 0 (away for s < 0), mass-proportional (f0 = m a):
// p = 2 with s = G M is Newton's pull of a fixed mass M, p = 0 a constant pull,
// p = -1 a linear spring per unit mass. No velocity term.
//   d f0/d x = m s (-phi I - 2 dphi/du d d^T)   (d d/d x = -I, d u/d x = -2 d^T).
#include "physim/forces/field_table.hpp"

namespace physim::forces {
namespace {

Vec3 attractor_force(const ForceField& f, const Vec3& x, double mass) {
  const Vec3 d = f.point - x;
  const DistanceLaw law = distance_law(d.squaredNorm() + f.softening * f.softening, f.falloff);
  return (mass * f.strength * law.phi) * d;
}

Eigen::Matrix3d attractor_jacobian(const ForceField& f, const Vec3& x, double mass) {
  const Vec3 d = f.point - x;
  const DistanceLaw law = distance_law(d.squaredNorm() + f.softening * f.softening, f.falloff);
  return mass * f.strength * (-law.phi * Eigen::Matrix3d::Identity() - 2.0 * law.dphi_du * d * d.transpose());
}

double no_drag(const ForceField&) { return 0.0; }

}  // namespace

extern const FieldKind kAttractorField;
const FieldKind kAttractorField{
    .name = "attractor", .force = &attractor_force, .jacobian = &attractor_jacobian, .drag = &no_drag};

}  // namespace physim::forces
