#pragma once
/// Integrity of a trajectory file. Every numeric dataset the writer makes
/// (sampled series, the solver log, topology, checkpoints) is chunked with
/// HDF5's Fletcher32 filter, so each chunk carries a checksum that HDF5 checks
/// whenever the chunk is read: a changed byte makes the read fail. verify_file()
/// reads every dataset of a file, chunk by chunk, and reports the ones that do
/// not read back (`physim info --verify`, and `run --resume` before it continues).
///
/// Not covered: variable-length strings (names, the scene text attribute) and
/// attributes, which are HDF5 metadata (the 1.10 file format this writer uses
/// checksums only the newer-format metadata objects).
#include <cstdint>
#include <string>
#include <vector>

namespace physim::output {

/// One dataset of the file and how it read back.
struct DatasetVerdict {
  std::string path;          ///< "/particles/points/position/value"
  bool checksummed = false;  ///< has the Fletcher32 filter
  std::int64_t bytes = 0;    ///< bytes read (the dataset's size in memory)
  std::string error;         ///< empty: read back whole (and matched its checksums)
};

struct VerifyReport {
  std::vector<DatasetVerdict> datasets;  ///< every dataset, sorted by path
  /// The datasets that did not read back.
  std::vector<const DatasetVerdict*> corrupt() const;
  std::int64_t checksummed_count() const;
};

/// Reads every dataset of the HDF5 file at `path` (in slabs of at most a few
/// MiB) and reports which fail. A Fletcher32 mismatch reads as "checksum
/// mismatch (the data changed after it was written)".
/// @throws IoError when the file cannot be opened at all.
VerifyReport verify_file(const std::string& path);

/// "/physim/checkpoint/state: checksum mismatch ...; /x: ..." for messages.
std::string describe_corruption(const VerifyReport& report);

}  // namespace physim::output
