#include "physim/output/run_summary.hpp"

#include <cmath>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5md_paths.hpp"

namespace physim::output {

RunSummary read_run_summary(const std::string& path) {
  RunSummary summary;
  summary.info = read_trajectory_info(path);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError("cannot open '" + path + "': " + h5::take_error_detail());
  h5::File file(id);
  try {
    h5::Group physim(h5::check_id(H5Gopen2(file, h5md::kPhysim, H5P_DEFAULT), "H5Gopen2", h5md::kPhysim));
    summary.rejected_steps = h5::read_int_attribute(physim, "rejected_steps");
    constexpr const char* kEnergy = h5md::kTotalEnergy.value;
    const std::int64_t rows = h5::has_link(file, kEnergy) ? static_cast<std::int64_t>(h5::dataset_dims(file, kEnergy).at(0)) : 0;
    summary.initial_energy = rows > 0 ? h5::read_double_at(file, kEnergy, 0) : std::nan("");
    summary.final_energy = rows > 0 ? h5::read_double_at(file, kEnergy, static_cast<hsize_t>(rows - 1)) : std::nan("");
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read '" + path + "': " + error.what());
  }
  return summary;
}

}  // namespace physim::output
