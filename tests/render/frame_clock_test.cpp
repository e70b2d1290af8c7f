// Frames at k/fps from samples: the clock, cubic Hermite interpolation, and
// the sequencer that both `run` and `render` drive.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "physim/render/frame_clock.hpp"

using namespace physim;
using namespace physim::render;

namespace {

/// A motion cubic in time, x(t) = a + b t + c t^2 + d t^3, per component: Hermite
/// interpolation reproduces it exactly, up to round-off.
struct CubicMotion {
  Matrix3Xd a, b, c, d;
  explicit CubicMotion(Index n) {
    a = Matrix3Xd::Zero(3, n);
    b = a;
    c = a;
    d = a;
    for (Index k = 0; k < n; ++k) {
      const double s = static_cast<double>(k + 1);
      a.col(k) = Vec3(s, -0.5 * s, 2.0);
      b.col(k) = Vec3(1.0, s, -3.0);
      c.col(k) = Vec3(-4.905, 0.25 * s, 1.5);  // free fall is the quadratic case
      d.col(k) = Vec3(0.3, -0.2, 0.1 * s);
    }
  }
  Matrix3Xd x(double t) const { return a + t * b + (t * t) * c + (t * t * t) * d; }
  Matrix3Xd v(double t) const { return b + (2.0 * t) * c + (3.0 * t * t) * d; }
};

/// |x| stays below ~20 on t in [0, 2]; a Hermite evaluation adds a few
/// roundings of terms of that size: 20 x 8 eps ~ 4e-14.
constexpr double kCubicRoundOff = 1.0e-13;

}  // namespace

TEST_CASE("the last frame at or before t is the largest k with k/fps <= t", "[render]") {
  CHECK(last_frame_at_or_before(0.0, 30.0) == 0);
  CHECK(last_frame_at_or_before(1.0, 30.0) == 30);
  CHECK(last_frame_at_or_before(0.1, 30.0) == 3);  // 3/30 rounds to the double 0.1
  CHECK(last_frame_at_or_before(0.0999, 30.0) == 2);
  for (const double fps : {7.0, 24.0, 29.97, 30.0, 60.0, 1000.0}) {
    for (std::int64_t k = 1; k <= 5000; ++k) {
      const double t = frame_time(k, fps);
      REQUIRE(last_frame_at_or_before(t, fps) == k);
      REQUIRE(last_frame_at_or_before(std::nextafter(t, 0.0), fps) == k - 1);
    }
  }
}

TEST_CASE("Hermite interpolation is exact for cubic motion", "[render]") {
  const CubicMotion motion(4);
  const double t0 = 0.35, t1 = 0.55;
  Matrix3Xd out;
  for (const double t : {0.35, 0.4, 0.45, 0.5, 0.55}) {
    hermite(t0, motion.x(t0), motion.v(t0), t1, motion.x(t1), motion.v(t1), t, out);
    CHECK((out - motion.x(t)).cwiseAbs().maxCoeff() < kCubicRoundOff);
  }
  // A quartic is not reproduced: the test can fail.
  const auto quartic = [](double t) { return Matrix3Xd::Constant(3, 1, t * t * t * t); };
  const auto quartic_v = [](double t) { return Matrix3Xd::Constant(3, 1, 4.0 * t * t * t); };
  hermite(0.0, quartic(0.0), quartic_v(0.0), 1.0, quartic(1.0), quartic_v(1.0), 0.5, out);
  // The error of cubic Hermite on t^4 at the midpoint is f''''/4! (s(1-s))^2 h^4 = 1/16.
  CHECK(0.0625 - out(0, 0) == Approx(0.0625).epsilon(1e-14));
}

