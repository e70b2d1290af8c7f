#pragma once
/// Rigid bodies in position-based steps: Müller, Macklin,
/// Chentanez, Jeschke & Kim 2020, "Detailed Rigid Body Simulation with Extended
/// Position Based Dynamics" (SCA 2020), Algorithm 2, with our `substeps` and
/// `iterations`. Built by DistanceProjector only when the model has bodies.
///
/// Per substep h (the integrator calls, in this order):
///  predict (after the particles' kick and drift), from y's [x | q | P | L]
///    and the forces F and torques tau of the derivative's body blocks:
///      v = P/M, omega = I_w^-1 L               (I_w = R I_body R^T)
///      v += h F/M,  x += h v
///      omega += h I_w^-1 (tau - omega x I_w omega)   (gyroscopic term explicit)
///      q += h/2 [omega, 0] (x) q,  q /= |q|
///    then the contacts of the predicted poses (below), once per substep;
///  project (after the distance sweep and the particle contacts of every
///    iteration), serially in a fixed order: body-plane, then body-particle
///    (body-major, particles ascending), then body-body pairs (sorted). Each
///    contact keeps its two surface points as anchors (body frame; a plane's in
///    the world; a particle's as a world offset from its centre) and its normal
///    n (from a to b); its depth d = n.(p_a - p_b) is re-evaluated at the
///    current poses. The points of one pair (a run of contacts with the same
///    a and b, at most kMaxGroup) are solved together, compliance 0 (hard):
///      K lambda >= d, lambda >= 0, complementary,
///      K_ij = sum over both ends of n_i.n_j / m + (r_i x n_i)^T I_w^-1 (r_j x n_j)
///    by kGroupSweeps projected Gauss-Seidel sweeps on that small system, and
///    applied as one move per end, p = sum lambda_i n_i:
///      x_a -= p/m_a, q_a -= 1/2 [I_a^-1 sum r_i x lambda_i n_i, 0] (x) q_a, + for b.
///    For one point this is the paper's update, lambda = d / (w_a + w_b) with
///    the generalized inverse masses w = 1/m + (r x n)^T I_w^-1 (r x n)
///    (particles: 1/m). Applied point by point instead, a box's four corners
///    turn it by finite rotations about different axes whose commutator is a
///    spin about the normal (README);
///    then, in the last iteration only, static friction, per pair after the
///    normal corrections of all, in the same way (spent in every iteration, a
///    stack crept on the floor by 1e-5 m/s: later normal corrections moved
///    the anchors after friction had been spent; README): the tangential part dp_t of the relative motion of each
///    point's anchors since the substep's start is to be removed (two rows per
///    point); a pair whose multipliers would leave the cone |sum lambda_t| <=
///    mu sum lambda_n slides and gets none (paper 3.5: static friction only
///    where it holds; a sliding pair's friction is the velocity pass's dynamic
///    friction, so clamping to the disc here would apply kinetic friction
///    twice); mu is the contact's one Coulomb coefficient, used as mu_s and mu_d;
///  finish (after the particles' velocity update): v = (x - x0)/h,
///    omega = 2 vec(q q0^-1)/h (the shorter way round); then, for every contact
///    active in the substep (lambda_n > 0), the velocity pass (paper 3.6) in
///    Gauss-Seidel sweeps, kVelocityOuterSweeps over the pairs and, within a
///    pair of several points, kVelocitySweeps over its points (the paper has
///    one; with one, a resting box kept a residual velocity that became creep,
///    README): per
///    point, dynamic friction, an impulse against the tangential relative
///    velocity v_t whose total per point is at most mu lambda_n / h (the
///    substep's normal impulse); then the normal relative velocity becomes
///    -e vbar_n (vbar_n before the substep) for approaches faster than the
///    bounce speed, else 0; both by impulses with the generalized inverse mass
///    of their direction. Last, P = M v and L = I_w omega go back into y.
///
/// CAUTION: the paper writes the dynamic friction as a velocity change
/// min(h mu_d |f_n|, |v_t|), which mixes units (an impulse and a speed); here the
/// friction impulse is bounded by mu J_n with J_n = lambda_n / h, and the speed
/// change it gives is that impulse times the generalized inverse mass.
///
/// Body springs (BodySpringSet) stay explicit forces of the prediction. No state
/// is kept between substeps (contacts are found anew each substep, nothing is
/// warm-started), so a checkpoint of y resumes bit for bit. Everything here is
/// serial and in a fixed order, so results do not depend on the thread count.
#include <cstdint>
#include <utility>
#include <vector>

#include "physim/collision/body_narrow_phase.hpp"
#include "physim/collision/broad_phase.hpp"
#include "physim/model/model.hpp"

