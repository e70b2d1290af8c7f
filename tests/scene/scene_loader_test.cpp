// Scene loading: defaults, name resolution, and every kind of error with its
// location, path and message. Inline YAML strings (MuJoCo's inline-XML tests).
#include <catch2/catch.hpp>

#include "physim/integrators/registry.hpp"
#include <limits>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "physim/core/errors.hpp"
#include "physim/scene/did_you_mean.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/scene/schema_text.hpp"

namespace physim::scene {
namespace {

/// The diagnostics `yaml` produces; fails the test if it loads.
std::vector<Diagnostic> diagnostics_of(const std::string& yaml,
                                       const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(yaml, "test.yaml", overrides);
  } catch (const SceneError& e) {
    return e.diagnostics();
  }
  FAIL("expected a SceneError for:\n" << yaml);
  return {};
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

const std::filesystem::path kSourceDir = PHYSIM_SOURCE_DIR;

}  // namespace

TEST_CASE("a one-line scene gets every documented default", "[scene]") {
  const SceneDesc s = load_scene_text("duration: 2.5\n", "dir/falling_ball.yaml");
  CHECK(s.name == "falling_ball");
  CHECK(s.duration == 2.5);
  CHECK(s.solver.integrator == "dopri5");
  CHECK(s.solver.dt == 1.0e-3);
  CHECK_FALSE(s.solver.dt_given);
  CHECK(s.solver.rtol == 1.0e-6);
  CHECK(s.solver.atol == 1.0e-9);
  CHECK(s.solver.dt_min == 1.0e-12);
  CHECK(s.solver.dt_max == std::numeric_limits<double>::infinity());
  CHECK_FALSE(s.solver.extrapolate);
  CHECK(s.output.path.empty());
  CHECK(s.output.rate == 60.0);
  CHECK(s.gravity == Vec3::Zero());
  CHECK(s.drag == 0.0);
  CHECK(s.particles.empty());
  CHECK(s.springs.empty());
  CHECK_FALSE(s.gravitation.has_value());
  CHECK_FALSE(s.coulomb.has_value());
  CHECK(s.source_path == "dir/falling_ball.yaml");
  CHECK(s.source_text == "duration: 2.5\n");
  CHECK(s.overrides.empty());
}

TEST_CASE("every key is read into SceneDesc", "[scene]") {
  const std::string yaml = R"(# comment
name: full
duration: 4
solver: {integrator: verlet, dt: 2.0e-4}
output: {path: out/full.h5, rate: 30}
gravity: [0, 0, -9.81]
drag: 0.25
particles:
  - {name: a, position: [0, 0, 1], velocity: [1, 2, 3], mass: 2, radius: 0.5, charge: -1.5e-6}
  - {position: [1, 0, 1], fixed: true}
  - position: [3, 4, 1]
springs:
  - {between: [a, 1], stiffness: 100, damping: 0.5, rest_length: 0.75}
  - {between: [p2, a], stiffness: 0}
interactions:
  - {type: gravitation, G: 1.0, softening: 0.01}
  - {type: coulomb, k: 2.0, softening: 0.02}
)";
  const SceneDesc s = load_scene_text(yaml, "full.yaml");
  CHECK(s.name == "full");
  CHECK(s.duration == 4.0);
  CHECK(s.solver.integrator == "verlet");
  CHECK(s.solver.dt == 2.0e-4);
  CHECK(s.output.path == "out/full.h5");
  CHECK(s.output.rate == 30.0);
  CHECK(s.gravity == Vec3(0, 0, -9.81));
  CHECK(s.drag == 0.25);

  REQUIRE(s.particles.size() == 3);
  CHECK(s.particles[0].name == "a");
  CHECK(s.particles[0].position == Vec3(0, 0, 1));
  CHECK(s.particles[0].velocity == Vec3(1, 2, 3));
  CHECK(s.particles[0].mass == 2.0);
  CHECK(s.particles[0].radius == 0.5);
  CHECK(s.particles[0].charge == -1.5e-6);
  CHECK_FALSE(s.particles[0].fixed);
  CHECK(s.particles[1].name == "p1");
  CHECK(s.particles[1].mass == 1.0);
  CHECK(s.particles[1].velocity == Vec3::Zero());
  CHECK(s.particles[1].fixed);
  CHECK(s.particles[2].name == "p2");

