#include "physim/output/trajectory_writer.hpp"

// Determinism: why the file layout depends only on the call sequence
// ------------------------------------------------------------------
// Two runs that make the same calls must give the same bytes, yet a long run
// flushes about once a second of wall time, i.e. at different points of the
// call sequence in each run. Timestamps are the easy part: they are off on the
// root group (via the file creation list), on every group and every dataset.
// The hard part is *where* HDF5 puts things. File space is handed out by an
// allocator whose state a flush can change, so a naive writer's layout depends
// on when the flushes happened. There are four ways that happens, and this
// writer closes each:
//
// 1. Chunks. HDF5 allocates a chunk when the chunk is first written to the
//    file; with the chunk cache that is when a dirty chunk is evicted or
//    flushed, a moment that depends on flush timing. Here every series dataset
//    has no fill value and a zero-byte chunk cache, so HDF5 writes straight to
//    the file and allocates the chunk inside the H5Dwrite that first touches
//    it. SeriesDataset (h5_series.hpp) writes the row that opens a chunk at
//    once, from append(), so every chunk and every chunk-index B-tree node is
//    allocated at a point fixed by the call sequence. Later rows of a chunk are
//    buffered and written when the chunk fills or when flush() asks; either
//    write lands in an allocated chunk. H5Dset_extent allocates nothing when
//    there is no fill value.
// 2. Aggregators. HDF5 carves small allocations out of pre-allocated metadata
//    and small-data blocks, and H5Fflush gives their unused tails back
//    (H5MF_free_aggrs), which moves every later allocation. Both are disabled
//    (block size 0): each allocation comes from the free list or the end of the
//    file, in the call that needs it.
// 3. Metadata cache evictions. The cache evicts clean entries before dirty
//    ones and a flush makes every entry clean, so which entries leave depends
//    on flush timing; a global-heap collection that leaves also leaves the list
//    of collections with free space, which moves later strings. Evictions are
//    disabled (HDF5 then requires automatic resizing off). The metadata of a
//    trajectory, object headers, chunk B-trees and the string heap, is about
//    0.1 % of its data and stays in memory until close. (The tests never fill
//    the cache, so they cannot show this case; it is closed by construction.)
// 4. Flush-time addresses. Fractal heaps get their file space when flushed.
//    They are avoided by keeping the oldest file format: groups are symbol
//    tables and attributes stay compact in their object headers (strings are
//    variable-length, so even a large scene text is a 16-byte heap reference).
//
// Rejected alternatives: writing whole chunks with H5Dwrite_chunk (a chunk
// first written by a flush would still be allocated at flush time); early
// allocation (needs the final size); a large chunk cache (every flush still
// allocates the dirty chunks). The "[determinism]" tests write one call
// sequence flushing after every call, at irregular points and never, and
// compare the bytes; each of measures 1 and 2, undone alone, makes them fail.
//
// File locking is off, so `physim info` or h5py can open the .partial file
// while a run goes on; a reader sees the file as of the last flush.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <system_error>

#include "physim/core/assert.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/version.hpp"
#include "physim/output/checkpoint_group.hpp"
#include "physim/output/crash_safe_flush.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5_series.hpp"

namespace physim::output {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// Runs `body`, turning an HDF5 failure into IoError "cannot VERB 'PATH': DETAIL".
template <typename Body>
void guarded(const char* verb, const std::string& path, Body&& body) {
  try {
    body();
  } catch (const h5::H5CallError& error) {
    throw IoError(std::string("cannot ") + verb + " '" + path + "': " + error.what());
  }
}

/// Samples the run is expected to write (0 when unknown): one at t = 0 and one
/// every 1/rate up to the duration. Only sizes chunks; any count works.
std::size_t expected_samples(const RunInfo& info) {
  if (!(info.rate > 0.0) || !(info.duration > 0.0)) return 0;
  const double samples = std::floor(info.duration * info.rate + 1e-9) + 1.0;
  return samples < 1e12 ? static_cast<std::size_t>(samples) : 0;
}

/// Accepted steps the run is expected to take (0 when unknown); sizes chunks.
std::size_t expected_steps(const RunInfo& info) {
  if (!(info.dt > 0.0) || !(info.duration > 0.0)) return 0;
  const double steps = std::ceil(info.duration / info.dt);
  return steps < 1e12 ? static_cast<std::size_t>(steps) : 0;
}

/// File access: no aggregators, no metadata evictions, no locking, and
/// H5Fclose fails if an object was left open (a leak check).
h5::PropertyList file_access_list() {
  h5::PropertyList fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "file access"));
  h5::check(H5Pset_meta_block_size(fapl, 0), "H5Pset_meta_block_size", "file access");
  h5::check(H5Pset_small_data_block_size(fapl, 0), "H5Pset_small_data_block_size", "file access");
  h5::check(H5Pset_file_locking(fapl, 0, 1), "H5Pset_file_locking", "file access");
  h5::check(H5Pset_fclose_degree(fapl, H5F_CLOSE_SEMI), "H5Pset_fclose_degree", "file access");

  H5AC_cache_config_t config{};
  config.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  h5::check(H5Pget_mdc_config(fapl, &config), "H5Pget_mdc_config", "file access");
  config.incr_mode = H5C_incr__off;
  config.flash_incr_mode = H5C_flash_incr__off;
  config.decr_mode = H5C_decr__off;
  config.evictions_enabled = 0;
  h5::check(H5Pset_mdc_config(fapl, &config), "H5Pset_mdc_config", "file access");
  return fapl;
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kRunning: return "running";
    case RunStatus::kComplete: return "complete";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kFailed: return "failed";
  }
  return "unknown";
}