namespace physim::pbd {

class BodyProjector {
 public:
  /// Gauss-Seidel sweeps of the velocity pass over all pairs, and within a
  /// pair of several points (see the README's measurements).
  static constexpr int kVelocityOuterSweeps = 2;
  static constexpr int kVelocitySweeps = 16;
  /// Points of one pair solved together (a box's 8 vertices on a plane).
  static constexpr std::size_t kMaxGroup = 8;
  /// Projected Gauss-Seidel sweeps on a group's small linear problem.
  static constexpr int kGroupSweeps = 16;

  /// The model must have bodies; it must outlive the projector.
  explicit BodyProjector(const Model& model);

  /// Length of the body blocks of y (13 per body).
  Index state_size() const { return 13 * model_.body_count(); }

  /// Predicts the bodies of `y` (x, q in place) over the substep h from the
  /// derivative `dydt` at the substep's start (its body blocks [v | q' | F | tau]);
  /// `x_start`, `p`: the particles' start and predicted positions (3 N each).
  void predict(double h, const VectorXd& dydt, VectorXd& y, const double* x_start, const double* p);
  /// One pass over the body contacts at the current poses (y's body blocks and
  /// the particle positions p = y's first 3 N numbers).
  /// `friction`: also the static friction (the substep's last iteration).
  void project(const double* x_start, double* y, bool friction);
  /// Velocities from positions, the velocity pass, and P, L back into y;
  /// `v_start` the particles' velocities before the substep's kick.
  void finish(double h, const double* v_start, VectorXd& y);

  /// Contacts active in the last substep (for /observables/contact_count).
  int contact_count() const { return active_count_; }

 private:
  /// One contact: a (-1 - plane index for a plane, else a body) against b (a
  /// body, or body_count + particle index).
  struct Contact {
    int a = -1, b = -1;
    Vec3 anchor_a = Vec3::Zero(), anchor_b = Vec3::Zero();
    Vec3 normal = Vec3::UnitZ();  ///< unit, from a to b
    double friction = 0.0, restitution = 0.0;
    double lambda_n = 0.0;  ///< accumulated this substep [kg m]
    double lambda_t1 = 0.0, lambda_t2 = 0.0;  ///< tangential, along n.unitOrthogonal() and n x that [kg m]
    // Velocity pass (finish), per active contact.
    Vec3 lever_a = Vec3::Zero(), lever_b = Vec3::Zero();  ///< [m] contact point - centre
    double target = 0.0;       ///< [m/s] normal relative velocity to leave with
    double normal_mass = 0.0;  ///< w_a + w_b along n [1/kg]
    Vec3 friction_impulse = Vec3::Zero();  ///< [N s] on b, accumulated over the sweeps
  };

  void find_contacts(const double* x_start, const double* p, const VectorXd& y);
  void add_contact(int a, int b, const Vec3& point_a, const Vec3& point_b, const Vec3& normal, double friction,
                   double restitution, const double* y);
  /// World point of an end's anchor at the current pose, or (start) at the
  /// substep's start (x_start: the particles' start positions).
  Vec3 point(int end, const Vec3& anchor, const double* y, const double* x_start, bool start) const;
  Vec3 centre(int end, const double* y) const;
  /// Generalized inverse mass of an end for a push along the unit `direction` at lever r.
  double inverse_mass(int end, const Vec3& r, const Vec3& direction) const;
  /// Moves an end by the positional impulse `impulse` and turns it by I^-1 `moment` (sign +1 or -1).
  void displace(int end, const Vec3& impulse, const Vec3& moment, double sign, double* y);
  /// The normal corrections of contacts [begin, end) of one pair, solved together.
  void solve_group(std::size_t begin, std::size_t end, double* y);
  /// The static friction of contacts [begin, end) of one pair, solved together.
  void friction_group(std::size_t begin, std::size_t end, const double* x_start, double* y);
  Vec3 velocity_at(int end, const Vec3& r, const double* y) const;
  void push(int end, const Vec3& r, const Vec3& impulse, double sign, double* y);
  void refresh_inertia(int body, const double* y);

  const Model& model_;
  int bodies_ = 0;
  int particles_ = 0;
  double gravity_ = 0.0;
  double resting_speed_ = 0.0;
  std::vector<int> spheres_;  ///< particles with radius > 0
  std::vector<double> inv_mass_;  ///< bodies, then particles [1/kg]
  // Per body, per substep.
  Matrix3Xd x0_, v_, omega_, v0_, omega0_;
  std::vector<Eigen::Quaterniond> q0_;
  std::vector<Eigen::Matrix3d> rotation_, inv_inertia_;  ///< at the current pose
  std::vector<collision::ShapePose> poses_;
  Matrix3Xd lo_, hi_;
  collision::BroadPhase broad_phase_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<Contact> contacts_;
  std::vector<std::size_t> group_offsets_;  ///< contacts_[offsets[g], offsets[g+1]) share a pair
  double h_ = 0.0;
  int active_count_ = 0;
};

}  // namespace physim::pbd