  // Springs resolve names and indices; the default rest length is the initial distance.
  REQUIRE(s.springs.size() == 2);
  CHECK(s.springs[0].a == 0);
  CHECK(s.springs[0].b == 1);
  CHECK(s.springs[0].stiffness == 100.0);
  CHECK(s.springs[0].damping == 0.5);
  CHECK(s.springs[0].rest_length == 0.75);
  CHECK(s.springs[1].a == 2);
  CHECK(s.springs[1].b == 0);
  CHECK(s.springs[1].damping == 0.0);
  CHECK(s.springs[1].rest_length == 5.0);  // |(3, 4, 1) - (0, 0, 1)|

  REQUIRE(s.gravitation.has_value());
  CHECK(s.gravitation->G == 1.0);
  CHECK(s.gravitation->softening == 0.01);
  REQUIRE(s.coulomb.has_value());
  CHECK(s.coulomb->k == 2.0);
  CHECK(s.coulomb->softening == 0.02);
}

TEST_CASE("interaction constants default to SI values", "[scene]") {
  const SceneDesc s =
      load_scene_text("duration: 1\ninteractions: [{type: coulomb}, {type: gravitation}]\n", "x");
  REQUIRE(s.gravitation.has_value());
  CHECK(s.gravitation->G == 6.674e-11);
  CHECK(s.gravitation->softening == 0.0);
  REQUIRE(s.coulomb.has_value());
  CHECK(s.coulomb->k == 8.9875517923e9);
  CHECK(s.coulomb->softening == 0.0);
}

TEST_CASE("numbers follow the YAML core schema", "[scene]") {
  const SceneDesc s = load_scene_text(
      "duration: 1e1\nparticles:\n  - {position: [+1., .5, -2.5E-1], mass: 3}\n", "x");
  CHECK(s.duration == 10.0);
  CHECK(s.particles[0].position == Vec3(1.0, 0.5, -0.25));
  CHECK(s.particles[0].mass == 3.0);
}

TEST_CASE("every shipped scene loads", "[scene]") {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSourceDir / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path());
    CHECK_NOTHROW(load_scene_file(entry.path().string()));
    ++count;
  }
  CHECK(count > 0);
}

TEST_CASE("the embedded schema is the file in schemas/", "[scene]") {
  CHECK(scene_schema_json() == read_file(kSourceDir / "schemas" / "scene.schema.json"));
}

