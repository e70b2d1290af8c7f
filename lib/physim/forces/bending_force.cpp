#include "physim/forces/bending_force.hpp"

#include <cmath>

namespace physim::forces {

namespace {

/// cot of the angle between a and b.
double cotangent(const Vec3& a, const Vec3& b) { return a.dot(b) / a.cross(b).norm(); }

/// The hinge's four positions from x.
std::array<Vec3, 4> hinge_points(const std::array<int, 4>& ids, const Eigen::Ref<const Matrix3Xd>& x) {
  return {x.col(ids[0]), x.col(ids[1]), x.col(ids[2]), x.col(ids[3])};
}

/// C = sum_i K_i p_i of an isometric hinge.
Vec3 curvature_vector(const std::array<double, 4>& K, const std::array<Vec3, 4>& p) {
  return K[0] * p[0] + K[1] * p[1] + K[2] * p[2] + K[3] * p[3];
}

}  // namespace

bool dihedral_angle(const std::array<Vec3, 4>& p, double& theta, std::array<Vec3, 4>* gradient) {
  theta = 0.0;
  if (gradient) gradient->fill(Vec3::Zero());
  const Vec3 e = p[1] - p[0];
  const Vec3 n1 = (p[2] - p[0]).cross(p[2] - p[1]);
  const Vec3 n2 = (p[3] - p[1]).cross(p[3] - p[0]);
  const double e_length = e.norm();
  const double n1_squared = n1.squaredNorm(), n2_squared = n2.squaredNorm();
  if (!(e_length > 0.0) || !(n1_squared > 0.0) || !(n2_squared > 0.0)) return false;
  // atan2 of the sine and cosine of the angle between the unit normals: accurate at every angle.
  const double scale = 1.0 / std::sqrt(n1_squared * n2_squared);
  const double cosine = n1.dot(n2) * scale;
  const double sine = n2.cross(n1).dot(e) * (scale / e_length);
  theta = std::atan2(sine, cosine);
  if (gradient) {
    const Vec3 g1 = n1 / n1_squared, g2 = n2 / n2_squared;
    const Vec3 unit_e = e / e_length;
    (*gradient)[2] = e_length * g1;
    (*gradient)[3] = e_length * g2;
    (*gradient)[0] = (p[2] - p[1]).dot(unit_e) * g1 + (p[3] - p[1]).dot(unit_e) * g2;
    (*gradient)[1] = -(p[2] - p[0]).dot(unit_e) * g1 - (p[3] - p[0]).dot(unit_e) * g2;
  }
  return true;
}

HingeRest hinge_rest(const std::array<Vec3, 4>& p) {
  HingeRest rest;
  const Vec3 e = p[1] - p[0];
  const double area_a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  const double area_b = 0.5 * (p[1] - p[0]).cross(p[3] - p[0]).norm();
  rest.area = area_a + area_b;
  rest.weight = e.squaredNorm() / rest.area;
  dihedral_angle(p, rest.rest_angle, nullptr);
  // Cotangents of the angles at p0 and p1 in triangle A (wing p2) and B (wing p3).
  const double a0 = cotangent(p[1] - p[0], p[2] - p[0]), a1 = cotangent(p[0] - p[1], p[2] - p[1]);
  const double b0 = cotangent(p[1] - p[0], p[3] - p[0]), b1 = cotangent(p[0] - p[1], p[3] - p[1]);
  rest.cotangent = {a1 + b1, a0 + b0, -(a0 + a1), -(b0 + b1)};
  return rest;
}

void add_hinge(HingeSet& hinges, const std::array<int, 4>& particles, double stiffness,
               const Eigen::Ref<const Matrix3Xd>& x) {
  const HingeRest rest = hinge_rest(hinge_points(particles, x));
  hinges.particles.push_back(particles);
  hinges.stiffness.push_back(stiffness);
  hinges.weight.push_back(rest.weight);
  hinges.area.push_back(rest.area);
  hinges.rest_angle.push_back(rest.rest_angle);
  hinges.cotangent.push_back(rest.cotangent);
}

void accumulate_dihedral_bending(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f) {
  std::array<Vec3, 4> gradient;
  for (Index k = 0; k < hinges.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    const std::array<int, 4>& ids = hinges.particles[s];
    double theta = 0.0;
    if (!dihedral_angle(hinge_points(ids, x), theta, &gradient)) continue;
    // f_i = -dE/dp_i = -k w (theta - theta0) d theta/d p_i.
    const double torque = -hinges.stiffness[s] * hinges.weight[s] * (theta - hinges.rest_angle[s]);
    for (int i = 0; i < 4; ++i) f.col(ids[static_cast<std::size_t>(i)]) += torque * gradient[static_cast<std::size_t>(i)];
  }
}

double dihedral_bending_potential(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x) {
  double energy = 0.0;
  for (Index k = 0; k < hinges.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    double theta = 0.0;
    if (!dihedral_angle(hinge_points(hinges.particles[s], x), theta, nullptr)) continue;
    const double d = theta - hinges.rest_angle[s];
    energy += 0.5 * hinges.stiffness[s] * hinges.weight[s] * d * d;
  }
  return energy;
}

void accumulate_isometric_bending(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f) {
  for (Index k = 0; k < hinges.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    const std::array<int, 4>& ids = hinges.particles[s];
    const std::array<double, 4>& K = hinges.cotangent[s];
    const Vec3 c = curvature_vector(K, hinge_points(ids, x));
    const Vec3 scaled = (-hinges.stiffness[s] / hinges.area[s]) * c;
    for (int i = 0; i < 4; ++i) f.col(ids[static_cast<std::size_t>(i)]) += K[static_cast<std::size_t>(i)] * scaled;
  }
}

double isometric_bending_potential(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x) {
  double energy = 0.0;
  for (Index k = 0; k < hinges.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    const Vec3 c = curvature_vector(hinges.cotangent[s], hinge_points(hinges.particles[s], x));
    energy += 0.5 * hinges.stiffness[s] / hinges.area[s] * c.squaredNorm();
  }
  return energy;
}

void add_isometric_bending_jacobian(const HingeSet& hinges, std::vector<Triplet>& dfdx) {
  for (Index k = 0; k < hinges.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    const std::array<int, 4>& ids = hinges.particles[s];
    const std::array<double, 4>& K = hinges.cotangent[s];
    const double scale = -hinges.stiffness[s] / hinges.area[s];
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 4; ++j) {
        const double value = scale * K[i] * K[j];
        for (Index c = 0; c < 3; ++c) dfdx.emplace_back(3 * ids[i] + c, 3 * ids[j] + c, value);
      }
    }
  }
}

}  // namespace physim::forces
