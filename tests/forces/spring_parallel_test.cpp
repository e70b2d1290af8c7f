// The parallel spring pass gives the serial loop's bits for any thread count.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "physim/core/thread_pool.hpp"
#include "physim/forces/spring_force.hpp"

namespace physim::forces {

TEST_CASE("springs: the parallel pass equals the serial loop bit for bit", "[forces]") {
  // 3000 particles, 12000 random springs (with repeats and one of length 0),
  // random states: every particle has several springs in both roles.
  constexpr Index kParticles = 3000;
  constexpr int kSprings = 12000;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, kParticles - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SpringSet springs;
  for (int k = 0; k < kSprings; ++k) {
    const int a = pick(rng);
    int b = pick(rng);
    if (b == a) b = (a + 1) % kParticles;
    springs.i.push_back(a);
    springs.j.push_back(b);
    springs.rest_length.push_back(0.5 + 0.5 * u(rng));
    springs.stiffness.push_back(100.0 * (1.5 + u(rng)));
    springs.damping.push_back(1.0 + u(rng));
  }
  Matrix3Xd x(3, kParticles), v(3, kParticles), start(3, kParticles);
  for (Index i = 0; i < kParticles; ++i) {
    x.col(i) = Vec3(u(rng), u(rng), u(rng));
    v.col(i) = Vec3(u(rng), u(rng), u(rng));
    start.col(i) = Vec3(u(rng), u(rng), u(rng));  // gravity and drag already accumulated
  }
  x.col(springs.j[5]) = x.col(springs.i[5]);  // a spring of length 0: no force

  Matrix3Xd serial = start;
  accumulate_springs(springs, x, v, serial);
  for (const int threads : {2, 3, 4}) {
    CAPTURE(threads);
    ThreadPool pool(threads);
    SpringScratch scratch(springs, kParticles);
    Matrix3Xd parallel = start;
    accumulate_springs_parallel(springs, x, v, parallel, scratch, pool);
    CHECK(std::memcmp(serial.data(), parallel.data(), sizeof(double) * static_cast<std::size_t>(serial.size())) == 0);
    // Twice with the same scratch: nothing is left over from the first pass.
    parallel = start;
    accumulate_springs_parallel(springs, x, v, parallel, scratch, pool);
    CHECK(std::memcmp(serial.data(), parallel.data(), sizeof(double) * static_cast<std::size_t>(serial.size())) == 0);
  }
  CHECK_FALSE(serial.isApprox(start));  // the springs did something
}

}  // namespace physim::forces
