#pragma once
/// Whether the tests run in the sanitized build (tools/sanitize.sh: g++ with
/// AddressSanitizer and UndefinedBehaviorSanitizer, PHYSIM_SANITIZED=1 in the
/// environment). There the code runs 10 to 30 times slower and every fork() of
/// the test process costs about 6 ms (the page tables of ASan's shadow memory),
/// so the few tests that would take minutes run a shorter version of themselves
/// or leave out a part, each saying why at the place (tests/README.md).
#include <cstdlib>

namespace physim::test {

inline bool under_sanitizers() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#else
  return std::getenv("PHYSIM_SANITIZED") != nullptr;
#endif
}

}  // namespace physim::test
