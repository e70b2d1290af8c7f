// /physim/checkpoint under a SIGKILL (output/checkpoint_io.cpp): whatever
// moment the run is killed at, the file as its last flush left it holds one
// whole checkpoint, attributes and datasets of the same record. The kill is
// reproduced deterministically: a checkpoint is written, not flushed, and the
// file's later writes are dropped (abandon_file_writes, what the writer does
// on a failed run), which leaves on disk exactly what a SIGKILL at that moment
// would: every flushed byte, plus the raw data H5Dwrite already put there.
#include "physim/output/checkpoint_group.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "output/h5_test_reader.hpp"
#include "physim/output/crash_safe_flush.hpp"
#include "physim/output/h5_handles.hpp"

namespace physim::output {
namespace {

/// A record whose every field differs with n (the state keeps its length, so
/// a later record is written over the datasets of an earlier one in place).
CheckpointRecord record_at(int n, bool contact_cache) {
  CheckpointRecord r;
  r.time = 20.0 * n;
  r.state = {0.1 * n, -0.2 * n, 1e-60 * n, 3.0 + n, 4.0, 5.0 * n};
  r.sample_rows = 600 * n + 1;
  r.solver_rows = 20000 * n;
  r.step = 20000 * n;
  r.rejected_steps = n;
  r.rhs_evaluations = 80000 * n;
  r.h_next = 1e-3 / n;
  r.initial_energy = -1.5;
  r.final_energy = -1.5 - 0.01 * n;
  r.initial_energy_content = 2.5;
  r.next_checkpoint_time = 20.0 * (n + 1);
  r.integrator = "rk4";
  r.integrator_internals = {0.5 * n, 7.0};
  if (contact_cache) r.contact_cache = {1.0 * n, 2.0 * n, 3.0 * n};
  return r;
}

void check_same(const CheckpointRecord& got, const CheckpointRecord& expected) {
  CHECK(got.time == expected.time);
  CHECK(got.state == expected.state);
  CHECK(got.sample_rows == expected.sample_rows);
  CHECK(got.solver_rows == expected.solver_rows);
  CHECK(got.step == expected.step);
  CHECK(got.rejected_steps == expected.rejected_steps);
  CHECK(got.rhs_evaluations == expected.rhs_evaluations);
  CHECK(got.h_next == expected.h_next);
  CHECK(got.initial_energy == expected.initial_energy);
  CHECK(got.final_energy == expected.final_energy);
  CHECK(got.initial_energy_content == expected.initial_energy_content);
  CHECK(got.next_checkpoint_time == expected.next_checkpoint_time);
  CHECK(got.integrator == expected.integrator);
  CHECK(got.integrator_internals == expected.integrator_internals);
  CHECK(got.contact_cache == expected.contact_cache);
}

/// A new file opened as the trajectory writer opens its own: metadata cache
/// evictions off (trajectory_writer.cpp, file_access_list), so that metadata
/// reaches the file only when flushed.
h5::File create_file(const std::string& path) {
  h5::PropertyList fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "fapl"));
  H5AC_cache_config_t config{};
  config.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  h5::check(H5Pget_mdc_config(fapl, &config), "H5Pget_mdc_config", "fapl");
  config.evictions_enabled = 0;
  config.incr_mode = H5C_incr__off;
  config.flash_incr_mode = H5C_flash_incr__off;
  config.decr_mode = H5C_decr__off;
  h5::check(H5Pset_mdc_config(fapl, &config), "H5Pset_mdc_config", "fapl");
  return h5::File(h5::check_id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "H5Fcreate", path));
}

CheckpointRecord read_back(const std::string& path) {
  const h5::File file(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "H5Fopen", path));
  const h5::Group physim(h5::check_id(H5Gopen2(file, "/physim", H5P_DEFAULT), "H5Gopen2", "/physim"));
  return read_checkpoint_group(physim);
}

TEST_CASE("a kill while a checkpoint is written leaves the previous one whole", "[output][checkpoint]") {
  // Without the spare group, the third record's state went to disk at once
  // (contiguous raw data) under the second record's attributes (metadata, not
  // yet flushed): a resumed run restarted at t = 40 s from the state of t = 60 s.
  // The same for a kill after one checkpoint and after several (the spare
  // group new, then reused).
  for (const int flushed : {1, 2, 3}) {
    INFO(flushed << " checkpoints flushed before the kill");
    const test::TempDir dir;
    const std::string path = dir.file("run.h5.partial");
    {
      const h5::File file = create_file(path);
      const h5::Group physim = h5::create_group(file, "physim");
      for (int n = 1; n <= flushed; ++n) {
        write_checkpoint_group(physim, record_at(n, true));
        crash_safe_flush(file, path);
      }
      write_checkpoint_group(physim, record_at(flushed + 1, true));
      abandon_file_writes(file);  // the kill: nothing after this reaches the file
    }
    check_same(read_back(path), record_at(flushed, true));
  }
}

TEST_CASE("checkpoints flushed in turn read back whole, without an older warm start", "[output][checkpoint]") {
  // Records 1 .. 5, the contact cache present in some only: a reused group must
  // not hand an older record's cache to a record without one.
  const test::TempDir dir;
  const std::string path = dir.file("run.h5.partial");
  const std::vector<bool> cache = {true, false, true, false, false};
  {
    const h5::File file = create_file(path);
    const h5::Group physim = h5::create_group(file, "physim");
    for (int n = 1; n <= 5; ++n) {
      INFO("checkpoint " << n);
      write_checkpoint_group(physim, record_at(n, cache[static_cast<std::size_t>(n - 1)]));
      crash_safe_flush(file, path);
      check_same(read_checkpoint_group(physim), record_at(n, cache[static_cast<std::size_t>(n - 1)]));
    }
  }
  check_same(read_back(path), record_at(5, false));  // and from the closed file
}

}  // namespace
}  // namespace physim::output
