// Render benchmark (tools/bench/run_render): milliseconds per 1280 x 720
// frame for a 64 x 64 particle/spring grid (a cloth stand-in, drawn as lines,
// and again as a two-sided mesh) and for a pile of 100 spheres on a ground
// plane, and a pile of 100 rigid bodies (boxes, balls, capsules, cans) on one,
// against the fixed cost of a frame measured in the same run (an empty
// scene: clear, sky, read-back, box filter). Medians; JSON on stdout.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "physim/render/frame_writer.hpp"
#include "physim/render/png_writer.hpp"

using namespace physim;
using namespace physim::render;

namespace {

constexpr int kWarmup = 2;
constexpr int kRepeats = 15;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string name;
  SceneGeometry geometry;
  Matrix3Xd x;
  FrameState state;  // set by cases with rigid bodies; otherwise x alone
};

Case grid(bool mesh) {
  // 64 x 64 particles 1 cm apart in a vertical sheet, structural springs.
  const int n = 64;
  Case c{mesh ? "grid_64x64_mesh" : "grid_64x64_springs", {}, Matrix3Xd(3, n * n), {}};
  c.geometry.radius.assign(n * n, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int k = i * n + j;
      c.x.col(k) = Vec3(0.01 * j, 0.002 * std::sin(0.3 * i), 1.0 - 0.01 * i);
      if (j + 1 < n) c.geometry.springs.push_back({k, k + 1});
      if (i + 1 < n) c.geometry.springs.push_back({k, k + n});
      if (mesh && i + 1 < n && j + 1 < n) {
        c.geometry.triangles.push_back({k, k + n, k + 1});
        c.geometry.triangles.push_back({k + 1, k + n, k + n + 1});
      }
    }
  }
  c.geometry.planes.push_back(RenderPlane{});
  return c;
}

Case pile() {
  // 100 spheres of 5 cm in a loose 5 x 5 x 4 stack on the ground.
  Case c{"pile_100_spheres", {}, Matrix3Xd(3, 100), {}};
  for (int k = 0; k < 100; ++k) {
    c.x.col(k) = Vec3(0.11 * (k % 5) + 0.02 * (k / 25), 0.11 * ((k / 5) % 5), 0.05 + 0.1 * (k / 25));
    c.geometry.radius.push_back(0.05);
  }
  c.geometry.planes.push_back(RenderPlane{});
  return c;
}

Case empty() { return Case{"empty_frame", {}, Matrix3Xd(3, 0), {}}; }

Case body_pile() {
  // 100 rigid bodies (crates 20 x 15 x 10 cm, balls r = 6 cm, capsules and
  // cans r = 4 cm, 15 cm long, in turn) in a 5 x 5 x 4 stack on the ground,
  // each turned about a different axis: 100 meshes, 100 blob shadows.
  Case c{"pile_100_bodies", {}, Matrix3Xd(3, 0), {}};
  c.state.x.resize(3, 0);
  c.state.body_x.resize(3, 100);
  c.state.body_q.resize(4, 100);
  const BodyShape kinds[4] = {BodyShape::kBox, BodyShape::kSphere, BodyShape::kCapsule, BodyShape::kCylinder};
  const Vec3 sizes[4] = {Vec3(0.2, 0.15, 0.1), Vec3(0.06, 0, 0), Vec3(0.04, 0.15, 0), Vec3(0.04, 0.15, 0)};
  for (int k = 0; k < 100; ++k) {
    c.geometry.bodies.push_back(body_geometry(ShapeSize{kinds[k % 4], sizes[k % 4]}));
    c.state.body_x.col(k) = Vec3(0.25 * (k % 5) + 0.03 * (k / 25), 0.25 * ((k / 5) % 5), 0.1 + 0.22 * (k / 25));
    const Vec3 axis = Vec3(std::sin(k), std::cos(2.0 * k), 1.0).normalized();
    const double angle = 0.37 * k;
    c.state.body_q.col(k) << std::cos(0.5 * angle), std::sin(0.5 * angle) * axis;
  }
  c.geometry.planes.push_back(RenderPlane{});
  return c;
}

}  // namespace