struct TrajectoryWriter::Impl {
  std::string final_path;
  std::string partial_path;
  std::string creating_path;  ///< partial_path + ".creating" until the layout is flushed
  WriterOptions options;
  /// A write failed: nothing more is written, so the file keeps its last
  /// flushed state (crash_safe_flush.hpp, abandon_file_writes).
  bool broken = false;

  /// guarded(), remembering a failure in `broken`.
  template <typename Body>
  void guard(const char* verb, Body&& body) {
    try {
      guarded(verb, partial_path, std::forward<Body>(body));
    } catch (...) {
      broken = true;
      throw;
    }
  }
  Index particle_count = 0;
  Index body_count = 0;
  std::size_t sample_rows = 0;  ///< expected samples, for chunk sizes
  std::size_t solver_rows = 0;  ///< expected solver rows, for chunk sizes
  Clock::time_point last_flush;

  // Declared before the objects in it, so that it is destroyed last.
  h5::File file;
  h5::Group physim;
  std::string clock_path;  ///< element group holding the real step and time

  // Time series, in the order write_sample() appends to them. Absent when the
  // scene lacks what they describe (no particles: no position or velocity).
  // CAUTION: a series added here must also be reopened in reopen_file(), or a
  // resumed run (--resume) stops appending to it.
  std::optional<h5::SeriesDataset> step, time, position, velocity;
  std::optional<h5::SeriesDataset> kinetic_energy, potential_energy, total_energy;
  std::optional<h5::SeriesDataset> linear_momentum, angular_momentum;
  std::optional<h5::SeriesDataset> constraint_violation;  ///< only with constraints
  std::optional<h5::SeriesDataset> solver_time, solver_dt, solver_error, solver_rejected,
      solver_rhs;
  // Collisions only.
  std::optional<h5::SeriesDataset> contact_count, solver_impulse, solver_impulses;
  // Rigid bodies only.
  std::optional<h5::SeriesDataset> body_position, body_orientation, body_velocity, body_angular_velocity;

  template <typename Visit>
  void for_each_series(Visit&& visit) {
    for (auto* series : {&step, &time, &position, &velocity, &kinetic_energy, &potential_energy,
                         &total_energy, &linear_momentum, &angular_momentum, &constraint_violation, &solver_time,
                         &solver_dt, &solver_error, &solver_rejected, &solver_rhs, &contact_count,
                         &solver_impulse, &solver_impulses, &body_position, &body_orientation,
                         &body_velocity, &body_angular_velocity}) {
      if (series->has_value()) visit(**series);
    }
  }

  void create_file();
  void reopen_file(const ResumeRows& rows);
  void write_layout(const RunInfo& info, const ParticleTopology& topology);
  void write_particles(const ParticleTopology& topology);
  void write_bodies(const RigidBodyTopology& bodies);
  void write_observables(const RunInfo& info, bool constraints);
  void write_run_groups(const RunInfo& info);
  void add_element(hid_t parent, const char* name, const std::vector<hsize_t>& row_shape,
                   const char* unit, std::optional<h5::SeriesDataset>& value,
                   hid_t file_type = H5T_IEEE_F64LE, hid_t memory_type = H5T_NATIVE_DOUBLE);
  void add_solver_column(hid_t parent, const char* name, hid_t file_type, hid_t memory_type,
                         const char* unit, std::optional<h5::SeriesDataset>& column);
  void write_pending_rows() {
    for_each_series([](h5::SeriesDataset& series) { series.write_pending(); });
  }
  /// Writes pending rows and flushes; out_of_process: crash_safe_flush(), else
  /// a plain H5Fflush (for the file still under its temporary name).
  void flush_file(bool out_of_process = true);
  void close_objects() {
    for_each_series([](h5::SeriesDataset& series) { series.close(); });
    physim.reset();
  }
};

