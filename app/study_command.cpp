// `physim study`: runs every configuration of a sweep against one reference and
// writes the work-precision table as CSV and/or JSON. The sweep, the runs and
// the metrics are lib/physim/study/; this file parses, reports and formats.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "thread_cap.hpp"
#include "progress.hpp"
#include "json_writer.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/status.hpp"
#include "physim/integrators/registry.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/study/error_metrics.hpp"
#include "physim/study/reference_file.hpp"
#include "physim/study/sweep.hpp"
#include "physim/study/trajectory_run.hpp"

namespace physim::app {

namespace {

/// A requested step that the time grid changes by more than this fraction is reported.
constexpr double kDtWarnRelative = 1.0e-9;

/// Solver keys the sweep sets itself; `--set` on them would be silently overridden.
constexpr std::string_view kSweptSolverKeys[] = {"solver", "solver.integrator", "solver.adaptive", "solver.rtol",
                                                 "solver.atol", "solver.dt"};

/// The table's columns, in order. They are part of the external contract:
/// add columns at the end, never rename.
constexpr const char* kColumns[] = {
    "scene", "integrator", "method", "order", "control", "tolerance", "rtol", "atol", "dt", "dt_effective",
    "status", "final_error", "final_position_error", "final_velocity_error", "rms_error", "energy_drift",
    "rhs_evaluations", "accepted_steps", "rejected_steps", "wall_seconds", "repeats", "samples", "final_time",
    "reference", "failure_reason"};

/// One cell: a number (NaN: not applicable or not available), an integer or text.
struct Cell {
  enum class Kind { kNumber, kInteger, kText } kind = Kind::kText;
  double number = 0.0;
  std::int64_t integer = 0;
  std::string text;
};

Cell number(double value) { return {Cell::Kind::kNumber, value, 0, {}}; }
Cell integer(std::int64_t value) { return {Cell::Kind::kInteger, 0.0, value, {}}; }
Cell text(std::string value) { return {Cell::Kind::kText, 0.0, 0, std::move(value)}; }

using Row = std::vector<Cell>;  // one Cell per entry of kColumns

/// Shortest text that reads back as the same double; empty for NaN/inf.
std::string csv_number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// RFC 4180: quote fields holding a separator, a quote or a line break.
std::string csv_field(const std::string& value) {
  if (value.find_first_of(",\"\r\n") == std::string::npos) return value;
  std::string quoted = "\"";
  for (const char c : value) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string format_csv(const std::vector<Row>& rows) {
  std::string out;
  for (std::size_t c = 0; c < std::size(kColumns); ++c) {
    if (c) out += ',';
    out += kColumns[c];
  }
  out += '\n';
  for (const Row& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ',';
      const Cell& cell = row[c];
      switch (cell.kind) {
        case Cell::Kind::kNumber: out += csv_number(cell.number); break;
        case Cell::Kind::kInteger: out += std::to_string(cell.integer); break;
        case Cell::Kind::kText: out += csv_field(cell.text); break;
      }
    }
    out += '\n';
  }
  return out;
}

std::string format_json(const std::vector<Row>& rows) {
  JsonWriter json;
  json.begin_array();
  for (const Row& row : rows) {
    json.begin_object();
    for (std::size_t c = 0; c < row.size(); ++c) {
      json.key(kColumns[c]);
      const Cell& cell = row[c];
      switch (cell.kind) {
        case Cell::Kind::kNumber: json.value(cell.number); break;  // NaN -> null
        case Cell::Kind::kInteger: json.value(cell.integer); break;
        case Cell::Kind::kText: json.value(cell.text); break;
      }
    }
    json.end_object();
  }
  json.end_array();
  return json.str() + '\n';
}

/// Where a table goes: a file opened before the study starts (so a bad path
/// fails in a second, not after an hour of runs), or stdout.
class TableSink {
 public:
  /// @throws IoError
  explicit TableSink(const std::string& target) : target_(target) {
    if (target_.empty() || target_ == "-") return;
    file_ = std::make_unique<std::ofstream>(target_, std::ios::binary | std::ios::trunc);
    if (!*file_) throw IoError("cannot write '" + target_ + "'");
  }
  bool active() const { return !target_.empty(); }
  /// @throws IoError
  void write(const std::string& content) {
    if (target_ == "-") {
      std::cout << content << std::flush;
      return;
    }
    *file_ << content;
    file_->flush();
    if (!*file_) throw IoError("cannot write '" + target_ + "'");
  }

