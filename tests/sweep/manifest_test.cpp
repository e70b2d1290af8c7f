// The sweep manifest (sweep/manifest.hpp): grid axes split at top-level commas
// only, the product in a fixed order, and a text format that reads back to the
// same points and refuses anything malformed with its line.
#include <catch2/catch.hpp>

#include "physim/core/errors.hpp"
#include "physim/sweep/manifest.hpp"

namespace physim::sweep {

TEST_CASE("grid axes split at commas outside brackets and braces", "[sweep]") {
  const GridAxis rtol = parse_grid_axis("solver.rtol=1e-4, 1e-6 ,1e-8");
  CHECK(rtol.key == "solver.rtol");
  CHECK(rtol.values == std::vector<std::string>{"1e-4", "1e-6", "1e-8"});
  const GridAxis gravity = parse_grid_axis("gravity=[0,0,-9.81],[0, 0, -1.62]");
  CHECK(gravity.values == std::vector<std::string>{"[0,0,-9.81]", "[0, 0, -1.62]"});
  const GridAxis map = parse_grid_axis("particles[0]={position: [0, 0, 1], mass: 2},{position: [1, 0, 0]}");
  CHECK(map.key == "particles[0]");
  CHECK(map.values.size() == 2);
  CHECK_THROWS_AS(parse_grid_axis("solver.rtol"), UsageError);
  CHECK_THROWS_WITH(parse_grid_axis("gravity=[0,0"), Catch::Contains("unbalanced"));
  CHECK_THROWS_WITH(parse_grid_axis("drag=0.1,,0.2"), Catch::Contains("empty value"));
  CHECK_THROWS_WITH(parse_grid_axis("name=a\tb"), Catch::Contains("tabs"));
}

TEST_CASE("the manifest is the product, last axis fastest, and reads back", "[sweep]") {
  const std::vector<GridAxis> axes{parse_grid_axis("a=1,2,3"), parse_grid_axis("b=x,y")};
  const Manifest m = make_manifest("s.yaml", "abc", "s", {"duration=2"}, axes, "out");
  REQUIRE(m.points.size() == 6);
  CHECK(m.points[0].overrides == std::vector<std::string>{"duration=2", "a=1", "b=x"});
  CHECK(m.points[1].overrides == std::vector<std::string>{"duration=2", "a=1", "b=y"});
  CHECK(m.points[5].overrides == std::vector<std::string>{"duration=2", "a=3", "b=y"});
  CHECK(m.points[5].output == "out/s_5.h5");
  CHECK(override_value(m.points[4], "a") == "3");
  CHECK(override_value(m.points[4], "b") == "x");

  // Eleven points: indices padded to two digits, so names sort by index.
  const Manifest wide = make_manifest("s.yaml", "abc", "s", {}, {parse_grid_axis("k=0,1,2,3,4,5,6,7,8,9,10")}, "d");
  CHECK(wide.points[3].output == "d/s_03.h5");
  // Ten points: indices 0 to 9 need one digit (the width is that of the
  // largest index, not of the count).
  const Manifest ten = make_manifest("s.yaml", "abc", "s", {}, {parse_grid_axis("k=0,1,2,3,4,5,6,7,8,9")}, "d");
  CHECK(ten.points[3].output == "d/s_3.h5");
  CHECK(ten.points[9].output == "d/s_9.h5");

  const Manifest back = parse_manifest(format_manifest(m), "m.tsv");
  CHECK(back.scene == "s.yaml");
  CHECK(back.scene_sha256 == "abc");
  CHECK(back.grid_keys == std::vector<std::string>{"a", "b"});
  REQUIRE(back.points.size() == m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    CHECK(back.points[i].index == m.points[i].index);
    CHECK(back.points[i].output == m.points[i].output);
    CHECK(back.points[i].overrides == m.points[i].overrides);
  }
  CHECK_THROWS_AS(make_manifest("s.yaml", "abc", "s", {}, {}, "d"), UsageError);
  CHECK_THROWS_WITH(make_manifest("s.yaml", "abc", "s", {}, {axes[0], axes[0]}, "d"), Catch::Contains("twice"));
}

TEST_CASE("a malformed manifest is refused with its line", "[sweep]") {
  const std::string header = "# physim sweep manifest 1\n# scene: s.yaml\n# scene_sha256: abc\n";
  CHECK_THROWS_WITH(parse_manifest("hello\n", "m.tsv"), Catch::Contains("m.tsv:1: not a physim sweep manifest"));
  CHECK_THROWS_WITH(parse_manifest(header + "0\tout.h5\n2\tout2.h5\n", "m.tsv"),
                    Catch::Contains("m.tsv:5: index 2 out of order"));
  CHECK_THROWS_WITH(parse_manifest(header + "zero\tout.h5\n", "m.tsv"), Catch::Contains("is not an integer"));
  CHECK_THROWS_WITH(parse_manifest("# physim sweep manifest 1\n0\to.h5\n", "m.tsv"), Catch::Contains("no '# scene:'"));
}

}  // namespace physim::sweep
