// Each constraint kind's C, J, C' = J v and J' v against finite differences of C
// and of J along random states, and the row layout the solver relies on.
#include <catch2/catch.hpp>
#include <random>

#include "physim/constraints/circle_constraint.hpp"
#include "physim/constraints/distance_constraint.hpp"
#include "physim/constraints/pin_constraint.hpp"
#include "physim/constraints/plane_constraint.hpp"

using namespace physim;
using namespace physim::constraints;

namespace {

// Central differences with step h have truncation error h^2 |C'''| / 6 and
// round-off about eps |C| / h; with h = 1e-5 on O(1) data both are below 1e-10,
// so 1e-8 (absolute, on O(1) quantities) cannot be met by a wrong formula.
constexpr double kStep = 1.0e-5;
constexpr double kFiniteDifferenceTolerance = 1.0e-8;

ConstraintSet random_set(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  ConstraintSet set;
  set.pins.particle = {0};
  set.pins.point = {vec()};
  set.pins.source = {0};
  set.distances.a = {0, 1};
  set.distances.b = {1, -1};
  set.distances.anchor = {Vec3::Zero(), vec()};
  set.distances.length = {1.3, 0.7};
  set.distances.source = {1, 2};
  set.circles.particle = {2};
  set.circles.center = {vec()};
  set.circles.axis = {vec().normalized()};
  set.circles.radius = {0.9};
  set.circles.source = {3};
  set.planes.particle = {1};
  set.planes.point = {vec()};
  set.planes.normal = {vec().normalized()};
  set.planes.source = {4};
  return set;
}

void evaluate_all(const ConstraintSet& set, const Matrix3Xd& x, const Matrix3Xd& v, RowValues& rows) {
  const KinematicView s{ConstPoints(x.data(), 3, x.cols()), ConstPoints(v.data(), 3, v.cols())};
  evaluate_pins(set.pins, 0, s, rows);
  evaluate_distances(set.distances, 3, s, rows);
  evaluate_circles(set.circles, 5, s, rows);
  evaluate_planes(set.planes, 7, s, rows);
}

}  // namespace

TEST_CASE("constraint rows: the layout is 3 per pin, 1 per distance, 2 per circle, 1 per plane",
          "[constraints]") {
  std::mt19937 rng(5);
  const ConstraintSet set = random_set(rng);
  RowTopology topology;
  append_pin_rows(set.pins, 3, topology);
  append_distance_rows(set.distances, 3, topology);
  append_circle_rows(set.circles, topology);
  append_plane_rows(set.planes, topology);
  REQUIRE(topology.size() == set.row_count());
  REQUIRE(topology.size() == 8);
  CHECK(topology.source == std::vector<int>{0, 0, 0, 1, 2, 3, 3, 4});
  CHECK(topology.b == std::vector<int>{-1, -1, -1, 1, -1, -1, -1, -1});
}

TEST_CASE("constraint rows: J, C' and J'q' match finite differences of C", "[constraints]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const ConstraintSet set = random_set(rng);
    Matrix3Xd x(3, 3), v(3, 3);
    for (Index i = 0; i < 3; ++i) {
      x.col(i) = Vec3(u(rng), u(rng), u(rng));
      v.col(i) = Vec3(u(rng), u(rng), u(rng));
    }
    RowValues rows, plus, minus;
    for (RowValues* r : {&rows, &plus, &minus}) r->resize(8);
    RowTopology topology;
    append_pin_rows(set.pins, 3, topology);
    append_distance_rows(set.distances, 3, topology);
    append_circle_rows(set.circles, topology);
    append_plane_rows(set.planes, topology);
    evaluate_all(set, x, v, rows);

    // J: dC/dx for each coordinate of the particles each row touches.
    for (Index p = 0; p < 3; ++p) {
      for (int c = 0; c < 3; ++c) {
        Matrix3Xd xp = x, xm = x;
        xp(c, p) += kStep;
        xm(c, p) -= kStep;
        evaluate_all(set, xp, v, plus);
        evaluate_all(set, xm, v, minus);
        for (Index r = 0; r < 8; ++r) {
          const auto ur = static_cast<size_t>(r);
          double analytic = 0.0;
          if (topology.a[ur] == p) analytic += rows.ja(c, r);
          if (topology.b[ur] == p) analytic += rows.jb(c, r);
          const double numeric = (plus.c[r] - minus.c[r]) / (2.0 * kStep);
          INFO("trial " << trial << " row " << r << " particle " << p << " component " << c);
          CHECK(std::abs(analytic - numeric) < kFiniteDifferenceTolerance);
        }
      }
    }

    // C' = dC/dt along x + t v, and J'q' = d(J v)/dt along (x + t v) at fixed v.
    evaluate_all(set, x + kStep * v, v, plus);
    evaluate_all(set, x - kStep * v, v, minus);
    for (Index r = 0; r < 8; ++r) {
      INFO("trial " << trial << " row " << r);
      CHECK(std::abs(rows.c_dot[r] - (plus.c[r] - minus.c[r]) / (2.0 * kStep)) < kFiniteDifferenceTolerance);
      CHECK(std::abs(rows.jdot_qdot[r] - (plus.c_dot[r] - minus.c_dot[r]) / (2.0 * kStep)) <
            kFiniteDifferenceTolerance);
    }
  }
}
