#include "physim/simd/simd_path.hpp"

#include <atomic>

namespace physim::simd {

namespace {

std::atomic<int>& state() {
  // -1: not decided yet; 0: scalar; 1: AVX.
  static std::atomic<int> value{-1};
  return value;
}

}  // namespace

bool avx_supported() {
#if defined(__x86_64__) || defined(__i386__)
  // libgcc's check includes the OS's XSAVE support of the ymm registers.
  return __builtin_cpu_supports("avx") != 0;
#else
  return false;
#endif
}

bool avx_enabled() {
  int value = state().load(std::memory_order_relaxed);
  if (value < 0) {
    value = avx_supported() ? 1 : 0;
    state().store(value, std::memory_order_relaxed);
  }
  return value == 1;
}

bool set_avx_enabled(bool enabled) {
  const bool previous = avx_enabled();
  state().store(enabled && avx_supported() ? 1 : 0, std::memory_order_relaxed);
  return previous;
}

}  // namespace physim::simd
