#pragma once
/// The force-field types (`fields:`), one row each, written in its own file
/// (forces/<type>_field.cpp). Every field acts on particle i as
///   f_i = f0(x_i, m_i) - c v_i    while x_i is inside the field's region,
/// with c >= 0 a constant of the field (a wind's drag; 0 for the others).
/// So df/dv = -c I exactly (symmetric, negative semidefinite: implicit_euler
/// takes it, dynamics/force_kinds.cpp "field_drag"), and df/dx = d f0/d x, which
/// each row gives in closed form (tested against central differences). That
/// position Jacobian is not symmetric (a curl, a swirl) or not negative
/// semidefinite (an attraction), which conjugate gradients cannot take, so it
/// enters implicit Euler explicitly, like gravitation. A row never sees threads:
/// the passes below visit particles in index order.
#include <span>
#include <string_view>

#include "physim/core/sparse.hpp"
#include "physim/core/types.hpp"
#include "physim/model/force_field.hpp"
#include "physim/model/model.hpp"

namespace physim::forces {

struct FieldKind {
  std::string_view name;  ///< the `type` in scenes
  /// f0 [N] on a particle of mass m at x (the velocity-independent part).
  Vec3 (*force)(const ForceField& field, const Vec3& x, double mass) = nullptr;
  /// d f0 / d x [N/m] at x, in closed form.
  Eigen::Matrix3d (*jacobian)(const ForceField& field, const Vec3& x, double mass) = nullptr;
  /// c [N s/m]: the velocity term is -c v.
  double (*drag)(const ForceField& field) = nullptr;
};

/// Every field type, indexed by FieldType.
std::span<const FieldKind> field_kinds();
const FieldKind& field_kind(FieldType type);

/// f_i += f0(x_i) of every field, fields in scene order, for particles inside each region.
void accumulate_field_forces(const std::vector<ForceField>& fields, const ParticleSet& particles,
                             const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f);
/// f_i += -c v_i of every field with c > 0, for particles inside each region.
void accumulate_field_drag(const std::vector<ForceField>& fields, const Eigen::Ref<const Matrix3Xd>& x,
                           const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f);
/// Appends df/dv = -c I of the field drag as diagonal triplets (coordinates 3 i + c).
void add_field_drag_jacobian(const std::vector<ForceField>& fields, const Eigen::Ref<const Matrix3Xd>& x,
                             std::vector<Triplet>& dfdv);
/// Any field has a velocity term (c > 0).
bool fields_have_drag(const std::vector<ForceField>& fields);

/// The turbulent part of a wind's velocity at x [m/s], and its gradient d u / d x [1/s].
Vec3 turbulence_velocity(const Turbulence& t, const Vec3& x);
Eigen::Matrix3d turbulence_gradient(const Turbulence& t, const Vec3& x);

/// The distance law of the vortex and the attractor: phi = (r^2 + eps^2)^(-(p+1)/2)
/// with u = r^2 + eps^2, and dphi/du; both 0 at u = 0 (the axis or the point,
/// where the direction is undefined).
struct DistanceLaw {
  double phi = 0.0;
  double dphi_du = 0.0;
};
DistanceLaw distance_law(double u, double falloff);

}  // namespace physim::forces
