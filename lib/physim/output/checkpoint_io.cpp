#include "physim/output/checkpoint_io.hpp"

#include "physim/core/errors.hpp"
#include "physim/output/checkpoint_group.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5md_paths.hpp"

namespace physim::output {
namespace {

/// Names under /physim.
constexpr const char* kGroup = h5md::leaf(h5md::kCheckpoint);
/// The previous checkpoint, kept so that the next one can be written where no
/// flushed metadata points (write_checkpoint_group).
constexpr const char* kSpareGroup = h5md::leaf(h5md::kCheckpointSpare);
/// The name /physim/checkpoint has for the moment of the swap.
constexpr const char* kSwapName = h5md::leaf(h5md::kCheckpointSwap);

/// Writes `values` into 1-D dataset `name` under `group`: in place when it
/// exists with that length, else (re)created.
void write_vector(hid_t group, const char* name, const std::vector<double>& values) {
  if (h5::has_link(group, name)) {
    const std::vector<hsize_t> dims = h5::dataset_dims(group, name);
    if (dims.size() == 1 && dims[0] == values.size()) {
      if (values.empty()) return;
      const h5::PropertyList dapl = h5::uncached_access_list(name);
      h5::Dataset dataset(h5::check_id(H5Dopen2(group, name, dapl), "H5Dopen2", name));
      h5::check(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                "H5Dwrite", name);
      return;
    }
    h5::check(H5Ldelete(group, name, H5P_DEFAULT), "H5Ldelete", name);
  }
  h5::write_fixed_dataset(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()},
                          values.empty() ? nullptr : values.data());
}

std::int64_t rows_of(hid_t file, const char* path) {
  if (!h5::has_link(file, path)) return 0;
  const std::vector<hsize_t> dims = h5::dataset_dims(file, path);
  return dims.empty() ? 0 : static_cast<std::int64_t>(dims[0]);
}

/// Writes the record's attributes and datasets into `group` (in place).
void fill_checkpoint_group(hid_t group, const CheckpointRecord& record) {
  h5::set_attribute(group, "time", record.time);
  h5::set_attribute(group, "h_next", record.h_next);
  h5::set_attribute(group, "initial_energy", record.initial_energy);
  h5::set_attribute(group, "final_energy", record.final_energy);
  h5::set_attribute(group, "initial_energy_content", record.initial_energy_content);
  h5::set_attribute(group, "next_checkpoint_time", record.next_checkpoint_time);
  h5::set_attribute(group, "sample_rows", record.sample_rows);
  h5::set_attribute(group, "solver_rows", record.solver_rows);
  h5::set_attribute(group, "step", record.step);
  h5::set_attribute(group, "rejected_steps", record.rejected_steps);
  h5::set_attribute(group, "rhs_evaluations", record.rhs_evaluations);
  h5::set_attribute(group, "integrator", std::string_view(record.integrator));
  write_vector(group, h5md::kCheckpointState, record.state);
  write_vector(group, h5md::kCheckpointInternals, record.integrator_internals);
  if (!record.contact_cache.empty()) {
    write_vector(group, h5md::kCheckpointContactCache, record.contact_cache);
  } else if (h5::has_link(group, h5md::kCheckpointContactCache)) {
    // A reused group must not keep an older record's warm start.
    h5::check(H5Ldelete(group, h5md::kCheckpointContactCache, H5P_DEFAULT), "H5Ldelete",
              h5md::kCheckpointContactCache);
  }
}

/// Renames link `from` of `parent` to `to`.
void move_link(hid_t parent, const char* from, const char* to) {
  h5::check(H5Lmove(parent, from, parent, to, H5P_DEFAULT, H5P_DEFAULT), "H5Lmove", from);
}

}  // namespace

