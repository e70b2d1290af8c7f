#pragma once
/// The three scalar functions joints are built from (model/joint_set.hpp), with
/// their rows on (v_a, omega_a | v_b, omega_b) and J' q' (the part of C'' that
/// does not depend on the accelerations):
///
///   point   C = p_a - p_b . e_k      J = [e_k, r_a x e_k | -e_k, -r_b x e_k]
///           J'q' = (w_a x (w_a x r_a) - w_b x (w_b x r_b)) . e_k
///   angle   C = u . w   (u = A_i, w = B_j)
///           C' = (w_a - w_b) . (u x w)      J = [0, u x w | 0, -(u x w)]
///           J'q' = (w_a x (w_a x u)) . w + 2 (w_a x u) . (w_b x w) + u . (w_b x (w_b x w))
///   offset  C = d . w   (d = p_a - p_b, w = B_j)
///           J = [w, r_a x w | -w, -(p_a - x_b) x w]
///           J'q' = (w_a x (w_a x r_a) - w_b x (w_b x r_b)) . w + 2 d' . (w_b x w) + d . (w_b x (w_b x w))
/// with r = p - x the lever arms and w_a, w_b the angular velocities (world end:
/// R = I, everything at rest, the b block unused).
#include "physim/constraints/constraint_rows.hpp"
#include "physim/model/joint_set.hpp"

namespace physim::constraints {

/// One joint at a state: its two anchor points, the bodies' centres, velocities
/// and angular velocities, and the world frames A = R_a F_a, B = R_b F_b.
struct JointPose {
  Vec3 pa, pb;            ///< anchor points [m]
  Vec3 va, vb;            ///< their velocities [m/s]
  Vec3 ra, rb;            ///< lever arms p - x [m]
  Vec3 wa, wb;            ///< angular velocities [rad/s]
  Vec3 xb;                ///< centre of body b (world end: 0) [m]
  Eigen::Matrix3d A, B;   ///< world frames (columns e0, e1, e2)
};

inline JointPose joint_pose(const JointSet& joints, Index k, const KinematicView& s) {
  const auto u = static_cast<std::size_t>(k);
  const BodyKinematics& b = *s.bodies;
  JointPose p;
  auto end = [&](int body, const Vec3& anchor, const Eigen::Matrix3d& frame, Vec3& point, Vec3& velocity, Vec3& lever,
                 Vec3& omega, Vec3& centre, Eigen::Matrix3d& world) {
    if (body < 0) {
      point = anchor;
      velocity = lever = omega = centre = Vec3::Zero();
      world = frame;
      return;
    }
    const Eigen::Matrix3d& r = (*b.rotation)[static_cast<std::size_t>(body)];
    centre = b.x.col(body);
    lever = r * anchor;
    omega = b.omega.col(body);
    point = centre + lever;
    velocity = b.v.col(body) + omega.cross(lever);
    world = r * frame;
  };
  Vec3 xa;
  end(joints.body_a[u], joints.anchor_a[u], joints.frame_a[u], p.pa, p.va, p.ra, p.wa, xa, p.A);
  end(joints.body_b[u], joints.anchor_b[u], joints.frame_b[u], p.pb, p.vb, p.rb, p.wb, p.xb, p.B);
  return p;
}

/// Rows r, r+1, r+2: p_a - p_b = 0 along the world axes.
inline void point_rows(const JointPose& p, Index r, RowValues& rows) {
  const Vec3 centripetal = p.wa.cross(p.wa.cross(p.ra)) - p.wb.cross(p.wb.cross(p.rb));
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 e = Vec3::Unit(axis);
    rows.ja.col(r + axis) = e;
    rows.jb.col(r + axis) = -e;
    rows.ra.col(r + axis) = p.ra.cross(e);
    rows.rb.col(r + axis) = -p.rb.cross(e);
    rows.c[r + axis] = p.pa[axis] - p.pb[axis];
    rows.c_dot[r + axis] = p.va[axis] - p.vb[axis];
    rows.jdot_qdot[r + axis] = centripetal[axis];
  }
}

/// Row r: A_i . B_j = 0.
inline void angle_row(const JointPose& p, int i, int j, Index r, RowValues& rows) {
  const Vec3 u = p.A.col(i);
  const Vec3 w = p.B.col(j);
  const Vec3 n = u.cross(w);
  rows.ja.col(r).setZero();
  rows.jb.col(r).setZero();
  rows.ra.col(r) = n;
  rows.rb.col(r) = -n;
  rows.c[r] = u.dot(w);
  rows.c_dot[r] = (p.wa - p.wb).dot(n);
  rows.jdot_qdot[r] = p.wa.cross(p.wa.cross(u)).dot(w) + 2.0 * p.wa.cross(u).dot(p.wb.cross(w)) +
                      u.dot(p.wb.cross(p.wb.cross(w)));
}

/// Row r: (p_a - p_b) . B_j = 0.
inline void offset_row(const JointPose& p, int j, Index r, RowValues& rows) {
  const Vec3 w = p.B.col(j);
  const Vec3 d = p.pa - p.pb;
  const Vec3 d_dot = p.va - p.vb;
  rows.ja.col(r) = w;
  rows.jb.col(r) = -w;
  rows.ra.col(r) = p.ra.cross(w);
  rows.rb.col(r) = -(p.pa - p.xb).cross(w);
  rows.c[r] = d.dot(w);
  rows.c_dot[r] = d_dot.dot(w) + d.dot(p.wb.cross(w));
  rows.jdot_qdot[r] = (p.wa.cross(p.wa.cross(p.ra)) - p.wb.cross(p.wb.cross(p.rb))).dot(w) +
                      2.0 * d_dot.dot(p.wb.cross(w)) + d.dot(p.wb.cross(p.wb.cross(w)));
}

}  // namespace physim::constraints