 private:
  std::string target_;
  std::unique_ptr<std::ofstream> file_;
};

std::string short_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

/// --set on a key the sweep sets is a usage error.
void check_overrides(const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::string path = o.substr(0, o.find('='));
    for (const std::string_view swept : kSweptSolverKeys) {
      if (path != swept) continue;
      throw UsageError("--set " + o + ": the study sets " + path +
                       " for every run; choose methods with --integrators and settings with --tolerances and "
                       "--dts (solver.dt_min, solver.dt_max and solver.extrapolate may be set)");
    }
  }
}

/// The table row of one run.
Row make_row(const scene::SceneDesc& scene, const study::RunConfig& config, const study::RunMeasurement& m,
             const study::ErrorMetrics& errors, const std::string& reference) {
  const bool fixed = config.control == study::Control::kFixed;
  const sim::RunResult& r = m.result;
  return {text(scene.name),
          text(config.integrator),
          text(config.method_label()),
          integer(config.order),
          text(study::control_name(config.control)),
          number(config.tolerance),
          number(config.tolerance),
          number(config.atol),
          number(config.dt),
          number(fixed && m.dt_effective > 0.0 ? m.dt_effective : std::nan("")),
          text(output::to_string(r.status)),
          number(errors.final_error),
          number(errors.final_position_error),
          number(errors.final_velocity_error),
          number(errors.rms_error),
          number(r.samples > 1 ? study::relative_energy_drift(r.initial_energy, r.final_energy) : std::nan("")),
          integer(r.stats.rhs_evaluations),
          integer(r.stats.accepted_steps),
          integer(r.stats.rejected_steps),
          number(m.median_wall_seconds),
          integer(static_cast<std::int64_t>(m.wall_seconds.size())),
          integer(r.samples),
          number(r.stats.final_time),
          text(reference),
          text(r.reason)};
}

/// Warns once per requested step that the time grid rounds (it must divide 1/rate).
void warn_rounded_steps(const std::vector<study::RunConfig>& runs, const sim::SimulationSettings& base) {
  std::vector<double> warned;
  for (const study::RunConfig& run : runs) {
    if (run.adaptive() || std::find(warned.begin(), warned.end(), run.dt) != warned.end()) continue;
    const sim::TimeGrid grid = sim::make_time_grid(study::configure(base, run));
    if (std::abs(grid.dt_effective - run.dt) <= kDtWarnRelative * run.dt) continue;
    warned.push_back(run.dt);
    print_warning("--dts: dt = " + short_number(run.dt) + " s does not divide the sample interval 1/" +
                  short_number(base.rate) + " s; those runs use dt = " + short_number(grid.dt_effective) +
                  " s (column dt_effective)");
  }
}

/// The reference trajectory and its description: from --reference, or the default run.
struct Reference {
  study::Trajectory trajectory;
  std::string description;
};

/// What every run of a study starts from.
struct StudyScene {
  const scene::SceneDesc& scene;
  const Model& model;
  const State& initial;
  const sim::SimulationSettings& base;  ///< the scene's settings; each run replaces the solver part
};

/// Returns the exit code (0: `reference` is filled).
int make_reference(const StudyOptions& options, const StudyScene& s, const std::vector<study::RunConfig>& runs,
                   const study::SweepRequest& request, Reference& reference) {
  // From a file: it must belong to this scene and clock.
  if (!options.reference.empty()) {
    try {
      study::ReferenceFile file = study::read_reference_file(options.reference);
      study::check_reference(file, sha256_hex(s.scene.source_text), s.scene.overrides, study::sample_times(s.base),
                             s.model.layout.particle_count);
      reference.description = file.description();
      reference.trajectory = std::move(file.trajectory);
    } catch (const IoError& e) {
      print_error(e.what());
      return to_int(ExitCode::kIo);
    } catch (const UsageError& e) {
      print_error(e.what());
      return to_int(ExitCode::kUsage);
    }
    return 0;
  }

  // The default: one untimed run of dop853 (or the rk4 fallback).
  const study::ReferenceChoice choice = study::default_reference(runs, request);
  if (choice.fallback && !options.quiet) {
    print_warning("reference: " + choice.description);
  }
  study::RunMeasurement run = study::run_configuration(s.model, s.initial, s.base, choice.config, 1);
  if (run.result.status != output::RunStatus::kComplete) {
    print_error("the reference run (" + choice.description + ") failed: " + run.result.reason +
                "; pass a trajectory with --reference OUT.h5, or loosen the sweep's tightest tolerance");
    return to_int(ExitCode::kNumerical);
  }
  if (!options.quiet) {
    std::cerr << "physim: reference: " << choice.description << " (" << run.result.stats.rhs_evaluations
              << " evaluations, " << short_number(run.median_wall_seconds) << " s)\n";
  }
  reference.description = choice.description;
  reference.trajectory = std::move(run.trajectory);
  return 0;
}

}  // namespace

