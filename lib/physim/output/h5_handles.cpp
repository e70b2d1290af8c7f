#include "physim/output/h5_handles.hpp"

#include <algorithm>

namespace physim::output::h5 {
namespace {

/// Collects the most specific message on the default HDF5 error stack.
herr_t collect_innermost(unsigned position, const H5E_error2_t* error, void* data) {
  auto* innermost = static_cast<std::string*>(data);
  if (position == 0 && error->desc != nullptr) *innermost = error->desc;
  return 0;
}

}  // namespace

std::string take_error_detail() {
  std::string innermost;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_innermost, &innermost);
  H5Eclear2(H5E_DEFAULT);
  static constexpr std::string_view kSystemMarker = "error message = '";
  if (const auto begin = innermost.find(kSystemMarker); begin != std::string::npos) {
    const auto start = begin + kSystemMarker.size();
    const auto end = innermost.find('\'', start);
    if (end != std::string::npos) return innermost.substr(start, end - start);
  }
  return innermost.empty() ? std::string("HDF5 reported no detail") : innermost;
}

namespace {

std::string attribute_label(hid_t object, const char* name) {
  return "attribute " + object_path(object) + "@" + name;
}

/// Opens attribute `name` on `object`, creating it with `type` and `space` when absent.
Attribute open_or_create_attribute(hid_t object, const char* name, hid_t type, hid_t space) {
  const htri_t exists = H5Aexists(object, name);
  if (exists < 0) throw_call_error("H5Aexists", attribute_label(object, name));
  const hid_t id = exists > 0 ? H5Aopen(object, name, H5P_DEFAULT)
                              : H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw_call_error(exists > 0 ? "H5Aopen" : "H5Acreate2", attribute_label(object, name));
  return Attribute(id);
}

/// Creates or overwrites attribute `name` with `data` of `type` and shape `space`.
void write_attribute(hid_t object, const char* name, hid_t type, hid_t space, const void* data) {
  Attribute attribute = open_or_create_attribute(object, name, type, space);
  // An empty array has nothing to write (and H5Awrite rejects a null buffer).
  if (data == nullptr) return;
  if (H5Awrite(attribute, type, data) < 0) throw_call_error("H5Awrite", attribute_label(object, name));
}

Dataspace scalar_space() { return Dataspace(check_id(H5Screate(H5S_SCALAR), "H5Screate", "scalar")); }

Dataspace vector_space(std::size_t size) {
  const hsize_t dims[1] = {size};
  return Dataspace(check_id(H5Screate_simple(1, dims, nullptr), "H5Screate_simple", "vector"));
}

/// Creation properties of a fixed dataset: no timestamps. Its space is
/// allocated by its one write, right after creation.
PropertyList creation_list(std::string_view name) {
  PropertyList dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", name));
  check(H5Pset_obj_track_times(dcpl, 0), "H5Pset_obj_track_times", name);
  return dcpl;
}

Attribute open_attribute(hid_t object, const char* name) {
  const hid_t id = H5Aopen(object, name, H5P_DEFAULT);
  if (id < 0) throw_call_error("H5Aopen", attribute_label(object, name));
  return Attribute(id);
}

}  // namespace

std::string object_path(hid_t object) {
  const ssize_t length = H5Iget_name(object, nullptr, 0);
  if (length <= 0) return "?";
  std::string path(static_cast<std::size_t>(length) + 1, '\0');
  H5Iget_name(object, path.data(), path.size());
  path.resize(static_cast<std::size_t>(length));
  return path;
}

void silence_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void throw_call_error(const char* operation, std::string_view object) {
  std::string message(operation);
  message += " failed for ";
  message += object;
  message += ": ";
  message += take_error_detail();
  throw H5CallError(message);
}

Datatype vlen_string_type() {
  Datatype type(check_id(H5Tcopy(H5T_C_S1), "H5Tcopy", "string type"));
  check(H5Tset_size(type, H5T_VARIABLE), "H5Tset_size", "string type");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "H5Tset_cset", "string type");
  return type;
}

Datatype fixed_string_type(std::size_t size) {
  Datatype type(check_id(H5Tcopy(H5T_C_S1), "H5Tcopy", "string type"));
  check(H5Tset_size(type, size == 0 ? 1 : size), "H5Tset_size", "string type");
  check(H5Tset_strpad(type, H5T_STR_NULLTERM), "H5Tset_strpad", "string type");
  return type;
}

Group create_group(hid_t parent, const char* name) {
  PropertyList gcpl(check_id(H5Pcreate(H5P_GROUP_CREATE), "H5Pcreate", name));
  check(H5Pset_obj_track_times(gcpl, 0), "H5Pset_obj_track_times", name);
  return Group(check_id(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl, H5P_DEFAULT), "H5Gcreate2", name));
}

