// `physim info [--json] [--verify] OUT.h5`.
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "json_writer.hpp"
#include "output_lock.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/format.hpp"
#include "physim/core/status.hpp"
#include "physim/output/checksums.hpp"
#include "physim/output/trajectory_writer.hpp"

namespace physim::app {
namespace {

/// What the file holds, one row per kind: its `--json` key and its word on the
/// text `contents:` line (left out there when zero).
struct ContentCount {
  const char* key;
  const char* label;
  std::int64_t output::TrajectoryInfo::*count;
};
constexpr ContentCount kContents[] = {
    {"particle_count", "particles", &output::TrajectoryInfo::particle_count},
    {"spring_count", "springs", &output::TrajectoryInfo::spring_count},
    {"body_count", "rigid bodies", &output::TrajectoryInfo::body_count},
    {"triangle_count", "triangles", &output::TrajectoryInfo::triangle_count},
};

void write_json(const output::TrajectoryInfo& info, const std::string& status, const std::string& writer,
                const output::VerifyReport* report) {
  JsonWriter w;
  w.begin_object()
      .key("path").value(info.path)
      .key("status").value(status)
      .key("recorded_status").value(info.status)
      .key("exit_code").value(info.exit_code)
      .key("failure_reason").value(info.failure_reason)
      .key("scene_name").value(info.scene_name)
      .key("scene_sha256").value(info.scene_sha256)
      .key("integrator").value(info.integrator)
      .key("adaptive").value(info.adaptive)
      .key("physim_version").value(info.physim_version)
      .key("overrides").begin_array();
  for (const auto& o : info.overrides) w.value(o);
  w.end_array().key("writer");
  if (writer.empty()) w.null(); else w.value(writer);
  for (const ContentCount& c : kContents) w.key(c.key).value(info.*c.count);
  w.key("sample_count").value(info.sample_count)
      .key("first_time").value(info.first_time)
      .key("last_time").value(info.last_time)
      .key("final_time").value(info.final_time)
      .key("accepted_steps").value(info.accepted_steps)
      .key("rejected_steps").value(info.rejected_steps)
      .key("rhs_evaluations").value(info.rhs_evaluations)
      .key("dt_min").value(info.dt_min)
      .key("dt_max").value(info.dt_max)
      .key("dt_mean").value(info.dt_mean)
      .key("groups").begin_array();
  for (const auto& g : info.groups) w.value(g);
  w.end_array();
  if (report != nullptr) {
    const auto bad = report->corrupt();
    w.key("verify").begin_object()
        .key("ok").value(bad.empty())
        .key("datasets").value(static_cast<std::int64_t>(report->datasets.size()))
        .key("checksummed").value(report->checksummed_count())
        .key("corrupt").begin_array();
    for (const output::DatasetVerdict* d : bad) {
      w.begin_object().key("path").value(d->path).key("error").value(d->error).end_object();
    }
    w.end_array().end_object();
  }
  w.end_object();
  std::cout << w.str() << '\n';
}

void write_text(const output::TrajectoryInfo& info, const std::string& status, const std::string& writer) {
  std::cout << "file:        " << info.path << '\n'
            << "status:      " << status;
  if (status == "dead") {
    std::cout << " (the file says running, but no process holds its lock: the run was killed; `--resume` it if it"
                 " has a checkpoint, else run it again)\n";
  } else if (!writer.empty()) {
    std::cout << " (written by " << writer << ")\n";
  } else {
    std::cout << " (exit code " << info.exit_code << ")\n";
  }
  if (!info.failure_reason.empty()) std::cout << "reason:      " << info.failure_reason << '\n';
  std::cout << "scene:       " << info.scene_name << " (sha256 " << info.scene_sha256 << ")\n"
            << "integrator:  " << info.integrator
            << (info.adaptive.empty() ? std::string() : ", step control " + info.adaptive) << '\n';
  std::string contents;
  for (const ContentCount& c : kContents) {
    if (info.*c.count == 0) continue;
    contents += (contents.empty() ? "" : ", ") + std::to_string(info.*c.count) + " " + c.label;
  }
  std::cout << "contents:    " << (contents.empty() ? std::string("nothing") : contents) << '\n'
            << "samples:     " << info.sample_count << ", t = " << info.first_time << " .. " << info.last_time << " s\n"
            << "steps:       " << info.accepted_steps << " accepted, " << info.rejected_steps << " rejected, "
            << info.rhs_evaluations << " derivative evaluations, final t = " << info.final_time << " s\n";
  if (info.dt_max > 0.0) {
    std::cout << "dt:          " << format_number(info.dt_min) << " .. " << format_number(info.dt_max)
              << " s, mean " << format_number(info.dt_mean) << " s\n";
  }
  std::cout << "written by:  physim " << info.physim_version << '\n';
  if (!info.overrides.empty()) {
    std::cout << "overrides:  ";
    for (const auto& o : info.overrides) std::cout << " --set " << o;
    std::cout << '\n';
  }
  std::cout << "groups:     ";
  for (const auto& g : info.groups) std::cout << ' ' << g;
  std::cout << '\n';
}

void write_verify_text(const output::VerifyReport& report) {
  const auto bad = report.corrupt();
  std::cout << "verify:      " << (bad.empty() ? "ok" : "CORRUPT") << ", " << report.datasets.size()
            << " datasets read (" << report.checksummed_count() << " with checksums)";
  if (!bad.empty()) std::cout << ", " << bad.size() << " fail";
  std::cout << '\n';
  for (const output::DatasetVerdict* d : bad) std::cout << "  " << d->path << ": " << d->error << '\n';
}

}  // namespace

int info_command(const std::string& path, bool json, bool verify) {
  // Verify first: a summary read can itself fail on a corrupt chunk.
  std::optional<output::VerifyReport> report;
  if (verify) {
    try {
      report = output::verify_file(path);
    } catch (const IoError& e) {
      print_error(e.what());
      return to_int(ExitCode::kIo);
    }
  }
  output::TrajectoryInfo info;
  try {
    info = output::read_trajectory_info(path);
  } catch (const IoError& e) {
    print_error(e.what());
    if (report) write_verify_text(*report);
    return to_int(ExitCode::kIo);
  }
  // A "running" file nobody writes any more is a dead run (output_lock.hpp).
  std::string writer;
  const std::string status = live_status(path, info.status, &writer);
  if (json) {
    write_json(info, status, writer, report ? &*report : nullptr);
  } else {
    write_text(info, status, writer);
    if (report) write_verify_text(*report);
  }
  if (report && !report->corrupt().empty()) {
    print_error("'" + path + "' is corrupt: " + std::to_string(report->corrupt().size()) +
                " dataset(s) do not read back (" + output::describe_corruption(*report) + ")");
    return to_int(ExitCode::kIo);
  }
  return 0;
}

}  // namespace physim::app
