// What a Model turns into for the renderer: cloth drawn as its surface (no
// markers on its vertices, no lines along its springs), everything else as
// before, and the collision planes as the collision pass sees them.
#include <catch2/catch.hpp>

#include "physim/collision/geometry.hpp"
#include "physim/render/frame_setup.hpp"

using namespace physim;

TEST_CASE("scene_geometry draws cloth as a mesh and keeps other particles, springs and planes", "[render]") {
  // Particles 0-3 are a cloth cell (two triangles), 4 is a ball with a radius,
  // 5 a point attached to the cloth by a spring.
  Model model;
  const int n = 6;
  model.layout.particle_count = n;
  model.particles.mass.assign(n, 1.0);
  model.particles.inv_mass.assign(n, 1.0);
  model.particles.radius = {0.0, 0.0, 0.0, 0.0, 0.25, 0.0};
  model.particles.charge.assign(n, 0.0);
  model.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto add_spring = [&](int i, int j) {
    model.springs.i.push_back(i);
    model.springs.j.push_back(j);
    model.springs.rest_length.push_back(1.0);
    model.springs.stiffness.push_back(1.0);
    model.springs.damping.push_back(0.0);
  };
  add_spring(0, 1);  // stretch: on the mesh
  add_spring(0, 2);  // shear: on the mesh
  add_spring(3, 5);  // from the mesh to a free point: drawn
  add_spring(4, 5);  // between non-mesh particles: drawn
  model.planes.push_back(collision::make_plane(Vec3(0, 0, -1), Vec3(0, 0, 1), 1.0, 0.0, true, 4.0, 2.0, Vec3(1, 0, 0)));

  const render::SceneGeometry g = render::scene_geometry(model);
  REQUIRE(g.markers_listed);
  CHECK(g.markers == std::vector<int>{4, 5});
  REQUIRE(g.springs.size() == 2);
  CHECK(g.springs[0] == std::array<int, 2>{3, 5});
  CHECK(g.springs[1] == std::array<int, 2>{4, 5});
  CHECK(g.triangles == model.triangles);
  REQUIRE(g.planes.size() == 1);
  const render::RenderPlane& p = g.planes[0];
  CHECK(p.finite);
  CHECK(p.half_u == 2.0);
  CHECK(p.half_v == 1.0);
  // The renderer's convention: axis_u x axis_v = normal.
  CHECK((p.axis_u.cross(p.axis_v) - p.normal).norm() < 1e-15);
}
