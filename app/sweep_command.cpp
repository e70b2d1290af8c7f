// `physim sweep` (write a manifest; collect its results) and `physim run
// --sweep M --index I` (run one point). The manifest format is
// lib/physim/sweep/manifest.hpp; the scheduling is GNU parallel's or Slurm's.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "output_lock.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/format.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/status.hpp"
#include "physim/output/checkpoint_io.hpp"
#include "physim/output/run_summary.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sweep/manifest.hpp"

namespace physim::app {
namespace {

namespace fs = std::filesystem;

int usage(const std::string& message) {
  print_error(message);
  return to_int(ExitCode::kUsage);
}

/// Writes `text` to `path` through PATH.partial and a rename.
void write_atomically(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw IoError("cannot write '" + partial + "'");
  }
  std::error_code error;
  fs::rename(partial, path, error);
  if (error) throw IoError("cannot rename '" + partial + "' to '" + path + "': " + error.message());
}

/// A point's output as the manifest at `manifest` names it: relative paths are
/// relative to the manifest's directory, so runs and --collect work from anywhere.
std::string point_output(const std::string& manifest, const std::string& output) {
  const fs::path base = fs::path(manifest).parent_path();
  if (base.empty() || fs::path(output).is_absolute()) return output;
  return (base / output).lexically_normal().string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// RFC 4180 field: quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

/// The shortest text that reads back as the same double; empty for NaN.
std::string csv_number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

int write_manifest(const SweepOptions& options) {
  if (options.scene_path.empty()) return usage("physim sweep needs a SCENE (or --collect MANIFEST)");
  std::vector<sweep::GridAxis> axes;
  try {
    for (const std::string& text : options.grid) axes.push_back(sweep::parse_grid_axis(text));
    if (!options.max_memory.empty()) parse_byte_size(options.max_memory);
  } catch (const UsageError& e) {
    return usage(e.what());
  }

  // The scene with the common overrides must load; so must every point.
  scene::SceneDesc base;
  if (const int code = load_scene_or_report(options.scene_path, options.overrides, base); code != 0) return code;
  const std::string stem = fs::path(options.scene_path).stem().string();
  const std::string manifest_path = options.manifest.empty() ? stem + ".sweep.tsv" : options.manifest;
  const std::string output_dir = options.output_dir.empty() ? stem + "_sweep" : options.output_dir;
  // The manifest names outputs relative to its own directory (point_output).
  std::string stored_dir = output_dir;
  if (const fs::path parent = fs::path(manifest_path).parent_path(); !parent.empty() && fs::path(output_dir).is_relative()) {
    std::error_code error;
    const fs::path relative = fs::relative(fs::absolute(output_dir), fs::absolute(parent), error);
    if (!error && !relative.empty()) stored_dir = relative.string();
  }
  sweep::Manifest manifest;
  try {
    manifest = sweep::make_manifest(options.scene_path, sha256_hex(base.source_text), stem, options.overrides, axes,
                                    stored_dir);
  } catch (const UsageError& e) {
    return usage(e.what());
  }
  // Every point is held to --max-memory (the memory of the nodes that will
  // run it) before its generators expand: one over it refuses the sweep. Without
  // the option, a point too large for this machine (sweeps are often made on a
  // login node, their points run on bigger ones) is checked up to its
  // generators and not expanded; its run is held to the memory where it runs.
  ResourcePlan plan;
  const scene::LoadChecks checks = resource_load_checks(options.max_memory, 0, plan);
  for (const sweep::SweepPoint& point : manifest.points) {
    try {
      scene::load_scene_text(base.source_text, options.scene_path, point.overrides, &checks);
    } catch (const ResourceError& e) {
      if (!options.max_memory.empty()) {
        print_error("resource limit: sweep point " + std::to_string(point.index) + ": " + e.what() +
                    "; no manifest was written");
        return to_int(ExitCode::kResource);
      }
      if (!options.quiet) {
        std::cerr << "physim: note: sweep point " << point.index
                  << " is checked up to its generators only, which are not expanded here: " << e.what() << '\n';
      }
    } catch (const SceneError& e) {
      print_error("sweep point " + std::to_string(point.index) + " is not a valid scene:");
      for (const Diagnostic& d : e.diagnostics()) std::cerr << d.format() << '\n';
      return to_int(ExitCode::kInvalidScene);
    } catch (const UsageError& e) {
      return usage("sweep point " + std::to_string(point.index) + ": " + e.what());
    }
  }

  try {
    write_atomically(manifest_path, sweep::format_manifest(manifest));
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }
  if (!options.quiet) {
    const std::size_t n = manifest.points.size();
    std::cerr << "physim: " << n << " points in '" << manifest_path << "' (nothing run); outputs go to '" << output_dir
              << "/'\n  run them, e.g.: seq 0 " << n - 1 << " | parallel physim run " << options.scene_path
              << " --sweep " << manifest_path << " --index {}\n  then: physim sweep --collect " << manifest_path << '\n';
  }
  return 0;
}

int collect(const SweepOptions& options) {
  sweep::Manifest manifest;
  try {
    manifest = sweep::read_manifest(options.collect);
  } catch (const UsageError& e) {
    return usage(e.what());
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }

  // One row per point, in index order; a missing or unreadable output is a row too.
  std::ostringstream table;
  table << "index,output,status,exit_code";
  for (const std::string& key : manifest.grid_keys) table << ',' << csv_field(key);
  table << ",samples,final_time,accepted_steps,rejected_steps,rhs_evaluations,initial_energy,final_energy,"
           "relative_energy_drift,failure_reason\n";
  std::size_t incomplete = 0;
  for (const sweep::SweepPoint& point : manifest.points) {
    std::string file = point_output(options.collect, point.output);
    if (!fs::exists(file) && fs::exists(file + ".partial")) file += ".partial";
    table << point.index << ',' << csv_field(file);
    if (!fs::exists(file)) {
      table << ",missing,";
      for (std::size_t k = 0; k < manifest.grid_keys.size(); ++k) table << ',' << csv_field(sweep::override_value(point, manifest.grid_keys[k]));
      table << ",,,,,,,,,\n";
      ++incomplete;
      continue;
    }
    output::RunSummary s;
    std::string problem;
    try {
      s = output::read_run_summary(file);
    } catch (const IoError& e) {
      problem = e.what();
    }
    const std::string status = problem.empty() ? live_status(file, s.info.status) : "unreadable";
    if (status != "complete") ++incomplete;
    table << ',' << status << ',' << (problem.empty() ? std::to_string(s.info.exit_code) : "");
    for (const std::string& key : manifest.grid_keys) table << ',' << csv_field(sweep::override_value(point, key));
    if (!problem.empty()) {
      table << ",,,,,,,,," << csv_field(problem) << '\n';
      continue;
    }
    const double drift = s.initial_energy != 0.0 ? (s.final_energy - s.initial_energy) / std::abs(s.initial_energy)
                                                 : std::nan("");
    table << ',' << s.info.sample_count << ',' << csv_number(s.info.final_time) << ',' << s.info.accepted_steps << ','
          << s.rejected_steps << ',' << s.info.rhs_evaluations << ',' << csv_number(s.initial_energy) << ','
          << csv_number(s.final_energy) << ',' << csv_number(drift) << ',' << csv_field(s.info.failure_reason) << '\n';
  }

  try {
    if (options.csv == "-") {
      std::cout << table.str() << std::flush;
    } else {
      write_atomically(options.csv, table.str());
    }
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }
  if (incomplete > 0 && !options.quiet) {
    print_warning(std::to_string(incomplete) + " of " + std::to_string(manifest.points.size()) +
                  " points are not complete (see their status column)");
  }
  return 0;
}

}  // namespace

int sweep_command(const SweepOptions& options) {
  if (!options.collect.empty()) {
    if (!options.scene_path.empty() || !options.grid.empty() || !options.overrides.empty()) {
      return usage("--collect MANIFEST takes no SCENE, --grid or --set: the manifest has them");
    }
    return collect(options);
  }
  return write_manifest(options);
}

int apply_sweep_point(RunOptions& options) {
  if (options.sweep.empty() || options.index < 0) return usage("--sweep MANIFEST and --index I go together (I >= 0)");
  if (!options.overrides.empty() || !options.output_path.empty()) {
    return usage("--sweep takes its --set overrides and output path from the manifest: give neither");
  }
  sweep::Manifest manifest;
  std::string text;
  try {
    manifest = sweep::read_manifest(options.sweep);
    text = read_text(options.scene_path);
  } catch (const UsageError& e) {
    return usage(e.what());
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }
  if (options.index >= static_cast<long long>(manifest.points.size())) {
    return usage("--index " + std::to_string(options.index) + ": '" + options.sweep + "' has " +
                 std::to_string(manifest.points.size()) + " points (0 .. " +
                 std::to_string(manifest.points.size() - 1) + ")");
  }
  if (sha256_hex(text) != manifest.scene_sha256) {
    return usage("'" + options.scene_path + "' is not the scene '" + options.sweep + "' was made from (sha256 " +
                 manifest.scene_sha256 + "); run the sweep with " + manifest.scene + " or make a new manifest");
  }
  const sweep::SweepPoint& point = manifest.points[static_cast<std::size_t>(options.index)];
  options.overrides = point.overrides;
  options.output_path = point_output(options.sweep, point.output);

  // Idempotent under requeues: continue this point's checkpointed partial file.
  const std::string partial = options.output_path + ".partial";
  if (options.resume.empty() && fs::exists(partial)) {
    try {
      const output::ResumePoint resume = output::read_resume_point(partial);
      if (resume.has_checkpoint && resume.status != "failed") {
        options.resume = partial;
        options.output_path.clear();
        if (!options.quiet) {
          std::cerr << "physim: note: resuming sweep point " << options.index << " from its checkpoint at t = "
                    << format_number(resume.checkpoint.time) << " s in '" << partial << "'\n";
        }
      }
    } catch (const IoError&) {
      // Unreadable (killed before its first flush): start again.
    }
  }
  const fs::path parent = fs::path(partial).parent_path();
  std::error_code error;
  if (!parent.empty()) fs::create_directories(parent, error);
  if (error) {
    print_error("cannot create '" + parent.string() + "': " + error.message());
    return to_int(ExitCode::kIo);
  }
  return 0;
}

}  // namespace physim::app
