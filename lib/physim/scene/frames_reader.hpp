#pragma once
/// Reading `output.frames` (private to scene/): the frames settings and the
/// camera, with the checks a JSON Schema cannot express (eye != target, up not
/// along the line of sight, the supersampled framebuffer within limits).
#include <string>

#include "physim/scene/scene_desc.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

inline constexpr double kMaxFps = 1000.0;            ///< [Hz]
inline constexpr int kMinFrameSide = 16;             ///< [px]
inline constexpr int kMaxFrameSide = 8192;           ///< [px], also for the supersampled framebuffer
inline constexpr int kMaxSamples = 4;                ///< supersampling per axis
/// up and the line of sight are "parallel" below this sine of their angle (0.06 deg).
inline constexpr double kMinUpSine = 1.0e-3;

/// Reads the mapping `field` (at `path`, "output.frames"), reporting problems
/// into `sink`; returns the settings with defaults for what is absent or bad.
FramesDesc read_frames(DiagnosticSink& sink, const Field& field, const std::string& path);

}  // namespace physim::scene
