// read_trajectory_info(): the summary behind `physim info`.
#include <algorithm>
#include <string_view>
#include <utility>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5md_paths.hpp"
#include "physim/output/trajectory_writer.hpp"

namespace physim::output {
namespace {

herr_t collect_group(hid_t, const char* name, const H5O_info_t* object, void* data) {
  if (object->type == H5O_TYPE_GROUP) {
    auto* groups = static_cast<std::vector<std::string>*>(data);
    std::string path("/");
    if (std::string_view(name) != ".") path.append(name);
    groups->push_back(std::move(path));
  }
  return 0;
}

/// Number of rows of 1-D or N-D dataset `path`, 0 when it is absent.
std::int64_t row_count(hid_t file, const char* path) {
  if (!h5::has_link(file, path)) return 0;
  const std::vector<hsize_t> dims = h5::dataset_dims(file, path);
  return dims.empty() ? 0 : static_cast<std::int64_t>(dims[0]);
}

void read_summary(hid_t file, TrajectoryInfo& info) {
  // How the run ended.
  h5::Group physim(h5::check_id(H5Gopen2(file, h5md::kPhysim, H5P_DEFAULT), "H5Gopen2", h5md::kPhysim));
  info.status = h5::read_string_attribute(physim, "status");
  info.exit_code = static_cast<int>(h5::read_int_attribute(physim, "exit_code"));
  info.failure_reason = h5::read_string_attribute(physim, "failure_reason");
  info.final_time = h5::read_double_attribute(physim, "final_time");
  info.accepted_steps = h5::read_int_attribute(physim, "accepted_steps");
  info.rhs_evaluations = h5::read_int_attribute(physim, "rhs_evaluations");
  info.rejected_steps = h5::read_int_attribute(physim, "rejected_steps");

  // Provenance.
  if (h5::has_link(file, h5md::kParameters)) {
    h5::Group parameters(h5::check_id(H5Gopen2(file, h5md::kParameters, H5P_DEFAULT), "H5Gopen2", h5md::kParameters));
    info.scene_name = h5::read_string_attribute(parameters, "scene_name");
    info.scene_sha256 = h5::read_string_attribute(parameters, "scene_sha256");
    info.integrator = h5::read_string_attribute(parameters, "integrator");
    info.physim_version = h5::read_string_attribute(parameters, "physim_version");
    info.overrides = h5::read_string_array_attribute(parameters, "overrides");
    if (h5::has_attribute(parameters, "adaptive")) info.adaptive = h5::read_string_attribute(parameters, "adaptive");
  }

  // Sizes and the sampled time span.
  info.particle_count = row_count(file, h5md::kPointsMass);
  info.spring_count = row_count(file, h5md::kSprings);
  info.triangle_count = row_count(file, h5md::kTriangles);
  info.body_count = row_count(file, h5md::kBodiesMass);
  for (const h5md::Element* element : h5md::kClockElements) {
    const char* clock = element->time;
    if (!h5::has_link(file, clock)) continue;
    info.sample_count = row_count(file, clock);
    if (info.sample_count > 0) {
      info.first_time = h5::read_double_at(file, clock, 0);
      info.last_time = h5::read_double_at(file, clock, static_cast<hsize_t>(info.sample_count - 1));
    }
    break;
  }

  // A run that never finished has zero totals in /physim: count the solver
  // log instead, as far as it reached the file.
  if (info.status == "running") {
    info.accepted_steps = row_count(file, h5md::kSolverTime);
    info.final_time = info.last_time;
    if (info.accepted_steps > 0) {
      info.final_time = std::max(info.final_time,
                                 h5::read_double_at(file, h5md::kSolverTime,
                                                    static_cast<hsize_t>(info.accepted_steps - 1)));
      double rhs_total = 0.0;
      for (const double rhs : h5::read_doubles(file, h5md::kSolverRhsEvaluations)) rhs_total += rhs;
      info.rhs_evaluations = static_cast<std::int64_t>(rhs_total);
      double rejected_total = 0.0;
      for (const double r : h5::read_doubles(file, h5md::kSolverRejected)) rejected_total += r;
      info.rejected_steps = static_cast<std::int64_t>(rejected_total);
    }
  }

  // The steps taken, as far as the solver log reached the file.
  if (h5::has_link(file, h5md::kSolverDt)) {
    const std::vector<double> dt = h5::read_doubles(file, h5md::kSolverDt);
    if (!dt.empty()) {
      const auto [low, high] = std::minmax_element(dt.begin(), dt.end());
      info.dt_min = *low;
      info.dt_max = *high;
      double sum = 0.0;
      for (const double h : dt) sum += h;
      info.dt_mean = sum / static_cast<double>(dt.size());
    }
  }

  // Every group, sorted.
  h5::check(H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, collect_group, &info.groups, H5O_INFO_BASIC),
            "H5Ovisit2", "/");
  std::sort(info.groups.begin(), info.groups.end());
}

}  // namespace

TrajectoryInfo read_trajectory_info(const std::string& path) {
  h5::silence_hdf5_errors();
  TrajectoryInfo info;
  info.path = path;

  // Open read-only; the writer holds no lock, so a running .partial file opens too.
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError("cannot open '" + path + "': " + h5::take_error_detail());
  h5::File file(id);

  try {
    if (!h5::has_link(file, h5md::kPhysim)) {
      throw IoError("cannot read '" + path + "': not a physim trajectory (no /physim group)");
    }
    read_summary(file, info);
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read '" + path + "': " + error.what());
  }
  return info;
}

}  // namespace physim::output
