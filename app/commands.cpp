#include "commands.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "thread_cap.hpp"
#include "frames_pipeline.hpp"
#include "progress.hpp"
#include "scene_warnings.hpp"
#include "json_writer.hpp"
#include "physim/constraints/constraint_solver.hpp"
#include "resume.hpp"
#include "signals.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/format.hpp"
#include "physim/core/sha256.hpp"
#include "physim/sim/run_records.hpp"
#include "physim/sim/scene_settings.hpp"
#include "physim/core/status.hpp"
#include "physim/core/thread_pool.hpp"
#include "physim/integrators/registry.hpp"
#include "physim/output/trajectory_writer.hpp"
#include "physim/output/xdmf_sidecar.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/scene/schema_text.hpp"
#include "physim/render/gl_context.hpp"
#include "physim/sim/frames_recorder.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::app {

namespace {

void print_diagnostics(const SceneError& error) {
  for (const Diagnostic& d : error.diagnostics()) std::cerr << d.format() << '\n';
}


std::string default_output_path(const scene::SceneDesc& scene) {
  if (!scene.output.path.empty()) return scene.output.path;
  return std::filesystem::path(scene.source_path).stem().string() + ".h5";
}

/// Relative energy drift (E_end - E_0)/|E_0|; NaN (JSON null) when E_0 = 0.
double relative_drift(double initial, double final) {
  if (initial == 0.0) return std::nan("");
  return (final - initial) / std::abs(initial);
}

void write_summary(const std::string& target, const std::string& text) {
  if (target.empty()) return;
  if (target == "-") {
    std::cout << text << '\n' << std::flush;
    return;
  }
  std::ofstream file(target, std::ios::binary | std::ios::trunc);
  file << text << '\n';
  if (!file) throw IoError("cannot write summary '" + target + "'");
}

}  // namespace

sim::SimulationSettings simulation_settings(const scene::SceneDesc& scene, int threads) {
  return sim::settings_from_scene(scene, resolve_thread_count(threads));
}

int load_scene_or_report(const std::string& path, const std::vector<std::string>& overrides, scene::SceneDesc& out) {
  try {
    out = scene::load_scene_file(path, overrides);
    return 0;
  } catch (const SceneError& e) {
    print_diagnostics(e);
    return to_int(ExitCode::kInvalidScene);
  } catch (const UsageError& e) {
    print_error(e.what());
    return to_int(ExitCode::kUsage);
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  } catch (const ResourceError& e) {
    print_error(std::string("resource limit: ") + e.what());
    return to_int(ExitCode::kResource);
  }
}

void print_error(const std::string& message) { std::cerr << "physim: error: " << message << '\n'; }
void print_warning(const std::string& message) { std::cerr << "physim: warning: " << message << '\n'; }

