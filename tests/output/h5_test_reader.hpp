#pragma once
// Test support for tests/output: temporary directories, file bytes, and a
// small HDF5 reader written directly against the C API (independent of the
// writer's own helpers, so a symmetric bug in them cannot hide).
#include <hdf5.h>
#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace physim::output::test {

/// A fresh directory under the system temp directory, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "physim_output_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add, ignored);
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Read-only view of one HDF5 file. Every accessor throws on failure.
class Reader {
 public:
  explicit Reader(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0) throw std::runtime_error("cannot open " + path);
  }
  ~Reader() { H5Fclose(file_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// True when every component of `path` exists.
  bool exists(const std::string& path) const {
    std::size_t end = 0;
    while ((end = path.find('/', end + 1)) != std::string::npos) {
      if (H5Lexists(file_, path.substr(0, end).c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0;
  }
  bool has_attribute(const std::string& object, const std::string& name) const {
    return H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
  }

  std::vector<hsize_t> dims(const std::string& path) const {
    const hid_t dataset = open_dataset(path);
    const hid_t space = H5Dget_space(dataset);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    H5Dclose(dataset);
    return dims;
  }
  /// Maximum dimensions (H5S_UNLIMITED for an extendible axis).
  std::vector<hsize_t> max_dims(const std::string& path) const {
    const hid_t dataset = open_dataset(path);
    const hid_t space = H5Dget_space(dataset);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    std::vector<hsize_t> max(dims.size());
    H5Sget_simple_extent_dims(space, dims.data(), max.data());
    H5Sclose(space);
    H5Dclose(dataset);
    return max;
  }
  H5D_layout_t layout(const std::string& path) const {
    const hid_t dataset = open_dataset(path);
    const hid_t dcpl = H5Dget_create_plist(dataset);
    const H5D_layout_t layout = H5Pget_layout(dcpl);
    H5Pclose(dcpl);
    H5Dclose(dataset);
    return layout;
  }
  /// H5T class and size of dataset `path`'s stored type.
  std::pair<H5T_class_t, std::size_t> type(const std::string& path) const {
    const hid_t dataset = open_dataset(path);
    const hid_t type = H5Dget_type(dataset);
    const std::pair<H5T_class_t, std::size_t> result{H5Tget_class(type), H5Tget_size(type)};
    H5Tclose(type);
    H5Dclose(dataset);
    return result;
  }

  std::vector<double> doubles(const std::string& path) const { return read<double>(path, H5T_NATIVE_DOUBLE); }
  std::vector<std::int64_t> int64s(const std::string& path) const {
    return read<std::int64_t>(path, H5T_NATIVE_INT64);
  }
  std::vector<std::int32_t> int32s(const std::string& path) const {
    return read<std::int32_t>(path, H5T_NATIVE_INT32);
  }
  std::vector<std::string> strings(const std::string& path) const {
    const hid_t dataset = open_dataset(path);
    const hid_t space = H5Dget_space(dataset);
    std::vector<char*> texts(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    const hid_t type = vlen_string();
    if (!texts.empty() && H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()) < 0) {
      throw std::runtime_error("cannot read " + path);
    }
    std::vector<std::string> values;
    for (char* text : texts) {
      values.emplace_back(text);
      H5free_memory(text);
    }
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(dataset);
    return values;
  }

  /// Scalar string attribute; `variable` reports whether it is variable-length.
  std::string attribute_string(const std::string& object, const std::string& name,
                               bool* variable = nullptr) const {
    const hid_t attribute = open_attribute(object, name);
    const hid_t file_type = H5Aget_type(attribute);
    const bool is_variable = H5Tis_variable_str(file_type) > 0;
    if (variable != nullptr) *variable = is_variable;
    std::string value;
    if (is_variable) {
      const hid_t type = vlen_string();
      char* text = nullptr;
      H5Aread(attribute, type, &text);
      value = text;
      H5free_memory(text);
      H5Tclose(type);
    } else {
      value.assign(H5Tget_size(file_type), '\0');
      H5Aread(attribute, file_type, value.data());
      value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
    }
    H5Tclose(file_type);
    H5Aclose(attribute);
    return value;
  }
  /// 1-D string attribute (variable- or fixed-length).
  std::vector<std::string> attribute_strings(const std::string& object, const std::string& name) const {
    const hid_t attribute = open_attribute(object, name);
    const hid_t file_type = H5Aget_type(attribute);
    const hid_t space = H5Aget_space(attribute);
    const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<std::string> values;
    if (H5Tis_variable_str(file_type) > 0) {
      std::vector<char*> texts(count);
      const hid_t type = vlen_string();
      if (count > 0) H5Aread(attribute, type, texts.data());
      for (char* text : texts) {
        values.emplace_back(text);
        H5free_memory(text);
      }
      H5Tclose(type);
    } else {
      const std::size_t width = H5Tget_size(file_type);
      std::string packed(width * count, '\0');
      if (count > 0) H5Aread(attribute, file_type, packed.data());
      for (std::size_t i = 0; i < count; ++i) values.emplace_back(packed.c_str() + i * width);
    }
    H5Sclose(space);
    H5Tclose(file_type);
    H5Aclose(attribute);
    return values;
  }
  double attribute_double(const std::string& object, const std::string& name) const {
    double value = 0.0;
    read_attribute(object, name, H5T_NATIVE_DOUBLE, &value);
    return value;
  }
  std::int64_t attribute_int(const std::string& object, const std::string& name) const {
    std::int64_t value = 0;
    read_attribute(object, name, H5T_NATIVE_INT64, &value);
    return value;
  }
  std::vector<std::int32_t> attribute_int32s(const std::string& object, const std::string& name) const {
    const hid_t attribute = open_attribute(object, name);
    const hid_t space = H5Aget_space(attribute);
    std::vector<std::int32_t> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Aread(attribute, H5T_NATIVE_INT32, values.data());
    H5Sclose(space);
    H5Aclose(attribute);
    return values;
  }
  /// Path of the object an object-reference attribute points to.
  std::string attribute_reference_target(const std::string& object, const std::string& name) const {
    hobj_ref_t reference{};
    read_attribute(object, name, H5T_STD_REF_OBJ, &reference);
    const hid_t target = H5Rdereference2(file_, H5P_DEFAULT, H5R_OBJECT, &reference);
    if (target < 0) throw std::runtime_error("dangling reference " + object + "@" + name);
    std::string path(256, '\0');
    path.resize(static_cast<std::size_t>(H5Iget_name(target, path.data(), path.size())));
    H5Oclose(target);
    return path;
  }
  /// One path of every dataset in the file (an object with several hard links
  /// is listed once, under the first of its names in name order).
  std::vector<std::string> dataset_paths() const {
    std::vector<std::string> paths;
    const auto collect = [](hid_t, const char* name, const H5O_info_t* object, void* data) -> herr_t {
      auto* out = static_cast<std::vector<std::string>*>(data);
      if (object->type == H5O_TYPE_DATASET) out->push_back(std::string("/") + name);
      return 0;
    };
    if (H5Ovisit2(file_, H5_INDEX_NAME, H5_ITER_INC, collect, &paths, H5O_INFO_BASIC) < 0) {
      throw std::runtime_error("cannot visit the file");
    }
    return paths;
  }
  /// HDF5 object address: two paths name the same object when equal.
  haddr_t address(const std::string& path) const {
    H5O_info_t info{};
    if (H5Oget_info_by_name2(file_, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) {
      throw std::runtime_error("no object " + path);
    }
    return info.addr;
  }

 private:
  hid_t open_dataset(const std::string& path) const {
    const hid_t dataset = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    if (dataset < 0) throw std::runtime_error("no dataset " + path);
    return dataset;
  }
  hid_t open_attribute(const std::string& object, const std::string& name) const {
    const hid_t attribute = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    if (attribute < 0) throw std::runtime_error("no attribute " + object + "@" + name);
    return attribute;
  }
  void read_attribute(const std::string& object, const std::string& name, hid_t type, void* value) const {
    const hid_t attribute = open_attribute(object, name);
    const herr_t status = H5Aread(attribute, type, value);
    H5Aclose(attribute);
    if (status < 0) throw std::runtime_error("cannot read " + object + "@" + name);
  }
  template <typename T>
  std::vector<T> read(const std::string& path, hid_t type) const {
    const hid_t dataset = open_dataset(path);
    const hid_t space = H5Dget_space(dataset);
    std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    const herr_t status =
        values.empty() ? 0 : H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Sclose(space);
    H5Dclose(dataset);
    if (status < 0) throw std::runtime_error("cannot read " + path);
    return values;
  }
  static hid_t vlen_string() {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    return type;
  }

  hid_t file_ = H5I_INVALID_HID;
};

}  // namespace physim::output::test
