// Reading a reference trajectory for `physim study --reference`.
//
// This is the one reader of trajectory arrays outside output/. It uses
// output/'s HDF5 handles and readers (h5_handles.hpp) instead of a second copy
// of the string and dataset plumbing; if more readers appear, a public
// output::read_trajectory() should take its place.
#include "physim/study/reference_file.hpp"

#include <cstdio>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5md_paths.hpp"

namespace physim::study {

namespace {

namespace h5md = output::h5md;
constexpr const char* kPositionTime = h5md::kPointsPosition.time;
constexpr const char* kPositionValue = h5md::kPointsPosition.value;
constexpr const char* kVelocityValue = h5md::kPointsVelocity.value;

std::string format_value(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string short_value(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

/// Reads a [T][N][3] dataset into rows [first_row, first_row + 3N) of `states`.
void read_points(hid_t file, const char* path, Index first_row, Eigen::MatrixXd& states) {
  const std::vector<hsize_t> dims = output::h5::dataset_dims(file, path);
  const auto samples = static_cast<Index>(states.cols());
  const Index width = states.rows() / 2;
  if (dims.size() != 3 || static_cast<Index>(dims[0]) != samples || static_cast<Index>(dims[1] * dims[2]) != width ||
      dims[2] != 3) {
    throw output::h5::H5CallError(std::string(path) + " does not have the shape [samples][particles][3]");
  }
  // Row-major [T][N][3] is, per sample, the column-major 3 x N layout of y.
  const std::vector<double> values = output::h5::read_doubles(file, path);
  for (Index k = 0; k < samples; ++k) {
    states.col(k).segment(first_row, width) =
        Eigen::Map<const Eigen::VectorXd>(values.data() + k * width, width);
  }
}

void read_file(hid_t file, ReferenceFile& reference) {
  namespace h5 = output::h5;
  for (const char* required : {h5md::kPhysim, h5md::kParameters, kPositionTime, kPositionValue, kVelocityValue}) {
    if (!h5::has_link(file, required)) {
      throw IoError("cannot use '" + reference.path + "' as a reference: it has no " + required +
                    " (write one with `physim run SCENE -o " + reference.path + "`)");
    }
  }

  // How the run ended, and what it was.
  h5::Group physim(h5::check_id(H5Gopen2(file, h5md::kPhysim, H5P_DEFAULT), "H5Gopen2", h5md::kPhysim));
  reference.status = h5::read_string_attribute(physim, "status");
  h5::Group parameters(
      h5::check_id(H5Gopen2(file, h5md::kParameters, H5P_DEFAULT), "H5Gopen2", h5md::kParameters));
  reference.scene_sha256 = h5::read_string_attribute(parameters, "scene_sha256");
  reference.overrides = h5::read_string_array_attribute(parameters, "overrides");
  reference.integrator = h5::read_string_attribute(parameters, "integrator");
  if (h5::has_attribute(parameters, "adaptive")) reference.adaptive = h5::read_string_attribute(parameters, "adaptive");
  if (h5::has_attribute(parameters, "rtol")) reference.rtol = h5::read_double_attribute(parameters, "rtol");
  if (h5::has_attribute(parameters, "atol")) reference.atol = h5::read_double_attribute(parameters, "atol");
  if (h5::has_attribute(parameters, "dt")) reference.dt = h5::read_double_attribute(parameters, "dt");

  // The sampled positions and velocities.
  reference.trajectory.times = h5::read_doubles(file, kPositionTime);
  const std::vector<hsize_t> dims = h5::dataset_dims(file, kPositionValue);
  const Index particles = dims.size() == 3 ? static_cast<Index>(dims[1]) : 0;
  reference.trajectory.states.setZero(6 * particles, static_cast<Index>(reference.trajectory.times.size()));
  read_points(file, kPositionValue, 0, reference.trajectory.states);
  read_points(file, kVelocityValue, 3 * particles, reference.trajectory.states);
}

}  // namespace

std::string ReferenceFile::description() const {
  std::string settings = integrator;
  if (adaptive == "embedded" || adaptive == "doubling") {
    settings += (adaptive == "doubling" ? "+doubling" : "") + std::string(" rtol=") + short_value(rtol) +
                " atol=" + short_value(atol);
  } else {
    settings += " dt=" + short_value(dt);
  }
  return "file " + path + " (" + settings + ")";
}

ReferenceFile read_reference_file(const std::string& path) {
  output::h5::silence_hdf5_errors();
  ReferenceFile reference;
  reference.path = path;
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError("cannot open reference '" + path + "': " + output::h5::take_error_detail());
  output::h5::File file(id);
  try {
    read_file(file, reference);
  } catch (const output::h5::H5CallError& error) {
    throw IoError("cannot read reference '" + path + "': " + error.what());
  }
  return reference;
}

bool is_physical_override(const std::string& override_text) {
  return !(override_text.starts_with("solver.") || override_text.starts_with("output.path="));
}

void check_reference(const ReferenceFile& reference, const std::string& scene_sha256,
                     const std::vector<std::string>& scene_overrides, const std::vector<double>& times,
                     Index particle_count) {
  const std::string prefix = "--reference '" + reference.path + "': ";
  const std::string remedy = "; write a matching one with `physim run SCENE [--set ...] -o " + reference.path + "`";

  // A complete run of the same scene text.
  if (reference.status != "complete") {
    throw UsageError(prefix + "its run is '" + reference.status + "', not complete" + remedy);
  }
  if (reference.scene_sha256 != scene_sha256) {
    throw UsageError(prefix + "it was written for another scene (scene SHA-256 " + reference.scene_sha256 +
                     ", this scene " + scene_sha256 + ")" + remedy);
  }

  // The same physical overrides, in order.
  std::vector<std::string> theirs, ours;
  for (const auto& o : reference.overrides) if (is_physical_override(o)) theirs.push_back(o);
  for (const auto& o : scene_overrides) if (is_physical_override(o)) ours.push_back(o);
  if (theirs != ours) {
    auto join = [](const std::vector<std::string>& list) {
      std::string text;
      for (const auto& o : list) {
        if (!text.empty()) text += ' ';
        text.append("--set ").append(o);
      }
      return text.empty() ? std::string("none") : text;
    };
    throw UsageError(prefix + "its scene overrides (" + join(theirs) + ") differ from this study's (" + join(ours) +
                     ")" + remedy);
  }

  // The same particles on exactly the same clock.
  if (reference.trajectory.particle_count() != particle_count) {
    throw UsageError(prefix + "it has " + std::to_string(reference.trajectory.particle_count()) +
                     " particles, the scene " + std::to_string(particle_count) + remedy);
  }
  if (reference.trajectory.times.size() != times.size()) {
    throw UsageError(prefix + "it has " + std::to_string(reference.trajectory.times.size()) +
                     " samples, the scene's clock " + std::to_string(times.size()) + remedy);
  }
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (reference.trajectory.times[k] != times[k]) {
      throw UsageError(prefix + "sample " + std::to_string(k) + " is at t = " +
                       format_value(reference.trajectory.times[k]) + " s, the scene's clock says " +
                       format_value(times[k]) + " s (times must match exactly)" + remedy);
    }
  }
}

}  // namespace physim::study
