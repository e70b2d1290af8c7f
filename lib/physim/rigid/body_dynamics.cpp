#include "physim/rigid/body_dynamics.hpp"

#include <cmath>

#include "physim/rigid/quaternion.hpp"

namespace physim::rigid {

BodyScratch::BodyScratch(Index bodies)
    : unit(static_cast<std::size_t>(bodies), Eigen::Quaterniond::Identity()),
      rotation(static_cast<std::size_t>(bodies), Eigen::Matrix3d::Identity()),
      velocity(3, bodies),
      omega(3, bodies),
      force(3, bodies),
      torque(3, bodies) {}

void compute_kinematics(const Model& model, const VectorXd& y, BodyScratch& s) {
  const ConstBodyView b(model.layout, y);
  const RigidBodySet& set = model.bodies;
  for (Index k = 0; k < model.body_count(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    s.unit[i] = unit_quaternion(b.q.col(k));
    const Eigen::Matrix3d r = s.unit[i].toRotationMatrix();
    s.rotation[i] = r;
    s.velocity.col(k) = b.P.col(k) * set.inv_mass[i];
    s.omega.col(k) = r * (set.inv_inertia[i] * (r.transpose() * b.L.col(k)));
  }
}

namespace {

/// A spring end: its world point, velocity and lever arm.
struct End {
  Vec3 point;
  Vec3 velocity;
  Vec3 lever;  ///< point - centre of mass (bodies)
};

End end_of(const ConstBodyView& b, const ConstParticleView& p, const BodyScratch& s, int body, int particle,
           const Vec3& anchor) {
  if (body < 0) return {p.x.col(particle), p.v.col(particle), Vec3::Zero()};
  const auto i = static_cast<std::size_t>(body);
  const Vec3 lever = s.rotation[i] * anchor;
  return {b.x.col(body) + lever, s.velocity.col(body) + s.omega.col(body).cross(lever), lever};
}

}  // namespace

void accumulate_body_forces(const Model& model, const VectorXd& y, BodyScratch& s, Matrix3Xd& particle_force) {
  const RigidBodySet& set = model.bodies;
  s.force.setZero();
  s.torque.setZero();
  for (Index k = 0; k < model.body_count(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (model.has_gravity) s.force.col(k) += set.mass[i] * model.gravity;
    if (set.linear_damping[i] > 0.0) s.force.col(k) -= set.linear_damping[i] * s.velocity.col(k);
    if (set.angular_damping[i] > 0.0) s.torque.col(k) -= set.angular_damping[i] * s.omega.col(k);
  }
  const BodySpringSet& springs = model.body_springs;
  if (springs.size() == 0) return;
  const ConstBodyView b(model.layout, y);
  const ConstParticleView p(model.layout, y);
  for (Index k = 0; k < springs.size(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const End a = end_of(b, p, s, springs.body_a[i], springs.particle_a[i], springs.anchor_a[i]);
    const End e = end_of(b, p, s, springs.body_b[i], springs.particle_b[i], springs.anchor_b[i]);
    const Vec3 l = a.point - e.point;
    const double length = l.norm();
    if (!(length > 0.0)) continue;  // no direction: the force is undefined, as for particle springs
    const Vec3 u = l / length;
    const double magnitude = springs.stiffness[i] * (length - springs.rest_length[i]) +
                             springs.damping[i] * (a.velocity - e.velocity).dot(u);
    const Vec3 f_a = -magnitude * u;
    if (springs.body_a[i] >= 0) {
      s.force.col(springs.body_a[i]) += f_a;
      s.torque.col(springs.body_a[i]) += a.lever.cross(f_a);
    } else {
      particle_force.col(springs.particle_a[i]) += f_a;
    }
    if (springs.body_b[i] >= 0) {
      s.force.col(springs.body_b[i]) -= f_a;
      s.torque.col(springs.body_b[i]) -= e.lever.cross(f_a);
    } else {
      particle_force.col(springs.particle_b[i]) -= f_a;
    }
  }
}

void write_body_derivative(const Model& model, double t, const VectorXd& /*y*/, const BodyScratch& s,
                           VectorXd& dydt) {
  BodyView d(model.layout, dydt);
  for (Index k = 0; k < model.body_count(); ++k) {
    if (model.bodies.kinematic(k)) {
      const MotionSample m = model.bodies.motion_of(k).at(t);
      d.x.col(k) = m.velocity;
      d.q.col(k) = quaternion_rate(s.unit[static_cast<std::size_t>(k)], m.angular_velocity);
      d.P.col(k).setZero();
      d.L.col(k).setZero();
      continue;
    }
    d.x.col(k) = s.velocity.col(k);
    d.q.col(k) = quaternion_rate(s.unit[static_cast<std::size_t>(k)], s.omega.col(k));
    d.P.col(k) = s.force.col(k);
    d.L.col(k) = s.torque.col(k);
  }
}

bool apply_motions(const Model& model, double t, VectorXd& y) {
  if (!model.bodies.any_kinematic()) return false;
  BodyView b(model.layout, y);
  bool changed = false;
  for (Index k = 0; k < model.body_count(); ++k) {
    if (!model.bodies.kinematic(k)) continue;
    const auto i = static_cast<std::size_t>(k);
    const MotionSample m = model.bodies.motion_of(k).at(t);
    const Eigen::Matrix3d r = m.orientation.toRotationMatrix();
    const Vec3 x = m.position;
    const Vec4 q = to_wxyz(m.orientation);
    const Vec3 p = model.bodies.mass[i] * m.velocity;
    const Vec3 l = r * model.bodies.inertia[i] * r.transpose() * m.angular_velocity;
    changed = changed || b.x.col(k) != x || b.q.col(k) != q || b.P.col(k) != p || b.L.col(k) != l;
    b.x.col(k) = x;
    b.q.col(k) = q;
    b.P.col(k) = p;
    b.L.col(k) = l;
  }
  return changed;
}

void normalise_quaternions(const StateLayout& layout, VectorXd& y) {
  BodyView b(layout, y);
  for (Index k = 0; k < layout.body_count; ++k) {
    const double norm = b.q.col(k).norm();
    if (norm > 0.0) b.q.col(k) /= norm;
  }
}

double body_spring_potential(const Model& model, const VectorXd& y) {
  const BodySpringSet& springs = model.body_springs;
  const ConstParticleView p(model.layout, y);
  double u = 0.0;
  auto point = [&](int body, int particle, const Vec3& anchor) -> Vec3 {
    return body < 0 ? Vec3(p.x.col(particle)) : world_point(model, y, body, anchor);
  };
  for (Index k = 0; k < springs.size(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double stretch = (point(springs.body_a[i], springs.particle_a[i], springs.anchor_a[i]) -
                            point(springs.body_b[i], springs.particle_b[i], springs.anchor_b[i]))
                               .norm() -
                           springs.rest_length[i];
    u += 0.5 * springs.stiffness[i] * stretch * stretch;
  }
  return u;
}

Vec3 angular_velocity(const Model& model, const VectorXd& y, Index k) {
  const ConstBodyView b(model.layout, y);
  const Eigen::Matrix3d r = unit_quaternion(b.q.col(k)).toRotationMatrix();
  return r * (model.bodies.inv_inertia[static_cast<std::size_t>(k)] * (r.transpose() * b.L.col(k)));
}

Vec3 world_point(const Model& model, const VectorXd& y, Index k, const Vec3& anchor) {
  const ConstBodyView b(model.layout, y);
  return b.x.col(k) + unit_quaternion(b.q.col(k)) * anchor;
}

double body_kinetic_energy(const Model& model, const VectorXd& y) {
  const ConstBodyView b(model.layout, y);
  double e = 0.0;
  for (Index k = 0; k < model.body_count(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    e += 0.5 * b.P.col(k).squaredNorm() * model.bodies.inv_mass[i];
    e += 0.5 * angular_velocity(model, y, k).dot(b.L.col(k));
  }
  return e;
}

}  // namespace physim::rigid
