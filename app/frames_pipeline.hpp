#pragma once
/// The frames of `physim run` and `physim render`: one setup for both, so
/// that the same samples give the same PNG files.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "physim/model/model.hpp"
#include "physim/render/frame_clock.hpp"
#include "physim/render/frame_setup.hpp"
#include "physim/render/module_loader.hpp"
#include "physim/scene/scene_desc.hpp"

#include <memory>

#include "progress.hpp"

namespace physim::app {

/// The scene's `output.frames` (defaults when it has none), with the
/// directory replaced by `dir` when that is not empty.
render::FrameSettings frame_settings(const scene::SceneDesc& scene, const std::string& dir);

/// A FrameSink from the render module (loaded here, on first use) and the
/// FrameSequencer that feeds it, with progress on stderr when asked.
class FramePipeline {
 public:
  /// `first`: the first sample's state; `range`: the frames to write, of
  /// which there are `frame_count` (for progress).
  /// @throws render::RenderError (no render module, no GL context), IoError.
  FramePipeline(const Model& model, const render::FrameSettings& settings, const render::FrameState& first,
                const render::FrameProvenance& provenance, render::FrameRange range, std::int64_t frame_count,
                ProgressMode progress, double progress_interval = kDefaultProgressInterval);
  ~FramePipeline();

  render::FrameSequencer& sequencer() { return sequencer_; }
  std::int64_t frames_written() const { return sink_->frames_written(); }
  /// Wall time spent rendering and writing frames [s].
  double render_seconds() const { return render_seconds_; }
  /// Ends the progress line.
  void finish();

 private:
  void emit(std::int64_t frame, double t, const render::FrameState& state);

  render::FrameSinkPtr sink_;
  render::FrameSequencer sequencer_;
  std::int64_t frame_count_;
  std::unique_ptr<ProgressMeter> meter_;  ///< progress in frames
  double render_seconds_ = 0.0;
};

/// The state of sample 0 of the trajectory at `path` (positions, and body
/// centres and orientations when `model` has bodies). @throws IoError.
render::FrameState first_sample_state(const std::string& path, const Model& model);

/// What the frames of the run writing `output_path` name (FrameProvenance).
render::FrameProvenance frame_provenance(const std::string& scene_sha256, const std::string& scene_path,
                                         const std::vector<std::string>& overrides, const std::string& output_path);

}  // namespace physim::app
