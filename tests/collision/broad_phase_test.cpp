// The grid broad phase against brute force, and the swept-sphere test against
// its closed form.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>

#include "physim/collision/broad_phase.hpp"
#include "physim/collision/geometry.hpp"
#include "support/lcg.hpp"

using namespace physim;

using test::Lcg;

TEST_CASE("broad phase finds exactly the overlapping boxes, once each", "[collision]") {
  const int m = GENERATE(2, 50, 700);
  const double spread = GENERATE(0.01, 1.0);  // box sizes from uniform to very uneven
  Lcg rng{static_cast<std::uint64_t>(m) * 977u + static_cast<std::uint64_t>(spread * 100)};
  Matrix3Xd lo(3, m), hi(3, m);
  for (int b = 0; b < m; ++b) {
    const Vec3 centre(rng.next(), rng.next(), rng.next());
    const double half = 0.02 * (1.0 + spread * 10.0 * rng.next());
    lo.col(b) = centre.array() - half;
    hi.col(b) = centre.array() + half;
  }
  std::vector<std::pair<int, int>> pairs;
  collision::BroadPhase broad;
  broad.find_pairs(lo, hi, pairs);

  std::set<std::pair<int, int>> expected;
  for (int a = 0; a < m; ++a) {
    for (int b = a + 1; b < m; ++b) {
      if (!((lo.col(a).array() > hi.col(b).array()).any() || (lo.col(b).array() > hi.col(a).array()).any())) {
        expected.emplace(a, b);
      }
    }
  }
  const std::set<std::pair<int, int>> found(pairs.begin(), pairs.end());
  CHECK(found.size() == pairs.size());  // no duplicates
  CHECK(found == expected);

  // Deterministic: a second call gives the same list in the same order.
  std::vector<std::pair<int, int>> again;
  broad.find_pairs(lo, hi, again);
  CHECK(again == pairs);
}

TEST_CASE("swept spheres: first contact of a linear sweep, and fast pairs that pass through", "[collision]") {
  const double R = 0.2;
  // Head-on along x: d0 = (1, 0, 0), d1 = (-1, 0, 0): contact when 1 - 2 s = R.
  CHECK(collision::sweep_spheres(Vec3(1, 0, 0), Vec3(-1, 0, 0), R) == Approx((1.0 - R) / 2.0).epsilon(1e-15));
  // Offset b < R: contact when (1 - 2 s)^2 + b^2 = R^2; they pass through entirely within the step.
  const double b = 0.1;
  const double s = (1.0 - std::sqrt(R * R - b * b)) / 2.0;
  CHECK(collision::sweep_spheres(Vec3(1, b, 0), Vec3(-1, b, 0), R) == Approx(s).epsilon(1e-14));
  // Offset b > R: no contact; moving apart: no contact; touching and approaching: now.
  CHECK(collision::sweep_spheres(Vec3(1, 0.3, 0), Vec3(-1, 0.3, 0), R) == -1.0);
  CHECK(collision::sweep_spheres(Vec3(1, 0, 0), Vec3(2, 0, 0), R) == -1.0);
  CHECK(collision::sweep_spheres(Vec3(R, 0, 0), Vec3(0, 0, 0), R) == 0.0);
  // Not reached within the step.
  CHECK(collision::sweep_spheres(Vec3(1, 0, 0), Vec3(0.5, 0, 0), R) == -1.0);
}
