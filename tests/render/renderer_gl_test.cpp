// Pixel tests on small images: objects land where the camera math says, the
// sky and the ground have the documented colours, every kind of primitive
// shows, and the same input gives the same bytes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <set>

#include "physim/render/frame_writer.hpp"
#include "physim/render/palette.hpp"
#include "physim/render/png_writer.hpp"
#include "physim/render/renderer.hpp"

using namespace physim;
using namespace physim::render;
using namespace std::string_literals;

namespace {

/// Float colours become 8-bit by rounding: one level either way.
constexpr int kLevelTolerance = 1;
/// A pixel belongs to an object when some channel differs from the empty
/// frame by more than this (well above the 1-level rounding, well below any
/// object's contrast against the sky).
constexpr int kObjectContrast = 30;
/// A value rounded to 8 bits twice (rendered, then scaled by the test): two levels.
constexpr int kTwoRoundings = 2;
/// The ratio of two 8-bit values of ~100-200 levels, each off by one: 2%.
constexpr double kShadeRatioTolerance = 0.02;
/// Pixel centres inside a disc of radius 2.2 px: between ~12 and ~19 for a disc
/// of area 15.2 px^2, depending on where its centre falls (Gauss's circle problem).
constexpr double kCoverageTolerance = 0.35;

GlContext& context() {
  static const std::unique_ptr<GlContext> shared = make_osmesa_context();
  return *shared;
}

int level(float c) { return static_cast<int>(std::lround(c * 255.0f)); }

/// A camera on -y at distance 10 looking at the origin, z up.
Camera front_camera(int w, int h, double fov = 40.0) {
  CameraDesc desc;
  desc.eye = Vec3(0.0, -10.0, 0.0);
  desc.target = Vec3::Zero();
  desc.fov_deg = fov;
  return Camera(desc, static_cast<double>(w) / h, 0.1, 1000.0);
}

Image render_list(const DrawList& list, const Camera& camera, int w, int h, int samples = 1,
                  Stage stage = {}) {
  Renderer renderer(context(), RenderSettings{w, h, samples});
  return renderer.render(list, camera, stage);
}

bool differs(const Image& a, const Image& b, int x, int y) {
  const auto p = a.at(x, y), q = b.at(x, y);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(int(p[c]) - int(q[c])) > kObjectContrast) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("a sphere appears at the pixel the camera math predicts", "[render]") {
  const int w = 96, h = 64;
  const Camera camera = front_camera(w, h);
  const Vec3 center(1.5, 0.0, 0.8);
  DrawList list;
  list.spheres.centers = center;
  list.spheres.radius = {0.25};
  const Image empty = render_list(DrawList{}, camera, w, h);
  const Image image = render_list(list, camera, w, h);

  // Hand-derived projection: ndc = (f x / (a d), f z / d), d = 10, f = 1/tan 20 deg.
  const double f = 1.0 / std::tan(20.0 * std::numbers::pi / 180.0);
  const double aspect = static_cast<double>(w) / h;
  const double px = 0.5 * w * (1.0 + f * center.x() / (aspect * 10.0));
  const double py = 0.5 * h * (1.0 - f * center.z() / 10.0);

  // The centroid of the sphere's pixels. A sphere's silhouette centre lies
  // off its projected centre by ~ (r/d)^2 tan(angle) ~ 1e-4 of the image, and
  // the centroid of a disc ~2.2 px in radius quantised to pixels is good to
  // ~0.3 px: 0.5 px bounds both.
  constexpr double kCentroidTolerance = 0.5;
  double sx = 0.0, sy = 0.0;
  int count = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!differs(image, empty, x, y)) continue;
      sx += x + 0.5;
      sy += y + 0.5;
      ++count;
    }
  }
  // Projected radius r f / d * h/2 = 0.25 * 2.747 / 10 * 32 = 2.2 px: ~15 pixels.
  const double radius_px = 0.25 * f / 10.0 * 0.5 * h;
  CHECK(count == Approx(std::numbers::pi * radius_px * radius_px).epsilon(kCoverageTolerance));
  REQUIRE(count > 0);
  CHECK(sx / count == Approx(px).margin(kCentroidTolerance));
  CHECK(sy / count == Approx(py).margin(kCentroidTolerance));
  // The pixel under the centre has the sphere's hue (orange: r > g > b).
  const auto c = image.at(static_cast<int>(px), static_cast<int>(py));
  CHECK(c[0] > c[1]);
  CHECK(c[1] > c[2]);
}

