#pragma once
/// Parameter sweeps on existing engines (GNU parallel, Slurm job arrays): the
/// manifest that `physim sweep` writes and `physim run --sweep M --index I` reads.
/// physim schedules nothing itself.
///
/// A manifest is a tab-separated text file, one line per point, after '#'
/// header lines:
///
///   # physim sweep manifest 1
///   # scene: scenes/hanging_chain.yaml
///   # scene_sha256: 5f1c...
///   # grid: solver.rtol
///   # grid: springs[0].stiffness
///   # columns: index output overrides...
///   0<TAB>sweep/hanging_chain_0.h5<TAB>solver.rtol=1e-4<TAB>springs[0].stiffness=10
///   ...
///
/// Each point line holds every --set override of that run (the sweep's own
/// --set first, then one per grid key), so a line is a complete description
/// of its run. Points enumerate the Cartesian product with the last --grid
/// varying fastest.
#include <cstdint>
#include <string>
#include <vector>

namespace physim::sweep {

/// One `--grid KEY=V1,V2,...` axis. Values are split at commas outside
/// brackets and braces, so `--grid 'gravity=[0,0,-1],[0,0,-2]'` has two values.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

/// @throws UsageError for a malformed axis (no '=', empty key or value, a tab
/// or newline, unbalanced brackets).
GridAxis parse_grid_axis(const std::string& text);

struct SweepPoint {
  std::int64_t index = 0;
  std::string output;                  ///< HDF5 path of this point's run
  std::vector<std::string> overrides;  ///< "PATH=VALUE", base first, then one per axis
};

struct Manifest {
  std::string scene;          ///< scene path as given to `physim sweep`
  std::string scene_sha256;   ///< of the scene text, checked by run --sweep
  std::vector<std::string> grid_keys;
  std::vector<SweepPoint> points;
};

/// The Cartesian product of `axes` (last axis fastest), each point with
/// `base_overrides` then its axis values, and output
/// `output_dir/<stem>_<index>.h5` (index zero-padded to the width of the last one).
/// @throws UsageError when there are no axes or a key repeats.
Manifest make_manifest(const std::string& scene, const std::string& scene_sha256, const std::string& stem,
                       const std::vector<std::string>& base_overrides, const std::vector<GridAxis>& axes,
                       const std::string& output_dir);

/// The manifest's text (format above).
std::string format_manifest(const Manifest& manifest);

/// Parses format_manifest()'s text. @throws UsageError naming `path` and the
/// line for anything malformed.
Manifest parse_manifest(const std::string& text, const std::string& path);

/// Reads and parses `path`. @throws IoError when unreadable, UsageError when malformed.
Manifest read_manifest(const std::string& path);

/// The value of `key` in `point`'s overrides ("" when absent).
std::string override_value(const SweepPoint& point, const std::string& key);

}  // namespace physim::sweep
