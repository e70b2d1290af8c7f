// What a scene will hold, counted before it is built (scene/scene_size.hpp):
// the generators' counts from their parameters equal what they make, the node
// scan equals the tree's node count, and the loader's hooks run before the
// tree is built and before any generator expands.
#include <catch2/catch.hpp>

#include <string>

#include "physim/core/errors.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/scene/yaml_limits.hpp"

namespace physim::scene {
namespace {

double name_bytes(const SceneDesc& scene, std::size_t first) {
  double sum = 0.0;
  for (std::size_t i = first; i < scene.particles.size(); ++i) sum += static_cast<double>(scene.particles[i].name.size());
  return sum;
}

constexpr const char* kGenerators = R"(duration: 1.0
particles:
  - {name: lone, position: [5, 5, 5], mass: 1}
springs:
  - {between: [lone, 'sheet[0,0]'], stiffness: 1.0}
  - {between: [lone, 'rope[1]'], stiffness: 1.0}
cloth:
  - {name: sheet, corner: [0, 0, 0], size: [1, 1], resolution: [NU, NV], stiffness: {stretch: 1.0, SHEAR}}
rope:
  - {name: rope, start: [0, 0, 2], end: [1, 0, 2], segments: SEG, stiffness: 1.0, BEND}
soft_body:
  - {name: jelly, corner: [3, 0, 0], size: [1, 1, 1], resolution: [NX, 3, 12], stiffness: {structural: 1.0, SHEAR}}
)";

std::string fill(std::string text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
  return text;
}

TEST_CASE("the generators' counts from their parameters equal what they make", "[scene][generators]") {
  const auto [nu, nv, seg, nx, extras] =
      GENERATE(std::make_tuple("2", "2", "1", "2", false), std::make_tuple("13", "7", "9", "11", true),
               std::make_tuple("100", "101", "1000", "2", true), std::make_tuple("10", "3", "99", "10", false));
  std::string text = fill(fill(fill(fill(kGenerators, "NU", nu), "NV", nv), "SEG", seg), "NX", nx);
  text = fill(fill(text, "SHEAR", extras ? "shear: 2.0, bend: 0.5" : "shear: 0.0"), "BEND", extras ? "bend: 1.0" : "damping: 0.0");
  text = fill(text, "{structural: 1.0, shear: 2.0, bend: 0.5}", "{structural: 1.0, shear: 2.0}");
  const YAML::Node root = YAML::Load(text);
  const SceneCounts counts = count_scene(root);
  const SceneDesc scene = load_scene_text(text, "gen.yaml");
  CHECK(counts.generated_particles == static_cast<double>(scene.particles.size() - 1));
  CHECK(counts.generated_springs == static_cast<double>(scene.springs.size() - 2));
  CHECK(counts.listed_springs == 2.0);
  CHECK(counts.generated_triangles == static_cast<double>(scene.triangles.size()));
  CHECK(counts.generated_name_bytes == name_bytes(scene, 1));
  CHECK(counts.rigid_bodies == 0.0);
}

TEST_CASE("malformed generator counts add nothing and leave the error to the validator", "[scene][generators]") {
  const YAML::Node root = YAML::Load(
      // The last of each list is beyond the reader's limits: an invalid scene (exit 3), not a resource refusal.
      "cloth: [{resolution: [x, 3]}, {resolution: 7}, 3, {resolution: [4096, 4096]}, {resolution: [4097, 2]}]\n"
      "rope: [{segments: -4}, {segments: [1]}, {segments: 1000001}]\n"
      "soft_body: [{resolution: [2, 2]}, {resolution: [257, 2, 2]}]\nrigid_bodies: [{}, {}]\n");
  const SceneCounts counts = count_scene(root);
  CHECK(counts.generated_particles == 0.0);
  CHECK(counts.generated_springs == 0.0);
  CHECK(counts.rigid_bodies == 2.0);
}

TEST_CASE("the node scan counts what yaml-cpp builds", "[scene]") {
  const std::string text = GENERATE(std::string("duration: 1\n"), std::string("a: [1, 2, {b: c, d: [e, f]}]\n"),
                                    std::string("particles:\n  - name: a\n    position: [0, 0, 0]\n  - ~\n"),
                                    std::string(kGenerators));
  YAML::Mark where;
  CHECK(count_yaml_nodes(text) == static_cast<double>(count_nodes(YAML::Load(text), 1u << 20, where)));
  CHECK(count_yaml_nodes("a: [1, 2\n") == 0.0);  // not YAML: the load reports it
}

TEST_CASE("the loader's checks run before the tree and before the generators", "[scene]") {
  const std::string text = fill(fill(fill(fill(fill(fill(kGenerators, "NU", "64"), "NV", "64"), "SEG", "5"), "NX", "4"),
                                     "SHEAR", "shear: 0.0"), "BEND", "damping: 0.0");
  LoadChecks checks;
  double parsed_nodes = -1.0;
  std::size_t particles_seen = 0;
  checks.before_parse = [&](const ParseSize& size) { parsed_nodes = size.nodes; };
  checks.before_generators = [&](const SceneDesc& partial, const ParseSize&, const SceneCounts& counts) {
    particles_seen = partial.particles.size();
    if (counts.generated_particles > 4000.0) throw ResourceError("too many");
  };
  CHECK_THROWS_AS(load_scene_text(text, "gen.yaml", {}, &checks), ResourceError);
  CHECK(parsed_nodes == count_yaml_nodes(text));
  CHECK(particles_seen == 1);  // only the explicit particle: nothing was generated yet
  // A refusal before the parse: the tree is never built (a syntax error would otherwise be reported).
  checks.before_parse = [](const ParseSize&) { throw ResourceError("no"); };
  CHECK_THROWS_AS(load_scene_text("a: [", "bad.yaml", {}, &checks), ResourceError);
}

}  // namespace
}  // namespace physim::scene
