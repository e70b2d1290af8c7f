// Resource limits (exit 6): the run's memory and output size, estimated from
// the scene before anything large is allocated (sim/resources.hpp), against
// the machine (or --max-memory) and the free disk space.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "commands.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/format.hpp"
#include "physim/core/status.hpp"
#include "physim/sim/resources.hpp"

namespace physim::app {

double parse_byte_size(const std::string& text) {
  // A number, then an optional decimal (k, M, G, T) or binary (Ki, Mi, Gi, Ti) unit, then an optional B.
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw UsageError("--max-memory '" + text + "': expected a size such as 2G, 512Mi or 1e9");
  }
  std::string unit = text.substr(used);
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
  double scale = 1.0;
  const std::string units = "kMGT";
  if (!unit.empty()) {
    const auto power = units.find(unit[0] == 'K' ? 'k' : unit[0]);
    const bool binary = unit.size() == 2 && unit[1] == 'i';
    if (power == std::string::npos || unit.size() > 2 || (unit.size() == 2 && !binary)) {
      throw UsageError("--max-memory '" + text + "': unknown unit '" + unit + "' (use k, M, G, T or Ki, Mi, Gi, Ti)");
    }
    scale = std::pow(binary ? 1024.0 : 1000.0, static_cast<double>(power + 1));
  }
  const double bytes = value * scale;
  if (!(bytes > 0.0) || !std::isfinite(bytes)) throw UsageError("--max-memory '" + text + "': must be a positive size");
  return bytes;
}

int check_resources(const scene::SceneDesc& scene, const sim::SimulationSettings& settings,
                    const std::string& max_memory, const std::string& output_path, sim::ResourceEstimate& e,
                    bool frames) {
  // The counts the estimate needs; the sample clock is the simulator's own.
  sim::ResourceInputs in;
  in.scene_bytes = static_cast<double>(scene.source_text.size());
  in.particles = static_cast<double>(scene.particles.size());
  in.springs = static_cast<double>(scene.springs.size());
  in.pairwise = scene.gravitation.has_value() || scene.coulomb.has_value();
  in.integrator = settings.integrator;
  in.adaptive = settings.control != sim::StepControl::kFixed;
  in.doubling = settings.control == sim::StepControl::kDoubling;
  in.threads = static_cast<double>(settings.threads);
  // Sample count and steps in doubles: duration * rate or duration / dt may be
  // far beyond any integer type; make_time_grid() is only trusted below 2^53.
  const double intervals = std::ceil(settings.duration * settings.rate);
  in.samples = intervals + 1.0;
  if (!in.adaptive) {
    in.solver_rows = intervals * std::ceil((1.0 / settings.rate) / settings.dt * (1.0 - 1e-9));
  } else if (std::isfinite(settings.dt_max)) {
    in.solver_rows = settings.duration / settings.dt_max;
  }
  if (frames || scene.output.frames) {
    const scene::FramesDesc f = scene.output.frames.value_or(scene::FramesDesc{});
    in.frame_pixels = static_cast<double>(f.samples * f.width) * static_cast<double>(f.samples * f.height);
  }
  e = sim::estimate_resources(in);

  // Memory: against --max-memory, else the machine (or its container).
  double limit = sim::machine_memory_bytes();
  std::string limit_source = "the machine's memory";
  if (!max_memory.empty()) {
    try {
      limit = parse_byte_size(max_memory);
    } catch (const UsageError& err) {
      print_error(err.what());
      return to_int(ExitCode::kUsage);
    }
    limit_source = "--max-memory " + max_memory;
  }
  const std::string counts = format_number(in.particles) + " particles, " + format_number(in.springs) + " springs, " +
                             settings.integrator;
  if (!(e.memory_bytes <= limit)) {
    print_error("resource limit: the run needs about " + sim::format_bytes(e.memory_bytes) + " of memory (" + counts +
                ") but " + limit_source + " is " + sim::format_bytes(limit) +
                "; hint: fewer particles, an explicit method instead of implicit_euler, or a larger --max-memory");
    return to_int(ExitCode::kResource);
  }

  // Output: against the free space where it will be written.
  std::filesystem::path directory = std::filesystem::path(output_path).parent_path();
  if (directory.empty()) directory = ".";
  const double free = sim::free_disk_bytes(directory.string());
  if (!(e.output_bytes <= free)) {
    print_error("resource limit: the output would take about " + sim::format_bytes(e.output_bytes) + " (" +
                format_number(in.samples) + " samples of " + format_number(in.particles) + " particles" +
                (in.solver_rows > 0.0 ? ", " + format_number(in.solver_rows) + " solver rows" : std::string()) +
                ") but " + sim::format_bytes(free) + " are free in '" + directory.string() +
                "'; hint: lower output.rate or duration, or write elsewhere with -o");
    return to_int(ExitCode::kResource);
  }
  return 0;
}

}  // namespace physim::app
