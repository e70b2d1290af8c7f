// Rigid bodies in frames: a body lands on the pixels the camera math predicts,
// turned by its orientation, and casts its blob shadow. (The meshes themselves
// are checked with the shape table, tests/rigid/shape_table_test.cpp.)
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "physim/render/frame_writer.hpp"
#include "physim/render/palette.hpp"

using namespace physim;
using namespace physim::render;

namespace {

constexpr double kPi = std::numbers::pi;
/// A pixel belongs to an object when some channel differs from the empty
/// frame by more than this (as in renderer_gl_test.cpp).
constexpr int kObjectContrast = 30;

GlContext& context() {
  static const std::unique_ptr<GlContext> shared = make_osmesa_context();
  return *shared;
}

ShapeSize shape(BodyShape kind, Vec3 size) { return ShapeSize{kind, size}; }

/// Unit quaternion (w, x, y, z) of `angle` about unit `axis`.
Eigen::Vector4d axis_angle(const Vec3& axis, double angle) {
  const Vec3 s = std::sin(0.5 * angle) * axis;
  return {std::cos(0.5 * angle), s.x(), s.y(), s.z()};
}

/// w x h images, no supersampling, from (0, -10, 0) looking at the origin.
FrameSettings front_settings(int w, int h) {
  FrameSettings settings;
  settings.dir = std::string(1, '.');  // not = ".": GCC 12 -Wrestrict false positive under ASan
  settings.image = {w, h, 1};
  CameraDesc camera;
  camera.eye = Vec3(0.0, -10.0, 0.0);
  camera.target = Vec3::Zero();
  camera.fov_deg = 40.0;
  settings.camera = camera;
  return settings;
}

/// Frames of one body (no planes, so no shadows), seen from (0, -10, 0)
/// looking at the origin with z up and a 40 degree vertical field of view.
struct BodyShot {
  FrameSettings settings;
  SceneGeometry geometry;
  FrameState state;
  BodyShot(const ShapeSize& body, const Vec3& x, const Eigen::Vector4d& q, int w, int h)
      : settings(front_settings(w, h)) {
    geometry.bodies = {body_geometry(body)};
    state.x.resize(3, 0);
    state.body_x = x;
    state.body_q = q;
  }
  FrameWriter writer() const { return FrameWriter(context(), geometry, settings, state, "0"); }
  Image image() const { return writer().render(state); }
  Image empty() const {
    FrameState none = state;
    none.body_x.resize(3, 0);
    none.body_q.resize(4, 0);
    return writer().render(none);
  }
};

bool covered(const Image& image, const Image& empty, int x, int y) {
  const auto p = image.at(x, y), q = empty.at(x, y);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(int(p[c]) - int(q[c])) > kObjectContrast) return true;
  }
  return false;
}

/// The pixel containing image point `p` (in pixels from the top-left corner).
std::pair<int, int> pixel(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))};
}

}  // namespace

TEST_CASE("a box turned 45 degrees about the line of sight shows a diamond", "[render]") {
  // A 2 m cube at the origin turned by 45 degrees about y (the view axis): its
  // silhouette is its front face (y = -1, 9 m from the eye), |x| + |z| <= sqrt 2.
  const int w = 128, h = 128;
  const BodyShot shot(shape(BodyShape::kBox, {2, 2, 2}), Vec3::Zero(), axis_angle(Vec3::UnitY(), kPi / 4), w, h);
  const Image image = shot.image(), empty = shot.empty();
  const Camera camera = shot.writer().camera();  // a copy: the writer is a temporary
  const auto at = [&](double x, double z) { return pixel(camera.to_pixel(Vec3(x, -1.0, z), w, h)); };
  const auto is_covered = [&](std::pair<int, int> p) { return covered(image, empty, p.first, p.second); };
  // The top corner (0, sqrt 2): covered 2 px below it, not 2 px above it
  // (the corner projects 28 px from the centre; edges are sharp to a pixel).
  const double s2 = std::sqrt(2.0);
  // One pixel on the face, 9 m away: the image's height spans 2 * 9 tan 20 deg.
  const double px = 2.0 * 9.0 * std::tan(20.0 * kPi / 180.0) / h;
  CHECK(is_covered(at(0.0, s2 - 2.0 * px)));
  CHECK_FALSE(is_covered(at(0.0, s2 + 2.0 * px)));
  CHECK(is_covered(at(s2 - 2.0 * px, 0.0)));
  CHECK_FALSE(is_covered(at(s2 + 2.0 * px, 0.0)));
  // Inside the unturned square but outside the diamond: (0.9, 0.9) has
  // |x| + |z| = 1.8 > 1.41, so the orientation was applied.
  CHECK_FALSE(is_covered(at(0.9, 0.9)));
  CHECK_FALSE(is_covered(at(-0.9, -0.9)));
  CHECK(is_covered(at(0.6, 0.6)));
  // The covered area is the projected front face, a square of side 2 m turned
  // (rotation keeps area): (2 m / px)^2 pixels, give or take the boundary
  // pixels (its perimeter in pixels, a generous bound).
  const double side_px = 2.0 / px;
  int count = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) count += covered(image, empty, x, y) ? 1 : 0;
  }
  CHECK(std::abs(count - side_px * side_px) <= 4.0 * side_px);
  // The face towards the camera has the body's hue (green: g > r, g > b).
  const auto c = image.at(w / 2, h / 2);
  CHECK(c[1] > c[0]);
  CHECK(c[1] > c[2]);
}

