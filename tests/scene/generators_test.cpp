// Generators: counts, names, index order, rest lengths, pins and triangles for
// small sizes, through the loader (inline YAML) so that the expansion, the name
// table and the spring order are what a scene gets.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>

#include "physim/core/errors.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/generators.hpp"
#include "physim/scene/scene_loader.hpp"

namespace physim::scene {
namespace {

// Rest lengths are distances of generated positions: exact up to the rounding of
// corner + i du + j dv and of the norm, a few ulps of the lengths (~1).
constexpr double kLengthTolerance = 1.0e-14;

SceneDesc load(const std::string& yaml) { return load_scene_text(yaml, "test.yaml"); }

int count_with_rest(const SceneDesc& s, double rest) {
  int n = 0;
  for (const SpringDesc& spring : s.springs) n += std::abs(spring.rest_length - rest) < kLengthTolerance;
  return n;
}

std::vector<Diagnostic> diagnostics_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const SceneError& e) {
    return e.diagnostics();
  }
  FAIL("expected a SceneError for:\n" << yaml);
  return {};
}

}  // namespace

TEST_CASE("cloth: particle and spring counts, names, positions and rest lengths", "[generators]") {
  // 4 x 3 particles, size 3 x 4 m: du = 1 m, dv = 2 m, diagonal sqrt(5) m.
  const SceneDesc s = load(R"(duration: 1
particles: [{name: anchor, position: [9, 9, 9]}]
cloth:
  - {name: sheet, corner: [1, 2, 3], size: [3, 4], resolution: [4, 3], mass: 2.4,
     stiffness: {stretch: 100, shear: 10, bend: 1}, damping: 0.5}
)");
  const int nu = 4, nv = 3;
  REQUIRE(s.particles.size() == 1 + nu * nv);
  // Index order: after the scene's particles, i fastest; names sheet[i,j].
  CHECK(s.particles[1].name == "sheet[0,0]");
  CHECK(s.particles[2].name == "sheet[1,0]");
  CHECK(s.particles[1 + nu].name == "sheet[0,1]");
  CHECK(s.particles.back().name == "sheet[3,2]");
  CHECK(s.particles[1 + 2 + nu * 1].position.isApprox(Vec3(1 + 2, 2 + 2, 3)));
  CHECK(s.particles.back().position == Vec3(4, 6, 3));
  for (std::size_t k = 1; k < s.particles.size(); ++k) CHECK(s.particles[k].mass == Approx(0.2));

  // Stretch: (nu-1) nv + nu (nv-1) = 9 + 8; shear: 2 (nu-1)(nv-1) = 12;
  // bend: (nu-2) nv + nu (nv-2) = 6 + 4.
  const int stretch_u = (nu - 1) * nv, stretch_v = nu * (nv - 1), shear = 2 * (nu - 1) * (nv - 1);
  const int bend_u = (nu - 2) * nv, bend_v = nu * (nv - 2);
  REQUIRE(s.springs.size() == static_cast<std::size_t>(stretch_u + stretch_v + shear + bend_u + bend_v));
  CHECK(count_with_rest(s, 1.0) == stretch_u);
  CHECK(count_with_rest(s, 2.0) == stretch_v + bend_u);  // bend along u spans 2 du = 2 m = dv
  CHECK(count_with_rest(s, std::sqrt(5.0)) == shear);
  CHECK(count_with_rest(s, 4.0) == bend_v);
  // Per-kind stiffness and the common damping, in the documented order.
  CHECK(s.springs[0].stiffness == 100.0);
  CHECK(s.springs[stretch_u + stretch_v].stiffness == 10.0);
  CHECK(s.springs.back().stiffness == 1.0);
  for (const SpringDesc& spring : s.springs) CHECK(spring.damping == 0.5);
  CHECK(s.springs[0].a == 1);
  CHECK(s.springs[0].b == 2);

  // Two triangles per cell, indices of the sheet, counter-clockwise about +z.
  REQUIRE(s.triangles.size() == static_cast<std::size_t>(2 * (nu - 1) * (nv - 1)));
  for (const auto& t : s.triangles) {
    const Vec3 n = (s.particles[t[1]].position - s.particles[t[0]].position)
                       .cross(s.particles[t[2]].position - s.particles[t[0]].position);
    CHECK(n.normalized().isApprox(Vec3::UnitZ()));
    for (const int i : t) CHECK((i >= 1 && i < 1 + nu * nv));
  }
  CHECK(s.triangles[0] == std::array<int, 3>{1, 2, 1 + nu + 1});
  const Model m = build_model(s);
  CHECK(m.triangles == s.triangles);
}

