// Keyframed motion (model/keyframe_motion.hpp): the interpolant passes every
// key, its velocity and angular velocity are the derivatives of its pose, cubic
// positions are C^1 at the keys (also across a loop's wrap), and the reader
// refuses bad keyframes with located errors (scene/motion_reader.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "physim/core/errors.hpp"
#include "physim/model/keyframe_motion.hpp"
#include "physim/rigid/quaternion.hpp"
#include "physim/scene/motion_reader.hpp"

using namespace physim;

namespace {

Eigen::Quaterniond about(const Vec3& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// Five keys at uneven times, turning about changing axes.
KeyframeMotion five_keys(bool cubic, bool loop) {
  KeyframeMotion m;
  m.cubic = cubic;
  m.loop = loop;
  m.keys = {{0.0, Vec3(0, 0, 0), Eigen::Quaterniond::Identity()},
            {0.4, Vec3(1, 0.5, 0), about(Vec3(0, 0, 1), 0.7)},
            {1.5, Vec3(2, -1, 1), about(Vec3(1, 1, 0), 1.9)},
            {1.7, Vec3(2.5, 0, 0.5), about(Vec3(0, 1, 0), -0.4)},
            {3.0, Vec3(0, 0, 0), Eigen::Quaterniond::Identity()}};
  return m;
}

}  // namespace

TEST_CASE("motion: the interpolant passes every keyframe exactly", "[motion]") {
  for (const bool cubic : {false, true}) {
    for (const bool loop : {false, true}) {
      const KeyframeMotion m = five_keys(cubic, loop);
      for (const Keyframe& key : m.keys) {
        const MotionSample s = m.at(key.t);
        CAPTURE(cubic, loop, key.t);
        // u = 0 or 1 exactly at a key: the Hermite basis is then exact, the slerp
        // the rotation by angle 0 or theta (one rounding of the axis-angle pair).
        CHECK((s.position - key.position).cwiseAbs().maxCoeff() <= 4.0e-16 * 4.0);
        CHECK(std::abs(std::abs(s.orientation.dot(key.orientation)) - 1.0) <= 1.0e-15);
      }
    }
  }
}

TEST_CASE("motion: velocities are the derivatives of the pose", "[motion]") {
  for (const bool cubic : {false, true}) {
    const KeyframeMotion m = five_keys(cubic, false);
    for (double t = 0.05; t < 3.0; t += 0.1) {
      const MotionSample s = m.at(t);
      // Central differences inside a segment (no key within h = 1e-6 of t):
      // error h^2 |p'''| / 6 + eps |p| / h, with |p'''| <= 6 |dp| / h_seg^3 ~ 6e3, below 1e-8.
      const double h = 1.0e-6;
      const MotionSample plus = m.at(t + h), minus = m.at(t - h);
      CAPTURE(cubic, t);
      CHECK((s.velocity - (plus.position - minus.position) / (2.0 * h)).cwiseAbs().maxCoeff() <= 1.0e-7);
      // The angular velocity carries q(t - h) to q(t + h) in 2h, to the same order.
      const Eigen::Quaterniond carried = rigid::rotate_by(minus.orientation, s.angular_velocity, 2.0 * h);
      CHECK(std::abs(std::abs(carried.dot(plus.orientation)) - 1.0) <= 1.0e-12);
    }
  }
}

TEST_CASE("motion: cubic positions are C1 at every key, linear ones only C0", "[motion]") {
  for (const bool loop : {false, true}) {
    const KeyframeMotion cubic = five_keys(true, loop), linear = five_keys(false, loop);
    // Interior keys, and for a loop the wrap at t = 3 (= 0).
    for (std::size_t k = 1; k + (loop ? 0 : 1) < cubic.keys.size(); ++k) {
      const double t = cubic.keys[k].t;
      // One-sided limits at distance d: the velocity differs from its limit by
      // at most d |p''| <= d 6 |dp| / h_seg^2 ~ 1e-9 * 6 * 3 / 0.04 ~ 5e-7.
      const double d = 1.0e-9;
      const Vec3 left = cubic.at(t - d).velocity, right = cubic.at(t + d).velocity;
      CAPTURE(loop, k);
      CHECK((left - right).cwiseAbs().maxCoeff() <= 1.0e-6);
      // And it equals the Catmull-Rom tangent there.
      CHECK((left - cubic.tangent(k == cubic.keys.size() - 1 ? 0 : k)).cwiseAbs().maxCoeff() <= 1.0e-6);
      // The linear interpolant's velocity jumps at these keys (by more than 0.5 m/s here).
      CHECK((linear.at(t - d).velocity - linear.at(t + d).velocity).norm() > 0.5);
    }
  }
}

TEST_CASE("motion: two keys move at constant velocity, ends hold still, a loop repeats", "[motion]") {
  KeyframeMotion m;
  m.cubic = true;
  m.keys = {{1.0, Vec3(0, 0, 0)}, {3.0, Vec3(4, -2, 0)}};
  for (const double t : {1.0, 1.3, 2.0, 2.9}) {
    CAPTURE(t);
    // One-sided end tangents make the cubic through two keys the straight line
    // (the Hermite basis sums to u and 1: a few ulps of the 4 m and 2 m/s involved).
    CHECK((m.at(t).velocity - Vec3(2, -1, 0)).cwiseAbs().maxCoeff() <= 1.0e-14);
    CHECK((m.at(t).position - Vec3(2, -1, 0) * (t - 1.0)).cwiseAbs().maxCoeff() <= 1.0e-14);
  }
  CHECK(m.at(0.0).velocity.isZero(0.0));
  CHECK(m.at(0.0).position.isZero(0.0));
  CHECK(m.at(5.0).velocity.isZero(0.0));
  CHECK(m.at(5.0).position == Vec3(4, -2, 0));

  const KeyframeMotion loop = five_keys(true, true);
  for (const double t : {0.2, 1.6, 2.5}) {
    CAPTURE(t);
    // Period 3 s; the time modulo the period rounds by about eps * 6 s.
    CHECK((loop.at(t + 6.0).position - loop.at(t).position).cwiseAbs().maxCoeff() <= 1.0e-12);
    CHECK((loop.at(t + 6.0).velocity - loop.at(t).velocity).cwiseAbs().maxCoeff() <= 1.0e-11);
  }
}

namespace {

/// The first diagnostic of reading `yaml` (a mapping with a `motion` key).
std::string first_error(const std::string& yaml) {
  scene::DiagnosticSink sink("m.yaml", {});
  const YAML::Node root = YAML::Load(yaml);
  scene::Field field{YAML::Node("motion"), root["motion"]};
  KeyframeMotion m;
  const bool ok = scene::read_motion(sink, field, "planes[0].motion", m);
  const std::vector<Diagnostic> d = sink.finish();
  if (ok || d.empty()) return ok ? "ok" : "no diagnostic";
  return std::to_string(d.front().line) + ":" + std::to_string(d.front().column) + " " + d.front().path + ": " +
         d.front().message;
}

}  // namespace

TEST_CASE("motion: bad keyframes are located errors naming the key", "[motion][scene]") {
  CHECK(first_error("motion: {keyframes: [{t: 0, position: [0, 0, 0]}, {t: 1, position: [1, 0, 0]}],"
                    " interpolation: cubic}") == "ok");
  CHECK(first_error("motion: {keyframes: [{t: 0, position: [0, 0, 0]}, {t: 2, position: [1, 0, 0]},\n"
                    "                     {t: 1, position: [2, 0, 0]}]}") ==
        "2:26 planes[0].motion.keyframes[2].t: keyframe times must increase: t = 1 follows t = 2");
  CHECK(first_error("motion: {keyframes: [{t: 0, position: [0, 0, 0], orientation: [1, 0, 0, 0.1]}]}") ==
        "1:63 planes[0].motion.keyframes[0].orientation: not a unit quaternion: |q| = 1.00499, must be 1 within "
        "1e-6");
  CHECK(first_error("motion: {keyframes: []}") == "1:21 planes[0].motion.keyframes: the keyframe list is empty");
  CHECK(first_error("motion: {keyframes: [{t: 0}]}") ==
        "1:22 planes[0].motion.keyframes[0]: missing required key 'position'");
  CHECK(first_error("motion: {keyframes: [{t: 0, position: [0, 0, 0]}], interpolation: cubc}") ==
        "1:67 planes[0].motion.interpolation: unknown interpolation 'cubc' (did you mean 'cubic'?)");
  CHECK(first_error("motion: {keyframes: [{t: 0, position: [0, 0, 0]}, {t: 1, position: [1, 0, 0]}], loop: true}") ==
        "1:87 planes[0].motion.loop: a looping motion must end where it starts: the last keyframe's pose differs "
        "from the first's");
}
