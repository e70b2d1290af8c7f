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

namespace {

/// The tangential part of v for the unit normal n.
Vec3 tangential(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

}  // namespace

TEST_CASE("pair impulse with friction: Coulomb slip and stick against the closed forms", "[collision]") {
  // Closed forms from the two laws alone, not from the formula in impulse.cpp:
  // the normal part is the 1D collision (as above); along the tangent the pair
  // keeps its momentum, so with M = m1 + m2 the tangential velocities are
  //   v1t' = vt_cm + (m2 / M) ut',  v2t' = vt_cm - (m1 / M) ut',
  // vt_cm = (m1 v1t + m2 v2t) / M, and only the relative slip ut changes:
  // Coulomb's |Jt| = mu Jn with Jn = (1 + e) |un| mu_red takes
  //   mu (1 + e) |un| off its length while that is less than |ut| (slip),
  // and ut' = 0 otherwise (stick).
  const double m1 = 1.0, m2 = 3.0, e = 0.5, M = m1 + m2;
  const Vec3 n(0.0, 0.0, 1.0);  // from 2 to 1: sphere 1 above
  const Vec3 v1(1.0, 0.5, -2.0), v2(-0.5, 0.25, 1.0);
  const Vec3 u = v1 - v2;       // (1.5, 0.25, -3): approaching at |un| = 3
  const double un = u.dot(n);
  const Vec3 ut = tangential(u, n);
  const double slip = ut.norm();  // 1.52 m/s
  const Vec3 vt_cm = (m1 * tangential(v1, n) + m2 * tangential(v2, n)) / M;
  // mu (1 + e) |un| = 4.5 mu against the slip 1.52: slip for mu < 0.338.
  // mu = 0.1 slips (0.45 m/s taken off); mu = 0.5 sticks (2.25 > 1.52), and so
  // would it with half the friction force (1.125 < 1.52 slips): both cases
  // tell a wrong factor on mu Jn apart from the right one.
  const double mu = GENERATE(0.1, 0.5);
  CAPTURE(mu);
  const double taken = mu * (1.0 + e) * std::abs(un);
  const bool sticks = taken >= slip;
  CHECK(sticks == (mu == 0.5));
  const Vec3 ut_after = sticks ? Vec3::Zero() : Vec3((1.0 - taken / slip) * ut);

  const Vec3 J = collision::pair_impulse(v1, v2, 1 / m1, 1 / m2, n, e, mu);
  const Vec3 a1 = v1 + J / m1, a2 = v2 - J / m2;
  // Tolerance: every component above and in pair_impulse is a chain of at most
  // ~12 rounded operations on values of magnitude <= 4.5 (the speeds, Jn = 3.375
  // N s, the slip), each off by at most half an ulp of 4.5 (2 eps * 4.5 / 2 ... ):
  // 12 * 4.5 eps ~ 54 eps, so 64 eps absolute.
  const double tol = 64 * kEps;
  CHECK((tangential(a1, n) - (vt_cm + (m2 / M) * ut_after)).norm() <= tol);
  CHECK((tangential(a2, n) - (vt_cm - (m1 / M) * ut_after)).norm() <= tol);
  // The normal parts are those of the frictionless 1D collision.
  const double n1 = (m1 * v1.z() + m2 * v2.z() - m2 * e * un) / M;
  const double n2 = (m1 * v1.z() + m2 * v2.z() + m1 * e * un) / M;
  CHECK(std::abs(a1.dot(n) - n1) <= tol);
  CHECK(std::abs(a2.dot(n) - n2) <= tol);
  // Friction only slows the slip: the relative tangential velocity keeps its
  // direction (or stops), never reverses.
  CHECK(tangential(a1 - a2, n).dot(ut) >= -tol);
}
