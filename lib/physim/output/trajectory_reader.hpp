#pragma once
/// Reading the samples of a trajectory back (for `physim render`): sample
/// times, positions and velocities one sample at a time, and the scene it came
/// from (/parameters@scene_yaml and @overrides).
#include <memory>
#include <string>
#include <vector>

#include "physim/core/types.hpp"

namespace physim::output {

class TrajectoryReader {
 public:
  /// Opens `path` read-only (a complete or a .partial file).
  /// @throws IoError when it cannot be opened, is not a physim trajectory, or
  /// holds no sample clock.
  explicit TrajectoryReader(const std::string& path);
  ~TrajectoryReader();
  TrajectoryReader(const TrajectoryReader&) = delete;
  TrajectoryReader& operator=(const TrajectoryReader&) = delete;

  const std::string& path() const { return path_; }
  /// Sample times [s], increasing: /particles/points/position/time, or the
  /// observables' clock when the scene had no particles.
  const std::vector<double>& times() const { return times_; }
  Index particle_count() const { return particle_count_; }
  /// Positions [m] and velocities [m/s] (3 x N) of sample `i`. @throws IoError.
  void read_sample(std::size_t i, Matrix3Xd& x, Matrix3Xd& v) const;
  /// Rigid bodies in the file (/particles/rigid_bodies), 0 without.
  Index body_count() const { return body_count_; }
  /// Centres [m], their velocities [m/s] (3 x B) and orientations (w, x, y, z;
  /// 4 x B) of sample `i`. @throws IoError.
  void read_body_sample(std::size_t i, Matrix3Xd& x, Matrix3Xd& v,
                        Eigen::Matrix<double, 4, Eigen::Dynamic>& q) const;

  const std::string& scene_yaml() const { return scene_yaml_; }
  const std::string& scene_path() const { return scene_path_; }
  const std::string& scene_sha256() const { return scene_sha256_; }
  const std::vector<std::string>& overrides() const { return overrides_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::vector<double> times_;
  Index particle_count_ = 0;
  Index body_count_ = 0;
  std::string scene_yaml_, scene_path_, scene_sha256_;
  std::vector<std::string> overrides_;
};

}  // namespace physim::output
