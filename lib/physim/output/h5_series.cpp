#include "physim/output/h5_series.hpp"

#include <algorithm>
#include <cstring>
#include <string>

namespace physim::output::h5 {
namespace {

constexpr std::size_t kTargetChunkBytes = 64 * 1024;
constexpr std::size_t kMaxChunkBytes = 1024 * 1024;
constexpr std::size_t kMinChunkRows = 64;

}  // namespace

std::vector<hsize_t> series_chunk_shape(const std::vector<hsize_t>& row_shape,
                                        std::size_t element_bytes, std::size_t expected_rows) {
  std::size_t row_bytes = element_bytes;
  for (const hsize_t d : row_shape) row_bytes *= static_cast<std::size_t>(d);
  std::vector<hsize_t> chunk{1};
  chunk.insert(chunk.end(), row_shape.begin(), row_shape.end());

  // A row too large for one chunk: one row per chunk, split along the first
  // row axis (the particle index) into slabs of at most kMaxChunkBytes.
  if (row_bytes > kMaxChunkBytes && !row_shape.empty()) {
    const std::size_t slab_bytes = row_bytes / static_cast<std::size_t>(row_shape[0]);
    chunk[1] = std::max<hsize_t>(1, kMaxChunkBytes / slab_bytes);
    return chunk;
  }

  // Whole rows: as many as fit the target, capped by the expected row count
  // (but not below kMinChunkRows, so an underestimate costs little).
  const std::size_t fit = std::max<std::size_t>(1, kTargetChunkBytes / std::max<std::size_t>(1, row_bytes));
  const std::size_t wanted = expected_rows == 0 ? fit : std::max(kMinChunkRows, expected_rows);
  chunk[0] = std::min(fit, wanted);
  return chunk;
}

SeriesDataset::SeriesDataset(hid_t parent, const char* name, hid_t file_type, hid_t memory_type,
                             std::vector<hsize_t> row_shape, const std::vector<hsize_t>& chunk_shape)
    : memory_type_(memory_type), name_(name), chunk_rows_(chunk_shape.at(0)) {
  // Shape [0, row_shape...], maximum [unlimited, row_shape...].
  shape_.push_back(0);
  shape_.insert(shape_.end(), row_shape.begin(), row_shape.end());
  std::vector<hsize_t> max_shape = shape_;
  max_shape[0] = H5S_UNLIMITED;
  row_bytes_ = H5Tget_size(memory_type);
  for (const hsize_t d : row_shape) row_bytes_ *= static_cast<std::size_t>(d);
  pending_.reserve(static_cast<std::size_t>(chunk_rows_) * row_bytes_);

  // Creation properties: chunked, no timestamps, no fill value. Without a fill
  // value HDF5 writes straight to the file instead of staging chunks in the
  // chunk cache (H5D__chunk_cacheable), given a cache too small for one chunk.
  //
  // No Fletcher32 here, unlike the fixed datasets and the checkpoint
  // (h5_handles.cpp): a series' last chunk is rewritten at every flush, and a
  // SIGKILL during that write can leave it torn (the first pages new, the rest
  // old). Without a checksum the rows the file already showed read back the
  // same in either version; with one, the whole chunk, and with it those rows,
  // fails to read, breaking the promise that a killed run leaves a readable
  // prefix (tests/e2e/test_checkpoint.py kills runs at random moments).
  const int rank = static_cast<int>(shape_.size());
  PropertyList dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", name_));
  check(H5Pset_obj_track_times(dcpl, 0), "H5Pset_obj_track_times", name_);
  check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "H5Pset_fill_time", name_);
  check(H5Pset_chunk(dcpl, rank, chunk_shape.data()), "H5Pset_chunk", name_);

  // Access properties: a zero-byte chunk cache, so no chunk is ever cached.
  PropertyList dapl(check_id(H5Pcreate(H5P_DATASET_ACCESS), "H5Pcreate", name_));
  check(H5Pset_chunk_cache(dapl, 0, 0, 1.0), "H5Pset_chunk_cache", name_);

