#include "physim/core/finite.hpp"

#include <cstdint>
#include <cstring>

#include "physim/core/simd_clones.hpp"

namespace physim {

PHYSIM_SIMD_CLONES
bool all_finite(const double* data, std::size_t count) {
  constexpr std::uint64_t kExponent = 0x7FF0000000000000ULL;
  constexpr std::uint64_t kExponentOne = 0x0010000000000000ULL;
  constexpr std::uint64_t kSign = 0x8000000000000000ULL;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, data + i, sizeof bits);
    seen |= (bits & kExponent) + kExponentOne;
  }
  return (seen & kSign) == 0;
}

}  // namespace physim
