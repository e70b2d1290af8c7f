#include "physim/core/finite.hpp"

#include "physim/core/simd_clones.hpp"

namespace physim {

PHYSIM_SIMD_CLONES
bool all_finite(const double* data, std::size_t count) {
  std::uint64_t marks = 0;
  for (std::size_t i = 0; i < count; ++i) marks |= finite_mark(data[i]);
  return finite_marks_ok(marks);
}

}  // namespace physim
