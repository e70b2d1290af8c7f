#include "physim/integrators/registry.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "physim/integrators/bs32_integrator.hpp"
#include "physim/integrators/dop853_integrator.hpp"
#include "physim/integrators/dopri5_integrator.hpp"
#include "physim/integrators/euler_integrator.hpp"
#include "physim/integrators/heun_euler_integrator.hpp"
#include "physim/integrators/implicit_euler_integrator.hpp"
#include "physim/integrators/midpoint_integrator.hpp"
#include "physim/integrators/position_based_integrator.hpp"
#include "physim/integrators/rk4_integrator.hpp"
#include "physim/integrators/symplectic_euler_integrator.hpp"
#include "physim/integrators/velocity_verlet_integrator.hpp"

namespace physim::integrators {
namespace {

template <class T>
std::unique_ptr<Integrator> make() {
  return std::make_unique<T>();
}

std::unique_ptr<Integrator> make_pbd() { return std::make_unique<PositionBasedIntegrator>("pbd"); }
std::unique_ptr<Integrator> make_xpbd() { return std::make_unique<PositionBasedIntegrator>("xpbd"); }

// The table, in documented order: general explicit Runge-Kutta methods by order,
// then the symplectic methods for [q | v] systems, the embedded pairs, the
// implicit method and the position-based ones.
constexpr std::array kRegistry{
    IntegratorInfo{.name = "euler", .order = 1,
                   .summary = "explicit Euler: 1 evaluation/step, order 1; gains energy on oscillators",
                   .make = &make<EulerIntegrator>, .step_doubling = true,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 2},
    IntegratorInfo{.name = "midpoint", .order = 2,
                   .summary = "explicit midpoint (RK2): 2 evaluations/step, order 2",
                   .make = &make<MidpointIntegrator>, .step_doubling = true,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 3},
    IntegratorInfo{.name = "rk4", .order = 4,
                   .summary = "classical Runge-Kutta: 4 evaluations/step, order 4",
                   .make = &make<Rk4Integrator>, .step_doubling = true,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 6},
    IntegratorInfo{.name = "symplectic_euler", .order = 1,
                   .summary = "symplectic Euler (kick, drift): 1 evaluation/step, order 1, "
                              "bounded energy error",
                   .make = &make<SymplecticEulerIntegrator>, .symplectic = true, .step_doubling = true,
                   .collisions = true, .constraints = true, .fused_step = true, .state_vectors = 3},
    IntegratorInfo{.name = "verlet", .order = 2,
                   .summary = "velocity Verlet (kick, drift, kick): 1 evaluation/step, order 2, "
                              "bounded energy error",
                   .make = &make<VelocityVerletIntegrator>, .symplectic = true, .step_doubling = true,
                   .collisions = true, .constraints = true, .state_vectors = 6},
    // Embedded pairs with Hairer's error control, by order. error_order is the q of
    // the estimate (it scales as h^(q+1)): dop853's combined 5th/3rd-order estimate
    // behaves as q = 7.
    IntegratorInfo{.name = "heun_euler", .order = 2,
                   .summary = "Heun-Euler 2(1): 2 evaluations/step, adaptive, no dense output",
                   .make = &make<HeunEulerIntegrator>, .embedded = true, .error_order = 1,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 7},
    IntegratorInfo{.name = "bs32", .order = 3,
                   .summary = "Bogacki-Shampine 3(2): 3 evaluations/step (FSAL), adaptive, "
                              "cubic Hermite dense output",
                   .make = &make<Bs32Integrator>, .embedded = true, .error_order = 2, .dense_output = true,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 10},
    IntegratorInfo{.name = "dopri5", .order = 5,
                   .summary = "Dormand-Prince 5(4): 6 evaluations/step (FSAL), adaptive, 4th-order "
                              "dense output; the general-purpose default",
                   .make = &make<Dopri5Integrator>, .embedded = true, .error_order = 4, .dense_output = true,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 16},
    IntegratorInfo{.name = "dop853", .order = 8,
                   .summary = "Dormand-Prince 8(5,3): 12 evaluations/step + 3 for dense output, "
                              "adaptive, 7th-order dense output; for tight tolerances",
                   .make = &make<Dop853Integrator>, .embedded = true, .error_order = 7, .dense_output = true,
                   .collisions = true, .constraints = true, .rigid_bodies = true, .state_vectors = 28},
    // Implicit: needs the [q | v] split and OdeSystem::linearisation. Contact and
    // constraint forces are not in its linearisation, so it refuses them.
    IntegratorInfo{.name = "implicit_euler", .order = 1,
                   .summary = "linearised backward Euler (Baraff-Witkin): 1 linearisation + 1 CG solve/step, "
                              "order 1, stable for any stiffness, damps oscillations",
                   .make = &make<ImplicitEulerIntegrator>, .implicit = true, .state_vectors = 10},
    // Position-based: springs become distance constraints (pbd/); contacts and
    // rigid bodies are projected there too.
    IntegratorInfo{.name = "pbd", .order = 1,
                   .summary = "position-based dynamics (Mueller 2007): springs projected as distance constraints; "
                              "stiffness depends on substeps and iterations",
                   .make = &make_pbd, .position_based = true, .collisions = true, .rigid_bodies = true,
                   .state_vectors = 5},
    IntegratorInfo{.name = "xpbd", .order = 1,
                   .summary = "extended position-based dynamics (Macklin 2016): springs as compliant constraints, "
                              "compliance 1/k; stiffness independent of substeps and iterations",
                   .make = &make_xpbd, .position_based = true, .compliant = true, .collisions = true,
                   .rigid_bodies = true, .state_vectors = 5},
};

}  // namespace

std::span<const IntegratorInfo> registry() { return kRegistry; }

const IntegratorInfo* find_integrator(std::string_view name) {
  for (const IntegratorInfo& info : kRegistry) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

const IntegratorInfo& integrator_info(std::string_view name) {
  const IntegratorInfo* info = find_integrator(name);
  if (info == nullptr) {
    std::string known;
    for (const IntegratorInfo& entry : kRegistry) {
      known += known.empty() ? "" : ", ";
      known += entry.name;
    }
    throw std::invalid_argument("unknown integrator '" + std::string(name) + "' (known: " +
                                known + ")");
  }
  return *info;
}

std::unique_ptr<Integrator> make_integrator(std::string_view name) { return integrator_info(name).make(); }

}  // namespace physim::integrators
