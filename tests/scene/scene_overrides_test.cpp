// `--set PATH=VALUE` overrides: every path form, creation of missing keys,
// diagnostics that name the override, and the usage errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "physim/core/errors.hpp"
#include "physim/scene/scene_loader.hpp"

namespace physim::scene {
namespace {

const char* const kScene = R"(duration: 1
particles:
  - {name: a, position: [0, 0, 0]}
  - {name: b, position: [1, 0, 0], mass: 2}
  - {position: [0, 2, 0]}
springs:
  - {between: [a, b], stiffness: 10}
interactions:
  - {type: coulomb}
)";

SceneDesc load_with(const std::vector<std::string>& overrides) {
  return load_scene_text(kScene, "scene.yaml", overrides);
}

/// The UsageError message of loading kScene with `overrides`.
std::string usage_error(const std::vector<std::string>& overrides) {
  try {
    load_with(overrides);
  } catch (const UsageError& e) {
    return e.what();
  }
  FAIL("expected a UsageError");
  return {};
}

std::vector<Diagnostic> scene_errors(const std::vector<std::string>& overrides) {
  try {
    load_with(overrides);
  } catch (const SceneError& e) {
    return e.diagnostics();
  }
  FAIL("expected a SceneError");
  return {};
}

}  // namespace

TEST_CASE("overrides replace values by path", "[scene]") {
  SECTION("a key that the file lacks is created, with its mapping") {
    const SceneDesc s = load_with({"solver.dt=1.0e-4", "output.rate=25", "drag=0.5"});
    CHECK(s.solver.dt == 1.0e-4);
    CHECK(s.output.rate == 25.0);
    CHECK(s.drag == 0.5);
  }
  SECTION("a list item by index") {
    CHECK(load_with({"particles[0].mass=3"}).particles[0].mass == 3.0);
  }
  SECTION("a particle by name, and by default name") {
    const SceneDesc s = load_with({"particles[b].mass=4", "particles[p2].charge=1e-6"});
    CHECK(s.particles[1].mass == 4.0);
    CHECK(s.particles[2].charge == 1.0e-6);
  }
  SECTION("a value parsed as YAML") {
    const SceneDesc s = load_with({"gravity=[0, 0, -1]", "particles[1].velocity=[1,2,3]"});
    CHECK(s.gravity == Vec3(0, 0, -1));
    CHECK(s.particles[1].velocity == Vec3(1, 2, 3));
  }
  SECTION("one component of a vector") {
    const SceneDesc s = load_with({"particles[a].position[2]=5"});
    CHECK(s.particles[0].position == Vec3(0, 0, 5));
    CHECK(s.springs[0].rest_length == Approx(std::sqrt(26.0)));  // from the new position
  }
  SECTION("a spring end") {
    const SceneDesc s = load_with({"springs[0].between[1]=2"});
    CHECK(s.springs[0].b == 2);
  }
  SECTION("a whole list item") {
    const SceneDesc s = load_with({"particles[2]={name: c, position: [9, 9, 9]}"});
    CHECK(s.particles[2].name == "c");
    CHECK(s.particles[2].position == Vec3(9, 9, 9));
  }
  SECTION("an interaction constant of its type") {
    CHECK(load_with({"interactions[0].k=2"}).coulomb->k == 2.0);
  }
  SECTION("in order, the last one winning") {
    const SceneDesc s = load_with({"duration=2", "duration=3"});
    CHECK(s.duration == 3.0);
    CHECK(s.overrides == std::vector<std::string>{"duration=2", "duration=3"});
  }
  SECTION("leaving the source text untouched") {
    CHECK(load_with({"duration=7"}).source_text == kScene);
  }
}

