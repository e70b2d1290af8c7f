// output::rotation_vector(): the orientation the trajectory stores as
// /particles/rigid_bodies/rotation_vector (axis times angle), against the
// quaternion of a known axis and angle.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "physim/output/trajectory_writer.hpp"

using namespace physim;

namespace {

Eigen::Vector4d wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace

TEST_CASE("rotation_vector is axis times angle for q and -q, from 0 to pi", "[output]") {
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  const double pi = std::numbers::pi;
  // The angle 2 atan2(|v|, w) of a quaternion built from (angle, axis) in double
  // carries a few ulps of the quaternion's rounding: 4e-16 absolute near pi
  // (|v| ~ 1, w ~ 0), 1 ulp relative near 0 (the series branch, 2 v / w).
  for (const double angle : {0.0, 1e-12, 1e-9, 1e-7, 0.3, 2.0, pi - 1e-9, pi}) {
    INFO("angle " << angle);
    const Eigen::Vector4d q = wxyz(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)));
    const Vec3 expected = angle * axis;
    const double tolerance = 1e-15 * std::max(angle, 1.0) + 4e-16;
    CHECK((output::rotation_vector(q) - expected).norm() <= tolerance);
    // -q is the same rotation: the same vector (|r| <= pi), not the 2 pi - angle one.
    if (angle < pi) CHECK((output::rotation_vector(-q) - expected).norm() <= tolerance);
  }
  // At exactly pi, q and -q give r and -r: both the same rotation, |r| = pi.
  const Eigen::Vector4d half_turn(0.0, axis.x(), axis.y(), axis.z());
  CHECK(output::rotation_vector(half_turn).norm() == Approx(pi).epsilon(1e-15));
  CHECK(output::rotation_vector(Eigen::Vector4d(1, 0, 0, 0)) == Vec3::Zero());
}
