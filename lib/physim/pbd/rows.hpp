#pragma once
/// Particle rows of the projections' flat arrays (3 doubles per particle: the
/// predicted positions p, the substep's start x_start) as Vec3.
#include "physim/core/types.hpp"

namespace physim::pbd {

inline Vec3 load_row(const double* p, Index i) { return Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]); }

inline void store_row(double* p, Index i, const Vec3& v) {
  p[3 * i] = v[0];
  p[3 * i + 1] = v[1];
  p[3 * i + 2] = v[2];
}

}  // namespace physim::pbd