Dataset write_fixed_dataset(hid_t parent, const char* name, hid_t file_type, hid_t memory_type,
                            const std::vector<hsize_t>& dims, const void* data, hid_t transfer) {
  hsize_t elements = 1;
  for (const hsize_t d : dims) elements *= d;
  // Numbers are checksummed (Fletcher32 needs chunks: rows of at most
  // kChecksumChunkBytes each); variable-length strings stay contiguous (a
  // checksum would cover only their heap references), and so does an empty
  // dataset (nothing to check, and a chunk may not exceed a fixed dimension).
  const bool checksummed = elements > 0 && H5Tis_variable_str(file_type) <= 0;
  PropertyList dcpl = creation_list(name);
  if (checksummed) set_checksummed_chunks(dcpl, dims, H5Tget_size(file_type), name);
  PropertyList dapl = uncached_access_list(name);
  Dataspace space(check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                           "H5Screate_simple", name));
  Dataset dataset(check_id(H5Dcreate2(parent, name, file_type, space, H5P_DEFAULT, dcpl, dapl),
                           "H5Dcreate2", name));
  // Storage is allocated by the first write, so only write when there is
  // something to write.
  if (elements > 0) {
    check(H5Dwrite(dataset, memory_type, H5S_ALL, H5S_ALL, transfer, data), "H5Dwrite", name);
  }
  return dataset;
}

void set_checksummed_chunks(hid_t dcpl, const std::vector<hsize_t>& dims, std::size_t element_bytes,
                            std::string_view name) {
  std::vector<hsize_t> chunk = dims;
  std::size_t row_bytes = element_bytes;
  for (std::size_t d = 1; d < dims.size(); ++d) row_bytes *= static_cast<std::size_t>(dims[d]);
  const hsize_t rows = std::max<hsize_t>(1, kChecksumChunkBytes / std::max<std::size_t>(1, row_bytes));
  chunk[0] = std::min(dims[0], rows);
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk", name);
  check(H5Pset_fletcher32(dcpl), "H5Pset_fletcher32", name);
}

PropertyList uncached_access_list(std::string_view name) {
  PropertyList dapl(check_id(H5Pcreate(H5P_DATASET_ACCESS), "H5Pcreate", name));
  check(H5Pset_chunk_cache(dapl, 0, 0, 1.0), "H5Pset_chunk_cache", name);
  return dapl;
}

Dataset write_string_dataset(hid_t parent, const char* name, const std::vector<std::string>& values) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& value : values) pointers.push_back(value.c_str());
  // Size the conversion buffers to the data: HDF5's default is to calloc 1 MiB
  // for them, which would be most of the cost of writing a short name list.
  constexpr std::size_t kStoredStringBytes = 16;  // a global-heap reference
  PropertyList transfer(check_id(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate", name));
  check(H5Pset_buffer(transfer, std::max<std::size_t>(256, values.size() * kStoredStringBytes), nullptr,
                      nullptr),
        "H5Pset_buffer", name);
  Datatype type = vlen_string_type();
  return write_fixed_dataset(parent, name, type, type, {values.size()}, pointers.data(), transfer);
}

void set_attribute(hid_t object, const char* name, double value) {
  write_attribute(object, name, H5T_NATIVE_DOUBLE, scalar_space(), &value);
}

void set_attribute(hid_t object, const char* name, std::int32_t value) {
  write_attribute(object, name, H5T_NATIVE_INT32, scalar_space(), &value);
}

void set_attribute(hid_t object, const char* name, std::int64_t value) {
  write_attribute(object, name, H5T_NATIVE_INT64, scalar_space(), &value);
}

void set_attribute(hid_t object, const char* name, std::string_view value) {
  const std::string text(value);
  const char* pointer = text.c_str();
  write_attribute(object, name, vlen_string_type(), scalar_space(), &pointer);
}

void set_attribute(hid_t object, const char* name, const std::vector<std::string>& values) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& value : values) pointers.push_back(value.c_str());
  write_attribute(object, name, vlen_string_type(), vector_space(values.size()), pointers.data());
}

void set_attribute(hid_t object, const char* name, const std::vector<std::int32_t>& values) {
  write_attribute(object, name, H5T_NATIVE_INT32, vector_space(values.size()), values.data());
}

void set_fixed_string_attribute(hid_t object, const char* name, std::string_view value) {
  const std::string text(value);
  write_attribute(object, name, fixed_string_type(text.size() + 1), scalar_space(), text.c_str());
}

void set_fixed_string_attribute(hid_t object, const char* name,
                                const std::vector<std::string>& values) {
  // One fixed width for all: the longest value plus its terminating NUL.
  std::size_t width = 1;
  for (const std::string& value : values) width = std::max(width, value.size() + 1);
  std::string packed(width * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) packed.replace(i * width, values[i].size(), values[i]);
  write_attribute(object, name, fixed_string_type(width), vector_space(values.size()), packed.data());
}

void set_reference_attribute(hid_t object, const char* name, const char* target_path) {
  hobj_ref_t reference{};
  check(H5Rcreate(&reference, object, target_path, H5R_OBJECT, -1), "H5Rcreate", target_path);
  write_attribute(object, name, H5T_STD_REF_OBJ, scalar_space(), &reference);
}

bool has_attribute(hid_t object, const char* name) {
  const htri_t exists = H5Aexists(object, name);
  if (exists < 0) throw_call_error("H5Aexists", attribute_label(object, name));
  return exists > 0;
}