TEST_CASE("the sky runs from the horizon colour to the zenith and the nadir", "[render]") {
  // A level camera, odd height: the middle row looks exactly at the horizon.
  const int w = 31, h = 33;
  const double fov = 40.0;
  const Image image = render_list(DrawList{}, front_camera(w, h, fov), w, h);
  const double ty = std::tan(0.5 * fov * std::numbers::pi / 180.0);
  const auto expected = [&](int row, int channel) {
    // Elevation of the ray through the row's pixel centres, the documented mix.
    const double ndc = 1.0 - 2.0 * (row + 0.5) / h;
    const double e = std::sin(std::atan(ndc * ty));
    const float* far = e >= 0.0 ? palette::kZenith : palette::kNadir;
    const double m = std::sqrt(std::abs(e));
    return (1.0 - m) * palette::kHorizon[channel] + m * far[channel];
  };
  for (const int row : {0, 5, h / 2, 25, h - 1}) {
    const auto p = image.at(w / 2, row);
    for (int c = 0; c < 3; ++c) {
      CHECK(std::abs(int(p[c]) - int(std::lround(expected(row, c) * 255.0))) <= kLevelTolerance);
    }
  }
  const auto top = image.at(w / 2, 0), middle = image.at(w / 2, h / 2);
  CHECK(top[2] - top[0] > middle[2] - middle[0]);  // bluer upwards
  // Along the middle row every ray is horizontal (forward + x right, both
  // perpendicular to up): the horizon colour at the edge too.
  for (int c = 0; c < 3; ++c) CHECK(std::abs(int(image.at(0, h / 2)[c]) - level(palette::kHorizon[c])) <= kLevelTolerance);
}

TEST_CASE("a frame of an empty scene is not blank", "[render]") {
  FrameSettings settings;
  settings.dir = ".";
  settings.image = {48, 32, 1};
  FrameWriter writer(context(), SceneGeometry{}, settings, Matrix3Xd(3, 0), "0");
  const Image image = writer.render(Matrix3Xd(3, 0));
  std::set<std::array<std::uint8_t, 3>> colours;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) colours.insert(image.at(x, y));
  }
  CHECK(colours.size() > 5);  // a gradient, not one flat colour
  CHECK(colours.count({0, 0, 0}) == 0);
}

TEST_CASE("the ground shows its checker colours where the camera looks", "[render]") {
  // Ground z = 0, camera above looking at (0.5, 0.5, 0): the middle of the
  // light square [0, 1) x [0, 1); (-0.5, 0.5, 0) lies in a dark square.
  const int w = 33, h = 33;
  CameraDesc desc;
  desc.eye = Vec3(0.5, -7.5, 6.0);
  desc.target = Vec3(0.5, 0.5, 0.0);
  const Camera camera(desc, 1.0, 0.1, 1000.0);
  DrawList list;
  list.planes.push_back(RenderPlane{});
  Stage stage;
  stage.checker_size = 1.0;
  stage.plane_extent = 200.0;  // fog starts at 60 m, far beyond these 11 m
  stage.focus = desc.target;
  const Image image = render_list(list, camera, w, h, 1, stage);

  const auto light = image.at(w / 2, h / 2);
  const Eigen::Vector2d dark_at = camera.to_pixel(Vec3(-0.5, 0.5, 0.0), w, h);
  const auto dark = image.at(static_cast<int>(dark_at.x()), static_cast<int>(dark_at.y()));
  // Both lit alike: base * (ambient(up) + diffuse n.l), n = +z.
  const double shade = palette::kAmbient[1] + palette::kDiffuse * std::max(key_light(camera, Vec3::UnitZ()).z(), 0.0);
  for (int c = 0; c < 3; ++c) {
    CHECK(std::abs(int(light[c]) - int(std::lround(std::min(1.0, palette::kLightSquare[c] * shade) * 255.0))) <=
          kLevelTolerance);
    CHECK(std::abs(int(dark[c]) - int(std::lround(std::min(1.0, palette::kDarkSquare[c] * shade) * 255.0))) <=
          kLevelTolerance);
  }
  // The sky above the horizon: the top row is not ground.
  const auto top = image.at(w / 2, 0);
  CHECK(top[2] > top[0]);
}

