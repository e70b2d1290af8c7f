#include "physim/forces/field_table.hpp"

#include <array>
#include <cmath>

namespace physim::forces {

// The rows, each in its own file.
extern const FieldKind kWindField;
extern const FieldKind kVortexField;
extern const FieldKind kAttractorField;

namespace {
const std::array<const FieldKind*, static_cast<std::size_t>(FieldType::kCount)> kRows{&kWindField, &kVortexField,
                                                                                     &kAttractorField};
std::array<FieldKind, static_cast<std::size_t>(FieldType::kCount)> rows_by_value() {
  std::array<FieldKind, static_cast<std::size_t>(FieldType::kCount)> out{};
  for (std::size_t k = 0; k < kRows.size(); ++k) out[k] = *kRows[k];
  return out;
}
}  // namespace

std::span<const FieldKind> field_kinds() {
  static const auto rows = rows_by_value();
  return rows;
}

const FieldKind& field_kind(FieldType type) { return *kRows[static_cast<std::size_t>(type)]; }

void accumulate_field_forces(const std::vector<ForceField>& fields, const ParticleSet& particles,
                             const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f) {
  for (const ForceField& field : fields) {
    const FieldKind& kind = field_kind(field.type);
    for (Index i = 0; i < x.cols(); ++i) {
      const Vec3 xi = x.col(i);
      if (field.bounded && !field.region.contains(xi)) continue;
      f.col(i) += kind.force(field, xi, particles.mass[static_cast<std::size_t>(i)]);
    }
  }
}

void accumulate_field_drag(const std::vector<ForceField>& fields, const Eigen::Ref<const Matrix3Xd>& x,
                           const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f) {
  for (const ForceField& field : fields) {
    const double c = field_kind(field.type).drag(field);
    if (c <= 0.0) continue;
    for (Index i = 0; i < x.cols(); ++i) {
      if (field.bounded && !field.region.contains(x.col(i))) continue;
      f.col(i) -= c * v.col(i);
    }
  }
}

void add_field_drag_jacobian(const std::vector<ForceField>& fields, const Eigen::Ref<const Matrix3Xd>& x,
                             std::vector<Triplet>& dfdv) {
  for (const ForceField& field : fields) {
    const double c = field_kind(field.type).drag(field);
    if (c <= 0.0) continue;
    for (Index i = 0; i < x.cols(); ++i) {
      if (field.bounded && !field.region.contains(x.col(i))) continue;
      for (Index k = 0; k < 3; ++k) dfdv.emplace_back(3 * i + k, 3 * i + k, -c);
    }
  }
}

bool fields_have_drag(const std::vector<ForceField>& fields) {
  for (const ForceField& field : fields) {
    if (field_kind(field.type).drag(field) > 0.0) return true;
  }
  return false;
}

Vec3 turbulence_velocity(const Turbulence& t, const Vec3& x) {
  Vec3 u = Vec3::Zero();
  for (const TurbulenceMode& m : t.modes) u += m.a * std::cos(m.k.dot(x) + m.phase);
  return u;
}

Eigen::Matrix3d turbulence_gradient(const Turbulence& t, const Vec3& x) {
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  for (const TurbulenceMode& m : t.modes) g -= std::sin(m.k.dot(x) + m.phase) * (m.a * m.k.transpose());
  return g;
}

DistanceLaw distance_law(double u, double falloff) {
  if (u <= 0.0) return {};
  const double phi = std::pow(u, -0.5 * (falloff + 1.0));
  return {phi, -0.5 * (falloff + 1.0) * phi / u};
}

}  // namespace physim::forces
