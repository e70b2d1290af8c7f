// The fluids' neighbour grid against brute force: every pair closer than the
// radius, nothing else, in a list order that depends on neither the thread
// count nor where the cloud sits.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>

#include "physim/collision/neighbour_grid.hpp"
#include "support/lcg.hpp"

using namespace physim;

using test::Lcg;

TEST_CASE("neighbour grid lists exactly the pairs within the radius", "[collision][fluids]") {
  const int n = GENERATE(1, 2, 300, 3000);
  // Far from the origin too: the cells start at the lowest point, so the
  // cloud at 10^6 m finds the same pairs (its coordinates are exact multiples
  // of 2^-33 m there, so distances below differ from the near cloud's by
  // rounding; the check is against brute force on the same coordinates).
  const double offset = GENERATE(0.0, -3.7, 1.0e6);
  const double radius = 0.05;
  Lcg rng{static_cast<std::uint64_t>(n) * 131u + 7u};
  std::vector<double> x(3 * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < x.size(); ++i) {
    // A slab 10 radii wide and 1 thick: empty cells beside full ones.
    const double extent = (i % 3 == 2) ? 0.05 : 0.5;
    x[i] = offset + extent * rng.next();
  }
  // An exact duplicate (distance 0: a neighbour like any other).
  if (n >= 300) {
    for (int c = 0; c < 3; ++c) x[3 + static_cast<std::size_t>(c)] = x[static_cast<std::size_t>(c)];
  }

  ThreadPool pool(2);
  collision::NeighbourGrid grid, grid_serial;
  REQUIRE(grid.build(x.data(), n, radius, &pool));
  REQUIRE(grid_serial.build(x.data(), n, radius, nullptr));

  std::size_t brute_pairs = 0;
  for (int i = 0; i < n; ++i) {
    std::set<int> expected;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      double d2 = 0.0;
      for (std::size_t c = 0; c < 3; ++c) {
        const double d = x[3 * static_cast<std::size_t>(j) + c] - x[3 * static_cast<std::size_t>(i) + c];
        d2 += d * d;
      }
      if (d2 < radius * radius) expected.insert(j);
    }
    brute_pairs += expected.size();
    const auto begin = grid.neighbours().begin() + grid.offsets()[static_cast<std::size_t>(i)];
    const auto end = grid.neighbours().begin() + grid.offsets()[static_cast<std::size_t>(i) + 1];
    const std::set<int> found(begin, end);
    REQUIRE(found == expected);
    REQUIRE(static_cast<std::size_t>(end - begin) == expected.size());  // each once
  }
  CHECK(grid.pair_count() * 2 == brute_pairs);
  if (n == 3000) CHECK(brute_pairs > 10u * static_cast<std::size_t>(n));  // the test sees real neighbourhoods

  // The same lists, in the same order, on 1 and 2 threads.
  CHECK(grid.offsets() == grid_serial.offsets());
  CHECK(grid.neighbours() == grid_serial.neighbours());
  // order() is a permutation.
  std::vector<int> sorted = grid.order();
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) REQUIRE(sorted[static_cast<std::size_t>(i)] == i);
}

TEST_CASE("neighbour grid: the list order is the same for a translated cloud", "[collision][fluids]") {
  // Lattice points (exact in binary at both offsets): the same cells, the same order.
  std::vector<double> near, far;
  const double spacing = 0.125;
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < 5; ++j) {
      for (int i = 0; i < 7; ++i) {
        for (const double base : {0.0, 4096.0}) {
          auto& out = base == 0.0 ? near : far;
          out.push_back(base + spacing * i);
          out.push_back(base + spacing * j);
          out.push_back(base + spacing * k);
        }
      }
    }
  }
  const int n = static_cast<int>(near.size() / 3);
  collision::NeighbourGrid a, b;
  REQUIRE(a.build(near.data(), n, 2.0 * spacing, nullptr));
  REQUIRE(b.build(far.data(), n, 2.0 * spacing, nullptr));
  CHECK(a.neighbours() == b.neighbours());
  CHECK(a.order() == b.order());
  // An interior lattice point has the 26 points of its 3 x 3 x 3 block within
  // 2 spacings (sqrt(3) < 2; the next, 2 spacings away along an axis, is excluded).
  const int interior = 3 + 7 * (2 + 5 * 2);
  CHECK(a.offsets()[static_cast<std::size_t>(interior) + 1] - a.offsets()[static_cast<std::size_t>(interior)] == 26);
}

TEST_CASE("neighbour grid refuses clouds too wide for its cells", "[collision][fluids]") {
  std::vector<double> x = {0.0, 0.0, 0.0, 1.0e6, 0.0, 0.0};
  collision::NeighbourGrid grid;
  CHECK_FALSE(grid.build(x.data(), 2, 0.1, nullptr));  // 10^7 cells across
  CHECK(grid.build(x.data(), 2, 1.0, nullptr));         // 10^6 cells: fine
  CHECK(grid.pair_count() == 0);
  x[3] = std::nan("");
  CHECK_FALSE(grid.build(x.data(), 2, 1.0, nullptr));
}