int run_command(const RunOptions& given) {
  const auto wall_start = std::chrono::steady_clock::now();
  // One point of a sweep: the manifest supplies overrides and output (sweep_command.cpp).
  RunOptions options = given;
  if (!options.sweep.empty() || options.index >= 0) {
    if (const int code = apply_sweep_point(options); code != 0) return code;
  }
  // --resume continues with the run's stored --set and --checkpoint-every (resume.hpp).
  if (const int code = adopt_stored_options(options); code != 0) return code;
  if (options.checkpoint_every < 0.0) options.checkpoint_every = 0.0;
  scene::SceneDesc scene;
  if (const int code = load_scene_or_report(options.scene_path, options.overrides, scene); code != 0) return code;

  // Resource limits, before anything large is allocated (resource_check.cpp).
  const sim::SimulationSettings settings =
      simulation_settings(scene, capped_thread_count(options.threads, options.quiet));
  sim::ResourceEstimate estimate;
  {
    std::string planned = options.output_path.empty() ? default_output_path(scene) : options.output_path;
    if (options.output_path.empty() && !options.output_dir.empty()) planned = options.output_dir + "/" + planned;
    if (!options.resume.empty()) planned = options.resume;
    const bool frames = !options.frames_dir.empty();
    if (const int code = check_resources(scene, settings, options.max_memory, planned, estimate, frames); code != 0) {
      return code;
    }
  }

  const Model model = scene::build_model(scene);
  sim::Simulator simulator(model, scene::initial_state(scene, model), settings);
  if (!options.quiet && !model.constraints.empty()) {
    const ConstParticleView p(model.layout, simulator.state().y);
    const std::string redundant = constraints::redundancy_warning(model.constraints, model.particles.inv_mass, {p.x, p.v});
    if (!redundant.empty()) print_warning(redundant);
  }

  const sim::TimeGrid& grid = simulator.grid();
  const bool fixed = settings.control == sim::StepControl::kFixed;
  if (!options.quiet) {
    for (const std::string& w : scene_warnings(scene, settings)) std::cerr << w << '\n';
  }

  std::string output_path = options.output_path.empty() ? default_output_path(scene) : options.output_path;
  if (options.output_path.empty() && !options.output_dir.empty()) {
    // Scene paths are relative without '..' (the loader checks), so they stay under the directory.
    const std::filesystem::path resolved = std::filesystem::path(options.output_dir) / output_path;
    std::error_code error;
    std::filesystem::create_directories(resolved.parent_path(), error);
    if (error) {
      print_error("cannot create '" + resolved.parent_path().string() + "' (--output-dir): " + error.message());
      return to_int(ExitCode::kIo);
    }
    output_path = resolved.string();
  }

  // Checkpoints and signals (sim/checkpoint.hpp); --resume continues a partial file.
  output::ResumePoint resume;
  if (!options.resume.empty()) {
    const std::string asked = options.output_path;
    if (const int code = load_resume_point(options.resume, scene, resume, output_path); code != 0) return code;
    if (!asked.empty() && asked != output_path) {
      print_error("-o '" + asked + "' does not match --resume '" + options.resume + "': a resumed run keeps its file");
      return to_int(ExitCode::kUsage);
    }
    try {
      simulator.resume_from(resume.checkpoint);
    } catch (const std::runtime_error& e) {
      print_error("cannot resume '" + options.resume + "': " + e.what());
      return to_int(ExitCode::kUsage);
    }
  }
  simulator.set_checkpoint_policy({options.checkpoint_every, install_interrupt_handlers()});
  output::RunInfo info = sim::run_info(scene, model, settings, grid);
  info.checkpoint_every = options.checkpoint_every;
  const output::ParticleTopology topology = sim::particle_topology(model);

  sim::RunResult result;
  std::string final_file;
  std::optional<FramePipeline> frames;
  try {
    // Frames, when the scene or --frames asks: made from the samples as they come.
    if (scene.output.frames || !options.frames_dir.empty()) {
      const render::FrameSettings frame_options = frame_settings(scene, options.frames_dir);
      const std::int64_t last = render::last_frame_at_or_before(settings.duration, frame_options.fps);
      if (options.resume.empty()) {
        frames.emplace(model, frame_options, sim::frame_state(model, simulator.state().y), info.scene_sha256,
                       render::FrameRange{0, last}, last + 1, ProgressMode::kOff);
      } else {
        // Resumed: the camera from the file's first sample, as the first run
        // had it; the frames after the checkpoint, interpolated from its state.
        const double t = resume.checkpoint.time;
        const render::FrameRange range{render::last_frame_at_or_before(t, frame_options.fps) + 1, last};
        frames.emplace(model, frame_options, first_sample_state(options.resume, model), info.scene_sha256, range,
                       range.last - range.first + 1, ProgressMode::kOff);
        if (!frames->sequencer().done()) sim::add_frame_sample(model, t, simulator.state().y, frames->sequencer());
      }
    }
    output::WriterOptions writer_options;
    writer_options.flush_interval_seconds = options.flush_interval;
    std::unique_ptr<output::TrajectoryWriter> writer_storage =
        options.resume.empty()
            ? std::make_unique<output::TrajectoryWriter>(output_path, info, topology, writer_options)
            : std::make_unique<output::TrajectoryWriter>(
                  output_path,
                  output::ResumeRows{resume.checkpoint.sample_rows, resume.checkpoint.solver_rows,
                                     options.checkpoint_every},
                  writer_options);
    output::TrajectoryWriter& writer = *writer_storage;
    sim::WriterRecorder recorder(writer);
    std::optional<sim::FramesRecorder> framed;
    if (frames) framed.emplace(&recorder, frames->sequencer());
    // Checkpoints complete whatever signal follows (signals.hpp); progress on stderr (progress.hpp).
    CriticalCheckpointRecorder critical(framed ? static_cast<sim::Recorder*>(&*framed) : &recorder);
    const double start_time = options.resume.empty() ? 0.0 : resume.checkpoint.time;
    ProgressMeter meter(progress_mode(options.quiet), options.progress_interval, "run", start_time,
                        settings.duration, "s", "steps");
    ProgressRecorder progress(&critical, meter, options.resume.empty() ? 0 : resume.checkpoint.step);
    result = simulator.run(meter.active() ? static_cast<sim::Recorder*>(&progress) : &critical);
    meter.finish();
    if (frames) frames->finish();
    const CriticalWrite critical_finish;
    writer.finish(result.status, result.exit_code, result.reason, result.stats);
    final_file = result.status == output::RunStatus::kComplete ? writer.final_path() : writer.partial_path();
    // The ParaView sidecar of a complete run (output/xdmf_sidecar.hpp).
    if (result.status == output::RunStatus::kComplete) output::write_xdmf_sidecar(final_file);
  } catch (const IoError& e) {
    if (frames) frames->finish();
    print_error(e.what());
    return to_int(ExitCode::kIo);
  } catch (const render::RenderError& e) {
    print_error(std::string("cannot render frames: ") + e.what());
    return to_int(ExitCode::kIo);
  }

  if (result.status == output::RunStatus::kInterrupted) {
    print_error(result.reason + "; continue with: " + continue_command(given, final_file));
  } else if (result.exit_code != ExitCode::kSuccess) {
    print_error("numerical failure: " + result.reason + "; the samples written so far are in '" + final_file + "'");
  }

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  JsonWriter json;
  json.begin_object()
      .key("status").value(output::to_string(result.status))
      .key("exit_code").value(to_int(result.exit_code))
      .key("output").value(final_file)
      .key("scene").value(scene.source_path)
      .key("integrator").value(settings.integrator)
      .key("adaptive").value(integrators::step_control_name(scene.solver.control))
      .key("dt").value(fixed ? grid.dt_effective : settings.dt)
      .key("threads").value(settings.threads)
      .key("accepted_steps").value(result.stats.accepted_steps)
      .key("rejected_steps").value(result.stats.rejected_steps)
      .key("rhs_evaluations").value(result.stats.rhs_evaluations)
      .key("samples").value(result.samples)
      .key("final_time").value(result.stats.final_time)
      .key("wall_seconds").value(wall)
      .key("initial_energy").value(result.initial_energy)
      .key("final_energy").value(result.final_energy)
      .key("relative_energy_drift").value(relative_drift(result.initial_energy, result.final_energy))
      .key("estimated_memory_bytes").value(estimate.memory_bytes)
      .key("estimated_output_bytes").value(estimate.output_bytes)
      .key("peak_memory_bytes").value(sim::peak_resident_bytes());
  if (!result.reason.empty()) json.key("failure_reason").value(result.reason);
  if (frames) json.key("frames").value(frames->frames_written()).key("render_seconds").value(frames->render_seconds());
  json.end_object();
  try {
    write_summary(options.summary_json, json.str());
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }
  return to_int(result.exit_code);
}