TEST_CASE("load_scene_file reads bytes and reports I/O failures", "[scene]") {
  const auto dir = std::filesystem::temp_directory_path() / "physim_scene_loader_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "crlf.yaml").string();
  const std::string bytes = "duration: 3\r\nname: crlf\r\n";
  std::ofstream(path, std::ios::binary) << bytes;

  const SceneDesc s = load_scene_file(path, {"drag=0.5"});
  CHECK(s.source_text == bytes);
  CHECK(s.source_path == path);
  CHECK(s.overrides == std::vector<std::string>{"drag=0.5"});
  CHECK(s.name == "crlf");
  CHECK(s.drag == 0.5);

  CHECK_THROWS_AS(load_scene_file((dir / "missing.yaml").string()), IoError);
  CHECK_THROWS_AS(load_scene_file(dir.string()), IoError);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------
// Errors, one kind at a time

namespace {
struct ErrorCase {
  const char* what;
  const char* yaml;
  int line;
  int column;
  const char* path;
  const char* fragment;
};

// Positions are worked out from the text: line 1 is the first line of `yaml`.
const ErrorCase kErrorCases[] = {
    {"syntax", "duration: 1\nparticles: [\n", 3, 1, "", "end of sequence flow not found"},
    {"tab indentation", "solver:\n\tdt: 1\n", 2, 1, "", "tab character in indentation"},
    {"second document", "duration: 1\n---\nduration: 2\n", 2, 1, "", "one YAML document"},
    {"empty file", "", 1, 1, "", "the scene is empty"},
    {"comments only", "# nothing\n", 1, 1, "", "the scene is empty"},
    {"top level scalar", "hello\n", 1, 1, "", "the top level must be a mapping of keys, got a string"},
    {"top level list", "- 1\n", 1, 1, "", "top level must be a mapping"},
    {"unknown key", "duration: 1\ndrag_coefficient: 2\n", 2, 1, "", "unknown key 'drag_coefficient'"},
    {"did you mean", "duration: 1\nparticles:\n  - {position: [0, 0, 0], mas: 1}\n", 3, 27,
     "particles[0]", "unknown key 'mas' (did you mean 'mass'?)"},
    {"did you mean, case", "duration: 1\nGravity: [0, 0, 0]\n", 2, 1, "",
     "unknown key 'Gravity' (did you mean 'gravity'?)"},
    {"non-string key", "duration: 1\n[a]: 1\n", 2, 1, "", "a key must be a plain name, got a list"},
    {"duplicate key", "duration: 1\nsolver: {dt: 0.1, dt: 0.2}\n", 2, 19, "solver.dt",
     "duplicate key 'dt' (first given on line 2)"},
    {"rigid body with mass and density",
     "duration: 1\nrigid_bodies:\n  - {shape: sphere, size: 0.1, mass: 1, density: 2, position: [0, 0, 0]}\n", 3, 41,
     "rigid_bodies[0].density", "both mass and density are given"},
    {"embedded control without a pair", "duration: 1\nsolver: {integrator: euler, adaptive: embedded}\n", 2, 39,
     "solver.adaptive", "integrator 'euler' has no embedded error estimate"},
    {"dt_max not above dt_min", "duration: 1\nsolver: {dt_min: 0.1, dt_max: 0.1}\n", 2, 31, "solver.dt_max",
     "must be > dt_min (got dt_max = 0.1, dt_min = 0.1)"},
    {"negative atol", "duration: 1\nsolver: {atol: -1}\n", 2, 16, "solver.atol", "must be >= 0 (got -1)"},
    {"string for number", "duration: long\n", 1, 11, "duration",
     "expected a number, got a string ('long')"},
    {"quoted number", "duration: '3'\n", 1, 11, "duration", "expected a number, got a string ('3')"},
    {"boolean for number", "duration: 1\ndrag: no\n", 2, 7, "drag",
     "expected a number, got a boolean (no)"},
    {"null for number", "duration: ~\n", 1, 1, "duration", "expected a number, got nothing"},
    {"hex is not a number", "duration: 0x10\n", 1, 11, "duration", "expected a number"},
    {"list for number", "duration: [1]\n", 1, 11, "duration", "expected a number, got a list"},
    {"map where list expected", "duration: 1\nsprings: {a: 1}\n", 2, 10, "springs",
     "expected a list of springs, got a mapping"},
    {"list where map expected", "duration: 1\nsolver: [rk4]\n", 2, 9, "solver",
     "expected a mapping, got a list"},
    {"vector of wrong length", "duration: 1\ngravity: [0, 0, -9.81, 0]\n", 2, 10, "gravity",
     "must have 3 components (got 4)"},
    {"vector as scalar", "duration: 1\ngravity: -9.81\n", 2, 10, "gravity",
     "expected a list of 3 numbers, got a number (-9.81)"},
    {"vector component", "duration: 1\ngravity: [0, zero, 0]\n", 2, 14, "gravity[1]",
     "expected a number, got a string ('zero')"},
    {"nan", "duration: .NaN\n", 1, 11, "duration", "must be a finite number (got .NaN)"},
    {"inf", "duration: .inf\n", 1, 11, "duration", "must be a finite number (got .inf)"},
    {"negative inf", "duration: 1\ndrag: -.Inf\n", 2, 7, "drag", "must be a finite number"},
    {"overflow", "duration: 2e400\n", 1, 11, "duration", "must be a finite number (got 2e400)"},
    {"zero duration", "duration: 0\n", 1, 11, "duration", "must be > 0 (got 0)"},
    {"negative dt", "duration: 1\nsolver: {dt: -1e-3}\n", 2, 14, "solver.dt", "must be > 0 (got -1e-3)"},
    {"zero rate", "duration: 1\noutput: {rate: 0}\n", 2, 16, "output.rate", "must be > 0 (got 0)"},
    {"negative drag", "duration: 1\ndrag: -1\n", 2, 7, "drag", "must be >= 0 (got -1)"},
    {"zero mass", "duration: 1\nparticles:\n  - {position: [0, 0, 0], mass: 0.0}\n", 3, 33,
     "particles[0].mass", "must be > 0 (got 0.0)"},
    {"negative radius", "duration: 1\nparticles:\n  - {position: [0, 0, 0], radius: -2}\n", 3, 35,
     "particles[0].radius", "must be >= 0 (got -2)"},
    {"negative stiffness",
     "duration: 1\nparticles: [{position: [0, 0, 0]}, {position: [1, 0, 0]}]\n"
     "springs: [{between: [0, 1], stiffness: -1}]\n",
     3, 40, "springs[0].stiffness", "must be >= 0 (got -1)"},
    {"negative softening", "duration: 1\ninteractions: [{type: coulomb, softening: -1}]\n", 2, 43,
     "interactions[0].softening", "must be >= 0 (got -1)"},
    {"zero k", "duration: 1\ninteractions: [{type: coulomb, k: 0}]\n", 2, 35, "interactions[0].k",
     "must be > 0 (got 0)"},
    {"missing duration", "name: x\n", 1, 1, "", "missing required key 'duration'"},
    {"missing position", "duration: 1\nparticles:\n  - name: a\n    mass: 2\n", 3, 5, "particles[0]",
     "missing required key 'position'"},
    {"missing type", "duration: 1\ninteractions:\n  - {G: 1}\n", 3, 5, "interactions[0]",
     "missing required key 'type'"},
    {"empty name", "duration: 1\nname: ''\n", 2, 7, "name", "must not be empty"},
    {"numeric name", "duration: 1\nname: 12\n", 2, 7, "name", "expected a string, got a number (12)"},
    {"boolean fixed", "duration: 1\nparticles: [{position: [0, 0, 0], fixed: maybe}]\n", 2, 42,
     "particles[0].fixed", "expected true or false, got a string ('maybe')"},
    {"unknown particle",
     "duration: 1\nparticles: [{name: alpha, position: [0, 0, 0]}, {name: beta, position: [1, 0, 0]}]\n"
     "springs: [{between: [alpha, betta], stiffness: 1}]\n",
     3, 29, "springs[0].between[1]", "unknown particle 'betta' (did you mean 'beta'?)"},
    {"index out of range",
     "duration: 1\nparticles: [{position: [0, 0, 0]}, {position: [1, 0, 0]}]\n"
     "springs: [{between: [0, 5], stiffness: 1}]\n",
     3, 25, "springs[0].between[1]", "particle index 5 out of range"},
    {"index not integer",
     "duration: 1\nparticles: [{position: [0, 0, 0]}, {position: [1, 0, 0]}]\n"
     "springs: [{between: [1e0, 0], stiffness: 1}]\n",
     3, 22, "springs[0].between[0]", "must be an integer (got 1e0)"},
    {"boolean end",
     "duration: 1\nparticles: [{position: [0, 0, 0]}, {position: [1, 0, 0]}]\n"
     "springs: [{between: [true, 0], stiffness: 1}]\n",
     3, 22, "springs[0].between[0]", "expected a particle name or index, got a boolean (true)"},
    {"spring to itself",
     "duration: 1\nparticles: [{position: [0, 0, 0]}, {position: [1, 0, 0]}]\n"
     "springs: [{between: [p1, 1], stiffness: 1}]\n",
     3, 21, "springs[0].between", "spring connects particle 'p1' to itself"},
    {"coincident ends",
     "duration: 1\nparticles: [{position: [0, 0, 0]}, {position: [0, 0, 0]}]\n"
     "springs:\n  - between: [0, 1]\n    stiffness: 1\n",
     4, 5, "springs[0]", "start at the same position and no rest_length is given"},
    {"duplicate particle name",
     "duration: 1\nparticles:\n  - {name: x, position: [0, 0, 0]}\n  - {name: x, position: [1, 0, 0]}\n",
     4, 12, "particles[1].name", "duplicate particle name 'x' (already used by particles[0])"},
    {"unknown interaction", "duration: 1\ninteractions: [{type: gravity}]\n", 2, 23,
     "interactions[0].type", "unknown interaction type 'gravity'"},
    {"duplicate interaction", "duration: 1\ninteractions: [{type: coulomb}, {type: coulomb}]\n", 2,
     40, "interactions[1].type", "duplicate interaction type 'coulomb' (first in interactions[0])"},
    {"unknown integrator", "duration: 1\nsolver: {integrator: Euler}\n", 2, 22, "solver.integrator",
     "unknown integrator 'Euler' (did you mean 'euler'?)"},
    {"substeps without pbd", "duration: 1\nsolver: {integrator: rk4, substeps: 4}\n", 2, 27, "solver.substeps",
     "'substeps' applies only to the position-based integrators, not 'rk4'"},
};
}  // namespace

TEST_CASE("each kind of error is located, named and explained", "[scene]") {
  for (const ErrorCase& c : kErrorCases) {
    INFO(c.what << ":\n" << c.yaml);
    const std::vector<Diagnostic> d = diagnostics_of(c.yaml);
    REQUIRE_FALSE(d.empty());
    CHECK(d.front().file == "test.yaml");
    CHECK(d.front().line == c.line);
    CHECK(d.front().column == c.column);
    CHECK(d.front().path == c.path);
    CHECK_THAT(d.front().message, Catch::Contains(c.fragment));
    CHECK_FALSE(d.front().hint.empty());
  }
}

TEST_CASE("unknown integrators get a hint listing the registry", "[scene]") {
  const auto d = diagnostics_of("duration: 1\nsolver: {integrator: leapfrog}\n");
  REQUIRE(d.size() == 1);
  CHECK(d[0].message == "unknown integrator 'leapfrog'");
  std::string expected = "available integrators: ";
  for (const auto& info : physim::integrators::registry()) {
    if (expected.back() != ' ') expected += ", ";
    expected += info.name;
  }
  CHECK(d[0].hint == expected);
  CHECK_THAT(d[0].hint, Catch::StartsWith("available integrators: euler, midpoint, rk4, symplectic_euler, verlet"));
}

TEST_CASE("a misspelt required key is one error, not two", "[scene]") {
  const auto d = diagnostics_of("durration: 1\n");
  REQUIRE(d.size() == 1);
  CHECK(d[0].message == "unknown key 'durration' (did you mean 'duration'?)");
}

TEST_CASE("the formatted diagnostic carries location, path, message and hint", "[scene]") {
  const auto d = diagnostics_of("duration: 1\nparticles:\n  - {position: [0, 0, 0], mass: -1}\n");
  REQUIRE(d.size() == 1);
  CHECK(d[0].format() ==
        "test.yaml:3:33: error: particles[0].mass: must be > 0 (got -1)\n"
        "  hint: expected the mass [kg], > 0, default 1, e.g. `mass: 1.0`");
}

TEST_CASE("all errors of a file are reported at once, sorted by position", "[scene]") {
  const std::string yaml = R"(springs:
  - {between: [a, z], stiffness: -1}
particles:
  - {name: a, position: [0, 0, .nan], mass: 0}
solver: {dt: 0, integrator: rk45}
duration: -1
)";
  const auto d = diagnostics_of(yaml);
  REQUIRE(d.size() == 7);
  CHECK(d[0].path == "springs[0].between[1]");  // 2:19
  CHECK(d[1].path == "springs[0].stiffness");   // 2:34
  CHECK(d[2].path == "particles[0].position[2]");
  CHECK(d[3].path == "particles[0].mass");
  CHECK(d[4].path == "solver.dt");
  CHECK(d[5].path == "solver.integrator");
  CHECK(d[6].path == "duration");
  for (std::size_t i = 1; i < d.size(); ++i) {
    CHECK(std::make_pair(d[i - 1].line, d[i - 1].column) < std::make_pair(d[i].line, d[i].column));
  }
}

