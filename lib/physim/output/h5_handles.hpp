#pragma once
/// Private to output/: RAII wrappers for HDF5 C API identifiers, error capture,
/// and the few attribute and dataset helpers the trajectory writer and reader
/// share. Every helper throws H5CallError; the public entry points translate it
/// into physim::IoError with the file path (see trajectory_writer.cpp).
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace physim::output::h5 {

/// A failed HDF5 call: "OPERATION OBJECT: DETAIL", where DETAIL is the most
/// specific message on the HDF5 error stack (the system error when there is one).
class H5CallError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Path of an open object ("/particles/points/mass"), for messages; "?" if unknown.
std::string object_path(hid_t object);

/// The most useful part of the HDF5 error stack: the system error text the
/// file drivers embed ("No space left on device"), else the innermost
/// description. Clears the stack.
std::string take_error_detail();

/// Turns off HDF5's own printing of its error stack (process-wide, idempotent).
void silence_hdf5_errors();

/// Throws H5CallError for `operation` on `object`, with the HDF5 error detail.
[[noreturn]] void throw_call_error(const char* operation, std::string_view object);

/// Returns `id`, or throws H5CallError when it is negative (a failed call).
inline hid_t check_id(hid_t id, const char* operation, std::string_view object) {
  if (id < 0) throw_call_error(operation, object);
  return id;
}

/// Throws H5CallError when `status` is negative (a failed call).
inline void check(herr_t status, const char* operation, std::string_view object) {
  if (status < 0) throw_call_error(operation, object);
}

/// Owns one HDF5 identifier and closes it with `Close` (errors ignored: a
/// close that matters, such as the file's, is done explicitly with close()).
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  operator hid_t() const { return id_; }  // NOLINT: handles stand in for hid_t in C calls
  bool valid() const { return id_ >= 0; }

  /// Closes now and reports the status (negative on failure).
  herr_t close() { return id_ >= 0 ? Close(std::exchange(id_, H5I_INVALID_HID)) : 0; }
  void reset() {
    if (id_ >= 0) Close(std::exchange(id_, H5I_INVALID_HID));
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Dataspace = Handle<H5Sclose>;
using Datatype = Handle<H5Tclose>;
using Attribute = Handle<H5Aclose>;
using PropertyList = Handle<H5Pclose>;

/// Variable-length UTF-8 string type (no size limit; data in the global heap).
Datatype vlen_string_type();
/// Fixed-length, NUL-terminated ASCII string type of `size` bytes (size >= 1).
Datatype fixed_string_type(std::size_t size);

// Creation. Every object has timestamps off (byte-identical reruns).

/// Creates group `name` under `parent`.
Group create_group(hid_t parent, const char* name);

/// Creates a dataset of `dims` and writes `data` (memory type `memory_type`)
/// into it, with transfer properties `transfer`. Numeric data is chunked with a
/// Fletcher32 checksum per chunk (set_checksummed_chunks); strings and empty
/// datasets are contiguous. Zero-sized dimensions are allowed.
Dataset write_fixed_dataset(hid_t parent, const char* name, hid_t file_type, hid_t memory_type,
                            const std::vector<hsize_t>& dims, const void* data,
                            hid_t transfer = H5P_DEFAULT);

/// Largest chunk of a checksummed fixed-size dataset [bytes]: the default
/// chunk cache's size, so a chunk never needs more than one buffer.
inline constexpr std::size_t kChecksumChunkBytes = 1024 * 1024;

/// Sets chunks of whole rows (at most kChecksumChunkBytes, at least one row)
/// and the Fletcher32 filter on creation list `dcpl` for a dataset of `dims`
/// (every dimension > 0) with elements of `element_bytes`.
void set_checksummed_chunks(hid_t dcpl, const std::vector<hsize_t>& dims, std::size_t element_bytes,
                            std::string_view name);

/// Access properties with a zero-byte chunk cache: every H5Dwrite reaches the
/// file at once (checkpoint_io.cpp relies on it), none waits for a flush.
PropertyList uncached_access_list(std::string_view name);

/// Creates a 1-D variable-length string dataset holding `values`.
Dataset write_string_dataset(hid_t parent, const char* name,
                             const std::vector<std::string>& values);

// Attributes: set_* creates the attribute or overwrites an existing one of the
// same name (the value's type and shape must not change between writes).

void set_attribute(hid_t object, const char* name, double value);
void set_attribute(hid_t object, const char* name, std::int32_t value);
void set_attribute(hid_t object, const char* name, std::int64_t value);
/// Variable-length UTF-8 string attribute (no 64 KiB attribute limit).
void set_attribute(hid_t object, const char* name, std::string_view value);
/// 1-D array of variable-length UTF-8 strings (may be empty).
void set_attribute(hid_t object, const char* name, const std::vector<std::string>& values);
/// 1-D int32 array attribute.
void set_attribute(hid_t object, const char* name, const std::vector<std::int32_t>& values);
/// Fixed-length ASCII string attribute, the form H5MD mandates for its metadata.
void set_fixed_string_attribute(hid_t object, const char* name, std::string_view value);
/// 1-D array of fixed-length ASCII strings (H5MD box/boundary).
void set_fixed_string_attribute(hid_t object, const char* name,
                                const std::vector<std::string>& values);
/// Object reference to `target_path` in the same file (H5MD particles_group).
void set_reference_attribute(hid_t object, const char* name, const char* target_path);

// Reading (for read_trajectory_info and tests).

bool has_attribute(hid_t object, const char* name);
bool has_link(hid_t location, const char* path);
/// Reads a scalar string attribute, fixed-length or variable-length.
std::string read_string_attribute(hid_t object, const char* name);
/// Reads a 1-D string attribute (variable-length strings).
std::vector<std::string> read_string_array_attribute(hid_t object, const char* name);
double read_double_attribute(hid_t object, const char* name);
std::int64_t read_int_attribute(hid_t object, const char* name);
/// Dimensions of dataset `path` relative to `location`.
std::vector<hsize_t> dataset_dims(hid_t location, const char* path);
/// Reads element `index` of a 1-D numeric dataset, converted to double.
double read_double_at(hid_t location, const char* path, hsize_t index);
/// Reads a whole 1-D numeric dataset converted to double.
std::vector<double> read_doubles(hid_t location, const char* path);

}  // namespace physim::output::h5
