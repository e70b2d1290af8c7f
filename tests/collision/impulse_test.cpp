// Impulse formulas against the closed forms of a collision of two bodies.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "physim/collision/impulse.hpp"

using namespace physim;

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
}

TEST_CASE("plane impulse: restitution on the normal, Coulomb friction with stick", "[collision]") {
  const Vec3 n(0, 0, 1);
  // Frictionless: v_t kept, v_n reversed and scaled by e.
  Vec3 v(1.0, 0.5, -2.0);
  Vec3 after = v + collision::plane_impulse(v, n, 0.5, 0.0);
  CHECK(after.isApprox(Vec3(1.0, 0.5, 1.0), 4 * kEps));
  // Friction: the slip loses mu (1 + e) |v_n| = 0.1 * 1.5 * 2 = 0.3 of its 1.118 m/s.
  after = v + collision::plane_impulse(v, n, 0.5, 0.1);
  const double slip = std::hypot(1.0, 0.5);
  CHECK(std::hypot(after.x(), after.y()) == Approx(slip - 0.3).epsilon(1e-15));
  CHECK(after.x() / after.y() == Approx(2.0).epsilon(1e-15));  // direction kept
  // Stick: mu (1 + e) |v_n| = 0.5 * 1.5 * 2 = 1.5 > 1.118, so the slip stops.
  after = v + collision::plane_impulse(v, n, 0.5, 0.5);
  CHECK(after.x() == Approx(0.0).margin(4 * kEps));
  CHECK(after.y() == Approx(0.0).margin(4 * kEps));
  CHECK(after.z() == Approx(1.0).epsilon(4 * kEps));
}

TEST_CASE("pair impulse: the 1D formulas, momentum exactly, energy for e = 1", "[collision]") {
  const double e = GENERATE(1.0, 0.5, 0.0);
  const double m1 = 1.0, m2 = 3.0;
  const Vec3 v1(2.0, 0.0, 0.0), v2(-1.0, 0.0, 0.0);
  const Vec3 n(-1.0, 0.0, 0.0);  // from 2 to 1: sphere 1 on the left
  const Vec3 J = collision::pair_impulse(v1, v2, 1 / m1, 1 / m2, n, e, 0.0);
  const Vec3 a1 = v1 + J / m1, a2 = v2 - J / m2;
  // Closed forms: v1' = (m1 v1 + m2 v2 - m2 e (v1 - v2)) / (m1 + m2), v2' likewise.
  const double u1 = (m1 * 2.0 + m2 * -1.0 - m2 * e * 3.0) / (m1 + m2);
  const double u2 = (m1 * 2.0 + m2 * -1.0 + m1 * e * 3.0) / (m1 + m2);
  CHECK(a1.x() == Approx(u1).margin(8 * kEps));
  CHECK(a2.x() == Approx(u2).margin(8 * kEps));
  CHECK((m1 * a1 + m2 * a2 - (m1 * v1 + m2 * v2)).norm() <= 8 * kEps);
  const double ke0 = 0.5 * m1 * v1.squaredNorm() + 0.5 * m2 * v2.squaredNorm();
  const double ke1 = 0.5 * m1 * a1.squaredNorm() + 0.5 * m2 * a2.squaredNorm();
  // Energy lost: (1 - e^2) mu_red u^2 / 2, mu_red = m1 m2 / (m1 + m2), u = 3.
  CHECK(ke0 - ke1 == Approx((1 - e * e) * 0.5 * (m1 * m2 / (m1 + m2)) * 9.0).margin(16 * kEps * ke0));
}

TEST_CASE("mixing rules: max restitution, geometric-mean friction", "[collision]") {
  CHECK(collision::mix_restitution(0.2, 0.9) == 0.9);
  CHECK(collision::mix_friction(0.25, 1.0) == 0.5);
  CHECK(collision::mix_friction(0.0, 1.0) == 0.0);
}
