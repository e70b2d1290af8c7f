// Narrow phase between rigid bodies (collision/body_narrow_phase.hpp) against
// hand-computed configurations: points, normals, depths and feature ids.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "physim/collision/body_narrow_phase.hpp"

namespace physim::collision {
namespace {

// Geometry here is exact to a few ulps of metre-sized numbers: 1e-12 m.
constexpr double kExact = 1e-12;

ShapePose make(BodyShape shape, const Vec3& size, const Vec3& x,
               const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  ShapePose p;
  p.shape = ShapeSize{shape, size};
  p.x = x;
  p.rotation = rotation;
  return p;
}

Eigen::Matrix3d about(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

TEST_CASE("sphere-sphere: depth, normal from A to B, point midway", "[rigid][narrow]") {
  const auto a = make(BodyShape::kSphere, Vec3(0.5, 0, 0), Vec3::Zero());
  const auto b = make(BodyShape::kSphere, Vec3(0.3, 0, 0), Vec3(0.0, 0.7, 0.0));
  std::array<ContactPoint, 4> out;
  REQUIRE(collide_shapes(a, b, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(0.1).margin(kExact));
  CHECK((out[0].normal - Vec3::UnitY()).norm() < kExact);
  // Surfaces at y = 0.5 (A) and 0.4 (B): midway 0.45.
  CHECK((out[0].position - Vec3(0, 0.45, 0)).norm() < kExact);
  // Swapped: same depth, opposite normal.
  REQUIRE(collide_shapes(b, a, 0.0, out.data()) == 1);
  CHECK((out[0].normal + Vec3::UnitY()).norm() < kExact);
  // Apart by 1 mm: nothing without a margin, a gap of 1 mm within a 2 mm margin.
  const auto far = make(BodyShape::kSphere, Vec3(0.3, 0, 0), Vec3(0.0, 0.801, 0.0));
  CHECK(collide_shapes(a, far, 0.0, out.data()) == 0);
  REQUIRE(collide_shapes(a, far, 2e-3, out.data()) == 1);
  CHECK(out[0].depth == Approx(-1e-3).margin(kExact));
}

TEST_CASE("sphere on a box face, edge and corner, and with its centre inside", "[rigid][narrow]") {
  const auto box = make(BodyShape::kBox, Vec3(2, 1, 0.5), Vec3::Zero());
  std::array<ContactPoint, 4> out;
  // Above the top face (z = 0.25), radius 0.1, centre at 0.34: depth 0.01, normal +z (box to sphere).
  const auto top = make(BodyShape::kSphere, Vec3(0.1, 0, 0), Vec3(0.3, 0.2, 0.34));
  REQUIRE(collide_shapes(box, top, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(0.01).margin(kExact));
  CHECK((out[0].normal - Vec3::UnitZ()).norm() < kExact);
  CHECK((out[0].position - Vec3(0.3, 0.2, 0.245)).norm() < kExact);
  // Sphere first: the normal flips.
  REQUIRE(collide_shapes(top, box, 0.0, out.data()) == 1);
  CHECK((out[0].normal + Vec3::UnitZ()).norm() < kExact);
  // Over the edge x = 1, z = 0.25 at 45 degrees: distance 0.09 from the edge.
  const double d = 0.09 / std::sqrt(2.0);
  const auto edge = make(BodyShape::kSphere, Vec3(0.1, 0, 0), Vec3(1 + d, 0, 0.25 + d));
  REQUIRE(collide_shapes(box, edge, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(0.01).margin(kExact));
  CHECK((out[0].normal - Vec3(1, 0, 1).normalized()).norm() < kExact);
  // Centre inside, nearest the top face (0.05 below it): depth r + 0.05.
  const auto inside = make(BodyShape::kSphere, Vec3(0.1, 0, 0), Vec3(0, 0, 0.2));
  REQUIRE(collide_shapes(box, inside, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(0.15).margin(kExact));
  CHECK((out[0].normal - Vec3::UnitZ()).norm() < kExact);
}

TEST_CASE("box resting face-on on a box: four points at the right depth", "[rigid][narrow]") {
  // A 1 m cube on a 2 x 2 x 1 slab, sunk 1 mm, shifted and turned 30 degrees about z.
  const auto slab = make(BodyShape::kBox, Vec3(2, 2, 1), Vec3::Zero());
  const Eigen::Matrix3d turn = about(Vec3::UnitZ(), M_PI / 6);
  const auto cube = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3(0.1, -0.2, 0.999), turn);
  std::array<ContactPoint, 4> out;
  REQUIRE(collide_shapes(slab, cube, 0.0, out.data()) == 4);
  std::array<bool, 4> seen{};
  for (int k = 0; k < 4; ++k) {
    CHECK(out[k].depth == Approx(1e-3).margin(kExact));
    CHECK((out[k].normal - Vec3::UnitZ()).norm() < kExact);
    CHECK(out[k].position.z() == Approx(0.5 - 0.5e-3).margin(kExact));
    // Each point is one of the cube's bottom corners (projected midway).
    for (int c = 0; c < 4; ++c) {
      const Vec3 corner = Vec3(0.1, -0.2, 0.0) + turn * Vec3(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, 0.0);
      if ((out[k].position.head<2>() - corner.head<2>()).norm() < kExact) seen[static_cast<std::size_t>(c)] = true;
    }
  }
  CHECK(std::all_of(seen.begin(), seen.end(), [](bool s) { return s; }));
  // Feature ids distinct, and the same after a small move (warm starting).
  std::array<ContactPoint, 4> moved;
  const auto nudged = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3(0.1001, -0.2, 0.9991), turn);
  REQUIRE(collide_shapes(slab, nudged, 0.0, moved.data()) == 4);
  for (int k = 0; k < 4; ++k) {
    CHECK(out[k].feature == moved[k].feature);
    for (int j = 0; j < k; ++j) CHECK(out[j].feature != out[k].feature);
  }
}

TEST_CASE("box on a box larger than its face clips to the reference face", "[rigid][narrow]") {
  // A 2 x 2 x 0.2 plate lying on a 1 m cube, sunk 2 mm: the incident face
  // (the plate's bottom) is clipped to the cube's 1 x 1 top: its four corners.
  const auto cube = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3::Zero());
  const auto plate = make(BodyShape::kBox, Vec3(2, 2, 0.2), Vec3(0, 0, 0.598));
  std::array<ContactPoint, 4> out;
  REQUIRE(collide_shapes(cube, plate, 0.0, out.data()) == 4);
  for (int k = 0; k < 4; ++k) {
    CHECK(out[k].depth == Approx(2e-3).margin(kExact));
    CHECK(std::abs(out[k].position.x()) == Approx(0.5).margin(kExact));
    CHECK(std::abs(out[k].position.y()) == Approx(0.5).margin(kExact));
    CHECK((out[k].normal - Vec3::UnitZ()).norm() < kExact);
  }
}

TEST_CASE("box-box edge on edge: one point at the closest points of the edges", "[rigid][narrow]") {
  // Two unit cubes, each turned 45 degrees so an edge points at the other: A's
  // top edge along x (about x by 45 deg), B's bottom edge along y (about y by
  // 45 deg), overlapping by 1 mm along z. The edges are at z = +-sqrt(2)/2 of
  // each centre; the closest points are on the z axis.
  const double h = std::sqrt(0.5);
  const auto a = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3::Zero(), about(Vec3::UnitX(), M_PI / 4));
  const auto b = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3(0, 0, 2 * h - 1e-3), about(Vec3::UnitY(), M_PI / 4));
  std::array<ContactPoint, 4> out;
  REQUIRE(collide_shapes(a, b, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(1e-3).margin(kExact));
  CHECK((out[0].normal - Vec3::UnitZ()).norm() < 1e-9);
  CHECK((out[0].position - Vec3(0, 0, h - 0.5e-3)).norm() < 1e-9);
  CHECK((out[0].feature >> 30) == 2u);  // an edge pair
}

TEST_CASE("a box tilted onto a corner touches at that corner", "[rigid][narrow]") {
  // A unit cube turned so that its body diagonal is vertical, corner down, 1 mm
  // into a slab top at z = 0: one point at the corner.
  const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(Vec3(1, 1, 1).normalized(), Vec3::UnitZ()).toRotationMatrix();
  const double half_diagonal = std::sqrt(3.0) / 2;
  const auto slab = make(BodyShape::kBox, Vec3(4, 4, 1), Vec3(0, 0, -0.5));
  const auto cube = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3(0, 0, half_diagonal - 1e-3), r);
  std::array<ContactPoint, 4> out;
  REQUIRE(collide_shapes(slab, cube, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(1e-3).margin(1e-9));
  CHECK((out[0].position - Vec3(0, 0, -0.5e-3)).norm() < 1e-9);
}

TEST_CASE("separated boxes give nothing, and a gap within the margin", "[rigid][narrow]") {
  const auto a = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3::Zero());
  const auto b = make(BodyShape::kBox, Vec3(1, 1, 1), Vec3(0.2, 0.1, 1.0005), about(Vec3::UnitZ(), 0.3));
  std::array<ContactPoint, 4> out;
  CHECK(collide_shapes(a, b, 0.0, out.data()) == 0);
  const int n = collide_shapes(a, b, 1e-3, out.data());
  REQUIRE(n == 4);
  for (int k = 0; k < n; ++k) CHECK(out[k].depth == Approx(-5e-4).margin(kExact));
}

TEST_CASE("segments' closest points", "[rigid][narrow]") {
  double s = 0, t = 0;
  // Crossing segments at right angles, 1 apart along z.
  closest_points_of_segments(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.5, -1, 1), Vec3(0.5, 1, 1), s, t);
  CHECK(s == Approx(0.75).margin(kExact));
  CHECK(t == Approx(0.5).margin(kExact));
  // Beyond an end: clamped.
  closest_points_of_segments(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, -1, 0), Vec3(2, 1, 0), s, t);
  CHECK(s == Approx(1.0).margin(kExact));
  CHECK(t == Approx(0.5).margin(kExact));
}