TEST_CASE("a sphere above the ground casts a soft shadow on it", "[render]") {
  const int w = 48, h = 48;
  CameraDesc desc;
  desc.eye = Vec3(0.0, -8.0, 6.0);
  desc.target = Vec3::Zero();
  const Camera camera(desc, 1.0, 0.1, 1000.0);
  Stage stage;
  stage.plane_extent = 200.0;
  DrawList ground;
  ground.planes.push_back(RenderPlane{});
  DrawList with_sphere = ground;
  with_sphere.spheres.centers = Vec3(0.0, 0.0, 1.0);
  with_sphere.spheres.radius = {0.5};
  const Image bare = render_list(ground, camera, w, h, 1, stage);
  const Image shaded = render_list(with_sphere, camera, w, h, 1, stage);

  // The shadow's centre: the sphere's centre projected along the key light onto z = 0.
  const Vec3 light = key_light(camera, Vec3::UnitZ());
  const Vec3 foot = Vec3(0.0, 0.0, 1.0) - (1.0 / light.z()) * light;
  const Eigen::Vector2d at = camera.to_pixel(foot, w, h);
  const int px = static_cast<int>(at.x()), py = static_cast<int>(at.y());
  const auto before = bare.at(px, py);
  const auto after = shaded.at(px, py);
  // Where that pixel's centre ray meets the ground, relative to the blob of
  // radius rb = r + slope (height - r): the documented falloff
  // darkness (r/rb)^2 (1 - smoothstep(0, 1, rho)).
  const double ty = std::tan(20.0 * std::numbers::pi / 180.0);
  const double ndc_x = 2.0 * (px + 0.5) / w - 1.0, ndc_y = 1.0 - 2.0 * (py + 0.5) / h;
  const Vec3 ray = camera.forward() + ndc_x * ty * camera.right() + ndc_y * ty * camera.up();
  const Vec3 hit = camera.eye() - (camera.eye().z() / ray.z()) * ray;
  const double rb = 0.5 + palette::kPenumbraSlope * 0.5;
  const double rho = (hit - foot).norm() / rb;
  REQUIRE(rho < 0.5);  // the pixel is well inside the blob
  const double falloff = 1.0 - rho * rho * (3.0 - 2.0 * rho);
  const double keep = 1.0 - palette::kShadowDarkness * (0.5 / rb) * (0.5 / rb) * falloff;
  for (int c = 0; c < 3; ++c) {
    CHECK(std::abs(int(after[c]) - int(std::lround(before[c] * keep))) <= kTwoRoundings);
  }
}

TEST_CASE("springs draw as lines and meshes show their two sides", "[render]") {
  const int w = 33, h = 33;
  const Camera camera = front_camera(w, h);
  const Image empty = render_list(DrawList{}, camera, w, h);

  DrawList line;
  line.lines.ends.resize(3, 2);
  line.lines.ends << -1.0, 1.0, 0.0, 0.0, 0.0, 0.0;
  const Image lined = render_list(line, camera, w, h);
  const auto p = lined.at(w / 2, h / 2);
  for (int c = 0; c < 3; ++c) CHECK(std::abs(int(p[c]) - level(palette::kLineColor[c])) <= kLevelTolerance);
  CHECK(!differs(lined, empty, w / 2, 2));  // and nothing far from it

  // A square in the plane y = 0, counter-clockwise seen from the camera (front),
  // and the same square wound the other way (its back towards the camera).
  TriangleMesh mesh;
  mesh.vertices.resize(3, 4);
  mesh.vertices << -1, 1, 1, -1, 0, 0, 0, 0, -1, -1, 1, 1;
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  DrawList front;
  front.meshes.push_back(mesh);
  DrawList back = front;
  back.meshes[0].triangles = {{0, 2, 1}, {0, 3, 2}};
  const auto f = render_list(front, camera, w, h).at(w / 2, h / 2);
  const auto b = render_list(back, camera, w, h).at(w / 2, h / 2);
  CHECK(f[2] > f[0]);  // kMeshFront is blue
  CHECK(b[0] > b[2]);  // kMeshBack is yellow
  // Both lit through the normal turned towards the viewer: the same shade factor.
  CHECK(double(f[2]) / (255.0 * palette::kMeshFront[2]) ==
        Approx(double(b[0]) / (255.0 * palette::kMeshBack[0])).epsilon(kShadeRatioTolerance));
}

