// cloth[].mass_distribution: equal masses by default, area-lumped masses on request.
#include <catch2/catch.hpp>

#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

namespace physim {

TEST_CASE("cloth masses: area lumping gives each particle a third of its triangles' area", "[scene][cloth]") {
  const auto masses = [](const std::string& distribution) {
    const std::string yaml = R"(duration: 1
cloth: [{name: c, corner: [0, 0, 0], size: [0.6, 0.3], resolution: [4, 3], mass: 1.2,
         stiffness: {stretch: 1.0e3})" + distribution + "}]\n";
    return scene::build_model(scene::load_scene_text(yaml, "test.yaml")).particles.mass;
  };
  const std::vector<double> equal = masses(""), explicit_equal = masses(", mass_distribution: equal");
  CHECK(equal == explicit_equal);
  for (const double m : equal) CHECK(m == 1.2 / 12.0);

  // 3 x 2 cells of 0.2 x 0.15 m, each split into two triangles of 0.015 m^2: 12
  // triangles of 0.1 kg each, of which a particle in t of them gets t thirds.
  const std::vector<double> area = masses(", mass_distribution: area");
  const auto at = [&area](int i, int j) { return area[static_cast<std::size_t>(i + 4 * j)]; };
  const double third = 1.2 / 12.0 / 3.0;  // 12 triangles of equal area, a third of each
  CHECK(at(1, 1) == Approx(6 * third).epsilon(1e-15));  // inner: six triangles
  CHECK(at(1, 0) == Approx(3 * third).epsilon(1e-15));  // bottom edge
  CHECK(at(0, 1) == Approx(3 * third).epsilon(1e-15));  // left edge
  CHECK(at(0, 0) == Approx(2 * third).epsilon(1e-15));  // on the diagonal's corner
  CHECK(at(3, 2) == Approx(2 * third).epsilon(1e-15));
  CHECK(at(3, 0) == Approx(1 * third).epsilon(1e-15));  // off it
  CHECK(at(0, 2) == Approx(1 * third).epsilon(1e-15));
  double total = 0.0;
  for (const double m : area) total += m;
  CHECK(total == Approx(1.2).epsilon(1e-14));
}

}  // namespace physim