TEST_CASE("capsules: crossing, parallel (two points), on a sphere", "[rigid][narrow]") {
  std::array<ContactPoint, 4> out;
  // Crossing at right angles, axes 0.19 apart, radii 0.1: depth 0.01.
  const auto a = make(BodyShape::kCapsule, Vec3(0.1, 1.0, 0), Vec3::Zero(), about(Vec3::UnitY(), M_PI / 2));
  const auto b = make(BodyShape::kCapsule, Vec3(0.1, 1.0, 0), Vec3(0.2, 0.0, 0.19), about(Vec3::UnitX(), M_PI / 2));
  REQUIRE(collide_shapes(a, b, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(0.01).margin(kExact));
  CHECK((out[0].position - Vec3(0.2, 0, 0.095)).norm() < kExact);
  // Parallel along x, offset by 0.5 along x: two points at the ends of the overlap.
  const auto c = make(BodyShape::kCapsule, Vec3(0.1, 1.0, 0), Vec3(0.5, 0.0, 0.19), about(Vec3::UnitY(), M_PI / 2));
  REQUIRE(collide_shapes(a, c, 0.0, out.data()) == 2);
  std::array<double, 2> xs{out[0].position.x(), out[1].position.x()};
  std::sort(xs.begin(), xs.end());
  CHECK(xs[0] == Approx(0.0).margin(kExact));
  CHECK(xs[1] == Approx(0.5).margin(kExact));
  for (int k = 0; k < 2; ++k) CHECK(out[k].depth == Approx(0.01).margin(kExact));
  // A sphere against the capsule's cap end: along the axis.
  const auto ball = make(BodyShape::kSphere, Vec3(0.2, 0, 0), Vec3(0.79, 0, 0));
  REQUIRE(collide_shapes(a, ball, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(0.01).margin(kExact));
  CHECK((out[0].normal - Vec3::UnitX()).norm() < kExact);
}

TEST_CASE("capsule lying on a box: two points, and across an edge one", "[rigid][narrow]") {
  std::array<ContactPoint, 4> out;
  const auto box = make(BodyShape::kBox, Vec3(2, 2, 1), Vec3::Zero());
  // Along x on the top face (z = 0.5), radius 0.1, 1 mm deep: the two segment ends.
  const auto lying = make(BodyShape::kCapsule, Vec3(0.1, 1.0, 0), Vec3(0.2, 0.3, 0.599), about(Vec3::UnitY(), M_PI / 2));
  REQUIRE(collide_shapes(lying, box, 0.0, out.data()) == 2);
  std::array<double, 2> xs{out[0].position.x(), out[1].position.x()};
  std::sort(xs.begin(), xs.end());
  CHECK(xs[0] == Approx(-0.3).margin(1e-9));
  CHECK(xs[1] == Approx(0.7).margin(1e-9));
  for (int k = 0; k < 2; ++k) {
    CHECK(out[k].depth == Approx(1e-3).margin(1e-9));
    CHECK((out[k].normal + Vec3::UnitZ()).norm() < 1e-9);  // capsule is A: from A (above) down to B
  }
  // Hanging over the edge x = 1 with its middle on it, tilted 45 degrees in xz
  // (segment along (1, 0, -1)): the closest point to the box is the edge.
  const double r = 0.1;
  const Vec3 over = Vec3(1, 0, 0.5) + r * Vec3(1, 0, 1).normalized() - 1e-3 * Vec3(1, 0, 1).normalized();
  const auto tilted = make(BodyShape::kCapsule, Vec3(r, 1.0, 0), over, about(Vec3::UnitY(), 3 * M_PI / 4));
  REQUIRE(collide_shapes(tilted, box, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(1e-3).margin(1e-9));
  CHECK((out[0].normal + Vec3(1, 0, 1).normalized()).norm() < 1e-6);
}

TEST_CASE("cylinders collide as their inscribed capsule or square prism", "[rigid][narrow]") {
  std::array<ContactPoint, 4> out;
  // Long cylinder (r 0.1, length 1) standing on a box: its capsule's end cap,
  // one point at the bottom of the axis, depth as for the flat end.
  const auto box = make(BodyShape::kBox, Vec3(2, 2, 1), Vec3::Zero());
  const auto tall = make(BodyShape::kCylinder, Vec3(0.1, 1.0, 0), Vec3(0, 0, 0.999));
  REQUIRE(collide_shapes(tall, box, 0.0, out.data()) == 1);
  CHECK(out[0].depth == Approx(1e-3).margin(1e-9));
  // Flat cylinder (a coin, r 0.2, length 0.05) on the box: the square prism's 4 corners.
  const auto coin = make(BodyShape::kCylinder, Vec3(0.2, 0.05, 0), Vec3(0, 0, 0.5 + 0.025 - 1e-3));
  REQUIRE(collide_shapes(coin, box, 0.0, out.data()) == 4);
  for (int k = 0; k < 4; ++k) CHECK(out[k].position.head<2>().norm() == Approx(0.2).margin(1e-9));
}

TEST_CASE("world boxes of the shapes", "[rigid][narrow]") {
  const Eigen::Matrix3d r = about(Vec3::UnitZ(), M_PI / 4);
  CHECK((shape_half_extents(make(BodyShape::kBox, Vec3(2, 2, 1), Vec3::Zero(), r)) - Vec3(std::sqrt(2.0), std::sqrt(2.0), 0.5)).norm() < kExact);
  CHECK((shape_half_extents(make(BodyShape::kCapsule, Vec3(0.1, 1, 0), Vec3::Zero())) - Vec3(0.1, 0.1, 0.6)).norm() < kExact);
  CHECK((shape_half_extents(make(BodyShape::kCylinder, Vec3(0.1, 1, 0), Vec3::Zero(), about(Vec3::UnitX(), M_PI / 2))) - Vec3(0.1, 0.5, 0.1)).norm() < kExact);
}

}  // namespace
}  // namespace physim::collision
