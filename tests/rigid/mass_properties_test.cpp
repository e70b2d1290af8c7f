// Mass properties of the shapes against an independent computation: the inertia
// of a solid of revolution integrated slice by slice (composite Simpson along
// the axis), and the parallel-axis theorem against composition of two halves.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>

#include "physim/rigid/mass_properties.hpp"

namespace physim::rigid {
namespace {

constexpr double kPi = std::numbers::pi;

/// Volume and inertia of a body of density 1 whose cross-section at height z in
/// [z0, z1] is a disc of radius R(z) (or, with `box_width`, a rectangle a x b):
/// a slice of thickness dz has mass dm = A dz and, about the body's centre,
/// I_zz = dm J/A, I_xx = dm (J_x/A + z^2). Composite Simpson with n intervals.
struct Integrated {
  double volume = 0.0;
  Vec3 inertia = Vec3::Zero();  // per unit density
};

Integrated integrate_discs(const std::function<double(double)>& radius, double z0, double z1, int n) {
  Integrated out;
  const double h = (z1 - z0) / n;
  for (int i = 0; i <= n; ++i) {
    const double z = z0 + i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double r = radius(z);
    const double area = kPi * r * r;
    out.volume += w * area;
    out.inertia[0] += w * area * (r * r / 4.0 + z * z);  // disc: I_xx = m r^2/4 about its centre
    out.inertia[2] += w * area * r * r / 2.0;
  }
  out.volume *= h / 3.0;
  out.inertia *= h / 3.0;
  out.inertia[1] = out.inertia[0];
  return out;
}

/// max_i |a_i - b_i| / |b_i|.
double relative_error(const Vec3& a, const Vec3& b) {
  return (a - b).cwiseQuotient(b).cwiseAbs().maxCoeff();
}

// Simpson is exact for the cylinder's and box's polynomial profiles; for the
// sphere and the capsule's caps R(z) = sqrt(r^2 - z^2) has a square-root end
// point, where composite Simpson converges as h^1.5: with 2e5 intervals over
// 2r the error is about (1e-5)^1.5 ~ 3e-8, so 1e-6 is a safe bound that still
// catches any wrong coefficient (the smallest, 83/320 vs 2/5, differs by 35%).
constexpr double kQuadratureTolerance = 1.0e-6;
constexpr int kIntervals = 200000;

TEST_CASE("sphere volume and inertia match the integrated solid", "[rigid]") {
  const double r = 0.3, m = 2.0;
  const ShapeSize s{BodyShape::kSphere, Vec3(r, 0, 0)};
  const Integrated q = integrate_discs([r](double z) { return std::sqrt(std::max(0.0, r * r - z * z)); }, -r, r, kIntervals);
  CHECK(std::abs(volume(s) - q.volume) / q.volume < kQuadratureTolerance);
  const Eigen::Matrix3d i = inertia(s, m);
  CHECK(relative_error(i.diagonal(), q.inertia * m / q.volume) < kQuadratureTolerance);
  CHECK(i.diagonal()[0] == Approx(0.4 * m * r * r).epsilon(1e-15));
}

TEST_CASE("cylinder volume and inertia match the integrated solid", "[rigid]") {
  const double r = 0.2, h = 0.9, m = 3.0;
  const ShapeSize s{BodyShape::kCylinder, Vec3(r, h, 0)};
  const Integrated q = integrate_discs([r](double) { return r; }, -h / 2, h / 2, 1000);
  CHECK(std::abs(volume(s) - q.volume) / q.volume < kQuadratureTolerance);
  CHECK(relative_error(inertia(s, m).diagonal(), q.inertia * m / q.volume) < kQuadratureTolerance);
}

TEST_CASE("capsule volume and inertia match the integrated solid", "[rigid]") {
  const double r = 0.15, h = 0.6, m = 1.5;
  const ShapeSize s{BodyShape::kCapsule, Vec3(r, h, 0)};
  auto profile = [r, h](double z) {
    const double beyond = std::max(0.0, std::abs(z) - h / 2);  // distance into a cap
    return std::sqrt(std::max(0.0, r * r - beyond * beyond));
  };
  // Integrate the cylinder and each cap separately, so every piece has a smooth
  // (or square-root end point) profile for Simpson.
  const Integrated mid = integrate_discs(profile, -h / 2, h / 2, 1000);
  const Integrated top = integrate_discs(profile, h / 2, h / 2 + r, kIntervals);
  const Integrated bottom = integrate_discs(profile, -h / 2 - r, -h / 2, kIntervals);
  const double v = mid.volume + top.volume + bottom.volume;
  const Vec3 i = mid.inertia + top.inertia + bottom.inertia;
  CHECK(std::abs(volume(s) - v) / v < kQuadratureTolerance);
  CHECK(relative_error(inertia(s, m).diagonal(), i * m / v) < kQuadratureTolerance);
  // A capsule of zero length is a sphere.
  const ShapeSize ball{BodyShape::kCapsule, Vec3(r, 0, 0)};
  CHECK(relative_error(inertia(ball, m).diagonal(), inertia({BodyShape::kSphere, Vec3(r, 0, 0)}, m).diagonal()) < 1e-15);
}

TEST_CASE("box inertia matches the integrated solid", "[rigid]") {
  const double a = 1.0, b = 0.5, c = 0.25, m = 4.0;
  const ShapeSize s{BodyShape::kBox, Vec3(a, b, c)};
  // Slices along z of a rectangle a x b: I_xx = dm (b^2/12 + z^2), I_yy = dm (a^2/12 + z^2),
  // I_zz = dm (a^2 + b^2)/12; the integrand is a polynomial of degree 2, so Simpson is exact.
  Vec3 i = Vec3::Zero();
  const int n = 10;
  const double hz = c / n;
  for (int k = 0; k <= n; ++k) {
    const double z = -c / 2 + k * hz;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    i += w * a * b * Vec3(b * b / 12 + z * z, a * a / 12 + z * z, (a * a + b * b) / 12);
  }
  i *= hz / 3.0 * m / (a * b * c);
  CHECK(volume(s) == Approx(a * b * c).epsilon(1e-15));
  CHECK(relative_error(inertia(s, m).diagonal(), i) < 1e-12);
}

TEST_CASE("parallel axis: two half boxes make the whole box", "[rigid]") {
  // A box [a, b, c] is two boxes [a/2, b, c] of half the mass, centred at +-a/4 on x.
  const double a = 1.2, b = 0.7, c = 0.4, m = 6.0;
  const Eigen::Matrix3d half = inertia({BodyShape::kBox, Vec3(a / 2, b, c)}, m / 2);
  const Eigen::Matrix3d sum = parallel_axis(half, m / 2, Vec3(a / 4, 0, 0)) + parallel_axis(half, m / 2, Vec3(-a / 4, 0, 0));
  // Rounding only: a few ulps of entries of order m a^2.
  CHECK((sum - inertia({BodyShape::kBox, Vec3(a, b, c)}, m)).cwiseAbs().maxCoeff() < 1e-14 * m * a * a);
  // Off-diagonal terms of a diagonal offset: -m d_x d_y.
  const Eigen::Matrix3d shifted = parallel_axis(Eigen::Matrix3d::Zero(), 2.0, Vec3(1, 2, 0));
  CHECK(shifted(0, 1) == -4.0);
  CHECK(shifted(2, 2) == 10.0);
}

TEST_CASE("inertia_defect accepts tensors of bodies and refuses the rest", "[rigid]") {
  CHECK(inertia_defect(inertia({BodyShape::kBox, Vec3(1, 2, 3)}, 1.0)).empty());
  // A rotated tensor is still a body's.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  CHECK(inertia_defect(r * inertia({BodyShape::kCylinder, Vec3(0.1, 2, 0)}, 1.0) * r.transpose()).empty());
  // A thin rod is the triangle inequality's limit I1 + I2 = I3 (here I_xx + I_yy vs I_zz of a flat plate).
  CHECK(inertia_defect(inertia({BodyShape::kBox, Vec3(1, 1, 0.0)}, 1.0)).empty());
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 1) = 0.1;
  CHECK(inertia_defect(bad) == "it is not symmetric");
  bad(1, 0) = 2.0;
  bad(0, 1) = 2.0;
  CHECK(inertia_defect(bad) == "it is not positive definite");
  CHECK(inertia_defect(Vec3(1, 1, 3).asDiagonal()).find("triangle") != std::string_view::npos);
  CHECK(inertia_defect(Eigen::Matrix3d::Zero()) == "it is zero");
}

}  // namespace
}  // namespace physim::rigid