TEST_CASE("the sequencer emits every frame once, in order, at exact times", "[render]") {
  // Samples at 20 Hz over 2 s, frames at 30 fps: frame k meets sample j when 2k = 3j.
  const double rate = 20.0, fps = 30.0;
  const CubicMotion motion(3);
  struct Frame {
    std::int64_t k;
    double t;
    Matrix3Xd x;
  };
  std::vector<Frame> frames;
  FrameSequencer sequencer(fps, FrameRange{}, [&](std::int64_t k, double t, const FrameState& s) {
    const Matrix3Xd& x = s.x;
    frames.push_back({k, t, x});
  });
  std::vector<Matrix3Xd> samples;
  for (int j = 0; j <= 40; ++j) {
    const double t = j / rate;
    samples.push_back(motion.x(t));
    sequencer.add_sample(t, motion.x(t), motion.v(t));
  }
  REQUIRE(frames.size() == 61);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    CHECK(f.k == static_cast<std::int64_t>(i));
    CHECK(f.t == frame_time(f.k, fps));
    CHECK((f.x - motion.x(f.t)).cwiseAbs().maxCoeff() < kCubicRoundOff);
    if (f.k % 3 == 0) CHECK(f.x == samples[static_cast<std::size_t>(2 * f.k / 3)]);  // the sample itself
  }
}

TEST_CASE("a range starts from the sample before it and gives the same frames", "[render]") {
  const double rate = 60.0, fps = 24.0;
  const CubicMotion motion(2);
  std::vector<std::pair<std::int64_t, Matrix3Xd>> all, part;
  FrameSequencer full(fps, FrameRange{}, [&](std::int64_t k, double, const FrameState& s) { all.push_back({k, s.x}); });
  FrameSequencer ranged(fps, FrameRange{7, 12},
                        [&](std::int64_t k, double, const FrameState& s) { part.push_back({k, s.x}); });
  const double t_first = frame_time(7, fps);
  for (int j = 0; j <= 60; ++j) {
    const double t = j / rate;
    full.add_sample(t, motion.x(t), motion.v(t));
    // The render command's seek: start at the last sample at or before frame 7.
    if (t <= t_first && (j + 1) / rate > t_first) ranged.add_sample(t, motion.x(t), motion.v(t));
    if (t > t_first && !ranged.done()) ranged.add_sample(t, motion.x(t), motion.v(t));
  }
  REQUIRE(part.size() == 6);
  for (const auto& [k, x] : part) {
    CHECK(x == all[static_cast<std::size_t>(k)].second);  // bit for bit
  }
  CHECK(part.front().first == 7);
  CHECK(part.back().first == 12);
  CHECK(ranged.done());
}

TEST_CASE("a range with a step gives every STEP-th frame of the full sequence", "[render]") {
  const double rate = 60.0, fps = 24.0;
  const CubicMotion motion(2);
  std::vector<std::pair<std::int64_t, Matrix3Xd>> all, part;
  FrameSequencer full(fps, FrameRange{}, [&](std::int64_t k, double, const FrameState& s) { all.push_back({k, s.x}); });
  const FrameRange range{5, 17, 3};  // 5, 8, 11, 14, 17
  FrameSequencer stepped(fps, range, [&](std::int64_t k, double, const FrameState& s) { part.push_back({k, s.x}); });
  for (int j = 0; j <= 60; ++j) {
    const double t = j / rate;
    full.add_sample(t, motion.x(t), motion.v(t));
    if (!stepped.done()) stepped.add_sample(t, motion.x(t), motion.v(t));
  }
  REQUIRE(range.count() == 5);
  REQUIRE(part.size() == 5);
  for (std::size_t i = 0; i < part.size(); ++i) {
    CHECK(part[i].first == 5 + 3 * static_cast<std::int64_t>(i));
    CHECK(part[i].second == all[static_cast<std::size_t>(part[i].first)].second);  // bit for bit
  }
  CHECK(stepped.done());
  CHECK(FrameRange{3, 2, 1}.count() == 0);
}

