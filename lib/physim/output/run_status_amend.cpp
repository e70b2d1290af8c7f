#include "physim/output/run_status_amend.hpp"

#include <cstdint>
#include <string_view>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5md_paths.hpp"

namespace physim::output {

void mark_run_failed(const std::string& path, ExitCode exit_code, const std::string& reason) {
  h5::silence_hdf5_errors();
  h5::PropertyList fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "file access"));
  h5::check(H5Pset_file_locking(fapl, 0, 1), "H5Pset_file_locking", "file access");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  if (id < 0) throw IoError("cannot reopen '" + path + "' to mark it failed: " + h5::take_error_detail());
  h5::File file(id);
  try {
    h5::Group physim(h5::check_id(H5Gopen2(file, h5md::kPhysim, H5P_DEFAULT), "H5Gopen2", h5md::kPhysim));
    h5::set_attribute(physim, "status", std::string_view("failed"));
    h5::set_attribute(physim, "exit_code", std::int32_t{to_int(exit_code)});
    h5::set_attribute(physim, "failure_reason", std::string_view(reason));
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot mark '" + path + "' failed: " + error.what());
  }
  if (file.close() < 0) throw IoError("cannot mark '" + path + "' failed: " + h5::take_error_detail());
}

}  // namespace physim::output
