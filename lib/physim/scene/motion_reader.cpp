#include "physim/scene/motion_reader.hpp"

#include <cmath>

#include "physim/core/format.hpp"
#include "physim/scene/did_you_mean.hpp"

namespace physim::scene {

namespace {

constexpr KeySpec kKeyframeSpecs[] = {
    {"t", KeyShape::kValue, nullptr, true, true, "the key's time [s], strictly increasing along the list", "t: 0.5"},
    {"position", KeyShape::kValue, nullptr, true, true, "the position at t [m], 3 numbers",
     "position: [0.0, 0.0, 1.0]"},
    {"orientation", KeyShape::kValue, nullptr, false, true,
     "the orientation at t, a unit quaternion (w, x, y, z), default [1, 0, 0, 0]", "orientation: [1, 0, 0, 0]"},
};
constexpr KeySpec kMotionSpecs[] = {
    {"keyframes", KeyShape::kList, &kKeyframeKeys, true, true, "a non-empty list of {t, position, orientation}",
     "keyframes: [{t: 0.0, position: [0, 0, 0]}, {t: 1.0, position: [1, 0, 0]}]"},
    {"interpolation", KeyShape::kValue, nullptr, false, true,
     "linear (straight segments) or cubic (Catmull-Rom, C1 positions), default linear", "interpolation: cubic"},
    {"loop", KeyShape::kValue, nullptr, false, true,
     "repeat the keys with period t_last - t_first (the last key must repeat the first pose), default false",
     "loop: true"},
};

/// How far a loop's last pose may be from its first: the rounding of typed numbers.
constexpr double kLoopTolerance = 1.0e-9;

}  // namespace

const KeyTable kKeyframeKeys{"in a keyframe", kKeyframeSpecs};
const KeyTable kMotionKeys{"in a motion", kMotionSpecs};

bool read_motion(DiagnosticSink& sink, const Field& field, const std::string& path, KeyframeMotion& out) {
  static constexpr KeySpec kSelf = {"motion", KeyShape::kMapping, &kMotionKeys, false, true,
                                    "a keyframed motion {keyframes, interpolation, loop}",
                                    "motion: {keyframes: [{t: 0, position: [0, 0, 0]}, {t: 1, position: [1, 0, 0]}]}"};
  if (!field.value.IsMap()) {
    report_shape(sink, field, path, "a mapping", kSelf);
    return false;
  }
  MapReader r(sink, field.value, path, kMotionKeys);
  bool ok = true;

  std::string interpolation = "linear";
  if (r.string("interpolation", interpolation) && r.find("interpolation") != nullptr) {
    const std::vector<std::string_view> names{"linear", "cubic"};
    if (interpolation != "linear" && interpolation != "cubic") {
      sink.error(r.find("interpolation")->mark(), r.path_of("interpolation"),
                 "unknown interpolation '" + interpolation + "'" + did_you_mean(interpolation, names),
                 "use linear or cubic");
      ok = false;
    }
  }
  out.cubic = interpolation == "cubic";
  ok = r.boolean("loop", out.loop) && ok;

  const Field* keys = r.find("keyframes");
  if (keys == nullptr) return false;  // reported as missing by the MapReader
  const std::string keys_path = r.path_of("keyframes");
  if (!keys->value.IsSequence()) {
    report_shape(sink, *keys, keys_path, "a list of keyframes", *kMotionKeys.find("keyframes"));
    return false;
  }
  if (keys->value.size() == 0) {
    sink.error(keys->mark(), keys_path, "the keyframe list is empty",
               "give at least one keyframe, e.g. `keyframes: [{t: 0.0, position: [0, 0, 0]}]`");
    return false;
  }
  out.keys.clear();
  for (std::size_t k = 0; k < keys->value.size(); ++k) {
    const YAML::Node item = keys->value[k];
    const std::string item_path = indexed(keys_path, k);
    if (!item.IsMap()) {
      sink.error(item.Mark(), item_path, "expected a keyframe mapping, got " + describe(item),
                 "e.g. `- {t: 0.0, position: [0, 0, 0]}`");
      ok = false;
      continue;
    }
    MapReader key(sink, item, item_path, kKeyframeKeys);
    Keyframe frame;
    bool key_ok = key.find("t") != nullptr && key.number("t", Bound::kAny, frame.t);
    key_ok = key.find("position") != nullptr && key.vec3("position", frame.position) && key_ok;
    if (key.find("orientation") != nullptr) {
      Eigen::Vector4d q(1, 0, 0, 0);
      if (!key.numbers("orientation", 4, Bound::kAny, q.data())) {
        key_ok = false;
      } else if (!(std::abs(q.norm() - 1.0) <= 1.0e-6)) {
        sink.error(key.find("orientation")->mark(), key.path_of("orientation"),
                   "not a unit quaternion: |q| = " + format_number(q.norm()) + ", must be 1 within 1e-6",
                   q.norm() > 0.0 ? "divide each number by |q| (w, x, y, z)"
                                  : "the identity is `orientation: [1, 0, 0, 0]` (w, x, y, z)");
        key_ok = false;
      } else {
        q /= q.norm();
        frame.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
      }
    }
    if (key_ok && !out.keys.empty() && !(frame.t > out.keys.back().t)) {
      sink.error(key.find("t")->mark(), key.path_of("t"),
                 "keyframe times must increase: t = " + format_number(frame.t) + " follows t = " +
                     format_number(out.keys.back().t),
                 "sort the keyframes by time; two keys at one time would make the velocity infinite");
      key_ok = false;
    }
    if (!key_ok) {
      ok = false;
      continue;
    }
    out.keys.push_back(frame);
  }
  if (!ok) return false;

  if (out.loop) {
    const Keyframe& first = out.keys.front();
    const Keyframe& last = out.keys.back();
    const double scale = 1.0 + first.position.cwiseAbs().maxCoeff();
    const bool same_pose = out.keys.size() >= 2 &&
                           (last.position - first.position).cwiseAbs().maxCoeff() <= kLoopTolerance * scale &&
                           std::abs(std::abs(last.orientation.dot(first.orientation)) - 1.0) <= kLoopTolerance;
    if (!same_pose) {
      sink.error(r.find("loop")->mark(), r.path_of("loop"),
                 "a looping motion must end where it starts: the last keyframe's pose differs from the first's",
                 "append a keyframe that repeats the first one's position and orientation at the loop's end time");
      return false;
    }
  }
  return true;
}

}  // namespace physim::scene