namespace {

/// The unit quaternion (w, x, y, z) of a rotation by `angle` about unit `axis`.
Eigen::Vector4d axis_angle(const Vec3& axis, double angle) {
  const Vec3 s = std::sin(0.5 * angle) * axis;
  return Eigen::Vector4d(std::cos(0.5 * angle), s.x(), s.y(), s.z());
}

/// The rotation angle between two unit quaternions [rad].
double angle_between(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return 2.0 * std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

/// Round-off of acos near 1 loses half the digits: acos(1 - e) ~ sqrt(2e), so
/// an angle computed from a dot product of unit vectors (error ~4 eps) is good
/// to 2 sqrt(8 eps) ~ 4e-8 rad at worst; 1e-7 rad covers it.
constexpr double kAngleRoundOff = 1.0e-7;

}  // namespace

TEST_CASE("slerp is exact for a rotation about a fixed axis at a constant rate", "[render]") {
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  for (const double total : {0.01, 0.3, 1.5, 3.0}) {  // below and above the nlerp switch (0.028 rad)
    Matrix4Xd q0(4, 1), q1(4, 1), out;
    q0.col(0) = axis_angle(axis, 0.2);
    q1.col(0) = axis_angle(axis, 0.2 + total);
    for (const double s : {0.0, 0.1, 0.25, 0.5, 0.9, 1.0}) {
      slerp(q0, q1, s, out);
      // nlerp's deviation below the switch: at most 9.1e-8 rad (frame_clock.hpp).
      const double tolerance = total < 0.028 ? 9.1e-8 + kAngleRoundOff : kAngleRoundOff;
      CHECK(angle_between(out.col(0), axis_angle(axis, 0.2 + s * total)) < tolerance);
      CHECK(std::abs(out.col(0).norm() - 1.0) < 1e-15);
    }
  }
  // Linear interpolation of the components would be wrong by ~0.2 rad at s = 1/4
  // for a 3 rad turn: this test can tell the two apart.
  Matrix4Xd q0(4, 1), q1(4, 1);
  q0.col(0) = axis_angle(axis, 0.0);
  q1.col(0) = axis_angle(axis, 3.0);
  const Eigen::Vector4d linear = (0.75 * q0.col(0) + 0.25 * q1.col(0)).normalized();
  CHECK(angle_between(linear, axis_angle(axis, 0.75)) > 0.1);
}

TEST_CASE("slerp takes the shorter arc: q and -q are the same rotation", "[render]") {
  const Vec3 axis = Vec3::UnitZ();
  Matrix4Xd q0(4, 1), q1(4, 1), out;
  q0.col(0) = axis_angle(axis, 0.1);
  q1.col(0) = -axis_angle(axis, 0.5);  // the same rotation as +q, 0.4 rad from q0
  slerp(q0, q1, 0.5, out);
  CHECK(angle_between(out.col(0), axis_angle(axis, 0.3)) < kAngleRoundOff);
}

TEST_CASE("the sequencer interpolates body centres by Hermite and orientations by slerp", "[render]") {
  // Two bodies: centres in cubic motion (exact under Hermite), spinning about
  // fixed axes at constant rates (exact under slerp). Samples at 10 Hz, frames at 25 fps.
  const double rate = 10.0, fps = 25.0;
  const CubicMotion centres(2);
  const Vec3 axes[2] = {Vec3::UnitZ(), Vec3(1.0, 1.0, 0.0).normalized()};
  const double spin[2] = {2.0, -5.0};  // [rad/s]: 0.2 and 0.5 rad per sample interval
  const auto orientation = [&](double t) {
    Matrix4Xd q(4, 2);
    for (int k = 0; k < 2; ++k) q.col(k) = axis_angle(axes[k], spin[k] * t);
    return q;
  };
  std::vector<std::pair<double, FrameState>> frames;
  FrameSequencer sequencer(fps, FrameRange{}, [&](std::int64_t, double t, const FrameState& s) { frames.push_back({t, s}); });
  const Matrix3Xd none(3, 0);
  for (int j = 0; j <= 10; ++j) {
    const double t = j / rate;
    sequencer.add_sample(t, none, none, centres.x(t), centres.v(t), orientation(t));
  }
  REQUIRE(frames.size() == 26);
  for (const auto& [t, s] : frames) {
    REQUIRE(s.body_x.cols() == 2);
    CHECK((s.body_x - centres.x(t)).cwiseAbs().maxCoeff() < kCubicRoundOff);
    for (int k = 0; k < 2; ++k) CHECK(angle_between(s.body_q.col(k), orientation(t).col(k)) < kAngleRoundOff);
  }
}