TEST_CASE("cloth: shear and bend springs only when their stiffness is given", "[generators]") {
  const SceneDesc s = load(R"(duration: 1
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [3, 3], stiffness: {stretch: 10}}]
)");
  CHECK(s.springs.size() == 12);  // 2 x 3 x 2 structural only
  CHECK(s.particles.size() == 9);
  CHECK(s.particles[0].mass == Approx(1.0 / 9));  // default total mass 1 kg
}

TEST_CASE("cloth: axes orient the sheet, pins by name and by index", "[generators]") {
  const SceneDesc s = load(R"(duration: 1
cloth:
  - {name: flag, corner: [0, 0, 0], size: [2, 1], resolution: [3, 2], axes: [[0, 2, 0], [0, 0, 5]],
     stiffness: {stretch: 10}, pin: [top_corners, [1, 0]]}
)");
  // Axes are normalised: u = +y, v = +z.
  CHECK(s.particles[2].position.isApprox(Vec3(0, 2, 0)));
  CHECK(s.particles[3].position.isApprox(Vec3(0, 0, 1)));
  std::set<std::string> fixed;
  for (const ParticleDesc& p : s.particles) {
    if (p.fixed) fixed.insert(p.name);
  }
  CHECK(fixed == std::set<std::string>{"flag[0,1]", "flag[2,1]", "flag[1,0]"});
  CHECK(s.triangles.size() == 4);
  const Vec3 n = (s.particles[1].position - s.particles[0].position).cross(s.particles[4].position - s.particles[0].position);
  CHECK(n.normalized().isApprox(Vec3::UnitX()));  // u x v = y x z = x
}

TEST_CASE("cloth: every named pin selects the documented grid points", "[generators]") {
  const std::pair<const char*, std::set<std::string>> cases[] = {
      {"corners", {"c[0,0]", "c[2,0]", "c[0,1]", "c[2,1]"}},
      {"top_edge", {"c[0,1]", "c[1,1]", "c[2,1]"}},
      {"bottom_edge", {"c[0,0]", "c[1,0]", "c[2,0]"}},
      {"left_edge", {"c[0,0]", "c[0,1]"}},
      {"right_edge", {"c[2,0]", "c[2,1]"}},
      {"bottom_corners", {"c[0,0]", "c[2,0]"}},
      {"left_corners", {"c[0,0]", "c[0,1]"}},
      {"right_corners", {"c[2,0]", "c[2,1]"}},
  };
  for (const auto& [pin, expected] : cases) {
    CAPTURE(pin);
    const SceneDesc s = load(std::string("duration: 1\ncloth: [{name: c, corner: [0, 0, 0], size: [1, 1], "
                                         "resolution: [3, 2], stiffness: {stretch: 1}, pin: [") +
                             pin + "]}]\n");
    std::set<std::string> fixed;
    for (const ParticleDesc& p : s.particles) {
      if (p.fixed) fixed.insert(p.name);
    }
    CHECK(fixed == expected);
  }
}

TEST_CASE("rope: particles between the ends, springs, bend springs and pins", "[generators]") {
  const SceneDesc s = load(R"(duration: 1
rope: [{name: r, start: [0, 0, 2], end: [3, 0, 2], segments: 3, mass: 0.8, stiffness: 50, bend: 5,
        damping: 0.1, pin: [start, end]}]
springs: [{between: ["r[1]", "r[2]"], stiffness: 7}]
)");
  REQUIRE(s.particles.size() == 4);
  CHECK(s.particles[0].name == "r[0]");
  CHECK(s.particles[3].name == "r[3]");
  CHECK(s.particles[3].position == Vec3(3, 0, 2));
  CHECK(s.particles[1].position.isApprox(Vec3(1, 0, 2)));
  CHECK(s.particles[0].fixed);
  CHECK(s.particles[3].fixed);
  CHECK_FALSE(s.particles[1].fixed);
  CHECK(s.particles[1].mass == Approx(0.2));
  // The scene's own spring first (naming generated particles), then 3 + 2 generated.
  REQUIRE(s.springs.size() == 6);
  CHECK(s.springs[0].stiffness == 7.0);
  CHECK(s.springs[0].a == 1);
  CHECK(s.springs[0].b == 2);
  CHECK(s.springs[1].rest_length == Approx(1.0).epsilon(kLengthTolerance));
  CHECK(s.springs[4].rest_length == Approx(2.0).epsilon(kLengthTolerance));
  CHECK(s.springs[4].stiffness == 5.0);
  CHECK(s.triangles.empty());
}

