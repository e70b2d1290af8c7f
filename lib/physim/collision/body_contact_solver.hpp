#pragma once
/// The contact solver of rigid bodies: body-plane and body-body contacts in one
/// projected Gauss-Seidel (sequential impulses), warm-started across steps, then
/// nonlinear Gauss-Seidel position iterations.
///
/// Called by the Simulator after every accepted step (after the quaternion
/// renormalisation), on the state the integrator produced:
///  1. Contacts: each body against each plane (the support points of
///     body_plane_contact.hpp within kContactMargin, one feature per support
///     point) and each pair whose world boxes overlap (BroadPhase's hashed grid,
///     pairs sorted) through the narrow phase (body_narrow_phase.hpp). Plane
///     contacts come first, then body pairs in index order: a fixed order, so
///     the result is the same on every run.
///  2. Warm start: a contact with the same (pair, feature) as one of the
///     previous solve (else the nearest one of the pair within
///     kWarmStartDistance) starts from that contact's accumulated normal impulse and
///     friction impulse (a world vector, projected onto the new tangent plane),
///     applied before the iterations.
///  3. Velocity iterations (`iterations` sweeps): friction, then per point the
///     normal impulse J_n >= 0 towards the target normal speed with effective
///     mass 1/(n K n), K = (1/M_a + 1/M_b) 1 - [r_a]x I_a^-1 [r_a]x - [r_b]x
///     I_b^-1 [r_b]x. Friction per patch (the points of one pair with one
///     normal: a face's manifold, or one point; find_patches()): the tangent
///     impulse at the points' centroid (both directions at once, by the 2 x 2
///     block of K there) clipped to |J_t| <= mu sum J_n, a twisting impulse
///     about n within (mu R + torsional_friction) sum J_n, and with
///     rolling_friction a rolling impulse about the tangents within
///     rolling_friction sum J_n. Target: -e v_n0
///     (Newton's restitution) for an approach faster than the bounce speed
///     that closes the gap within a step (-v_n0 h >= gap), 0 for a resting
///     contact, -gap/h for one not yet touching (speculative: it may close
///     its gap in the next step but not more). Per-point Newton targets can
///     gain a little energy when several points of one body bounce at e = 1
///     (measured below 1e-5 of the energy, README); Poisson's e J0 after the
///     sweeps was tried and gained far more with warm starting and friction.
///  4. Positions of the bodies that bounced off a plane: from where they
///     struck, x_0 + s (x_1 - x_0) + (1 - s) h v' for the earliest time of
///     impact s (fraction of the step). Positions of the bodies that took a
///     resting impulse (none of their contacts bounced), from the step's start with
///     the new velocities (x = x_0 + h v', q = exp(h omega'/2) q_0: the step
///     becomes a symplectic Euler step for them, as in Box2D, whose order is
///     "forces, contact velocities, positions"). The integrator has moved them
///     with the velocities before contact: a body resting on the floor fell
///     g h^2/2 into it every step, which the position iterations below would
///     have to undo through every box of a stack (measured: a ten-box stack
///     sank 0.9 mm and crept sideways by centimetres with 10 sweeps).
///  5. Position iterations (kPositionIterations sweeps, NGS as in Box2D v2):
///     per point, the current separation s from the two body-frame anchors,
///     C = clamp(kPositionFraction (s + kLinearSlop), -kMaxCorrection, 0), and a
///     pseudo-impulse -C/(n K n) that moves and turns the bodies without changing
///     their velocities. This removes the fall of one step, g h^2 / 2, that the
///     integrator adds to a body resting on something, without adding energy
///     (Baumgarte's velocity bias would leave the bodies moving).
///
/// Restitution and friction: body-plane contacts use the plane's; body-body
/// contacts mix the bodies' `restitution` and `friction` as the particles do,
/// e = max(e_a, e_b), mu = sqrt(mu_a mu_b).
///
/// Particles with a radius take part as solver bodies
/// B + i: a sphere of the particle's radius at its position, inverse mass 1/m
/// (0 for a fixed particle), zero inverse inertia, identity rotation, so the
/// same rows, sweeps and position iterations push both the body and the
/// particle (two-way). Only body-particle pairs are found here (a = the body,
/// b = the particle, every body against every sphere whose boxes overlap);
/// particle-particle and particle-plane contacts stay with the event pass
/// (sim/collision_events). The particle's material is its collision
/// `restitution` / `friction` (collisions.*), mixed with the body's as above.
/// The impulse changes the particle's velocity v += J/m; a particle that took
/// a resting impulse moves from the step's start as a body does (step 4).
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "physim/collision/body_narrow_phase.hpp"
#include "physim/collision/body_plane_contact.hpp"
#include "physim/collision/broad_phase.hpp"
#include "physim/model/model.hpp"

