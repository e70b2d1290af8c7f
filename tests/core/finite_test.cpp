// all_finite (core/finite.hpp) against std::isfinite on the values where a
// bit trick could go wrong: infinities, quiet and signalling NaNs of either
// sign, the largest finite double, subnormals and signed zeros, at every
// position of an array (the compiler vectorises the loop, so lanes and the
// scalar tail both have to be right).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "physim/core/finite.hpp"

namespace physim {

TEST_CASE("all_finite: the exponent test agrees with std::isfinite everywhere", "[core]") {
  using Limits = std::numeric_limits<double>;
  const double values[] = {0.0,
                           -0.0,
                           1.0,
                           -2.5,
                           Limits::max(),
                           -Limits::max(),
                           Limits::min(),
                           Limits::denorm_min(),
                           -Limits::denorm_min(),
                           Limits::infinity(),
                           -Limits::infinity(),
                           Limits::quiet_NaN(),
                           -Limits::quiet_NaN(),
                           Limits::signaling_NaN()};
  for (const double bad : values) {
    CAPTURE(bad);
    for (const std::size_t size : {1u, 2u, 3u, 7u, 8u, 33u}) {
      for (std::size_t at = 0; at < size; ++at) {
        std::vector<double> data(size, 0.25);
        data[at] = bad;
        CHECK(all_finite(data.data(), size) == static_cast<bool>(std::isfinite(bad)));
      }
    }
  }
  CHECK(all_finite(nullptr, 0));
  std::vector<double> large(100001, -Limits::max());
  CHECK(all_finite(large.data(), large.size()));
  large.back() = Limits::infinity();
  CHECK_FALSE(all_finite(large.data(), large.size()));
}

}  // namespace physim
