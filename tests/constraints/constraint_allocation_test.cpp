// "No allocation per evaluation": the constraint solve, after its first call,
// neither calls malloc nor operator new. Eigen allocates through std::malloc, so
// the count is taken at malloc itself: this test binary interposes glibc's
// malloc family (forwarding to __libc_malloc and friends) and counts calls while
// `counting` is set, on the calling thread only.
#include <catch2/catch.hpp>
#include <cstddef>

#include "constraints/constraint_test_support.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
}

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
}  // namespace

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

using namespace physim;
using namespace physim::constraint_test;

TEST_CASE("constraint solver: derivative evaluations allocate nothing after the first", "[constraints]") {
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
