// Wind: f = c (w(x) - v), the linear drag of coefficient c [N s/m] towards the
// air's velocity w(x) = velocity + turbulence(x) (model/force_field.hpp's random
// Fourier modes). A particle of mass m in a uniform wind w relaxes to it as
// v(t) = w + (v0 - w) exp(-c t / m). d f0/d x = c d u/d x.
#include "physim/forces/field_table.hpp"

namespace physim::forces {
namespace {

Vec3 wind_force(const ForceField& f, const Vec3& x, double) {
  if (f.turbulence.modes.empty()) return f.drag * f.velocity;
  return f.drag * (f.velocity + turbulence_velocity(f.turbulence, x));
}

Eigen::Matrix3d wind_jacobian(const ForceField& f, const Vec3& x, double) {
  if (f.turbulence.modes.empty()) return Eigen::Matrix3d::Zero();
  return f.drag * turbulence_gradient(f.turbulence, x);
}

double wind_drag(const ForceField& f) { return f.drag; }

}  // namespace

extern const FieldKind kWindField;
const FieldKind kWindField{.name = "wind", .force = &wind_force, .jacobian = &wind_jacobian, .drag = &wind_drag};

}  // namespace physim::forces
