#include "physim/simd/kernels.hpp"

#include "physim/simd/simd_path.hpp"

namespace physim::simd {

void project_distances(const DistanceBlock& d, int begin, int end) {
  int k = avx_enabled() ? project_distance_avx(d, begin, end) : begin;
  for (; k < end; ++k) project_distance<ScalarLanes>(d, k);
}

void spring_forces(const SpringBlock& s, int begin, int end, double* force, unsigned char* active) {
  const int done = avx_enabled() ? spring_force_avx(s, begin, end, force, active) : begin;
  for (int k = done; k < end; ++k) {
    spring_force<ScalarLanes>(s, k, force + 3 * (k - begin), active + (k - begin));
  }
}

}  // namespace physim::simd