int study_command(const StudyOptions& options) {
  // Command-line sweep: usage errors before anything is read.
  study::SweepRequest request;
  try {
    check_overrides(options.overrides);
    if (!options.integrators.empty()) request.methods = study::parse_methods(options.integrators);
    if (!options.tolerances.empty()) request.tolerances = study::parse_tolerances(options.tolerances);
    if (!options.dts.empty()) request.dts = study::parse_values(options.dts, "--dts");
    request.atol_scale = options.atol_scale;
    if (options.csv == "-" && options.json == "-") throw UsageError("--csv - and --json - cannot both use stdout");
  } catch (const UsageError& e) {
    print_error(e.what());
    return to_int(ExitCode::kUsage);
  }

  // The scene, then the runs it implies.
  // Held to the memory limit as `run` is: before the parse, before the
  // generators, then with the two trajectories a study keeps (below).
  ResourcePlan plan;
  plan.held_trajectories = 2.0;
  const scene::LoadChecks checks = resource_load_checks(options.max_memory, options.threads, plan);
  scene::SceneDesc scene;
  if (const int code = load_scene_or_report(options.scene_path, options.overrides, scene, &checks); code != 0) {
    return code;
  }
  request.scene_dt = scene.solver.dt;
  request.sample_interval = 1.0 / scene.output.rate;
  // As `run` does, a method without constraint support refuses scenes with constraints.
  for (const study::MethodSpec& method : request.methods) {
    const integrators::IntegratorInfo* info = integrators::find_integrator(method.integrator);
    if (info != nullptr && !info->constraints && !scene.constraints.empty()) {
      print_error("--integrators: " + method.integrator + " does not take constraints" +
                  (info->implicit ? " (its linearisation has no constraint Jacobian, and with explicit constraint "
                                    "forces the energy rises)"
                                  : "") +
                  "; study explicit methods");
      return to_int(ExitCode::kUsage);
    }
  }
  // Its error metrics compare particle states [x | v]; a body's [x | q | P | L] is not measured yet.
  if (!scene.rigid_bodies.empty()) {
    print_error(options.scene_path + ": physim study does not measure rigid bodies yet (its errors compare "
                "particle positions and velocities); run the scene with `physim run` at several tolerances");
    return to_int(ExitCode::kUsage);
  }
  std::vector<study::RunConfig> runs;
  try {
    runs = study::expand_sweep(request);
  } catch (const UsageError& e) {
    print_error(e.what());
    return to_int(ExitCode::kUsage);
  }

  // Outputs are opened now; CSV on stdout when neither is named.
  std::optional<TableSink> csv, json;
  try {
    csv.emplace(options.csv.empty() && options.json.empty() ? std::string("-") : options.csv);
    json.emplace(options.json);
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }

  const sim::SimulationSettings base = simulation_settings(scene, capped_thread_count(options.threads, options.quiet));
  // Memory: the reference and the measured run's trajectories, every sample,
  // beside one run of the hungriest method studied (they run one at a time).
  for (const study::RunConfig& config : runs) {
    sim::ResourceEstimate estimate;
    const sim::SimulationSettings settings = study::configure(base, config);
    if (const int code = check_resources(scene, settings, options.max_memory, plan, estimate); code != 0) return code;
  }
  const Model model = scene::build_model(scene);
  const State initial = scene::initial_state(scene, model);
  if (!options.quiet) warn_rounded_steps(runs, base);

  Reference reference;
  const StudyScene study_scene{scene, model, initial, base};
  if (const int code = make_reference(options, study_scene, runs, request, reference); code != 0) {
    return code;
  }

  // Every configuration in turn (never in parallel: they would share the cores being timed).
  ProgressMeter meter(progress_mode(options.quiet), options.progress_interval, "study", 0.0,
                      static_cast<double>(runs.size()), "runs", "runs");
  std::vector<Row> rows;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const study::RunConfig& config = runs[i];
    meter.update(static_cast<double>(i), static_cast<std::int64_t>(i));
    const study::RunMeasurement m = study::run_configuration(model, initial, base, config, options.repeats);
    const study::ErrorMetrics errors = study::measure_errors(m.trajectory, reference.trajectory);
    rows.push_back(make_row(scene, config, m, errors, reference.description));
  }
  meter.finish();

  // The table.
  try {
    if (csv->active()) csv->write(format_csv(rows));
    if (json->active()) json->write(format_json(rows));
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }
  return 0;
}

}  // namespace physim::app
