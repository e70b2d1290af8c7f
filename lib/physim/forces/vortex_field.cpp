// Vortex: a swirl about the line through `point` along the unit `axis`. With
// rho the offset from the axis (d = x - point, rho = d - (d . n) n), u = |rho|^2 + eps^2
// and phi = u^(-(p+1)/2), the acceleration is
//   a = s phi (n x rho),   |a| = s |rho|^-p  for eps = 0,
// tangential (counter-clockwise about n for s > 0), mass-proportional like
// gravity (f0 = m a). p = 1 is a line vortex's 1/r law, p = 0 a uniform swirl,
// and softening eps rounds the core. No velocity term.
//   d f0/d x = m s (phi [n]x + 2 dphi/du (n x rho) rho^T)   (d rho/d x = I - n n^T, [n]x n = 0).
#include "physim/forces/field_table.hpp"

namespace physim::forces {
namespace {

Eigen::Matrix3d cross_matrix(const Vec3& n) {
  Eigen::Matrix3d m;
  m << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  return m;
}

Vec3 axis_offset(const ForceField& f, const Vec3& x) {
  const Vec3 d = x - f.point;
  return d - d.dot(f.axis) * f.axis;
}

Vec3 vortex_force(const ForceField& f, const Vec3& x, double mass) {
  const Vec3 rho = axis_offset(f, x);
  const DistanceLaw law = distance_law(rho.squaredNorm() + f.softening * f.softening, f.falloff);
  return (mass * f.strength * law.phi) * f.axis.cross(rho);
}

Eigen::Matrix3d vortex_jacobian(const ForceField& f, const Vec3& x, double mass) {
  const Vec3 rho = axis_offset(f, x);
  const DistanceLaw law = distance_law(rho.squaredNorm() + f.softening * f.softening, f.falloff);
  return mass * f.strength *
         (law.phi * cross_matrix(f.axis) + 2.0 * law.dphi_du * f.axis.cross(rho) * rho.transpose());
}

double no_drag(const ForceField&) { return 0.0; }

}  // namespace

extern const FieldKind kVortexField;
const FieldKind kVortexField{
    .name = "vortex", .force = &vortex_force, .jacobian = &vortex_jacobian, .drag = &no_drag};

}  // namespace physim::forces
