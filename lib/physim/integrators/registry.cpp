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
// then the symplectic methods for [q | v] systems.
constexpr std::array kRegistry{
    IntegratorInfo{"euler", 1, false,
                   "explicit Euler: 1 evaluation/step, order 1; gains energy on oscillators",
                   &make<EulerIntegrator>},
    IntegratorInfo{"midpoint", 2, false,
                   "explicit midpoint (RK2): 2 evaluations/step, order 2",
                   &make<MidpointIntegrator>},
    IntegratorInfo{"rk4", 4, false,
                   "classical Runge-Kutta: 4 evaluations/step, order 4",
                   &make<Rk4Integrator>},
    IntegratorInfo{"symplectic_euler", 1, true,
                   "symplectic Euler (kick, drift): 1 evaluation/step, order 1, "
                   "bounded energy error",
                   &make<SymplecticEulerIntegrator>},
    IntegratorInfo{"verlet", 2, true,
                   "velocity Verlet (kick, drift, kick): 1 evaluation/step, order 2, "
                   "bounded energy error",
                   &make<VelocityVerletIntegrator>},
    // Embedded pairs with Hairer's error control, by order. error_order is the q of
    // the estimate (it scales as h^(q+1)): dop853's combined 5th/3rd-order estimate
    // behaves as q = 7.
    IntegratorInfo{"heun_euler", 2, false,
                   "Heun-Euler 2(1): 2 evaluations/step, adaptive, no dense output",
                   &make<HeunEulerIntegrator>, true, 1, false},
    IntegratorInfo{"bs32", 3, false,
                   "Bogacki-Shampine 3(2): 3 evaluations/step (FSAL), adaptive, "
                   "cubic Hermite dense output",
                   &make<Bs32Integrator>, true, 2, true},
    IntegratorInfo{"dopri5", 5, false,
                   "Dormand-Prince 5(4): 6 evaluations/step (FSAL), adaptive, 4th-order "
                   "dense output; the general-purpose default",
                   &make<Dopri5Integrator>, true, 4, true},
    IntegratorInfo{"dop853", 8, false,
                   "Dormand-Prince 8(5,3): 12 evaluations/step + 3 for dense output, "
                   "adaptive, 7th-order dense output; for tight tolerances",
                   &make<Dop853Integrator>, true, 7, true},
    // Implicit: needs the [q | v] split and OdeSystem::linearisation.
    IntegratorInfo{"implicit_euler", 1, false,
                   "linearised backward Euler (Baraff-Witkin): 1 linearisation + 1 CG solve/step, "
                   "order 1, stable for any stiffness, damps oscillations",
                   &make<ImplicitEulerIntegrator>, false, 0, false, true},
    // Position-based: springs become distance constraints (pbd/).
    IntegratorInfo{"pbd", 1, false,
                   "position-based dynamics (Mueller 2007): springs projected as distance constraints; "
                   "stiffness depends on substeps and iterations",
                   &make_pbd, false, 0, false, false, true},
    IntegratorInfo{"xpbd", 1, false,
                   "extended position-based dynamics (Macklin 2016): springs as compliant constraints, "
                   "compliance 1/k; stiffness independent of substeps and iterations",
                   &make_xpbd, false, 0, false, false, true},
};

}  // namespace

std::span<const IntegratorInfo> registry() { return kRegistry; }

const IntegratorInfo* find_integrator(std::string_view name) {
  for (const IntegratorInfo& info : kRegistry) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

std::unique_ptr<Integrator> make_integrator(std::string_view name) {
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
  return info->make();
}

}  // namespace physim::integrators
