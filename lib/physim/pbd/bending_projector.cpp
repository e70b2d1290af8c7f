#include "physim/pbd/bending_projector.hpp"

#include "physim/forces/bending_force.hpp"

namespace physim::pbd {

namespace {

Vec3 point(const double* p, int i) { return Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]); }

void move(double* p, int i, const Vec3& d) {
  p[3 * i] += d.x();
  p[3 * i + 1] += d.y();
  p[3 * i + 2] += d.z();
}

}  // namespace

BendingProjector::BendingProjector(const Model& model, bool xpbd) : xpbd_(xpbd) {
  const auto add = [&model](const HingeSet& set, bool dihedral, std::vector<Hinge>& out) {
    for (Index k = 0; k < set.size(); ++k) {
      const auto s = static_cast<std::size_t>(k);
      Hinge h;
      h.particles = set.particles[s];
      for (std::size_t i = 0; i < 4; ++i) h.inv_mass[i] = model.particles.inv_mass[static_cast<std::size_t>(h.particles[i])];
      h.cotangent = set.cotangent[s];
      h.rest_angle = set.rest_angle[s];
      // E = (k/2) w (theta - theta0)^2 = C^2 / (2 alpha), or (k / (2 A)) |C|^2.
      h.compliance = dihedral ? 1.0 / (set.stiffness[s] * set.weight[s]) : set.area[s] / set.stiffness[s];
      out.push_back(h);
    }
  };
  add(model.dihedral_bending, true, dihedral_);
  add(model.isometric_bending, false, isometric_);
}

void BendingProjector::begin_substep(double h) {
  const double inv_h2 = 1.0 / (h * h);
  for (Hinge& hinge : dihedral_) {
    hinge.alpha_tilde = hinge.compliance * inv_h2;
    hinge.lambda.setZero();
  }
  for (Hinge& hinge : isometric_) {
    hinge.alpha_tilde = hinge.compliance * inv_h2;
    hinge.lambda.setZero();
    double w = 0.0;
    for (std::size_t i = 0; i < 4; ++i) w += hinge.inv_mass[i] * hinge.cotangent[i] * hinge.cotangent[i];
    hinge.inv_denominator = w == 0.0 ? 0.0 : 1.0 / (w + hinge.alpha_tilde);
  }
}

void BendingProjector::project_dihedral(Hinge& hinge, double* p) const {
  const std::array<Vec3, 4> x{point(p, hinge.particles[0]), point(p, hinge.particles[1]),
                              point(p, hinge.particles[2]), point(p, hinge.particles[3])};
  double theta = 0.0;
  std::array<Vec3, 4> gradient;
  if (!forces::dihedral_angle(x, theta, &gradient)) return;  // a collapsed triangle: no direction
  double w = 0.0;
  for (std::size_t i = 0; i < 4; ++i) w += hinge.inv_mass[i] * gradient[i].squaredNorm();
  if (!(w > 0.0)) return;
  const double memory = xpbd_ ? hinge.alpha_tilde * hinge.lambda.x() : 0.0;
  const double dlambda = (-(theta - hinge.rest_angle) - memory) / (w + hinge.alpha_tilde);
  hinge.lambda.x() += dlambda;
  for (std::size_t i = 0; i < 4; ++i) {
    if (hinge.inv_mass[i] != 0.0) move(p, hinge.particles[i], (hinge.inv_mass[i] * dlambda) * gradient[i]);
  }
}

void BendingProjector::project_isometric(Hinge& hinge, double* p) const {
  if (hinge.inv_denominator == 0.0) return;
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < 4; ++i) c += hinge.cotangent[i] * point(p, hinge.particles[i]);
  const Vec3 memory = xpbd_ ? Vec3(hinge.alpha_tilde * hinge.lambda) : Vec3::Zero();
  const Vec3 dlambda = (-c - memory) * hinge.inv_denominator;
  hinge.lambda += dlambda;
  for (std::size_t i = 0; i < 4; ++i) {
    if (hinge.inv_mass[i] != 0.0) move(p, hinge.particles[i], (hinge.inv_mass[i] * hinge.cotangent[i]) * dlambda);
  }
}

void BendingProjector::project(double* p) {
  for (Hinge& hinge : dihedral_) project_dihedral(hinge, p);
  for (Hinge& hinge : isometric_) project_isometric(hinge, p);
}

}  // namespace physim::pbd