namespace physim::collision {

/// Contacts are kept down to a gap of this much [m] (speculative contacts, which
/// keep a resting manifold alive when a point lifts by round-off, and warm-start
/// it). 1 mm: below what a viewer sees, above a step's fall at dt = 2 ms
/// (g h^2/2 = 2e-5 m) by fifty times.
inline constexpr double kContactMargin = 1.0e-3;
/// Penetration [m] the position iterations leave alone, so a resting contact
/// stays a contact (and warm-starts) from step to step. See scenes/README.md "Rigid
/// bodies" for the measurement behind 2e-5 m.
inline constexpr double kLinearSlop = 2.0e-5;
/// Fraction of the remaining penetration removed per position iteration.
inline constexpr double kPositionFraction = 0.5;
/// Largest correction [m] of one position iteration (deep overlaps at start-up
/// are pushed apart over several steps, not in one jump).
inline constexpr double kMaxCorrection = 0.05;
/// Position iterations per step (2: see scenes/README.md "Rigid bodies" for the
/// measurements of 1, 2, 4 and 10 on the ten-box stack).
inline constexpr int kPositionIterations = 2;
/// A contact without a feature match warm-starts from the nearest point of the
/// same pair of the previous solve closer than this [m] (in b's frame): 5 mm,
/// a tenth of the smallest shapes in the example scenes.
inline constexpr double kWarmStartDistance = 5.0e-3;
/// Default velocity iterations (solver.contact_iterations), see README: the top
/// of the ten-box stack drifts 1.6 mm over 10 s at 10 sweeps, 1.0 mm at 15,
/// 0.6 mm at 20 (and, not understood yet, 3.7 mm and 1.9 mm at 30 and 40,
/// where the stack keeps rocking at 0.04 m/s).
inline constexpr int kDefaultContactIterations = 20;
/// Points of one pair whose normals agree to this cosine form one friction
/// patch (a SAT manifold and a face on a plane share one normal exactly; 1e-6
/// admits rounding only).
inline constexpr double kPatchNormalCosine = 1.0 - 1.0e-6;

/// One contact point of the solver (public for tests and the checkpoint).
struct SolverContact {
  std::uint64_t pair = 0;     ///< (id_a << 32) | id_b; planes are ids 0..P-1, bodies P + index
  std::uint32_t feature = 0;  ///< narrow-phase feature id, or support point index
  int a = -1, b = -1;         ///< body indices; a = -1: a plane (static)
  Vec3 normal = Vec3::UnitZ();  ///< unit, from a to b
  Vec3 point = Vec3::Zero();    ///< [m] world point the impulses act at
  Vec3 anchor_a = Vec3::Zero(), anchor_b = Vec3::Zero();  ///< body frame (a plane: world) surface points
  double depth = 0.0;           ///< [m] at detection, > 0 penetrating
  double friction = 0.0, restitution = 0.0;
  double target = 0.0;          ///< [m/s] normal speed the impulses aim for
  double bounce = 0.0;          ///< restitution of a bouncing contact (0: none)
  double impact = 1.0;          ///< a bouncing contact's time of impact, fraction of the step
  double normal_mass = 0.0;     ///< 1/(n K n)
  Vec3 t1 = Vec3::UnitX(), t2 = Vec3::UnitY();
  double normal_impulse = 0.0;  ///< [N s] accumulated, >= 0
  Vec3 friction_impulse = Vec3::Zero();  ///< [N s] accumulated, |.| <= mu J_n
  bool matched = false;         ///< taken as a warm start by the next solve
};

struct BodyContactStats {
  double impulse = 0.0;  ///< [N s] sum of the normal impulses
  int contacts = 0;      ///< contact points (touching or speculative)
  int warm_started = 0;  ///< of which matched the previous solve
};

class BodyContactSolver {
 public:
  explicit BodyContactSolver(const Model& model);

  /// Resolves every contact of the bodies at state y after a step of length h
  /// [s] from `y_start` (the state at the step's start; null: keep the
  /// integrator's positions); `bounce_speed` [m/s]: slower approaches are
  /// inelastic. Returns true when y changed.
  bool solve(VectorXd& y, const VectorXd* y_start, double h, double bounce_speed, int iterations,
             BodyContactStats& stats);

  /// The contacts of the last solve (their accumulated impulses are the next
  /// solve's warm start).
  const std::vector<SolverContact>& contacts() const { return contacts_; }

  /// The warm-start cache as numbers (pair key halves, feature, J_n, J_t), for
  /// checkpoints; restore() reads it back exactly.
  std::vector<double> save() const;
  /// @throws std::runtime_error when `values` is not a saved cache.
  void restore(const std::vector<double>& values);