TEST_CASE("diagnostics stop at kMaxDiagnostics with a note saying how many more", "[scene]") {
  std::string yaml = "duration: 1\nparticles:\n";
  const int bad = kMaxDiagnostics + 25;
  for (int i = 0; i < bad; ++i) yaml += "  - {position: [0, 0, 0], mass: -1}\n";
  const auto d = diagnostics_of(yaml);
  REQUIRE(d.size() == static_cast<std::size_t>(kMaxDiagnostics) + 1);
  CHECK(d.front().line == 3);
  CHECK(d[kMaxDiagnostics - 1].line == kMaxDiagnostics + 2);  // the first 50, in order
  CHECK(d.back().message == "too many errors: 25 more not shown");
  CHECK(d.back().line == 0);

  // The summary of the exception names the first problem and the total.
  try {
    load_scene_text(yaml, "test.yaml");
  } catch (const SceneError& e) {
    CHECK_THAT(std::string(e.what()), Catch::StartsWith("test.yaml:3:33: error: particles[0].mass"));
  }
}

TEST_CASE("did-you-mean picks plausible misspellings only", "[scene]") {
  CHECK(edit_distance("stifness", "stiffness") == 1);
  CHECK(edit_distance("rset_length", "rest_length") == 1);  // a swap costs 1
  CHECK(edit_distance("MASS", "mass") == 0);
  CHECK(edit_distance("", "abc") == 3);
  const std::vector<std::string_view> keys = {"dt", "integrator"};
  CHECK(closest_match("dtt", keys) == "dt");
  CHECK(closest_match("integratr", keys) == "integrator");
  CHECK(closest_match("x", keys).empty());
  CHECK(closest_match("velocity", keys).empty());
  CHECK(did_you_mean("intgrator", keys) == " (did you mean 'integrator'?)");
  CHECK(did_you_mean("zzz", keys).empty());
}

}  // namespace physim::scene
