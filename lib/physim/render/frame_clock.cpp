#include "physim/render/frame_clock.hpp"

#include <cmath>

#include "physim/core/assert.hpp"

namespace physim::render {

std::int64_t last_frame_at_or_before(double t, double fps) {
  // floor(t fps) can be off by one either way after rounding: settle it with
  // the same division frame_time() does.
  auto k = static_cast<std::int64_t>(std::floor(t * fps));
  while (k > 0 && frame_time(k, fps) > t) --k;
  while (frame_time(k + 1, fps) <= t) ++k;
  return k;
}

void hermite(double t0, const Matrix3Xd& x0, const Matrix3Xd& v0, double t1, const Matrix3Xd& x1,
             const Matrix3Xd& v1, double t, Matrix3Xd& out) {
  // Basis of the unit interval, s = (t - t0)/h.
  const double h = t1 - t0;
  const double s = (t - t0) / h;
  const double r = 1.0 - s;
  const double h00 = (1.0 + 2.0 * s) * r * r;
  const double h10 = s * r * r;
  const double h01 = s * s * (3.0 - 2.0 * s);
  const double h11 = -s * s * r;
  out = h00 * x0 + (h10 * h) * v0 + h01 * x1 + (h11 * h) * v1;
}

FrameSequencer::FrameSequencer(double fps, FrameRange range, Emit emit)
    : fps_(fps), range_(range), emit_(std::move(emit)), next_(range.first) {}

void FrameSequencer::add_sample(double t, const Eigen::Ref<const Matrix3Xd>& x,
                                const Eigen::Ref<const Matrix3Xd>& v) {
  PHYSIM_DEMAND(!have_previous_ || t > t_previous_);
  x_ = x;
  v_ = v;
  while (next_ <= range_.last) {
    const double tf = frame_time(next_, fps_);
    if (tf > t) break;
    if (tf == t) {
      emit_(next_, tf, x_);
    } else {
      // Earlier than the first sample fed in: the caller started too late.
      PHYSIM_DEMAND(have_previous_ && tf > t_previous_);
      hermite(t_previous_, x_previous_, v_previous_, t, x_, v_, tf, frame_);
      emit_(next_, tf, frame_);
    }
    ++next_;
  }
  std::swap(x_previous_, x_);
  std::swap(v_previous_, v_);
  t_previous_ = t;
  have_previous_ = true;
}

}  // namespace physim::render
