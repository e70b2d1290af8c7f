// "No allocation per evaluation": the constraint solve, after its first call,
// neither calls malloc nor operator new. Eigen allocates through std::malloc, so
// the count is taken at malloc itself: this test binary interposes glibc's
// malloc family (forwarding to __libc_malloc and friends) and counts calls while
// `counting` is set, on the calling thread only.
//
// Under AddressSanitizer (tools/test.sh's sanitized pass) the interposition
// must not exist: the executable's malloc would shadow ASan's interceptor while
// free stays ASan's, so the first block glibc allocates (a dlerror string,
// during ASan's own start-up) is freed by the wrong allocator and ASan aborts
// with "CHECK failed: asan_posix.cpp:124 tsd_key_inited" before main. There the
// count is taken with ASan's allocation hook instead, which sees every malloc,
// calloc, realloc and operator new of its allocator: the same test, not a skip.
#include <catch2/catch.hpp>
#include <cstddef>

#include "constraints/constraint_test_support.hpp"
#include "physim/pbd/distance_projector.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define PHYSIM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PHYSIM_TEST_ASAN 1
#endif
#endif

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
}  // namespace

#if defined(PHYSIM_TEST_ASAN)
// sanitizer/allocator_interface.h (not shipped with g++'s libasan, which has the symbol).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void count_allocation(const volatile void*, std::size_t) {
  if (counting) ++allocations;
}
void ignore_free(const volatile void*) {}
// Installed before any test runs; ASan keeps at most 5 hooks, one is used here.
const int hook_installed = __sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
}

extern "C" {
void* malloc(std::size_t size) {
  if (counting) ++allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (counting) ++allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  if (counting) ++allocations;
  return __libc_realloc(pointer, size);
}
}
#endif

using namespace physim;
using namespace physim::constraint_test;

TEST_CASE("constraint solver: derivative evaluations allocate nothing after the first", "[constraints]") {
#if defined(PHYSIM_TEST_ASAN)
  REQUIRE(hook_installed != 0);
#endif
  // The chain (tridiagonal J W J^T), a pin with rods, and the circle's two rows;
  // evaluations, the violation observable and the post-step projection.
  for (const char* name : {"constrained_chain.yaml", "double_pendulum.yaml", "bead_on_wire.yaml"}) {
    const LoadedScene s = load(read_scene_file(name));
    const VectorXd y = scene::initial_state(s.desc, *s.model).y;
    dynamics::Workspace ws(*s.model, 1);
    VectorXd dydt(y.size());
    REQUIRE(dynamics::eval_derivative(*s.model, 0.0, y, dydt, ws).is_ok());  // first: rank analysis

    // The check can see an allocation (it is not vacuous).
    counting = true;
    VectorXd probe(16);
    counting = false;
    REQUIRE(allocations == 1);
    allocations = 0;

    VectorXd projected = y;
    counting = true;
    bool ok = true;
    for (int k = 0; k < 10; ++k) {
      ok = dynamics::eval_derivative(*s.model, 0.0, y, dydt, ws).is_ok() && ok;
      ok = dynamics::project_constraints(*s.model, projected, ws).is_ok() && ok;
      const ConstParticleView p(s.model->layout, y);
      ok = ws.constraints->violation({p.x, p.v}).position < 1.0 && ok;
    }
    counting = false;
    INFO(name);
    CHECK(ok);
    CHECK(allocations == 0);
    allocations = 0;
  }
}

TEST_CASE("cloth: the fused explicit step and the XPBD projection allocate nothing after the first", "[forces][runs][pbd]") {
#if defined(PHYSIM_TEST_ASAN)
  REQUIRE(hook_installed != 0);
#endif
  // A 40 x 40 sheet (6 162 springs: above the parallel threshold of the
  // spring pass) on 2 threads: the pool's hand-offs, the run kernel, the
  // spinning barrier of the one-region projection. Counted on the calling
  // thread, which takes part in every pass.
  const std::string text =
      "duration: 1\ngravity: [0, 0, -9.81]\ncloth:\n  - {name: c, corner: [0, 0, 0], size: [1, 1], "
      "resolution: [40, 40], axes: [[1, 0, 0], [0, 0, 1]], mass: 16, stiffness: {stretch: 1000, shear: 1000}, "
      "damping: 0.01, pin: [top_edge]}\n";
  const LoadedScene s = load(text);
  VectorXd y = scene::initial_state(s.desc, *s.model).y;
  dynamics::Workspace ws(*s.model, 2);
  REQUIRE(dynamics::can_fuse_symplectic_euler(*s.model, ws));
  REQUIRE(dynamics::fused_symplectic_euler_step(*s.model, 1.0e-3, y, ws));  // first: sizes the scratch

  pbd::DistanceProjector projector(*s.model, pbd::Method::kXpbd, 4, ws.pool.get(), 1);
  std::vector<double> start(y.data(), y.data() + 3 * s.model->particle_count());
  std::vector<double> p = start;
  projector.project(1.0e-3, start.data(), p.data());

  allocations = 0;
  counting = true;
  bool ok = true;
  for (int k = 0; k < 10; ++k) {
    ok = dynamics::fused_symplectic_euler_step(*s.model, 1.0e-3, y, ws) && ok;
    projector.project(1.0e-3, start.data(), p.data());
  }
  counting = false;
  CHECK(ok);
  CHECK(allocations == 0);
  allocations = 0;
}
