#pragma once
/// Quaternion kinematics of rigid bodies (Baraff's course notes, section 4).
/// In the state, an orientation is 4 numbers (w, x, y, z): the unit quaternion
/// that rotates body-frame vectors into the world frame, x_world = R(q) x_body.
#include "physim/core/types.hpp"

namespace physim::rigid {

using Matrix3d = Eigen::Matrix3d;
using Vec4 = Eigen::Vector4d;

/// The Eigen quaternion of the 4 stored numbers (w, x, y, z), normalised: a
/// state between renormalisations (or inside a Runge-Kutta stage) is off the
/// unit sphere by the integration error, and every rotation is taken from the
/// nearest unit quaternion. A zero quaternion gives the identity.
inline Eigen::Quaterniond unit_quaternion(const Vec4& wxyz) {
  const double norm = wxyz.norm();
  if (!(norm > 0.0)) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(wxyz[0] / norm, wxyz[1] / norm, wxyz[2] / norm, wxyz[3] / norm);
}

inline Vec4 to_wxyz(const Eigen::Quaterniond& q) { return Vec4(q.w(), q.x(), q.y(), q.z()); }

/// q' = 1/2 omega (x) q for the angular velocity omega [rad/s] in the world frame,
/// with (0, omega) (x) (w, v) = (-omega.v, w omega + omega x v).
inline Vec4 quaternion_rate(const Eigen::Quaterniond& q, const Vec3& omega) {
  const Vec3 v = q.vec();
  const Vec3 dv = 0.5 * (q.w() * omega + omega.cross(v));
  return Vec4(-0.5 * omega.dot(v), dv[0], dv[1], dv[2]);
}

/// The world-frame inverse inertia R I_body^-1 R^T.
inline Matrix3d world_inverse_inertia(const Matrix3d& rotation, const Matrix3d& inv_inertia_body) {
  return rotation * inv_inertia_body * rotation.transpose();
}

/// Exact rotation by angle |omega| h about omega (the exponential map), for tests
/// and analytic references: q(t + h) = exp(h omega / 2) q(t) for constant omega.
inline Eigen::Quaterniond rotate_by(const Eigen::Quaterniond& q, const Vec3& omega, double h) {
  const double angle = omega.norm() * h;
  if (angle == 0.0) return q;
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized())) * q;
}

}  // namespace physim::rigid