 private:
  void find_contacts(const VectorXd& y, double h, double bounce_speed);
  void add_contact(int a, int b, std::uint64_t pair, const ContactPoint& cp, const Vec3& lever_point, double h,
                   double bounce_speed, const VectorXd& y);
  void find_particle_contacts(const VectorXd& y, double h, double bounce_speed);
  double material_of(int body, bool restitution) const;
  Vec3 position(const VectorXd& y, int body) const;
  Vec3 velocity_at(int body, const Vec3& r) const;
  void apply(int body, const Vec3& r, const Vec3& impulse, double sign);
  void solve_positions(VectorXd& y);
  void find_patches(const VectorXd& y);

  const Model& model_;
  int plane_count_ = 0;
  int body_count_ = 0;
  std::vector<int> spheres_;  ///< particles with radius > 0 (solver bodies body_count_ + index)
  std::vector<double> inv_mass_;  ///< per solver body: bodies, then every particle
  // Per solver body (bodies, then particles: identity rotation, zero inverse inertia), for one solve.
  std::vector<Eigen::Matrix3d> rotation_, inv_inertia_;
  Matrix3Xd velocity_, omega_;
  Matrix3Xd lo_, hi_;
  std::vector<ShapePose> poses_;
  BroadPhase broad_phase_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::pair<int, int>> joined_;  ///< body pairs (a < b) held by a joint, sorted
  bool joined(int a, int b) const {
    return !joined_.empty() && std::binary_search(joined_.begin(), joined_.end(), std::pair<int, int>(std::minmax(a, b)));
  }
  std::vector<SolverContact> contacts_, previous_;
  /// Per contact, for the sweeps: levers' cross products with n, t1, t2 and
  /// their images under the world inverse inertia, per body end (a: zero for a plane).
  struct Row {
    int a = -1, b = -1;
    double ma = 0.0, mb = 0.0;
    Vec3 rna = Vec3::Zero(), ina = Vec3::Zero();
    Vec3 rnb, inb;
  };
  std::vector<Row> rows_;
  /// The friction of the points [begin, end) of one pair with one normal (a
  /// face's manifold, or a single point): two tangent rows at their centroid,
  /// one twisting row about the normal, two rolling rows (find_patches()).
  /// One body's terms in a patch's rows, r the lever from its centre of mass
  /// to the patch centre.
  struct PatchSide {
    double m = 0.0;  ///< inverse mass
    Vec3 rt1 = Vec3::Zero(), rt2 = Vec3::Zero();  ///< r x t1, r x t2
    Vec3 it1 = Vec3::Zero(), it2 = Vec3::Zero();  ///< I^-1 (r x t1), I^-1 (r x t2)
    Vec3 in = Vec3::Zero();                       ///< I^-1 n
    Vec3 ir1 = Vec3::Zero(), ir2 = Vec3::Zero();  ///< I^-1 t1, I^-1 t2
  };
  struct Patch {
    std::size_t begin = 0, end = 0;
    int a = -1, b = -1;
    double friction = 0.0;
    double radius = 0.0;  ///< [m] twisting friction lever: |J_tw| <= mu radius sum J_n
    Vec3 normal = Vec3::UnitZ(), t1 = Vec3::UnitX(), t2 = Vec3::UnitY();
    PatchSide sa, sb;  ///< the terms of body a (zero for a plane) and of body b
    Eigen::Matrix2d tangent_mass = Eigen::Matrix2d::Zero();  ///< inverse of the tangent block of K at the centre
    double twist_mass = 0.0;       ///< 1 / (n (I_a^-1 + I_b^-1) n)
    Vec3 impulse = Vec3::Zero();   ///< [N s] accumulated tangent impulse on b
    double twist = 0.0;            ///< [N m s] accumulated twisting impulse on b about n
    double rolling = 0.0, torsional = 0.0;  ///< [m] rolling_friction, torsional_friction of the pair
    Eigen::Matrix2d roll_mass = Eigen::Matrix2d::Zero();  ///< inverse of t^T (I_a^-1 + I_b^-1) t
    Eigen::Vector2d roll = Eigen::Vector2d::Zero();       ///< [N m s] accumulated rolling impulse on b (t1, t2)
  };
  double angular_friction(int a, int b, const std::vector<double>& values) const;
  PatchSide patch_side(const Patch& patch, std::size_t body, const Vec3& lever) const;
  void solve_patch(Patch& patch);
  std::vector<Patch> patches_;
  std::vector<int> patch_of_;  ///< per contact: its patch, or -1 (a single point)
  std::vector<char> pushed_;  ///< per body: took a contact impulse in this solve
  std::vector<double> impact_;  ///< per body: earliest time of impact of its bounces (fraction of the step)
};

}  // namespace physim::collision