TEST_CASE("soft_body: lattice counts and rest lengths", "[generators]") {
  // 3 x 2 x 2 lattice of 1 m cells.
  const SceneDesc s = load(R"(duration: 1
soft_body: [{name: j, corner: [0, 0, 0], size: [2, 1, 1], resolution: [3, 2, 2],
             stiffness: {structural: 100, shear: 10}, pin: [[2, 1, 1]]}]
)");
  const int nx = 3, ny = 2, nz = 2;
  REQUIRE(s.particles.size() == nx * ny * nz);
  CHECK(s.particles[1 + nx * (1 + ny * 1)].name == "j[1,1,1]");
  CHECK(s.particles.back().fixed);
  const int structural = (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1);  // 8 + 6 + 6
  const int faces = 2 * ((nx - 1) * (ny - 1) * nz + (nx - 1) * ny * (nz - 1) + nx * (ny - 1) * (nz - 1));
  const int bodies = 4 * (nx - 1) * (ny - 1) * (nz - 1);
  REQUIRE(s.springs.size() == static_cast<std::size_t>(structural + faces + bodies));
  CHECK(count_with_rest(s, 1.0) == structural);
  CHECK(count_with_rest(s, std::sqrt(2.0)) == faces);
  CHECK(count_with_rest(s, std::sqrt(3.0)) == bodies);
}

TEST_CASE("generators: bad keys are located and explained", "[generators]") {
  struct Case {
    const char* yaml;
    int line, column;
    const char* path;
    const char* message;
  };
  const Case cases[] = {
      {"duration: 1\ncloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [1, 3], stiffness: {stretch: 1}}]\n",
       2, 65, "cloth[0].resolution[0]", "must be between 2 and 4096 (got 1)"},
      {"duration: 1\ncloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [2, 2], stiffness: {stretch: 1}, "
       "pin: [[2, 0]]}]\n",
       2, 104, "cloth[0].pin[0][0]", "grid index 2 out of range along the first axis (i)"},
      {"duration: 1\ncloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [2, 2], stiffness: {stretch: 1}, "
       "pin: [top]}]\n",
       2, 103, "cloth[0].pin[0]", "unknown pin 'top'"},
      {"duration: 1\ncloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [2, 2], stiffness: {stretch: 1}, "
       "axes: [[1, 0, 0], [2, 0, 0]]}]\n",
       2, 103, "cloth[0].axes", "the two axes are parallel"},
      {"duration: 1\ncloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [2, 2], stiffness: {shear: 1}}]\n",
       2, 83, "cloth[0].stiffness", "missing required key 'stretch'"},
      {"duration: 1\nparticles: [{name: 'r[0]', position: [0, 0, 0]}]\nrope: [{name: r, start: [0, 0, 0], end: [1, 0, 0], "
       "segments: 2, stiffness: 1}]\n",
       3, 15, "rope[0].name", "the generated particle name 'r[0]' is already used by particles[0]"},
      {"duration: 1\nrope: [{name: r, start: [0, 0, 0], end: [0, 0, 0], segments: 2, stiffness: 1}]\n", 2, 41,
       "rope[0].end", "the rope's end is its start"},
      {"duration: 1\nrope: [{name: r, start: [0, 0, 0], end: [1, 0, 0], segments: 2.5, stiffness: 1}]\n", 2, 62,
       "rope[0].segments", "expected an integer, got a number (2.5)"},
      {"duration: 1\nsoft_body: [{name: j, corner: [0, 0, 0], size: [1, 1, 0], resolution: [2, 2, 2], "
       "stiffness: {structural: 1}}]\n",
       2, 55, "soft_body[0].size[2]", "must be > 0 (got 0)"},
      {"duration: 1\nsprings: [{between: ['s[0,0]', 's[9,9]'], stiffness: 1}]\ncloth: [{name: s, corner: [0, 0, 0], "
       "size: [1, 1], resolution: [2, 2], stiffness: {stretch: 1}}]\n",
       2, 32, "springs[0].between[1]", "unknown particle 's[9,9]'"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.yaml);
    const std::vector<Diagnostic> d = diagnostics_of(c.yaml);
    REQUIRE(!d.empty());
    CHECK(d[0].message.find(c.message) != std::string::npos);
    CHECK(d[0].path == c.path);
    CHECK(d[0].line == c.line);
    CHECK(d[0].column == c.column);
  }
}

TEST_CASE("generators: a broken generator is reported once, not again by every spring naming it",
          "[generators]") {
  const std::vector<Diagnostic> d = diagnostics_of(R"(duration: 1
particles: [{name: anchor, position: [0, 0, 2]}]
springs:
  - {between: [anchor, "sheet[0,0]"], stiffness: 1}
  - {between: [anchor, "sheet[1,0]"], stiffness: 1}
  - {between: [anchor, "sheets[1,0]"], stiffness: 1}
cloth: [{name: sheet, corner: [0, 0, 0], size: [1, 1], resolution: [1, 2], stiffness: {stretch: 1}}]
)");
  REQUIRE(d.size() == 2);  // the resolution, and the name no generator makes
  CHECK(d[0].path == "springs[2].between[1]");
  CHECK(d[0].message == "unknown particle 'sheets[1,0]'");
  CHECK(d[1].path == "cloth[0].resolution[0]");
}

}  // namespace physim::scene
