#include "physim/output/checksums.hpp"

#include <algorithm>
#include <string_view>
#include <utility>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"

namespace physim::output {
namespace {

/// Slab size for reading [bytes]: bounds verify_file's memory for any dataset.
constexpr std::size_t kSlabBytes = 4 * 1024 * 1024;

herr_t collect_dataset(hid_t, const char* name, const H5O_info_t* object, void* data) {
  if (object->type == H5O_TYPE_DATASET) {
    std::string path(1, '/');
    path.append(name);
    static_cast<std::vector<std::string>*>(data)->push_back(std::move(path));
  }
  return 0;
}

/// Every description on the HDF5 error stack, innermost first.
herr_t collect_all(unsigned, const H5E_error2_t* error, void* data) {
  auto* all = static_cast<std::vector<std::string>*>(data);
  if (error->desc != nullptr && *error->desc != '\0') all->push_back(error->desc);
  return 0;
}

/// The error of a failed read, with the checksum case in words.
std::string read_error_detail() {
  std::vector<std::string> all;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_all, &all);
  for (const std::string& d : all) {
    if (d.find("Fletcher32") != std::string::npos || d.find("checksum") != std::string::npos) {
      H5Eclear2(H5E_DEFAULT);
      return "checksum mismatch (the data changed after it was written): " + d;
    }
  }
  const std::string detail = h5::take_error_detail();
  std::string lower = detail;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.find("fletcher32") != std::string::npos || lower.find("checksum") != std::string::npos) {
    return "checksum mismatch (the data changed after it was written): " + detail;
  }
  return detail;
}

/// Reads dataset `path` of `file` in slabs of whole rows; fills `verdict`.
void verify_dataset(hid_t file, DatasetVerdict& verdict) {
  const hid_t id = H5Dopen2(file, verdict.path.c_str(), H5P_DEFAULT);
  if (id < 0) {
    verdict.error = "cannot open: " + read_error_detail();
    return;
  }
  const h5::Dataset dataset(id);
  {
    const h5::PropertyList dcpl(h5::check_id(H5Dget_create_plist(dataset), "H5Dget_create_plist", verdict.path));
    unsigned flags = 0;
    std::size_t values = 0;
    unsigned config = 0;
    verdict.checksummed =
        H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, &flags, &values, nullptr, 0, nullptr, &config) >= 0;
    H5Eclear2(H5E_DEFAULT);
  }
  const h5::Datatype stored(h5::check_id(H5Dget_type(dataset), "H5Dget_type", verdict.path));
  const h5::Datatype memory(h5::check_id(H5Tget_native_type(stored, H5T_DIR_DEFAULT), "H5Tget_native_type",
                                         verdict.path));
  const bool variable = H5Tis_variable_str(memory) > 0 || H5Tget_class(memory) == H5T_VLEN;
  const h5::Dataspace space(h5::check_id(H5Dget_space(dataset), "H5Dget_space", verdict.path));
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);

  // Rows of dimension 0 per slab (a scalar is one row of one element).
  std::size_t row_elements = 1;
  for (std::size_t d = 1; d < dims.size(); ++d) row_elements *= static_cast<std::size_t>(dims[d]);
  const std::size_t element_bytes = H5Tget_size(memory);
  const hsize_t rows = rank == 0 ? 1 : dims[0];
  if (rows == 0 || row_elements == 0) return;
  const hsize_t slab_rows =
      std::max<hsize_t>(1, kSlabBytes / std::max<std::size_t>(1, row_elements * element_bytes));
  std::vector<unsigned char> buffer(static_cast<std::size_t>(std::min(rows, slab_rows)) * row_elements * element_bytes);

  for (hsize_t first = 0; first < rows; first += slab_rows) {
    const hsize_t count_rows = std::min(slab_rows, rows - first);
    // CAUTION: every HDF5 API call clears the error stack, so a failed read's
    // detail is taken before any other call (the dataspaces' closes included).
    std::string failure;
    if (rank == 0) {
      if (H5Dread(dataset, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0) {
        failure = read_error_detail();
      } else if (variable) {
        H5Dvlen_reclaim(memory, space, H5P_DEFAULT, buffer.data());
      }
    } else {
      std::vector<hsize_t> start(dims.size(), 0), count = dims;
      start[0] = first;
      count[0] = count_rows;
      const h5::Dataspace file_space(h5::check_id(H5Dget_space(dataset), "H5Dget_space", verdict.path));
      h5::check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                "H5Sselect_hyperslab", verdict.path);
      const h5::Dataspace memory_space(h5::check_id(
          H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), "H5Screate_simple", verdict.path));
      if (H5Dread(dataset, memory, memory_space, file_space, H5P_DEFAULT, buffer.data()) < 0) {
        failure = read_error_detail();
      } else if (variable) {
        H5Dvlen_reclaim(memory, memory_space, H5P_DEFAULT, buffer.data());
      }
    }
    if (!failure.empty()) {
      verdict.error = "rows " + std::to_string(first) + ".." + std::to_string(first + count_rows - 1) +
                      " do not read: " + failure;
      return;
    }
    verdict.bytes += static_cast<std::int64_t>(count_rows * row_elements * element_bytes);
  }
}

}  // namespace

std::vector<const DatasetVerdict*> VerifyReport::corrupt() const {
  std::vector<const DatasetVerdict*> bad;
  for (const DatasetVerdict& d : datasets) {
    if (!d.error.empty()) bad.push_back(&d);
  }
  return bad;
}

std::int64_t VerifyReport::checksummed_count() const {
  return std::count_if(datasets.begin(), datasets.end(), [](const DatasetVerdict& d) { return d.checksummed; });
}

VerifyReport verify_file(const std::string& path) {
  h5::silence_hdf5_errors();
  h5::PropertyList fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "file access"));
  h5::check(H5Pset_file_locking(fapl, 0, 1), "H5Pset_file_locking", "file access");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  if (id < 0) throw IoError("cannot open '" + path + "': " + h5::take_error_detail());
  const h5::File file(id);

  VerifyReport report;
  std::vector<std::string> paths;
  if (H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &paths, H5O_INFO_BASIC) < 0) {
    // A damaged group: report what was found and the failure as one entry.
    report.datasets.push_back({"/", false, 0, "cannot list the file's objects: " + read_error_detail()});
  }
  std::sort(paths.begin(), paths.end());
  for (const std::string& p : paths) {
    DatasetVerdict verdict;
    verdict.path = p;
    try {
      verify_dataset(file, verdict);
    } catch (const h5::H5CallError& error) {
      verdict.error = error.what();
    }
    report.datasets.push_back(std::move(verdict));
  }
  return report;
}

std::string describe_corruption(const VerifyReport& report) {
  std::string text;
  for (const DatasetVerdict* d : report.corrupt()) {
    if (!text.empty()) text += "; ";
    text += d->path + ": " + d->error;
  }
  return text;
}

}  // namespace physim::output
