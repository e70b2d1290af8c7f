#pragma once
/// Rigid-body part of f(t, y) (Baraff's course notes, section 2.11): for each body
/// v = P/M, q' = 1/2 omega (x) q, P' = F, L' = tau, with omega = I_world^-1 L and
/// I_world = R I_body R^T. Called by dynamics::eval_derivative only when the
/// model has bodies.
#include <vector>

#include "physim/model/model.hpp"
#include "physim/state/state.hpp"

namespace physim::rigid {

/// Per-evaluation kinematics and accumulators of the bodies, sized once.
struct BodyScratch {
  explicit BodyScratch(Index bodies = 0);
  std::vector<Eigen::Quaterniond> unit;   ///< q / |q|
  std::vector<Eigen::Matrix3d> rotation;  ///< R(q / |q|)
  Matrix3Xd velocity;                     ///< v = P/M [m/s]
  Matrix3Xd omega;                        ///< omega = I_world^-1 L [rad/s]
  Matrix3Xd force;                        ///< F [N]
  Matrix3Xd torque;                       ///< tau [N m] about the centre of mass
};

/// Rotation, velocity and angular velocity of every body at state y.
void compute_kinematics(const Model& model, const VectorXd& y, BodyScratch& scratch);

/// Body forces and torques (gravity, damping, body springs) into scratch.force and
/// scratch.torque, and the body springs' forces on particles added to
/// `particle_force` (3 x N). Needs compute_kinematics first.
void accumulate_body_forces(const Model& model, const VectorXd& y, BodyScratch& scratch,
                            Matrix3Xd& particle_force);

/// Writes the body blocks of dydt: [v | 1/2 omega (x) q | F | tau]; for a
/// kinematic body [v(t) | 1/2 omega(t) (x) q | 0 | 0] from its motion at t, so
/// that forces do not move it and a stage's pose follows the keyframes.
void write_body_derivative(const Model& model, double t, const VectorXd& y, const BodyScratch& scratch,
                           VectorXd& dydt);

/// Sets every kinematic body's x, q, P = M v and L = I_world omega in y to its
/// motion at t (after each step, and between contact impulses, which must not
/// move it). Returns whether any number changed.
bool apply_motions(const Model& model, double t, VectorXd& y);

/// Rescales every body quaternion of y to unit length: the one place where the
/// drift of |q| is removed (the Simulator calls it after every accepted step).
void normalise_quaternions(const StateLayout& layout, VectorXd& y);

/// Potential energy [J] of the body springs at y.
double body_spring_potential(const Model& model, const VectorXd& y);

/// Kinetic energy 1/2 M v^2 + 1/2 omega . L [J] of the bodies.
double body_kinetic_energy(const Model& model, const VectorXd& y);

/// World-frame angular velocity [rad/s] of body `b` at y.
Vec3 angular_velocity(const Model& model, const VectorXd& y, Index b);

/// World point [m] of the body-frame point `anchor` of body `b` at y.
Vec3 world_point(const Model& model, const VectorXd& y, Index b, const Vec3& anchor);

}  // namespace physim::rigid