TEST_CASE("a sphere body appears where the camera math predicts", "[render]") {
  const int w = 192, h = 128;
  const Vec3 center(1.5, 0.0, 0.8);
  const double r = 0.5;
  const BodyShot shot(shape(BodyShape::kSphere, {r, 0, 0}), center, Eigen::Vector4d(1, 0, 0, 0), w, h);
  const Image image = shot.image(), empty = shot.empty();
  const Eigen::Vector2d predicted = shot.writer().camera().to_pixel(center, w, h);
  double sx = 0.0, sy = 0.0;
  int count = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!covered(image, empty, x, y)) continue;
      sx += x + 0.5;
      sy += y + 0.5;
      ++count;
    }
  }
  // Projected radius r f / d * h/2 = 0.5 * 2.747 / 10 * 64 = 8.8 px. The
  // silhouette centre of a sphere off the axis moves by ~(r/d)^2 of its offset
  // (~0.1 px here) and a quantised disc's centroid is good to ~0.3 px: 0.5 px.
  constexpr double kCentroidTolerance = 0.5;
  const double radius_px = r * (1.0 / std::tan(20.0 * kPi / 180.0)) / 10.0 * 0.5 * h;
  REQUIRE(count > 0);
  CHECK(sx / count == Approx(predicted.x()).margin(kCentroidTolerance));
  CHECK(sy / count == Approx(predicted.y()).margin(kCentroidTolerance));
  // Area pi r^2 within its boundary pixels (2 pi r of them, half counted
  // wrongly at worst) and the inscribed polygon's 0.6% deficit.
  CHECK(std::abs(count - kPi * radius_px * radius_px) <= kPi * radius_px);
}

TEST_CASE("cylinders and capsules lie along their turned axis with the right length", "[render]") {
  // Body z turned onto world x (90 degrees about y): the shape spans x in
  // [-e, e] with e = L/2 (cylinder) or L/2 + r (capsule), at z = 0.
  const int w = 160, h = 96;
  const double r = 0.25, l = 2.0;
  const double px = 2.0 * 10.0 * std::tan(20.0 * kPi / 180.0) / h;  // one pixel at the axis, 10 m away [m]
  for (const auto& [kind, extent] : {std::pair{BodyShape::kCylinder, 0.5 * l}, std::pair{BodyShape::kCapsule, 0.5 * l + r}}) {
    const BodyShot shot(shape(kind, {r, l, 0}), Vec3::Zero(), axis_angle(Vec3::UnitY(), kPi / 2), w, h);
    const Image image = shot.image(), empty = shot.empty();
    const Camera camera = shot.writer().camera();  // a copy: the writer is a temporary
    // Along x at z = 0; the end nearest the eye is at y = -r, so probe the
    // silhouette there (3 px in, 3 px out: the ends are round or flat-on).
    const auto probe = [&](double x) {
      const auto [i, j] = pixel(camera.to_pixel(Vec3(x, 0.0, 0.0), w, h));
      return covered(image, empty, i, j);
    };
    CHECK(probe(0.0));
    CHECK(probe(extent - 3.0 * px));
    CHECK(probe(-(extent - 3.0 * px)));
    CHECK_FALSE(probe(extent + 3.0 * px * 1.05));
    CHECK_FALSE(probe(-(extent + 3.0 * px * 1.05)));
    // Not along z: the turned shape is only 2r tall.
    const auto [i, j] = pixel(camera.to_pixel(Vec3(0.0, 0.0, r + 3.0 * px), w, h));
    CHECK_FALSE(covered(image, empty, i, j));
  }
}

TEST_CASE("bodies cast blob shadows on a ground plane and render to the same bytes twice", "[render]") {
  const int w = 96, h = 64;
  BodyShot shot(shape(BodyShape::kBox, {0.5, 0.5, 0.5}), Vec3(0.0, 0.0, 0.25), Eigen::Vector4d(1, 0, 0, 0), w, h);
  shot.settings.camera->eye = Vec3(0.0, -4.0, 3.0);
  shot.settings.camera->target = Vec3::Zero();
  shot.geometry.planes = {RenderPlane{}};
  const Image with = shot.image();
  CHECK(shot.image().rgb == with.rgb);
  // The ground right beside the box's foot, on the side away from the light,
  // is darker than the same ground without the body.
  SceneGeometry bare = shot.geometry;
  FrameState none = shot.state;
  none.body_x.resize(3, 0);
  none.body_q.resize(4, 0);
  FrameWriter writer(context(), bare, shot.settings, shot.state, "0");
  const Image ground = writer.render(none);
  const Camera& camera = writer.camera();
  const Vec3 light = key_light(camera, Vec3::UnitZ());
  // The shadow's centre: the box centre projected along the light onto z = 0.
  const Vec3 foot = Vec3(0.0, 0.0, 0.25) - (0.25 / light.z()) * light;
  // A point of the blob outside the box's own silhouette: past the foot, away from the light.
  Vec3 probe = foot - 0.3 * Vec3(light.x(), light.y(), 0.0).normalized();
  const auto [i, j] = pixel(camera.to_pixel(probe, w, h));
  REQUIRE(i >= 0);
  REQUIRE(i < w);
  REQUIRE(j >= 0);
  REQUIRE(j < h);
  const auto a = with.at(i, j), b = ground.at(i, j);
  CHECK(a[0] + a[1] + a[2] < b[0] + b[1] + b[2]);
}
