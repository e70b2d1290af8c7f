#pragma once
/// Private to output/: an extendible, chunked HDF5 dataset that grows by one
/// row per append and allocates its chunks only at moments fixed by the append
/// sequence (the determinism rule explained in trajectory_writer.cpp).
#include <cstddef>
#include <string>
#include <vector>

#include "physim/output/h5_handles.hpp"

namespace physim::output::h5 {

/// Shape of one chunk of a series whose rows have `row_shape` elements of
/// `element_bytes` each, for a run expected to append about `expected_rows`
/// rows (0 when unknown). A chunk holds whole rows up to ~64 KiB, never more
/// rows than expected (small runs stay small) but at least 64 rows when they
/// fit; a row larger than 1 MiB is split along its first axis.
std::vector<hsize_t> series_chunk_shape(const std::vector<hsize_t>& row_shape,
                                        std::size_t element_bytes, std::size_t expected_rows);

/// A dataset of shape [rows, row_shape...] with an unlimited first dimension.
///
/// Rows are buffered in memory. A row that starts a new chunk is written at
/// once (so the chunk gets its file space inside append(), at a point fixed by
/// the call sequence); the rest of a chunk is written when the chunk fills or
/// when write_pending() is called, and both only ever touch chunks that are
/// already allocated. The dataset bypasses the chunk cache, so HDF5 never
/// holds a dirty chunk that a flush or an eviction could allocate later.
class SeriesDataset {
 public:
  /// Creates dataset `name` under `parent`, empty, with the given element
  /// types (file: little-endian standard type; memory: native).
  SeriesDataset(hid_t parent, const char* name, hid_t file_type, hid_t memory_type,
                std::vector<hsize_t> row_shape, const std::vector<hsize_t>& chunk_shape);

  /// Opens the existing series `name` under `parent` (written by the
  /// constructor above) and keeps only its first `keep_rows` rows, so that
  /// appending continues from there (a resumed run). @throws H5CallError, also
  /// when the dataset has fewer than keep_rows rows.
  SeriesDataset(hid_t parent, const char* name, hid_t memory_type, hsize_t keep_rows);

  /// Appends one row of `row_bytes()` bytes. @throws H5CallError.
  void append(const void* row);
  /// Writes every buffered row and sets the extent to all appended rows.
  /// Never allocates file space. @throws H5CallError.
  void write_pending();

  hid_t id() const { return dataset_; }
  std::size_t row_bytes() const { return row_bytes_; }
  hsize_t rows() const { return appended_; }
  /// Closes the dataset (buffered rows not yet written are dropped).
  void close() { dataset_.reset(); }

 private:
  Dataset dataset_;
  hid_t memory_type_;
  std::string name_;
  std::vector<hsize_t> shape_;  ///< current extent, [rows, row_shape...]
  hsize_t chunk_rows_;
  std::size_t row_bytes_;
  hsize_t appended_ = 0;  ///< rows passed to append()
  hsize_t written_ = 0;   ///< rows already in the file
  std::vector<unsigned char> pending_;  ///< rows [written_, appended_), packed
};

}  // namespace physim::output::h5
