#pragma once
/// Contacts of position-based steps: planes and particle spheres as inequality
/// constraints inside the projection, instead of the
/// event-based pass of sim/collision_events, which needs a smooth trajectory
/// between steps that a projection does not have.
///
/// Per substep h (x the substep's start, p the predicted positions):
///   begin_substep: pair candidates, once, from boxes around x and p grown by
///     the radius and a margin (the largest predicted move of the substep):
///     sphere-sphere pairs from the broad-phase grid (in its deterministic
///     order), then every radius-0 point against every sphere's box (by point,
///     then sphere: O(points x spheres), cheap for cloth over a few balls);
///   project (after every distance sweep, compliance 0: hard contact):
///     pairs, serially in candidate order: C = |p_a - p_b| - (r_a + r_b) >= 0,
///       corrected only when violated, mass-weighted (w the inverse masses; a
///       fixed particle, w = 0, never moves); pairs of two radius-0 points do
///       not collide;
///     planes, per particle (split across threads: particles are independent),
///       in plane order: C = n.(p - q) - r >= 0, only when violated, for a
///       finite rectangle only when the foot of p lies on it and the substep
///       started with the centre in front of it; fixed particles ignore planes;
///     Coulomb friction right after each normal correction d > 0 (Macklin et
///       al. 2014, "Unified particle physics for real-time applications", eq.
///       24; Müller et al. 2020, "Detailed rigid body simulation with extended
///       position based dynamics", 3.5): the tangential part dt of the motion
///       over the substep (relative motion for a pair) is cancelled when
///       |dt| <= mu d (static), else shortened by mu d (kinetic), the same mu
///       for both as the impulse response (collision/impulse.hpp). Over a
///       substep this takes mu g h of speed from a particle sliding on a floor,
///       the Coulomb deceleration;
///   correct_velocities (after the velocity update v = (p - x)/h): for every
///     contact corrected in the substep, the normal velocity becomes
///     -e vbar_n when the approach speed before the substep, -vbar_n, exceeds
///     collisions.resting_speed, else 0 (Müller et al. 2020, 3.6): bounces keep
///     e of their speed, resting contacts do not jitter. Pairs split the change
///     of their relative normal velocity by w_a/(w_a + w_b), w_b/(w_a + w_b).
/// Restitution and friction: the plane's own values against planes (as the
/// event pass does), the mixing rule of collision/impulse.hpp for pairs.
/// Results do not depend on the thread count (tested).
#include <cstdint>
#include <utility>
#include <vector>

#include "physim/collision/broad_phase.hpp"
#include "physim/core/thread_pool.hpp"
#include "physim/model/model.hpp"

namespace physim::pbd {

class ContactProjector {
 public:
  /// Plane work is split across threads from this many particles on (below, the
  /// calling thread does it: the split costs more than it saves). No bit depends on it.
  static constexpr int kDefaultParallelMinimum = 4096;

  /// `pool` may be null (serial) and must outlive the projector. A Model
  /// without `collisions` gives an inactive projector.
  ContactProjector(const Model& model, ThreadPool* pool, int parallel_minimum = kDefaultParallelMinimum);

  /// Whether there is anything to project (planes, or spheres that can meet).
  bool active() const { return active_; }

  /// Per substep, before the sweeps: `x_start` the substep's start, `p` the prediction.
  void begin_substep(const double* x_start, const double* p);
  /// One pass over the contacts (call after each distance sweep).
  void project(const double* x_start, double* p);
  /// Restitution pass; `v_start` the velocities before the substep, `y` = [x; v].
  void correct_velocities(const double* v_start, double* y);

  /// Contacts with gap <= the contact slop in positions x (3 N): particle-plane
  /// and sphere pairs (among the last substep's candidates), for the output.
  int contact_count(const double* x) const;

 private:
  void project_planes(int begin, int end, const double* x_start, double* p);
  void project_pairs(const double* x_start, double* p);

  bool active_ = false;
  ThreadPool* pool_;
  int parallel_minimum_;
  int n_ = 0;
  double resting_speed_ = 0.0;
  std::vector<Plane> planes_;
  std::vector<double> inv_mass_, radius_, restitution_, friction_;
  bool pairs_enabled_ = false;  ///< some particle has a radius and another can meet it
  std::vector<int> collidable_;  ///< particles with a radius: the grid's boxes (box index -> particle)
  std::vector<int> points_;      ///< particles without one, tested against each sphere's box

  // Per-substep scratch, sized once.
  std::vector<std::uint8_t> plane_hit_;  ///< [particle * planes + plane]: corrected this substep
  std::vector<std::uint8_t> plane_front_;  ///< [particle * planes + plane]: started in front (finite planes)
  collision::BroadPhase broad_phase_;
  Matrix3Xd lo_, hi_;                ///< per particle: the substep's box
  Matrix3Xd sphere_lo_, sphere_hi_;  ///< the spheres' boxes, for the grid
  std::vector<std::pair<int, int>> candidates_;  ///< particle pairs (a < b)
  std::vector<double> pair_e_, pair_mu_;
  std::vector<std::uint8_t> pair_hit_;
};

}  // namespace physim::pbd
