#pragma once
/// Reading a keyframed motion (`motion: {keyframes: [{t, position,
/// orientation}], interpolation: linear | cubic, loop}`, model/keyframe_motion.hpp)
/// with located errors (private to scene/).
#include <string>

#include "physim/model/keyframe_motion.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

extern const KeyTable kMotionKeys;
extern const KeyTable kKeyframeKeys;

/// Reads the motion mapping `field` at `path` into `out`. Reports a value that
/// is not a mapping, an empty or missing keyframe list, keyframes that are not
/// mappings, times that do not strictly increase (at the first late one),
/// orientations off the unit sphere by more than 1e-6 (normalised otherwise),
/// an unknown interpolation, and a loop whose last key is not its first pose.
/// Returns false after reporting.
bool read_motion(DiagnosticSink& sink, const Field& field, const std::string& path, KeyframeMotion& out);

}  // namespace physim::scene