TEST_CASE("supersampling is the box filter of the image drawn at the larger size", "[render]") {
  const int w = 40, h = 30, s = 2;
  DrawList list;
  list.spheres.centers = Vec3(0.3, 0.0, 0.2);
  list.spheres.radius = {1.1};
  list.planes.push_back(RenderPlane{Vec3(0, 0, -1), Vec3::UnitZ()});
  const Camera camera = front_camera(w, h);
  const Image small = render_list(list, camera, w, h, s);
  const Image large = render_list(list, camera, s * w, s * h, 1);
  int edge_pixels = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::set<std::array<std::uint8_t, 3>> block;
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int j = 0; j < s; ++j) {
          for (int i = 0; i < s; ++i) sum += large.at(s * x + i, s * y + j)[c];
        }
        REQUIRE(int(small.at(x, y)[c]) == (sum + s * s / 2) / (s * s));
      }
      for (int j = 0; j < s; ++j) {
        for (int i = 0; i < s; ++i) block.insert(large.at(s * x + i, s * y + j));
      }
      edge_pixels += block.size() > 1 ? 1 : 0;
    }
  }
  CHECK(edge_pixels > 0);  // some output pixels do average different samples
}

TEST_CASE("the same frame renders to the same bytes, with its provenance", "[render]") {
  SceneGeometry geometry;
  geometry.radius = {0.2, 0.0, 0.1};
  geometry.springs = {{0, 1}, {1, 2}};
  geometry.triangles = {{0, 1, 2}};
  geometry.planes.push_back(RenderPlane{});
  Matrix3Xd x(3, 3);
  x << 0.0, 1.0, 0.5, 0.0, 0.2, 1.0, 1.0, 1.5, 0.6;
  FrameSettings settings;
  settings.dir = ".";
  settings.image = {64, 48, 2};
  const PngText text = {{"physim:scene_sha256", "abc123"}, {"physim:frame", "7"}};
  FrameWriter first(context(), geometry, settings, x, "abc123");
  const std::vector<unsigned char> a = encode_png(first.render(x), text);
  const std::vector<unsigned char> b = encode_png(first.render(x), text);
  // A second writer (new renderer, same context) too.
  FrameWriter second(context(), geometry, settings, x, "abc123");
  const std::vector<unsigned char> c = encode_png(second.render(x), text);
  CHECK(a == b);
  CHECK(a == c);

  // PNG signature, IHDR size, the text chunks, and no time chunk.
  const std::string bytes(a.begin(), a.end());
  CHECK(bytes.substr(1, 3) == "PNG");
  CHECK(static_cast<unsigned char>(bytes[19]) == 64);  // width, big-endian, in IHDR
  CHECK(static_cast<unsigned char>(bytes[23]) == 48);
  // The ""s literal keeps the embedded NUL (keyword, NUL, text).
  CHECK(bytes.find("tEXtphysim:scene_sha256\0abc123"s) != std::string::npos);
  CHECK(bytes.find("tEXtphysim:frame\0" "7"s) != std::string::npos);
  CHECK(bytes.find("tIME") == std::string::npos);
}

TEST_CASE("frame files are named by number and written whole", "[render]") {
  CHECK(frame_file_name(0) == "frame_000000.png");
  CHECK(frame_file_name(123) == "frame_000123.png");
  CHECK(frame_file_name(12345678) == "frame_12345678.png");
}

TEST_CASE("a finite plane is drawn only within its rectangle", "[render]") {
  // A 2 m x 1 m wall at y = 2 facing the camera, seen straight on.
  const int w = 41, h = 31;
  const Camera camera = front_camera(w, h);
  RenderPlane wall;
  wall.point = Vec3(0.0, 2.0, 0.0);
  wall.normal = -Vec3::UnitY();
  wall.finite = true;
  wall.axis_u = Vec3::UnitX();
  wall.axis_v = Vec3::UnitZ();  // (-y) x x = +z: u x v = n
  wall.half_u = 1.0;
  wall.half_v = 0.5;
  DrawList list;
  list.planes.push_back(wall);
  const Image empty = render_list(DrawList{}, camera, w, h);
  const Image image = render_list(list, camera, w, h);
  // Inside: (0.5, 2, 0.25) and (-0.5, 2, 0.25) lie in squares of opposite colour.
  const Eigen::Vector2d a = camera.to_pixel(Vec3(0.5, 2.0, 0.25), w, h);
  const Eigen::Vector2d b = camera.to_pixel(Vec3(-0.5, 2.0, 0.25), w, h);
  const Eigen::Vector2d outside = camera.to_pixel(Vec3(1.5, 2.0, 0.0), w, h);
  const auto pa = image.at(int(a.x()), int(a.y())), pb = image.at(int(b.x()), int(b.y()));
  CHECK(differs(image, empty, int(a.x()), int(a.y())));
  CHECK(std::abs(int(pa[0]) - int(pb[0])) > kObjectContrast);  // a checker, not a flat colour
  CHECK(image.at(int(outside.x()), int(outside.y())) == empty.at(int(outside.x()), int(outside.y())));
}
