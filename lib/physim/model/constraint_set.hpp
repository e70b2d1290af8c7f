#pragma once
/// Constraint definitions held by the Model (Witkin & Baraff, "Constrained
/// dynamics"): implicit constraints C(q) = 0 whose forces Q_c = J^T lambda are
/// deduced at every derivative evaluation (constraints/constraint_solver.hpp).
///
/// Each kind is a structure-of-arrays set, and each kind's C, its Jacobian J
/// and J-dot q-dot live in its own file (pin_, distance_, circle_,
/// plane_constraint.hpp in constraints/). Every constraint row touches at most two particles.
/// The particle kinds write C as a length [m] (joint angle rows: [1]):
///   pin       C = x - p                                   (3 rows)
///   distance  C = (|x_a - x_b|^2 - L^2) / (2 L)            (1 row; = |d| - L to first order)
///   circle    C = (n . (x - c), (|x - c|^2 - R^2) / (2 R))   (2 rows: plane of the wire, sphere)
///   plane     C = n . (x - p)                              (1 row)
/// The quadratic forms (rather than |d| - L) are smooth everywhere, including
/// d = 0, and make J-dot q-dot a plain |v|^2 / L.
#include <string>
#include <vector>

#include "physim/core/types.hpp"
#include "physim/model/joint_set.hpp"

namespace physim::constraints {

/// Particles held at fixed points: C = x - p (3 rows each).
struct PinSet {
  std::vector<int> particle;
  std::vector<Vec3> point;   ///< p [m]
  std::vector<int> source;   ///< index in the scene's constraints list (cold, for messages)
  /// Body attachments (empty, or one per pin): body >= 0 pins the body-frame
  /// point `anchor` of that body instead of the particle: C = x + R anchor - p.
  std::vector<int> body;
  std::vector<Vec3> anchor;  ///< [m] body frame
  /// Joints (empty, or one per pin): instead of the world point p, the end is
  /// held at a second end, particle `other` (>= 0) or the point `other_anchor`
  /// of body `other_body` (>= 0): C = p_a - p_b, a ball joint between bodies.
  std::vector<int> other, other_body;
  std::vector<Vec3> other_anchor;  ///< [m] body frame
  Index size() const { return static_cast<Index>(particle.size()); }
};

/// Rigid rods between two particles, or from a particle to a fixed point
/// (b = -1, anchor used): C = (|x_a - x_b|^2 - L^2) / (2 L).
struct DistanceSet {
  std::vector<int> a;
  std::vector<int> b;            ///< -1: to `anchor`
  std::vector<Vec3> anchor;      ///< [m] fixed end when b = -1
  std::vector<double> length;    ///< L [m] > 0
  std::vector<int> source;
  /// Body attachments (empty, or one per rod): body_a >= 0 replaces particle a
  /// by the body-frame point anchor_a of that body (same for b; b = -1 with
  /// body_b < 0 is still the fixed `anchor`).
  std::vector<int> body_a, body_b;
  std::vector<Vec3> anchor_a, anchor_b;  ///< [m] body frame
  Index size() const { return static_cast<Index>(a.size()); }
};

/// Beads on circular wires of centre c, unit axis n, radius R:
/// C = (n . (x - c), (|x - c|^2 - R^2) / (2 R)).
struct CircleSet {
  std::vector<int> particle;
  std::vector<Vec3> center;    ///< c [m]
  std::vector<Vec3> axis;      ///< n, unit
  std::vector<double> radius;  ///< R [m] > 0
  std::vector<int> source;
  Index size() const { return static_cast<Index>(particle.size()); }
};

/// Particles sliding on planes through p with unit normal n: C = n . (x - p).
struct PlaneSet {
  std::vector<int> particle;
  std::vector<Vec3> point;   ///< p [m]
  std::vector<Vec3> normal;  ///< n, unit
  std::vector<int> source;
  Index size() const { return static_cast<Index>(particle.size()); }
};

/// Baumgarte-style feedback added to the constraint equation:
/// C'' = -stiffness C - damping C' instead of C'' = 0.
struct Feedback {
  double stiffness = 100.0;  ///< k_s [1/s^2]
  double damping = 20.0;     ///< k_d [1/s]
};

/// Everything the Model knows about constraints.
struct ConstraintSet {
  PinSet pins;
  DistanceSet distances;
  CircleSet circles;
  PlaneSet planes;
  JointSet joints;  ///< between rigid bodies (model/joint_set.hpp); rows after the planes'
  Feedback feedback;
  bool projection = false;  ///< project onto C = 0, C' = 0 after every accepted step
  std::vector<std::string> labels;  ///< per scene constraint, e.g. "constraints[2] (distance a-b)"

  /// True when some constraint end is a rigid-body point.
  bool has_body_ends() const {
    auto any = [](const std::vector<int>& v) {
      for (int b : v) {
        if (b >= 0) return true;
      }
      return false;
    };
    return joints.size() > 0 || any(pins.body) || any(pins.other_body) || any(distances.body_a) ||
           any(distances.body_b);
  }
  bool empty() const {
    return pins.size() + distances.size() + circles.size() + planes.size() + joints.size() == 0;
  }
  /// Scalar constraint rows: 3 per pin, 1 per distance, 2 per circle, 1 per plane,
  /// and the joints' (JointSet::row_count()).
  Index row_count() const {
    return 3 * pins.size() + distances.size() + 2 * circles.size() + planes.size() + joints.row_count();
  }
};

}  // namespace physim::constraints