int validate_command(const std::vector<std::string>& scenes, const std::vector<std::string>& overrides,
                     bool quiet) {
  int worst = 0;
  for (const std::string& path : scenes) {
    scene::SceneDesc scene;
    const int code = load_scene_or_report(path, overrides, scene);
    if (code == 0 && !quiet) {
      // The warnings `run` would print (scene_warnings.hpp), then the verdict.
      const std::vector<std::string> warnings = scene_warnings(scene, simulation_settings(scene, 1));
      for (const std::string& w : warnings) std::cerr << w << '\n';
      std::cerr << path << ": ok" << (warnings.empty() ? "" : " (with " + std::to_string(warnings.size()) + " warnings)")
                << '\n';
    }
    // Usage and I/O problems outrank an invalid scene.
    if (code != 0 && (worst == 0 || code != to_int(ExitCode::kInvalidScene))) worst = code;
  }
  return worst;
}

int schema_command() {
  std::cout << scene::scene_schema_json();
  return 0;
}

int integrators_command(bool json) {
  if (json) {
    JsonWriter w;
    w.begin_array();
    for (const auto& info : integrators::registry()) {
      w.begin_object()
          .key("name").value(info.name)
          .key("order").value(info.order)
          .key("symplectic").value(info.symplectic)
          .key("summary").value(info.summary)
          .end_object();
    }
    w.end_array();
    std::cout << w.str() << '\n';
    return 0;
  }
  for (const auto& info : integrators::registry()) {
    std::printf("%-18s order %d  %s\n", std::string(info.name).c_str(), info.order,
                std::string(info.summary).c_str());
  }
  return 0;
}

}  // namespace physim::app
