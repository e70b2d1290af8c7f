// Hostile YAML (scene/yaml_limits.hpp): deep nesting, alias bombs and huge
// files end in a clear error at a bounded cost, and ordinary scenes, however
// large, never reach the limits.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "physim/core/errors.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/scene/yaml_limits.hpp"

namespace physim::scene {
namespace {

std::string first_message(const std::string& yaml) {
  try {
    load_scene_text(yaml, "hostile.yaml");
  } catch (const SceneError& e) {
    return e.diagnostics().at(0).format();
  }
  FAIL("expected a SceneError");
  return "";
}

/// `levels` levels of `width` aliases, each level referring to the previous one:
/// width^levels nodes when expanded, from O(levels * width) bytes.
std::string alias_bomb(int levels, int width) {
  std::ostringstream yaml;
  yaml << "duration: 1.0\nl0: &l0 [x]\n";
  for (int level = 1; level <= levels; ++level) {
    yaml << 'l' << level << ": &l" << level << " [";
    for (int i = 0; i < width; ++i) yaml << (i ? ", *l" : "*l") << level - 1;
    yaml << "]\n";
  }
  return yaml.str();
}

}  // namespace

TEST_CASE("deep nesting is an error at its place, not a stack overflow", "[scene][hostile]") {
  // 100 000 levels: yaml-cpp's depth guard stops the recursive parser.
  std::string deep = "duration: 1.0\nx: ";
  deep.append(100000, '[').append(100000, ']').append("\n");
  const std::string message = first_message(deep);
  CHECK_THAT(message, Catch::StartsWith("hostile.yaml:2:"));
  CHECK_THAT(message, Catch::Contains("nesting deeper than"));
  std::string maps = "duration: 1.0\nx: ";
  for (int i = 0; i < 50000; ++i) maps.append("{a: ");
  maps.append("1").append(50000, '}').append("\n");
  CHECK_THAT(first_message(maps), Catch::Contains("nesting deeper than"));
}

TEST_CASE("an alias bomb is refused within the node budget, in bounded time", "[scene][hostile]") {
  // 10^12 nodes when expanded; refused after visiting about 2 per byte.
  const std::string bomb = alias_bomb(12, 10);
  const auto start = std::chrono::steady_clock::now();
  CHECK_THAT(first_message(bomb), Catch::Contains("an alias bomb"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The budget is ~1300 nodes here: a second would mean the walk expanded far beyond it.
  CHECK(seconds < 1.0);

  // Small aliases are fine: the same values reused in a few places.
  const std::string reuse =
      "duration: 1.0\nparticles:\n  - {position: &p [0, 0, 1], mass: &m 2}\n  - {position: *p, mass: *m}\n"
      "  - {position: *p, mass: *m, velocity: [1, 0, 0]}\n";
  const SceneDesc desc = load_scene_text(reuse, "reuse.yaml");
  CHECK(desc.particles.size() == 3);
  CHECK(desc.particles[2].mass == 2.0);
}

TEST_CASE("the node budget never refuses an alias-free document", "[scene][hostile]") {
  // The densest alias-free YAML: one-character scalars in a flow list, 2 bytes
  // per node; the budget is 2 per byte, so 4x the nodes there are.
  std::string dense = "[0";
  for (int i = 0; i < 200000; ++i) dense += ",0";
  dense += "]";
  const YAML::Node root = YAML::Load(dense);
  YAML::Mark where;
  const std::size_t budget = node_budget(dense.size());
  const std::size_t nodes = count_nodes(root, budget, where);
  CHECK(nodes == 200002);  // the list and its items
  CHECK(nodes <= budget);
  // And a bomb of the same size is caught: 10^6 nodes from ~100 bytes.
  const YAML::Node bomb = YAML::Load(alias_bomb(6, 10));
  CHECK(count_nodes(bomb, node_budget(alias_bomb(6, 10).size()), where) > node_budget(alias_bomb(6, 10).size()));
}

TEST_CASE("a scene above the size cap is refused before it is parsed", "[scene][hostile]") {
  const auto path = std::filesystem::temp_directory_path() / "physim_huge_scene.yaml";
  {
    std::ofstream out(path, std::ios::binary);
    out << "duration: 1.0\n# ";
    out << std::string(kMaxSceneBytes, 'x');  // one comment line past the cap
  }
  REQUIRE_THROWS_AS(load_scene_file(path.string()), ResourceError);
  REQUIRE_THROWS_WITH(load_scene_file(path.string()), Catch::Contains("at most 32 MiB"));
  std::filesystem::remove(path);
  // A device is cut at the cap instead of being read forever.
  REQUIRE_THROWS_WITH(load_scene_file("/dev/zero"), Catch::Contains("reading stopped there"));
}

}  // namespace physim::scene