TEST_CASE("a bad overridden value is reported against the override", "[scene]") {
  const auto d = scene_errors({"solver.dt=-1"});
  REQUIRE(d.size() == 1);
  CHECK(d[0].file == "--set solver.dt=-1");
  CHECK(d[0].line == 0);
  CHECK(d[0].column == 0);
  CHECK(d[0].path == "solver.dt");
  CHECK(d[0].message == "must be > 0 (got -1)");
  CHECK_THAT(d[0].format(), Catch::StartsWith("--set solver.dt=-1: error: solver.dt: must be > 0"));

  SECTION("including problems inside a replaced subtree") {
    const auto inner = scene_errors({"gravity=[0, 0, .nan]", "particles[p2]={mass: 1}"});
    REQUIRE(inner.size() == 2);
    CHECK(inner[0].file == "--set gravity=[0, 0, .nan]");
    CHECK(inner[0].path == "gravity[2]");
    CHECK(inner[1].file == "--set particles[p2]={mass: 1}");
    CHECK(inner[1].message == "missing required key 'position'");
  }
  SECTION("while file problems keep their lines, and come first") {
    const auto mixed = scene_errors({"particles[0].name=x", "duration=0"});
    REQUIRE(mixed.size() == 2);
    CHECK(mixed[0].file == "scene.yaml");
    CHECK(mixed[0].line == 7);  // springs[0].between[0] now names a missing particle
    CHECK(mixed[0].column == 16);
    CHECK(mixed[1].file == "--set duration=0");
  }
}

TEST_CASE("malformed overrides are usage errors", "[scene]") {
  CHECK(usage_error({"solver.dtt=1"}) ==
        "--set solver.dtt=1: unknown key 'dtt' in 'solver' (did you mean 'dt'?)");
  CHECK(usage_error({"durations=1"}) ==
        "--set durations=1: unknown key 'durations' at the top level (did you mean 'duration'?)");
  CHECK(usage_error({"particles[0].mas=1"}) ==
        "--set particles[0].mas=1: unknown key 'mas' in 'particles[0]' (did you mean 'mass'?)");
  CHECK(usage_error({"interactions[0].G=1"}) ==
        "--set interactions[0].G=1: unknown key 'G' in 'interactions[0]'");
  CHECK_THAT(usage_error({"solver.dt"}), Catch::Contains("expected PATH=VALUE"));
  CHECK_THAT(usage_error({"=1"}), Catch::Contains("malformed path"));
  CHECK_THAT(usage_error({"solver..dt=1"}), Catch::Contains("malformed path"));
  CHECK_THAT(usage_error({"particles[0=1"}), Catch::Contains("malformed path"));
  CHECK(usage_error({"duration.x=1"}) == "--set duration.x=1: 'duration' is not a mapping");
  CHECK(usage_error({"gravity.x=1"}) == "--set gravity.x=1: 'gravity' is not a mapping");
  CHECK(usage_error({"duration[0]=1"}) == "--set duration[0]=1: 'duration' is not a list");
  CHECK(usage_error({"particles[3].mass=1"}) ==
        "--set particles[3].mass=1: index 3 out of range: 'particles' has 3 items (0 to 2)");
  CHECK_THAT(usage_error({"particles[-1].mass=1"}), Catch::Contains("out of range"));
  CHECK(usage_error({"particles[bb].mass=1"}) ==
        "--set particles[bb].mass=1: no item named 'bb' in 'particles' (did you mean 'b'?)");
  CHECK_THAT(usage_error({"springs[s].stiffness=1"}), Catch::Contains("have no names"));
  CHECK(usage_error({"gravity[0]=1"}) == "--set gravity[0]=1: 'gravity' is not in the scene");
  CHECK_THAT(usage_error({"output.frames.fsp=1"}), Catch::Contains("did you mean 'fps'?"));
  CHECK_THAT(usage_error({"gravity=[0, 0"}), Catch::Contains("the value is not valid YAML"));
  CHECK_THAT(usage_error({"duration=2", "bogus=1"}), Catch::StartsWith("--set bogus=1: unknown key"));
}

TEST_CASE("overrides on a file that is not a mapping are still checked for form", "[scene]") {
  CHECK_THROWS_AS(load_scene_text("- 1\n", "x.yaml", {"solver.dt"}), UsageError);
  CHECK_THROWS_AS(load_scene_text("- 1\n", "x.yaml", {"solver.dt=1"}), SceneError);
}

}  // namespace physim::scene
