#pragma once
/// Frames at exact times k/fps, made from trajectory samples: the one code
/// that both `physim run` (samples as they are computed) and `physim render`
/// (samples read back from the HDF5 file) drive, so that both write the same
/// frames bit for bit.
#include <cstdint>
#include <functional>
#include <limits>

#include "physim/core/types.hpp"

namespace physim::render {

/// The time of frame k [s]: k / fps, one correctly rounded division, so a frame
/// and a sample k'/rate at the same rational time have the same double.
inline double frame_time(std::int64_t k, double fps) { return static_cast<double>(k) / fps; }

/// The last frame at or before time t >= 0: the largest k with k/fps <= t.
std::int64_t last_frame_at_or_before(double t, double fps);

/// Cubic Hermite interpolation at time t in [t0, t1] (t0 < t1) between positions
/// x0, x1 with velocities v0, v1 (3 x N): exact for motions cubic in time, and
/// C1 across consecutive intervals.
void hermite(double t0, const Matrix3Xd& x0, const Matrix3Xd& v0, double t1, const Matrix3Xd& x1,
             const Matrix3Xd& v1, double t, Matrix3Xd& out);

/// Inclusive range of frame numbers.
struct FrameRange {
  std::int64_t first = 0;
  std::int64_t last = std::numeric_limits<std::int64_t>::max();
};

/// Receives samples in time order and emits every frame of its range whose
/// time falls in (t_previous, t] as soon as sample t arrives: frame times equal
/// to a sample time take the sample's positions as they are, the others the
/// Hermite interpolant of the two samples around them.
class FrameSequencer {
 public:
  /// Called with the frame number, its time [s] and the positions (3 x N).
  using Emit = std::function<void(std::int64_t frame, double t, const Matrix3Xd& x)>;

  FrameSequencer(double fps, FrameRange range, Emit emit);

  /// The next sample, at time t later than the previous one.
  void add_sample(double t, const Eigen::Ref<const Matrix3Xd>& x,
                  const Eigen::Ref<const Matrix3Xd>& v);

  /// The next frame still to be emitted.
  std::int64_t next_frame() const { return next_; }
  bool done() const { return next_ > range_.last; }

 private:
  double fps_;
  FrameRange range_;
  Emit emit_;
  std::int64_t next_;
  bool have_previous_ = false;
  double t_previous_ = 0.0;
  Matrix3Xd x_previous_, v_previous_, x_, v_, frame_;
};

}  // namespace physim::render