  Dataspace space(check_id(H5Screate_simple(rank, shape_.data(), max_shape.data()),
                           "H5Screate_simple", name_));
  dataset_ = Dataset(check_id(H5Dcreate2(parent, name, file_type, space, H5P_DEFAULT, dcpl, dapl),
                              "H5Dcreate2", name_));
  name_ = object_path(dataset_);
}

SeriesDataset::SeriesDataset(hid_t parent, const char* name, hid_t memory_type, hsize_t keep_rows)
    : memory_type_(memory_type), name_(name), chunk_rows_(1) {
  // The same zero-byte chunk cache as a new series.
  PropertyList dapl(check_id(H5Pcreate(H5P_DATASET_ACCESS), "H5Pcreate", name_));
  check(H5Pset_chunk_cache(dapl, 0, 0, 1.0), "H5Pset_chunk_cache", name_);
  dataset_ = Dataset(check_id(H5Dopen2(parent, name, dapl), "H5Dopen2", name_));
  name_ = object_path(dataset_);

  // Shape and chunk rows as stored.
  {
    Dataspace space(check_id(H5Dget_space(dataset_), "H5Dget_space", name_));
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 1) throw_call_error("H5Sget_simple_extent_ndims", name_);
    shape_.resize(static_cast<std::size_t>(rank));
    check(H5Sget_simple_extent_dims(space, shape_.data(), nullptr), "H5Sget_simple_extent_dims", name_);
    PropertyList dcpl(check_id(H5Dget_create_plist(dataset_), "H5Dget_create_plist", name_));
    std::vector<hsize_t> chunk(shape_.size());
    if (H5Pget_chunk(dcpl, rank, chunk.data()) != rank) throw_call_error("H5Pget_chunk", name_);
    chunk_rows_ = chunk[0];
  }
  row_bytes_ = H5Tget_size(memory_type);
  for (std::size_t d = 1; d < shape_.size(); ++d) row_bytes_ *= static_cast<std::size_t>(shape_[d]);
  pending_.reserve(static_cast<std::size_t>(chunk_rows_) * row_bytes_);

  // Drop the rows after keep_rows (chunks wholly beyond the extent are freed).
  if (shape_[0] < keep_rows) {
    throw H5CallError("truncate " + name_ + ": it has " + std::to_string(shape_[0]) + " rows, fewer than the " +
                      std::to_string(keep_rows) + " the checkpoint needs");
  }
  if (shape_[0] != keep_rows) {
    shape_[0] = keep_rows;
    check(H5Dset_extent(dataset_, shape_.data()), "H5Dset_extent", name_);
  }
  appended_ = written_ = keep_rows;
}

void SeriesDataset::append(const void* row) {
  // Buffer the row.
  const auto* bytes = static_cast<const unsigned char*>(row);
  pending_.insert(pending_.end(), bytes, bytes + row_bytes_);
  ++appended_;

  // Write through when the row opens a chunk (this allocates the chunk, here
  // and only here) or completes one.
  const hsize_t position_in_chunk = (appended_ - 1) % chunk_rows_;
  if (position_in_chunk == 0 || position_in_chunk == chunk_rows_ - 1) write_pending();
}

void SeriesDataset::write_pending() {
  if (written_ == appended_) return;

  // Grow the extent to every appended row. With no fill value this allocates
  // nothing; it only rewrites the dataspace message.
  if (shape_[0] < appended_) {
    shape_[0] = appended_;
    check(H5Dset_extent(dataset_, shape_.data()), "H5Dset_extent", name_);
  }

  // Select rows [written_, appended_) of the file and write the buffer there.
  std::vector<hsize_t> start(shape_.size(), 0);
  std::vector<hsize_t> count = shape_;
  start[0] = written_;
  count[0] = appended_ - written_;
  Dataspace file_space(check_id(H5Dget_space(dataset_), "H5Dget_space", name_));
  check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "H5Sselect_hyperslab", name_);
  Dataspace memory_space(check_id(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                                  "H5Screate_simple", name_));
  check(H5Dwrite(dataset_, memory_type_, memory_space, file_space, H5P_DEFAULT, pending_.data()),
        "H5Dwrite", name_);
  written_ = appended_;
  pending_.clear();
}

}  // namespace physim::output::h5