int main() {
  const auto context = make_osmesa_context();
  FrameSettings settings;
  settings.dir = "/tmp";
  settings.image = {1280, 720, 2};
  std::printf("{\n  \"size\": [1280, 720], \"samples\": 2, \"repeats\": %d,\n", kRepeats);
  double baseline = 0.0;
  const std::vector<Case> cases = {empty(), grid(false), grid(true), pile(), body_pile()};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const bool bodies = !c.geometry.bodies.empty();
    FrameWriter writer = bodies ? FrameWriter(*context, c.geometry, settings, c.state, "bench")
                                : FrameWriter(*context, c.geometry, settings, c.x, "bench");
    std::vector<double> render_ms, png_ms;
    for (int r = 0; r < kWarmup + kRepeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const Image image = bodies ? writer.render(c.state) : writer.render(c.x);
      const auto t1 = std::chrono::steady_clock::now();
      const std::vector<unsigned char> png = encode_png(image, {{"physim:frame", "0"}});
      const auto t2 = std::chrono::steady_clock::now();
      if (r < kWarmup) continue;
      render_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      png_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    const double render = median(render_ms), encode = median(png_ms);
    if (i == 0) baseline = render;
    std::printf("  \"%s\": {\"render_ms\": %.2f, \"png_ms\": %.2f, \"frame_ms\": %.2f, \"render_vs_empty\": %.2f}%s\n",
                c.name.c_str(), render, encode, render + encode, render / baseline,
                ",");
  }
  // PNG encodings of the same frames: ms and bytes against the one frames use
  // (frame_png_encoding()), on the rendered images of three of the cases.
  std::printf("  \"png_encodings\": [\n");
  using F = PngEncoding::Filter;
  const std::pair<const char*, PngEncoding> encodings[] = {
      {"level6_adaptive", {6, false, F::kAdaptive}}, {"level1_adaptive", {1, false, F::kAdaptive}},
      {"level3_adaptive", {3, false, F::kAdaptive}}, {"level1_up", {1, false, F::kUp}},
      {"level1_sub", {1, false, F::kSub}},           {"level1_paeth", {1, false, F::kPaeth}},
      {"level1_none", {1, false, F::kNone}},         {"rle_up", {6, true, F::kUp}},
      {"rle_sub", {6, true, F::kSub}},               {"rle_paeth", {6, true, F::kPaeth}},
      {"rle_adaptive", {6, true, F::kAdaptive}},     {"level6_up", {6, false, F::kUp}}};
  bool first_row = true;
  for (const std::size_t i : {std::size_t{1}, std::size_t{3}, std::size_t{4}}) {
    const Case& c = cases[i];
    const bool bodies = !c.geometry.bodies.empty();
    FrameWriter writer = bodies ? FrameWriter(*context, c.geometry, settings, c.state, "bench")
                                : FrameWriter(*context, c.geometry, settings, c.x, "bench");
    const Image image = bodies ? writer.render(c.state) : writer.render(c.x);
    for (const auto& [name, encoding] : encodings) {
      std::vector<double> ms;
      std::size_t bytes = 0;
      for (int r = 0; r < kWarmup + kRepeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        bytes = encode_png(image, {{"physim:frame", "0"}}, encoding).size();
        const auto t1 = std::chrono::steady_clock::now();
        if (r >= kWarmup) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
      std::printf("%s    {\"case\": \"%s\", \"encoding\": \"%s\", \"png_ms\": %.2f, \"bytes\": %zu}",
                  first_row ? "" : ",\n", c.name.c_str(), name, median(ms), bytes);
      first_row = false;
    }
  }
  std::printf("\n  ],\n");
  std::printf("  \"renderer\": \"%s\"\n}\n", context->describe().c_str());
  return 0;
}
