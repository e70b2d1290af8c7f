#pragma once
/// Keyframed motion (`motion: {keyframes: [{t, position, orientation}],
/// interpolation: linear | cubic, loop}`): a pose that is a function of time,
/// with its velocity and angular velocity the exact derivatives of the
/// interpolant (what a contact must see as the surface's velocity).
///
/// Position. `linear`: straight segments, velocity constant on each. `cubic`:
/// a Hermite cubic per segment with the tangents of a non-uniform Catmull-Rom
/// spline, m_k = (p_{k+1} - p_{k-1}) / (t_{k+1} - t_{k-1}) inside and the
/// one-sided difference at the ends (so two keys give the straight line at
/// constant speed); the curve passes every key and its velocity is continuous
/// at the keys (C^1). With `loop` the neighbours wrap round (the last key
/// must repeat the first pose), so the velocity is continuous at the wrap too.
/// Orientation. In both modes the spherical linear interpolation of the keys'
/// unit quaternions (the shorter way), whose angular velocity is constant on
/// each segment: omega = theta u / (t_{k+1} - t_k) for q_{k+1} q_k^-1 = exp(theta u / 2).
/// Before t_first and from t_last on the motion holds the end pose at rest
/// (at t_first itself it already moves), unless it loops, when time is taken
/// modulo t_last - t_first.
#include <cmath>
#include <vector>

#include "physim/core/types.hpp"

namespace physim {

struct Keyframe {
  double t = 0.0;                                                ///< [s], strictly increasing
  Vec3 position = Vec3::Zero();                                  ///< [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< unit, body to world
};

/// The pose and its derivatives at one time.
struct MotionSample {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Vec3 velocity = Vec3::Zero();          ///< [m/s] d position / dt
  Vec3 angular_velocity = Vec3::Zero();  ///< [rad/s] world frame
};

struct KeyframeMotion {
  std::vector<Keyframe> keys;  ///< at least one, times strictly increasing
  bool cubic = false;
  bool loop = false;

  /// The pose at time t.
  MotionSample at(double t) const {
    MotionSample s;
    const std::size_t n = keys.size();
    if (n == 0) return s;
    if (n == 1) {
      s.position = keys[0].position;
      s.orientation = keys[0].orientation;
      return s;
    }
    const double t0 = keys.front().t, t1 = keys.back().t;
    if (loop) {
      const double period = t1 - t0;
      t = t0 + (t - t0) - std::floor((t - t0) / period) * period;
      if (t > t1) t = t1;  // rounding of the modulo
    } else if (t < t0 || t >= t1) {
      const Keyframe& end = t < t0 ? keys.front() : keys.back();
      s.position = end.position;
      s.orientation = end.orientation;
      return s;
    }
    // The segment [keys[k].t, keys[k + 1].t] holding t (the last one for t = t1).
    std::size_t k = 0;
    while (k + 2 < n && t >= keys[k + 1].t) ++k;
    const Keyframe& a = keys[k];
    const Keyframe& b = keys[k + 1];
    const double h = b.t - a.t;
    const double u = (t - a.t) / h;
    if (cubic) {
      const Vec3 ma = tangent(k), mb = tangent(k + 1);
      // Hermite basis and its derivative in u.
      const double u2 = u * u, u3 = u2 * u;
      const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
      const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
      s.position = h00 * a.position + h10 * h * ma + h01 * b.position + h11 * h * mb;
      s.velocity = (d00 * a.position + d01 * b.position) / h + d10 * ma + d11 * mb;
    } else {
      s.position = a.position + u * (b.position - a.position);
      s.velocity = (b.position - a.position) / h;
    }
    // Slerp the shorter way: q(u) = exp(u theta n / 2) q_a with q_b q_a^-1 = exp(theta n / 2).
    Eigen::Quaterniond relative = b.orientation * a.orientation.conjugate();
    if (relative.w() < 0.0) relative.coeffs() = -relative.coeffs();
    const Eigen::AngleAxisd rotation(relative);
    const Vec3 axis_angle = rotation.angle() * rotation.axis();
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(u * rotation.angle(), rotation.axis())) * a.orientation;
    s.angular_velocity = axis_angle / h;
    return s;
  }

  /// The Catmull-Rom tangent at key k (one-sided at the ends unless looping).
  Vec3 tangent(std::size_t k) const {
    const std::size_t n = keys.size();
    if (loop && (k == 0 || k == n - 1)) {
      // Neighbours across the wrap: keys[n - 2] before the first (= last) key, keys[1] after it.
      const double span = (keys[n - 1].t - keys[n - 2].t) + (keys[1].t - keys[0].t);
      return (keys[1].position - keys[n - 2].position) / span;
    }
    if (k == 0) return (keys[1].position - keys[0].position) / (keys[1].t - keys[0].t);
    if (k == n - 1) return (keys[n - 1].position - keys[n - 2].position) / (keys[n - 1].t - keys[n - 2].t);
    return (keys[k + 1].position - keys[k - 1].position) / (keys[k + 1].t - keys[k - 1].t);
  }
};

}  // namespace physim
