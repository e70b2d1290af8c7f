// The step-stability predictor (sim/stability.hpp): mode_growth is the spectral
// radius of one step of the method on x'' = -omega^2 x - 2 gamma x', checked
// against the closed form of explicit Euler, whose one-step matrix is I + h A
// with the eigenvalues 1 + h lambda, lambda = -gamma +- sqrt(gamma^2 - omega^2).
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "physim/sim/stability.hpp"

using namespace physim;

namespace {

/// max |1 + h lambda| over the two roots lambda of lambda^2 + 2 gamma lambda + omega^2.
double euler_growth(double omega, double gamma, double h) {
  const std::complex<double> root = std::sqrt(std::complex<double>(gamma * gamma - omega * omega, 0.0));
  return std::max(std::abs(1.0 + h * (-gamma + root)), std::abs(1.0 + h * (-gamma - root)));
}

}  // namespace

TEST_CASE("mode growth: the larger root of Euler's one-step matrix, also for an overdamped mode", "[sim]") {
  // Tolerance: the one-step matrix (1, h; -h omega^2, 1 - 2 gamma h) is exact
  // to rounding, and its trace, determinant and the square root of their
  // discriminant each add a few ulps of values below 10: 1e-12 relative.
  // Undamped: both roots 1 +- i omega h, of modulus sqrt(1 + (omega h)^2).
  CHECK(sim::mode_growth("euler", 10.0, 0.0, 0.01) == Approx(std::sqrt(1.01)).epsilon(1e-12));
  // Underdamped: a complex pair of one modulus, sqrt(1 - 2 gamma h + omega^2 h^2).
  CHECK(sim::mode_growth("euler", 10.0, 2.0, 0.01) == Approx(euler_growth(10.0, 2.0, 0.01)).epsilon(1e-12));
  // Overdamped (gamma = 100 > omega = 1), gamma h = 1.5: the slow root
  // 1 + h (-gamma + sqrt(gamma^2 - 1)) = 0.99993 decays, the fast one is
  // 1 - h (gamma + sqrt(gamma^2 - 1)) = -1.99992: the step is unstable, and
  // the growth is the larger modulus.
  const double growth = sim::mode_growth("euler", 1.0, 100.0, 0.015);
  CHECK(growth == Approx(euler_growth(1.0, 100.0, 0.015)).epsilon(1e-12));
  CHECK(growth > 1.9);
}