bool has_link(hid_t location, const char* path) {
  // H5Lexists fails rather than answering "no" when an intermediate group is
  // missing, so walk the path one component at a time.
  const std::string full(path);
  std::size_t end = full[0] == '/' ? 1 : 0;
  while (end < full.size()) {
    end = full.find('/', end + 1);
    const std::string prefix = full.substr(0, end);
    const htri_t exists = H5Lexists(location, prefix.c_str(), H5P_DEFAULT);
    if (exists < 0) throw_call_error("H5Lexists", prefix);
    if (exists == 0) return false;
    if (end == std::string::npos) break;
  }
  return true;
}

std::string read_string_attribute(hid_t object, const char* name) {
  Attribute attribute = open_attribute(object, name);
  Datatype file_type(check_id(H5Aget_type(attribute), "H5Aget_type", name));
  if (H5Tget_class(file_type) != H5T_STRING) throw H5CallError(attribute_label(object, name) + " is not a string");
  const htri_t variable = H5Tis_variable_str(file_type);
  if (variable < 0) throw_call_error("H5Tis_variable_str", attribute_label(object, name));

  // Variable-length: HDF5 allocates the string, which is released with H5free_memory.
  if (variable > 0) {
    Datatype memory_type = vlen_string_type();
    char* text = nullptr;
    if (H5Aread(attribute, memory_type, &text) < 0) throw_call_error("H5Aread", attribute_label(object, name));
    std::string value = text != nullptr ? std::string(text) : std::string();
    H5free_memory(text);
    return value;
  }

  // Fixed-length: read the padded bytes and cut at the first NUL.
  const std::size_t size = H5Tget_size(file_type);
  std::string value(size, '\0');
  if (H5Aread(attribute, file_type, value.data()) < 0) throw_call_error("H5Aread", attribute_label(object, name));
  value.resize(value.find('\0') == std::string::npos ? size : value.find('\0'));
  return value;
}

std::vector<std::string> read_string_array_attribute(hid_t object, const char* name) {
  Attribute attribute = open_attribute(object, name);
  Dataspace space(check_id(H5Aget_space(attribute), "H5Aget_space", name));
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  if (count < 0) throw_call_error("H5Sget_simple_extent_npoints", attribute_label(object, name));
  std::vector<char*> texts(static_cast<std::size_t>(count), nullptr);
  std::vector<std::string> values;
  if (count == 0) return values;
  Datatype memory_type = vlen_string_type();
  if (H5Aread(attribute, memory_type, texts.data()) < 0) throw_call_error("H5Aread", attribute_label(object, name));
  for (char* text : texts) {
    values.emplace_back(text != nullptr ? text : "");
    H5free_memory(text);
  }
  return values;
}

double read_double_attribute(hid_t object, const char* name) {
  Attribute attribute = open_attribute(object, name);
  double value = 0.0;
  if (H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) < 0) throw_call_error("H5Aread", attribute_label(object, name));
  return value;
}

std::int64_t read_int_attribute(hid_t object, const char* name) {
  Attribute attribute = open_attribute(object, name);
  std::int64_t value = 0;
  if (H5Aread(attribute, H5T_NATIVE_INT64, &value) < 0) throw_call_error("H5Aread", attribute_label(object, name));
  return value;
}

std::vector<hsize_t> dataset_dims(hid_t location, const char* path) {
  Dataset dataset(check_id(H5Dopen2(location, path, H5P_DEFAULT), "H5Dopen2", path));
  Dataspace space(check_id(H5Dget_space(dataset), "H5Dget_space", path));
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) throw_call_error("H5Sget_simple_extent_ndims", path);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space, dims.data(), nullptr), "H5Sget_simple_extent_dims", path);
  return dims;
}

double read_double_at(hid_t location, const char* path, hsize_t index) {
  Dataset dataset(check_id(H5Dopen2(location, path, H5P_DEFAULT), "H5Dopen2", path));
  Dataspace file_space(check_id(H5Dget_space(dataset), "H5Dget_space", path));
  const hsize_t start[1] = {index};
  const hsize_t count[1] = {1};
  check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr),
        "H5Sselect_hyperslab", path);
  Dataspace memory_space(check_id(H5Screate_simple(1, count, nullptr), "H5Screate_simple", path));
  double value = 0.0;
  check(H5Dread(dataset, H5T_NATIVE_DOUBLE, memory_space, file_space, H5P_DEFAULT, &value), "H5Dread", path);
  return value;
}

std::vector<double> read_doubles(hid_t location, const char* path) {
  Dataset dataset(check_id(H5Dopen2(location, path, H5P_DEFAULT), "H5Dopen2", path));
  Dataspace space(check_id(H5Dget_space(dataset), "H5Dget_space", path));
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  if (count < 0) throw_call_error("H5Sget_simple_extent_npoints", path);
  std::vector<double> values(static_cast<std::size_t>(count));
  if (count > 0) {
    check(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dread", path);
  }
  return values;
}

}  // namespace physim::output::h5