void TrajectoryWriter::Impl::create_file() {
  h5::silence_hdf5_errors();

  // Refuse a directory in the way: the final rename would fail at the end.
  std::error_code error;
  for (const std::string* path : {&final_path, &partial_path}) {
    if (fs::is_directory(*path, error)) throw IoError("cannot create '" + *path + "': Is a directory");
  }

  // Remove a stale partial file, so a reader still holding the old one never
  // sees the new one grow underneath it.
  fs::remove(partial_path, error);
  if (error) throw IoError("cannot remove stale '" + partial_path + "': " + error.message());

  // The file is created under a temporary name and takes the partial name once
  // its layout is flushed (the constructor), so that a run killed while
  // creating it never leaves a .partial file HDF5 cannot open.
  fs::remove(creating_path, error);
  guarded("create", partial_path, [&] {
    h5::PropertyList fapl = file_access_list();
    h5::PropertyList fcpl(h5::check_id(H5Pcreate(H5P_FILE_CREATE), "H5Pcreate", "file creation"));
    h5::check(H5Pset_obj_track_times(fcpl, 0), "H5Pset_obj_track_times", "file creation");
    const hid_t id = H5Fcreate(creating_path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
    // The message already names the path: add only the system's reason.
    if (id < 0) throw h5::H5CallError(h5::take_error_detail());
    file = h5::File(id);
  });
}

void TrajectoryWriter::Impl::add_element(hid_t parent, const char* name,
                                         const std::vector<hsize_t>& row_shape, const char* unit,
                                         std::optional<h5::SeriesDataset>& value, hid_t file_type,
                                         hid_t memory_type) {
  h5::Group group = h5::create_group(parent, name);

  // The first element owns step and time; the others hard-link them, as H5MD
  // allows for elements sampled at equal times.
  if (clock_path.empty()) {
    clock_path = h5::object_path(group);
    step.emplace(group, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, std::vector<hsize_t>{},
                 h5::series_chunk_shape({}, sizeof(std::int64_t), sample_rows));
    time.emplace(group, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, std::vector<hsize_t>{},
                 h5::series_chunk_shape({}, sizeof(double), sample_rows));
    h5::set_attribute(time->id(), "unit", std::string_view("s"));
  } else {
    for (const char* shared : {"step", "time"}) {
      const std::string target = clock_path + "/" + shared;
      h5::check(H5Lcreate_hard(file, target.c_str(), group, shared, H5P_DEFAULT, H5P_DEFAULT),
                "H5Lcreate_hard", target);
    }
  }

  value.emplace(group, "value", file_type, memory_type, row_shape,
                h5::series_chunk_shape(row_shape, H5Tget_size(memory_type), sample_rows));
  if (unit != nullptr) h5::set_attribute(value->id(), "unit", std::string_view(unit));
}

void TrajectoryWriter::Impl::add_solver_column(hid_t parent, const char* name, hid_t file_type,
                                               hid_t memory_type, const char* unit,
                                               std::optional<h5::SeriesDataset>& column) {
  column.emplace(parent, name, file_type, memory_type, std::vector<hsize_t>{},
                 h5::series_chunk_shape({}, H5Tget_size(memory_type), solver_rows));
  if (unit != nullptr) h5::set_attribute(column->id(), "unit", std::string_view(unit));
}

void TrajectoryWriter::Impl::write_layout(const RunInfo& info, const ParticleTopology& topology) {
  // /h5md: specification version and provenance, fixed-length strings as H5MD asks.
  {
    h5::Group h5md = h5::create_group(file, "h5md");
    h5::set_attribute(h5md, "version", std::vector<std::int32_t>{1, 1});
    h5::Group author = h5::create_group(h5md, "author");
    h5::set_fixed_string_attribute(author, "name", "physim");
    h5::Group creator = h5::create_group(h5md, "creator");
    h5::set_fixed_string_attribute(creator, "name", "physim");
    h5::set_fixed_string_attribute(creator, "version", kVersion);
  }
  if (particle_count > 0) write_particles(topology);
  if (body_count > 0) write_bodies(topology.bodies);
  write_observables(info, topology.has_constraints);
  write_run_groups(info);
}

void TrajectoryWriter::Impl::write_bodies(const RigidBodyTopology& bodies) {
  const auto b = static_cast<hsize_t>(body_count);
  h5::Group particles = particle_count > 0
                            ? h5::Group(h5::check_id(H5Gopen2(file, "particles", H5P_DEFAULT), "H5Gopen2", "particles"))
                            : h5::create_group(file, "particles");
  h5::Group group = h5::create_group(particles, "rigid_bodies");
  {
    h5::Group box = h5::create_group(group, "box");
    h5::set_attribute(box, "dimension", std::int32_t{3});
    h5::set_fixed_string_attribute(box, "boundary", std::vector<std::string>{"none", "none", "none"});
  }
  add_element(group, "position", {b, 3}, "m", body_position);
  add_element(group, "orientation", {b, 4}, nullptr, body_orientation);
  h5::set_attribute(body_orientation->id(), "components", std::string_view("w x y z"));
  add_element(group, "velocity", {b, 3}, "m s-1", body_velocity);
  add_element(group, "angular_velocity", {b, 3}, "rad s-1", body_angular_velocity);
  h5::Dataset mass = h5::write_fixed_dataset(group, "mass", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {b}, bodies.mass.data());
  h5::set_attribute(mass, "unit", std::string_view("kg"));
  h5::Dataset inertia = h5::write_fixed_dataset(group, "inertia", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {b, 3, 3},
                                                bodies.inertia.data());
  h5::set_attribute(inertia, "unit", std::string_view("kg m2"));
  h5::write_string_dataset(group, "name", bodies.names);
  h5::write_string_dataset(group, "shape", bodies.shape);
  h5::Dataset size = h5::write_fixed_dataset(group, "size", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {b, 3},
                                             bodies.size.data());
  h5::set_attribute(size, "unit", std::string_view("m"));
}

void TrajectoryWriter::Impl::write_particles(const ParticleTopology& topology) {
  const auto n = static_cast<hsize_t>(particle_count);
  h5::Group particles = h5::create_group(file, "particles");
  h5::Group points = h5::create_group(particles, "points");

  // The box H5MD requires: three open dimensions.
  {
    h5::Group box = h5::create_group(points, "box");
    h5::set_attribute(box, "dimension", std::int32_t{3});
    h5::set_fixed_string_attribute(box, "boundary", std::vector<std::string>{"none", "none", "none"});
  }

  // Trajectories.
  add_element(points, "position", {n, 3}, "m", position);
  add_element(points, "velocity", {n, 3}, "m s-1", velocity);

  // Time-independent particle data; radius and charge only when used.
  {
    h5::Dataset mass = h5::write_fixed_dataset(points, "mass", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                                               {n}, topology.mass.data());
    h5::set_attribute(mass, "unit", std::string_view("kg"));
  }
  h5::write_string_dataset(points, "name", topology.names);
  if (std::any_of(topology.radius.begin(), topology.radius.end(), [](double r) { return r > 0.0; })) {
    h5::Dataset radius = h5::write_fixed_dataset(points, "radius", H5T_IEEE_F64LE,
                                                 H5T_NATIVE_DOUBLE, {n}, topology.radius.data());
    h5::set_attribute(radius, "unit", std::string_view("m"));
  }
  if (topology.has_charge) {
    h5::Dataset charge = h5::write_fixed_dataset(points, "charge", H5T_IEEE_F64LE,
                                                 H5T_NATIVE_DOUBLE, {n}, topology.charge.data());
    h5::set_attribute(charge, "unit", std::string_view("C"));
  }

  // Springs and triangles as H5MD tuples, referring to the particle group.
  if (!topology.springs.empty() || !topology.triangles.empty()) {
    h5::Group connectivity = h5::create_group(file, "connectivity");
    if (!topology.springs.empty()) {
      h5::Dataset springs = h5::write_fixed_dataset(
          connectivity, "springs", H5T_STD_I32LE, H5T_NATIVE_INT32,
          {static_cast<hsize_t>(topology.springs.size()), 2}, topology.springs.data());
      h5::set_reference_attribute(springs, "particles_group", "/particles/points");
    }
    if (!topology.triangles.empty()) {
      h5::Dataset triangles = h5::write_fixed_dataset(
          connectivity, "triangles", H5T_STD_I32LE, H5T_NATIVE_INT32,
          {static_cast<hsize_t>(topology.triangles.size()), 3}, topology.triangles.data());
      h5::set_reference_attribute(triangles, "particles_group", "/particles/points");
    }
  }
}

void TrajectoryWriter::Impl::write_observables(const RunInfo& info, bool constraints) {
  h5::Group observables = h5::create_group(file, "observables");
  add_element(observables, "kinetic_energy", {}, "J", kinetic_energy);
  add_element(observables, "potential_energy", {}, "J", potential_energy);
  add_element(observables, "total_energy", {}, "J", total_energy);
  add_element(observables, "linear_momentum", {3}, "kg m s-1", linear_momentum);
  add_element(observables, "angular_momentum", {3}, "kg m2 s-1", angular_momentum);
  if (constraints) {
    // Two columns of different units: max |C| [m], max |C'| [m/s].
    add_element(observables, "constraint_violation", {2}, "m, m s-1", constraint_violation);
  }
  if (info.collisions) {
    add_element(observables, "contact_count", {}, nullptr, contact_count, H5T_STD_I32LE, H5T_NATIVE_INT32);
  }
}

void TrajectoryWriter::Impl::write_run_groups(const RunInfo& info) {
  // /physim: how the run ended (rewritten by finish()) and the solver log.
  physim = h5::create_group(file, "physim");
  h5::set_attribute(physim, "status", std::string_view(to_string(RunStatus::kRunning)));
  h5::set_attribute(physim, "exit_code", std::int32_t{0});
  h5::set_attribute(physim, "failure_reason", std::string_view());
  h5::set_attribute(physim, "final_time", 0.0);
  h5::set_attribute(physim, "accepted_steps", std::int64_t{0});
  h5::set_attribute(physim, "rejected_steps", std::int64_t{0});
  h5::set_attribute(physim, "rhs_evaluations", std::int64_t{0});
  {
    h5::Group solver = h5::create_group(physim, "solver");
    add_solver_column(solver, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, "s", solver_time);
    add_solver_column(solver, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, "s", solver_dt);
    add_solver_column(solver, "error_estimate", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, nullptr,
                      solver_error);
    add_solver_column(solver, "rejected", H5T_STD_I32LE, H5T_NATIVE_INT32, nullptr, solver_rejected);
    add_solver_column(solver, "rhs_evaluations", H5T_STD_I32LE, H5T_NATIVE_INT32, nullptr,
                      solver_rhs);
    if (info.collisions) {
      add_solver_column(solver, "impulse", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, "N s", solver_impulse);
      add_solver_column(solver, "impulses", H5T_STD_I32LE, H5T_NATIVE_INT32, nullptr, solver_impulses);
    }
  }

  // /parameters: the exact scene text and how this binary was built.
  h5::Group parameters = h5::create_group(file, "parameters");
  h5::set_attribute(parameters, "scene_yaml", std::string_view(info.scene_text));
  h5::set_attribute(parameters, "scene_sha256",
                    std::string_view(info.scene_sha256.empty() ? sha256_hex(info.scene_text)
                                                               : info.scene_sha256));
  h5::set_attribute(parameters, "scene_name", std::string_view(info.scene_name));
  h5::set_attribute(parameters, "scene_path", std::string_view(info.scene_path));
  h5::set_attribute(parameters, "overrides", info.overrides);
  h5::set_attribute(parameters, "integrator", std::string_view(info.integrator));
  h5::set_attribute(parameters, "dt", info.dt);
  h5::set_attribute(parameters, "adaptive", std::string_view(info.adaptive));
  if (info.adaptive != "none") {
    h5::set_attribute(parameters, "rtol", info.rtol);
    h5::set_attribute(parameters, "atol", info.atol);
    h5::set_attribute(parameters, "dt_min", info.dt_min);
    h5::set_attribute(parameters, "dt_max", info.dt_max);
  }
  h5::set_attribute(parameters, "rate", info.rate);
  h5::set_attribute(parameters, "duration", info.duration);
  h5::set_attribute(parameters, "physim_version", std::string_view(kVersion));
  h5::set_attribute(parameters, "build_type", std::string_view(kBuildType));
  h5::set_attribute(parameters, "compiler", std::string_view(kCompiler));
}

void TrajectoryWriter::Impl::flush_file(bool out_of_process) {
  write_pending_rows();
  if (out_of_process) {
    crash_safe_flush(file, partial_path);  // a SIGKILL cannot stop it halfway (crash_safe_flush.hpp)
  } else {
    h5::check(H5Fflush(file, H5F_SCOPE_LOCAL), "H5Fflush", partial_path);
  }
  last_flush = Clock::now();
}

TrajectoryWriter::TrajectoryWriter(const std::string& final_path, const RunInfo& info,
                                   const ParticleTopology& topology, const WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  // Topology arrays must agree (a caller bug, not an input error).
  const std::size_t n = topology.mass.size();
  PHYSIM_DEMAND(topology.names.size() == n);
  PHYSIM_DEMAND(topology.radius.empty() || topology.radius.size() == n);
  PHYSIM_DEMAND(!topology.has_charge || topology.charge.size() == n);

  Impl& impl = *impl_;
  impl.final_path = final_path;
  impl.partial_path = final_path + ".partial";
  impl.creating_path = impl.partial_path + ".creating";
  impl.options = options;
  impl.particle_count = static_cast<Index>(n);
  impl.body_count = static_cast<Index>(topology.bodies.size_of());
  PHYSIM_DEMAND(topology.bodies.names.size() == topology.bodies.size_of() &&
                topology.bodies.inertia.size() == topology.bodies.size_of() &&
                topology.bodies.shape.size() == topology.bodies.size_of() &&
                topology.bodies.size.size() == topology.bodies.size_of());
  impl.sample_rows = expected_samples(info);
  impl.solver_rows = expected_steps(info);

  // Create the file, write everything known up front and flush, so that even
  // a run killed before its first sample leaves a readable file.
  impl.create_file();
  impl.guard("write", [&] {
    impl.write_layout(info, topology);
    impl.flush_file(/*out_of_process=*/false);  // nobody sees the file before the rename
  });
  std::error_code error;
  fs::rename(impl.creating_path, impl.partial_path, error);
  if (error) {
    throw IoError("cannot rename '" + impl.creating_path + "' to '" + impl.partial_path + "': " + error.message());
  }
}

TrajectoryWriter::~TrajectoryWriter() {
  if (!impl_ || !impl_->file.valid()) return;
  // Keep every row passed in so far, unless a write failed (then the file stays
  // as last flushed); a failure here has nowhere to go. Then close without
  // writing: everything worth keeping is on disk, and a close that fails
  // halfway (a full disk) must not overwrite the last consistent state.
  if (!impl_->broken) {
    try {
      impl_->flush_file();
    } catch (const h5::H5CallError&) {
    }
  }
  abandon_file_writes(impl_->file);
  impl_->close_objects();
  impl_->file.close();
}

void TrajectoryWriter::write_sample(std::int64_t step, double t, const Matrix3Xd& position,
                                    const Matrix3Xd& velocity, const Observables& observables) {
  Impl& impl = *impl_;
  PHYSIM_DEMAND(impl.file.valid());
  PHYSIM_DEMAND(position.cols() == impl.particle_count && velocity.cols() == impl.particle_count);
  impl.guard("write", [&] {
    // A 3 x N column-major matrix is already the row-major [N][3] row.
    impl.step->append(&step);
    impl.time->append(&t);
    if (impl.position) {
      impl.position->append(position.data());
      impl.velocity->append(velocity.data());
    }
    impl.kinetic_energy->append(&observables.kinetic_energy);
    impl.potential_energy->append(&observables.potential_energy);
    impl.total_energy->append(&observables.total_energy);
    impl.linear_momentum->append(observables.linear_momentum.data());
    impl.angular_momentum->append(observables.angular_momentum.data());
    if (impl.constraint_violation) impl.constraint_violation->append(observables.constraint_violation.data());
    if (impl.contact_count) impl.contact_count->append(&observables.contact_count);
  });
}

void TrajectoryWriter::write_body_sample(const RigidBodySample& sample) {
  Impl& impl = *impl_;
  PHYSIM_DEMAND(impl.file.valid() && impl.body_count > 0);
  PHYSIM_DEMAND(sample.position.cols() == impl.body_count && sample.orientation.cols() == impl.body_count &&
                sample.velocity.cols() == impl.body_count && sample.angular_velocity.cols() == impl.body_count);
  guarded("write", impl.partial_path, [&] {
    impl.body_position->append(sample.position.data());
    impl.body_orientation->append(sample.orientation.data());
    impl.body_velocity->append(sample.velocity.data());
    impl.body_angular_velocity->append(sample.angular_velocity.data());
  });
}

void TrajectoryWriter::write_solver_row(const SolverRow& row) {
  Impl& impl = *impl_;
  PHYSIM_DEMAND(impl.file.valid());
  impl.guard("write", [&] {
    impl.solver_time->append(&row.time);
    impl.solver_dt->append(&row.dt);
    impl.solver_error->append(&row.error_estimate);
    impl.solver_rejected->append(&row.rejected);
    impl.solver_rhs->append(&row.rhs_evaluations);
    if (impl.solver_impulse) {
      impl.solver_impulse->append(&row.impulse);
      impl.solver_impulses->append(&row.impulses);
    }
  });
}

void TrajectoryWriter::flush_if_due() {
  const Impl& impl = *impl_;
  if (!impl.file.valid()) return;  // finished: nothing left to flush
  const auto interval = std::chrono::duration<double>(impl.options.flush_interval_seconds);
  if (impl.options.flush_interval_seconds <= 0.0 || Clock::now() - impl.last_flush >= interval) {
    flush();
  }
}

void TrajectoryWriter::flush() {
  Impl& impl = *impl_;
  PHYSIM_DEMAND(impl.file.valid());
  impl.guard("write", [&] { impl.flush_file(); });
}

void TrajectoryWriter::finish(RunStatus status, ExitCode exit_code, const std::string& reason,
                              const FinalStats& stats) {
  Impl& impl = *impl_;
  if (!impl.file.valid()) {
    throw IoError("cannot finish '" + impl.partial_path + "': the file is already closed");
  }

  // Rows, status and totals. On failure the file stays open, so a second
  // finish() (say, with kFailed) may still record why.
  impl.guard("write", [&] {
    impl.write_pending_rows();
    h5::set_attribute(impl.physim, "status", std::string_view(to_string(status)));
    h5::set_attribute(impl.physim, "exit_code", std::int32_t{to_int(exit_code)});
    h5::set_attribute(impl.physim, "failure_reason", std::string_view(reason));
    h5::set_attribute(impl.physim, "final_time", stats.final_time);
    h5::set_attribute(impl.physim, "accepted_steps", stats.accepted_steps);
    h5::set_attribute(impl.physim, "rejected_steps", stats.rejected_steps);
    h5::set_attribute(impl.physim, "rhs_evaluations", stats.rhs_evaluations);
    // Out of process first, so that a SIGKILL during the close below only
    // interrupts rewriting bytes already on disk (crash_safe_flush.hpp).
    impl.flush_file();
  });

  // Close; H5Fclose writes the metadata and fails if an object leaked.
  impl.close_objects();
  if (impl.file.close() < 0) {
    throw IoError("cannot write '" + impl.partial_path + "': H5Fclose failed: " +
                  h5::take_error_detail());
  }

  // Only a complete run takes the final name (atomic; replaces an old file).
  if (status == RunStatus::kComplete) {
    std::error_code error;
    fs::rename(impl.partial_path, impl.final_path, error);
    if (error) {
      throw IoError("cannot rename '" + impl.partial_path + "' to '" + impl.final_path +
                    "': " + error.message());
    }
  }
}

// Resuming (checkpoint_io.hpp): the partial file as the interrupted run left
// it, its series cut back to the checkpoint. The layout was written by the
// constructor above, so every object is found where write_layout() put it.
void TrajectoryWriter::Impl::reopen_file(const ResumeRows& rows) {
  h5::silence_hdf5_errors();
  std::error_code error;
  if (fs::is_directory(final_path, error)) throw IoError("cannot create '" + final_path + "': Is a directory");
  guarded("reopen", partial_path, [&] {
    h5::PropertyList fapl = file_access_list();
    const hid_t id = H5Fopen(partial_path.c_str(), H5F_ACC_RDWR, fapl);
    if (id < 0) throw h5::H5CallError(h5::take_error_detail());
    file = h5::File(id);
  });
  guarded("resume", partial_path, [&] {
    physim = h5::Group(h5::check_id(H5Gopen2(file, "/physim", H5P_DEFAULT), "H5Gopen2", "/physim"));
    const auto samples = static_cast<hsize_t>(rows.sample_rows);
    const auto steps = static_cast<hsize_t>(rows.solver_rows);
    const bool has_particles = h5::has_link(file, "/particles/points/position");
    const bool has_bodies = h5::has_link(file, "/particles/rigid_bodies/position");
    // The first element written holds the real step and time (add_element): points, else bodies.
    clock_path = has_particles ? "/particles/points/position"
                 : has_bodies  ? "/particles/rigid_bodies/position"
                               : "/observables/kinetic_energy";
    step.emplace(file, (clock_path + "/step").c_str(), H5T_NATIVE_INT64, samples);
    time.emplace(file, (clock_path + "/time").c_str(), H5T_NATIVE_DOUBLE, samples);
    if (has_particles) {
      position.emplace(file, "/particles/points/position/value", H5T_NATIVE_DOUBLE, samples);
      velocity.emplace(file, "/particles/points/velocity/value", H5T_NATIVE_DOUBLE, samples);
      particle_count = static_cast<Index>(h5::dataset_dims(file, "/particles/points/mass").at(0));
    }
    kinetic_energy.emplace(file, "/observables/kinetic_energy/value", H5T_NATIVE_DOUBLE, samples);
    potential_energy.emplace(file, "/observables/potential_energy/value", H5T_NATIVE_DOUBLE, samples);
    total_energy.emplace(file, "/observables/total_energy/value", H5T_NATIVE_DOUBLE, samples);
    linear_momentum.emplace(file, "/observables/linear_momentum/value", H5T_NATIVE_DOUBLE, samples);
    angular_momentum.emplace(file, "/observables/angular_momentum/value", H5T_NATIVE_DOUBLE, samples);
    solver_time.emplace(file, "/physim/solver/time", H5T_NATIVE_DOUBLE, steps);
    solver_dt.emplace(file, "/physim/solver/dt", H5T_NATIVE_DOUBLE, steps);
    solver_error.emplace(file, "/physim/solver/error_estimate", H5T_NATIVE_DOUBLE, steps);
    solver_rejected.emplace(file, "/physim/solver/rejected", H5T_NATIVE_INT32, steps);
    solver_rhs.emplace(file, "/physim/solver/rhs_evaluations", H5T_NATIVE_INT32, steps);
    // The series only some scenes have.
    if (has_bodies) {
      body_count = static_cast<Index>(h5::dataset_dims(file, "/particles/rigid_bodies/mass").at(0));
      body_position.emplace(file, "/particles/rigid_bodies/position/value", H5T_NATIVE_DOUBLE, samples);
      body_orientation.emplace(file, "/particles/rigid_bodies/orientation/value", H5T_NATIVE_DOUBLE, samples);
      body_velocity.emplace(file, "/particles/rigid_bodies/velocity/value", H5T_NATIVE_DOUBLE, samples);
      body_angular_velocity.emplace(file, "/particles/rigid_bodies/angular_velocity/value", H5T_NATIVE_DOUBLE,
                                    samples);
    }
    if (h5::has_link(file, "/observables/constraint_violation")) {
      constraint_violation.emplace(file, "/observables/constraint_violation/value", H5T_NATIVE_DOUBLE, samples);
    }
    if (h5::has_link(file, "/observables/contact_count")) {
      contact_count.emplace(file, "/observables/contact_count/value", H5T_NATIVE_INT32, samples);
      solver_impulse.emplace(file, "/physim/solver/impulse", H5T_NATIVE_DOUBLE, steps);
      solver_impulses.emplace(file, "/physim/solver/impulses", H5T_NATIVE_INT32, steps);
    }

    h5::set_attribute(physim, "status", std::string_view(to_string(RunStatus::kRunning)));
    h5::set_attribute(physim, "exit_code", std::int32_t{0});
    h5::set_attribute(physim, "failure_reason", std::string_view());
    flush_file();
  });
}

TrajectoryWriter::TrajectoryWriter(const std::string& final_path, const ResumeRows& rows,
                                   const WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.final_path = final_path;
  impl.partial_path = final_path + ".partial";
  impl.options = options;
  impl.reopen_file(rows);
}

void TrajectoryWriter::write_checkpoint(const CheckpointRecord& record) {
  Impl& impl = *impl_;
  PHYSIM_DEMAND(impl.file.valid());
  impl.guard("write", [&] {
    impl.write_pending_rows();
    write_checkpoint_group(impl.physim, record);
    impl.flush_file();
  });
}

const std::string& TrajectoryWriter::partial_path() const { return impl_->partial_path; }
const std::string& TrajectoryWriter::final_path() const { return impl_->final_path; }

}  // namespace physim::output