// Why two groups. The attributes are metadata: they reach the file only in the
// (crash-safe, all-or-nothing) flush. The datasets' raw data does not: with
// no chunk cache (h5::uncached_access_list) H5Dwrite puts it on disk at once. Overwriting the checkpoint's `state`
// in place therefore left a window, from that write to the end of the next
// flush, in which a SIGKILL left the new state under the old attributes (the
// previous checkpoint's time and counters): a resumed run then repeated the
// samples after the old time from the newer state. Late in the hanging-chain
// run of test_sigkill_at_random_moments the two states differ only in their
// decaying last bits, so the resumed file differed from the uninterrupted one
// by round-off (angular momenta of ~1e-60 in their last bits), once in many runs.
//
// So a new checkpoint is written into the spare group, which no flushed
// metadata calls `checkpoint`, and then the two links swap names. The renames
// are metadata, flushed with the attributes, so the file on disk names either
// the old checkpoint whole or the new one whole. The spare group keeps the
// previous checkpoint (its datasets are reused in place, so the file does not
// grow per checkpoint). Rejected: compact datasets (raw data in the object
// header, hence metadata) hold at most 64 KiB, a 128 x 128 cloth's state is 786 KiB.
void write_checkpoint_group(hid_t physim, const CheckpointRecord& record) {
  // The first checkpoint: no flushed metadata points at it yet.
  if (!h5::has_link(physim, kGroup)) {
    const h5::Group group = h5::create_group(physim, kGroup);
    fill_checkpoint_group(group, record);
    return;
  }
  {
    const h5::Group spare =
        h5::has_link(physim, kSpareGroup)
            ? h5::Group(h5::check_id(H5Gopen2(physim, kSpareGroup, H5P_DEFAULT), "H5Gopen2", kSpareGroup))
            : h5::create_group(physim, kSpareGroup);
    fill_checkpoint_group(spare, record);
  }
  move_link(physim, kGroup, kSwapName);
  move_link(physim, kSpareGroup, kGroup);
  move_link(physim, kSwapName, kSpareGroup);
}

CheckpointRecord read_checkpoint_group(hid_t physim) {
  h5::Group group(h5::check_id(H5Gopen2(physim, kGroup, H5P_DEFAULT), "H5Gopen2", h5md::kCheckpoint));
  CheckpointRecord c;
  c.time = h5::read_double_attribute(group, "time");
  c.h_next = h5::read_double_attribute(group, "h_next");
  c.initial_energy = h5::read_double_attribute(group, "initial_energy");
  c.final_energy = h5::read_double_attribute(group, "final_energy");
  c.initial_energy_content = h5::read_double_attribute(group, "initial_energy_content");
  c.next_checkpoint_time = h5::read_double_attribute(group, "next_checkpoint_time");
  c.sample_rows = h5::read_int_attribute(group, "sample_rows");
  c.solver_rows = h5::read_int_attribute(group, "solver_rows");
  c.step = h5::read_int_attribute(group, "step");
  c.rejected_steps = h5::read_int_attribute(group, "rejected_steps");
  c.rhs_evaluations = h5::read_int_attribute(group, "rhs_evaluations");
  c.integrator = h5::read_string_attribute(group, "integrator");
  c.state = h5::read_doubles(group, h5md::kCheckpointState);
  c.integrator_internals = h5::read_doubles(group, h5md::kCheckpointInternals);
  if (h5::has_link(group, h5md::kCheckpointContactCache)) {
    c.contact_cache = h5::read_doubles(group, h5md::kCheckpointContactCache);
  }
  return c;
}

ResumePoint read_resume_point(const std::string& path) {
  h5::silence_hdf5_errors();
  h5::PropertyList fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "file access"));
  h5::check(H5Pset_file_locking(fapl, 0, 1), "H5Pset_file_locking", "file access");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  if (id < 0) throw IoError("cannot open '" + path + "': " + h5::take_error_detail());
  h5::File file(id);

  ResumePoint point;
  try {
    if (!h5::has_link(file, h5md::kPhysim) || !h5::has_link(file, h5md::kParameters)) {
      throw IoError("cannot read '" + path + "': not a physim trajectory (no /physim group)");
    }
    h5::Group physim(h5::check_id(H5Gopen2(file, h5md::kPhysim, H5P_DEFAULT), "H5Gopen2", h5md::kPhysim));
    h5::Group parameters(
        h5::check_id(H5Gopen2(file, h5md::kParameters, H5P_DEFAULT), "H5Gopen2", h5md::kParameters));
    point.status = h5::read_string_attribute(physim, "status");
    point.scene_sha256 = h5::read_string_attribute(parameters, "scene_sha256");
    point.overrides = h5::read_string_array_attribute(parameters, "overrides");
    point.physim_version = h5::read_string_attribute(parameters, "physim_version");
    point.compiler = h5::read_string_attribute(parameters, "compiler");
    if (h5::has_attribute(parameters, "checkpoint_every")) {
      point.checkpoint_every = h5::read_double_attribute(parameters, "checkpoint_every");
    }
    for (const h5md::Element* element : h5md::kClockElements) {
      const char* clock = element->time;
      if (h5::has_link(file, clock)) {
        point.file_sample_rows = rows_of(file, clock);
        break;
      }
    }
    point.file_solver_rows = rows_of(file, h5md::kSolverTime);

    if (!h5::has_link(physim, kGroup)) return point;
    point.checkpoint = read_checkpoint_group(physim);
    point.has_checkpoint = true;
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read '" + path + "': " + error.what());
  }
  return point;
}

}  // namespace physim::output
