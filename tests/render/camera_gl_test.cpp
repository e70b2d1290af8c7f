// The camera math against hand-derived pinhole projections.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "physim/render/camera.hpp"

using namespace physim;
using namespace physim::render;

namespace {

/// Round-off in a 4x4 projection of coordinates of order 10, in pixels of a 100 px image.
constexpr double kPixelRoundOff = 1.0e-9;

}  // namespace

TEST_CASE("a point projects where the pinhole formula puts it", "[render]") {
  // Camera on -y looking at the origin, z up: a point (x, 0, z) at depth d = 10
  // lands at ndc (f x / (a d), f z / d) with f = 1/tan(fov/2), a = w/h.
  CameraDesc desc;
  desc.eye = Vec3(0.0, -10.0, 0.0);
  desc.target = Vec3::Zero();
  desc.fov_deg = 40.0;
  const int w = 96, h = 64;
  const double aspect = static_cast<double>(w) / h;
  const Camera camera(desc, aspect, 0.1, 100.0);
  const double f = 1.0 / std::tan(20.0 * std::numbers::pi / 180.0);
  for (const Vec3& p : {Vec3(1.5, 0.0, 0.8), Vec3(-2.0, 0.0, -1.0), Vec3(0.0, 0.0, 0.0)}) {
    const Eigen::Vector2d pixel = camera.to_pixel(p, w, h);
    CHECK(pixel.x() == Approx(0.5 * w * (1.0 + f * p.x() / (aspect * 10.0))).margin(kPixelRoundOff));
    CHECK(pixel.y() == Approx(0.5 * h * (1.0 - f * p.z() / 10.0)).margin(kPixelRoundOff));
  }
  // Depth: the near plane maps to -1, the far plane to +1 in ndc.
  const Eigen::Vector4d near = camera.projection() * camera.view() * Eigen::Vector4d(0, -9.9, 0, 1);
  const Eigen::Vector4d far = camera.projection() * camera.view() * Eigen::Vector4d(0, 90.0, 0, 1);
  CHECK(near.z() / near.w() == Approx(-1.0).margin(1e-12));
  CHECK(far.z() / far.w() == Approx(1.0).margin(1e-12));
}

TEST_CASE("the camera basis is orthonormal and right-handed", "[render]") {
  CameraDesc desc;
  desc.eye = Vec3(3.0, -4.0, 2.0);
  desc.target = Vec3(0.5, 0.2, 0.1);
  desc.up = Vec3(0.1, 0.0, 2.0);  // not unit, not perpendicular to the line of sight
  const Camera camera(desc, 1.0, 0.1, 10.0);
  CHECK(camera.forward().dot(camera.right()) == Approx(0.0).margin(1e-15));
  CHECK(camera.forward().dot(camera.up()) == Approx(0.0).margin(1e-15));
  CHECK(camera.right().cross(camera.up()).isApprox(-camera.forward(), 1e-15));
  // The view maps the eye to the origin and the target onto -z at its distance.
  const Eigen::Vector4d t = camera.view() * desc.target.homogeneous();
  CHECK(t.head<2>().norm() == Approx(0.0).margin(1e-14));
  CHECK(t.z() == Approx(-(desc.target - desc.eye).norm()).epsilon(1e-14));
  CHECK((camera.view() * desc.eye.homogeneous()).head<3>().norm() == Approx(0.0).margin(1e-14));
}

TEST_CASE("the automatic camera fits the bounding sphere in the narrower field of view", "[render]") {
  Bounds bounds;
  bounds.add(Vec3(-1.0, 0.0, 0.0), 0.1);
  bounds.add(Vec3(3.0, 2.0, 1.0), 0.2);
  for (const double aspect : {0.5, 1.0, 16.0 / 9.0}) {
    const CameraDesc desc = auto_camera(bounds, 40.0, Vec3::UnitZ(), aspect);
    const double distance = (desc.eye - desc.target).norm();
    const double half_v = 20.0 * std::numbers::pi / 180.0;
    const double half_h = std::atan(std::tan(half_v) * aspect);
    // asin(R / D) is the sphere's angular radius; the rule makes it (1 - margin) min(half fov).
    CHECK(std::asin(bounds.radius() / distance) ==
          Approx((1.0 - kAutoMargin) * std::min(half_v, half_h)).epsilon(1e-12));
    CHECK(desc.target.isApprox(bounds.center(), 1e-15));
    CHECK((desc.eye - desc.target).normalized().isApprox(kAutoViewDirection, 1e-12));
    // Every corner of the box lands inside the image.
    const Camera camera(desc, aspect, 0.01, 100.0);
    const int h = 100, w = static_cast<int>(100 * aspect);
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p((corner & 1) ? bounds.max.x() : bounds.min.x(), (corner & 2) ? bounds.max.y() : bounds.min.y(),
                   (corner & 4) ? bounds.max.z() : bounds.min.z());
      const Eigen::Vector2d pixel = camera.to_pixel(p, w, h);
      CHECK(pixel.x() > 0.0);
      CHECK(pixel.x() < w);
      CHECK(pixel.y() > 0.0);
      CHECK(pixel.y() < h);
    }
  }
}

TEST_CASE("a scene without extent is framed as a sphere of the default radius", "[render]") {
  Bounds empty;
  CHECK(empty.radius() == Bounds::kDefaultRadius);
  Bounds point;
  point.add(Vec3(5.0, 5.0, 5.0));
  CHECK(point.radius() == Bounds::kDefaultRadius);
  CHECK(point.center() == Vec3(5.0, 5.0, 5.0));
  // The automatic camera for another up turns with it.
  const CameraDesc y_up = auto_camera(point, 40.0, Vec3::UnitY(), 1.0);
  const Vec3 direction = (y_up.eye - y_up.target).normalized();
  CHECK(direction.dot(Vec3::UnitY()) == Approx(kAutoViewDirection.z()).epsilon(1e-12));
}
