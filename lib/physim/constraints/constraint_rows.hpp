#pragma once
/// Scalar constraint rows: the common currency of the constraint kinds and the
/// solver. A row i has C_i(q), its gradient over the position coordinates (at
/// most two nonzero 3-blocks, for particles a_i and b_i), C'_i = J_i q' and the
/// term (J' q')_i of C''_i = J_i q'' + (J' q')_i.
#include <vector>

#include "physim/core/types.hpp"
#include "physim/state/state.hpp"

namespace physim::constraints {

/// Which ends each row touches; fixed for a Model. An end index below the
/// particle count N is a particle; N + k is rigid body k, whose rows also have
/// an angular part (RowValues::ra, rb) acting on its angular velocity.
struct RowTopology {
  std::vector<int> a;       ///< first end of each row (particle, or N + body)
  std::vector<int> b;       ///< second end, or -1
  std::vector<int> source;  ///< the scene constraint the row belongs to
  Index size() const { return static_cast<Index>(a.size()); }
  void add(int first, int second, int scene_index) {
    a.push_back(first);
    b.push_back(second);
    source.push_back(scene_index);
  }
};

/// The rows' values at one state, sized once.
struct RowValues {
  Matrix3Xd ja;        ///< dC_i/dx_a [1], 3 x m
  Matrix3Xd jb;        ///< dC_i/dx_b [1], 3 x m (zero when b = -1)
  Matrix3Xd ra;        ///< body end a: dC'_i/d omega_a = r_a x n_i [m], 3 x m (zero for particles)
  Matrix3Xd rb;        ///< body end b: dC'_i/d omega_b [m], 3 x m
  VectorXd c;          ///< C [m]
  VectorXd c_dot;      ///< C' = J q' [m/s]
  VectorXd jdot_qdot;  ///< J' q' [m/s^2]

  void resize(Index rows) {
    ja.setZero(3, rows);
    jb.setZero(3, rows);
    ra.setZero(3, rows);
    rb.setZero(3, rows);
    c.setZero(rows);
    c_dot.setZero(rows);
    jdot_qdot.setZero(rows);
  }
};

/// The rigid bodies seen by the kinds (scenes/README.md "Constraints", body attachments):
/// centres of mass, velocities, angular velocities and angular momenta, 3 x B,
/// and the rotations R(q / |q|).
struct BodyKinematics {
  ConstPoints x;      ///< [m]
  ConstPoints v;      ///< [m/s]
  ConstPoints omega;  ///< [rad/s] world frame
  ConstPoints L;      ///< [kg m^2/s] world frame
  const std::vector<Eigen::Matrix3d>* rotation = nullptr;
};

/// The state seen by the kinds: particle positions [m] and velocities [m/s],
/// 3 x N, and the bodies (null when no constraint has a body end).
struct KinematicView {
  ConstPoints x;
  ConstPoints v;
  const BodyKinematics* bodies = nullptr;
};

/// One end of a row at a state: world point, its velocity, the lever arm
/// r = point - centre of mass and the body's angular velocity (both zero for a
/// particle). A body point moves with v + omega x r.
struct EndState {
  Vec3 point;
  Vec3 velocity;
  Vec3 lever;
  Vec3 omega;
};

/// A particle (body < 0) or the body-frame `anchor` of body `body`.
inline EndState end_state(const KinematicView& s, int particle, int body, const Vec3& anchor) {
  if (body < 0) return {s.x.col(particle), s.v.col(particle), Vec3::Zero(), Vec3::Zero()};
  const BodyKinematics& b = *s.bodies;
  const Vec3 lever = (*b.rotation)[static_cast<std::size_t>(body)] * anchor;
  const Vec3 omega = b.omega.col(body);
  return {b.x.col(body) + lever, b.v.col(body) + omega.cross(lever), lever, omega};
}

/// Element u of an optional per-constraint vector (empty: all particles).
inline int body_or_none(const std::vector<int>& body, std::size_t u) { return u < body.size() ? body[u] : -1; }
inline Vec3 anchor_or_zero(const std::vector<Vec3>& anchor, std::size_t u) {
  return u < anchor.size() ? anchor[u] : Vec3::Zero();
}

}  // namespace physim::constraints
