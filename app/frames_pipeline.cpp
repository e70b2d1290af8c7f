#include "frames_pipeline.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "physim/core/errors.hpp"
#include "physim/output/trajectory_reader.hpp"

namespace physim::app {

render::FrameSettings frame_settings(const scene::SceneDesc& scene, const std::string& dir) {
  const scene::FramesDesc frames = scene.output.frames.value_or(scene::FramesDesc{});
  render::FrameSettings settings;
  settings.dir = dir.empty() ? frames.dir : dir;
  settings.fps = frames.fps;
  settings.image.width = frames.width;
  settings.image.height = frames.height;
  settings.image.samples = frames.samples;
  settings.fov_deg = frames.camera.fov;
  settings.up = frames.camera.up;
  if (frames.camera.placed) {
    render::CameraDesc camera;
    camera.eye = frames.camera.eye;
    camera.target = frames.camera.target;
    camera.up = frames.camera.up;
    camera.fov_deg = frames.camera.fov;
    settings.camera = camera;
  }
  return settings;
}

render::FrameState first_sample_state(const std::string& path, const Model& model) {
  const output::TrajectoryReader trajectory(path);
  if (trajectory.times().empty() || trajectory.particle_count() != model.particle_count() ||
      trajectory.body_count() != model.body_count()) {
    throw IoError("cannot read the first sample of '" + path + "' for the frames' camera: it holds " +
                  std::to_string(trajectory.times().size()) + " samples of " +
                  std::to_string(trajectory.particle_count()) + " particles and " +
                  std::to_string(trajectory.body_count()) + " rigid bodies");
  }
  render::FrameState state;
  Matrix3Xd v;
  trajectory.read_sample(0, state.x, v);
  state.body_x.resize(3, 0);
  state.body_q.resize(4, 0);
  if (model.body_count() > 0) trajectory.read_body_sample(0, state.body_x, v, state.body_q);
  return state;
}

render::FrameProvenance frame_provenance(const std::string& scene_sha256, const std::string& scene_path,
                                         const std::vector<std::string>& overrides, const std::string& output_path) {
  render::FrameProvenance p(scene_sha256);
  p.scene = scene_path;
  for (const std::string& o : overrides) p.overrides += (p.overrides.empty() ? "--set " : " --set ") + o;
  // The run's name: its final file name (a resumed or rendered .partial names the same run).
  std::string name = std::filesystem::path(output_path).filename().string();
  constexpr std::string_view kPartial = ".partial";
  if (name.size() > kPartial.size() && name.compare(name.size() - kPartial.size(), kPartial.size(), kPartial) == 0) {
    name.resize(name.size() - kPartial.size());
  }
  p.run = name;
  return p;
}

FramePipeline::FramePipeline(const Model& model, const render::FrameSettings& settings,
                             const render::FrameState& first, const render::FrameProvenance& provenance,
                             render::FrameRange range, std::int64_t frame_count, ProgressMode progress,
                             double progress_interval)
    : sequencer_(settings.fps, range,
                 [this](std::int64_t frame, double t, const render::FrameState& state) { emit(frame, t, state); }),
      frame_count_(frame_count),
      meter_(std::make_unique<ProgressMeter>(progress, progress_interval, "render", 0.0,
                                             static_cast<double>(frame_count), "frames", "frames")) {
  const render::SceneGeometry geometry = render::scene_geometry(model);
  sink_ = render::make_frame_sink({&geometry, &settings, &first, &provenance});
}

FramePipeline::~FramePipeline() = default;

void FramePipeline::emit(std::int64_t frame, double t, const render::FrameState& state) {
  const auto start = std::chrono::steady_clock::now();
  render::ModuleError error;
  if (!sink_->write(frame, t, state, error)) render::raise(error);
  render_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto written = static_cast<double>(sink_->frames_written());
  meter_->update(written, sink_->frames_written());
}

void FramePipeline::finish() {
  meter_->finish();
}

}  // namespace physim::app
